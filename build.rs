//! Turns the one variable table, `modelDescription/variables.toml`, into Rust:
//! the scene's side (`$OUT_DIR/variables.rs`, included by
//! `src/scene/variables.rs`: names, kinds of value, units, bounds, roles,
//! effects) and the FMI side (`$OUT_DIR/fmi_variables.rs`, included by
//! `src/fmi/variables.rs`: value references, causality, variability, and the
//! table digest that enters every FMU's GUID). A malformed table stops the
//! build with a message naming the row.

use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::PathBuf;

const TABLE: &str = "modelDescription/variables.toml";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    variable: Vec<Row>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Row {
    name: String,
    value_reference: u32,
    #[serde(rename = "type")]
    kind: String,
    causality: String,
    variability: Option<String>,
    unit: Option<String>,
    min: Option<toml::Value>,
    max: Option<toml::Value>,
    min_open: Option<bool>,
    max_open: Option<bool>,
    effect: Option<String>,
    description: String,
}

fn fail(message: String) -> ! {
    panic!("{TABLE}: {message}");
}

/// `fluid1.density` → `Fluid1Density`.
fn variant_name(name: &str) -> String {
    name.split(['.', '_'])
        .map(|part| {
            let mut chars = part.chars();
            match chars.next() {
                Some(first) => first.to_ascii_uppercase().to_string() + chars.as_str(),
                None => String::new(),
            }
        })
        .collect()
}

fn bound(row: &Row, value: &Option<toml::Value>, which: &str) -> String {
    match value {
        None => "None".into(),
        Some(toml::Value::Float(v)) => format!("Some({v:?})"),
        Some(toml::Value::Integer(v)) => format!("Some({:?})", *v as f64),
        Some(other) => fail(format!(
            "{}: {which} must be a number, got {other}",
            row.name
        )),
    }
}

fn main() {
    println!("cargo:rerun-if-changed={TABLE}");
    println!("cargo:rerun-if-changed=build.rs");
    let text = std::fs::read_to_string(TABLE).unwrap_or_else(|e| fail(format!("cannot read: {e}")));
    let table: Table = toml::from_str(&text).unwrap_or_else(|e| fail(format!("{e}")));

    let mut names = HashSet::new();
    let mut references = HashSet::new();
    let mut variants = HashSet::new();
    let mut rows = String::new();
    let mut fmi_rows = String::new();
    let mut all = String::new();
    let mut enum_body = String::new();
    let mut outputs = Vec::new();
    for row in &table.variable {
        if !names.insert(row.name.clone()) {
            fail(format!("{} is declared twice", row.name));
        }
        if !references.insert(row.value_reference) {
            fail(format!(
                "{}: value_reference {} is taken",
                row.name, row.value_reference
            ));
        }
        let variant = variant_name(&row.name);
        if !variants.insert(variant.clone()) {
            fail(format!("{}: Rust name {variant} clashes", row.name));
        }
        let kind = match row.kind.as_str() {
            "Real" | "Integer" | "Boolean" | "String" => row.kind.clone(),
            other => fail(format!("{}: unknown type {other}", row.name)),
        };
        let (causality, role) = match row.causality.as_str() {
            "parameter" => ("Parameter", "Parameter"),
            "calculatedParameter" => ("CalculatedParameter", "Calculated"),
            "input" => ("Input", "Input"),
            "output" => ("Output", "Output"),
            other => fail(format!("{}: unknown causality {other}", row.name)),
        };
        let variability = match (row.variability.as_deref(), causality, kind.as_str()) {
            (Some("fixed"), _, _) => "Fixed",
            (Some("tunable"), _, _) => "Tunable",
            (Some("continuous"), _, "Real") => "Continuous",
            (Some("discrete"), _, _) => "Discrete",
            (Some(other), _, _) => fail(format!("{}: variability {other} not allowed", row.name)),
            (None, "Parameter" | "CalculatedParameter", _) => "Fixed",
            (None, _, "Real") => "Continuous",
            (None, _, _) => "Discrete",
        };
        let effect = match row.effect.as_deref() {
            None => "None".to_string(),
            Some("surface_tension") => "Some(Effect::SurfaceTension)".into(),
            Some("contact_angle") => "Some(Effect::ContactAngle)".into(),
            Some(other) => fail(format!("{}: unknown effect {other}", row.name)),
        };
        // The scene holds Integer parameters and inputs as counts (usize) and
        // refuses a negative one by its range: the range must not reach below 0.
        if kind == "Integer" && matches!(causality, "Parameter" | "Input") {
            match &row.min {
                Some(toml::Value::Integer(v)) if *v >= 0 => {}
                _ => fail(format!(
                    "{}: an Integer parameter needs a min of 0 or more",
                    row.name
                )),
            }
        }
        let (min_open, max_open) = (row.min_open.unwrap_or(false), row.max_open.unwrap_or(false));
        if (min_open && row.min.is_none()) || (max_open && row.max.is_none()) {
            fail(format!("{}: an open end needs its bound", row.name));
        }
        if row.description.trim().is_empty() {
            fail(format!("{}: description must not be empty", row.name));
        }
        writeln!(
            rows,
            "    VariableInfo {{ name: {:?}, kind: Kind::{kind}, role: Role::{role}, unit: {}, min: {}, max: {}, min_open: {min_open}, max_open: {max_open}, effect: {effect}, description: {:?} }},",
            row.name,
            match &row.unit { Some(u) => format!("Some({u:?})"), None => "None".into() },
            bound(row, &row.min, "min"),
            bound(row, &row.max, "max"),
            row.description,
        )
        .unwrap();
        writeln!(
            fmi_rows,
            "    FmiVariable {{ value_reference: {}, causality: Causality::{causality}, variability: Variability::{variability} }},",
            row.value_reference,
        )
        .unwrap();
        writeln!(enum_body, "    /// `{}`: {}", row.name, row.description).unwrap();
        writeln!(enum_body, "    {variant},").unwrap();
        writeln!(all, "        Variable::{variant},").unwrap();
        if causality == "Output" {
            outputs.push(format!("Variable::{variant}"));
        }
    }

    let digest: String = Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let code = format!(
        "// Generated by build.rs from {TABLE}; do not edit.\n\n\
         /// Every variable a scene may have, in table order.\n\
         #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]\n\
         pub enum Variable {{\n{enum_body}}}\n\n\
         impl Variable {{\n    /// All variables, in table order.\n    pub const ALL: &'static [Variable] = &[\n{all}    ];\n}}\n\n\
         /// The rows of the table, indexed by `Variable as usize`.\n\
         pub static TABLE: [VariableInfo; {n}] = [\n{rows}];\n\n\
         /// The pattern matching every output (they map onto observables, not onto the scene).\n\
         macro_rules! output_variables {{\n    () => {{\n        {outputs}\n    }};\n}}\n\
         pub(crate) use output_variables;\n",
        n = table.variable.len(),
        outputs = outputs.join(" | "),
    );
    let fmi_code = format!(
        "// Generated by build.rs from {TABLE}; do not edit.\n\n\
         /// The FMI side of the rows of the table, indexed by `Variable as usize`.\n\
         pub static FMI_TABLE: [FmiVariable; {n}] = [\n{fmi_rows}];\n\n\
         /// SHA-256 of the variable table's text (part of every FMU's GUID).\n\
         pub const TABLE_DIGEST: &str = {digest:?};\n",
        n = table.variable.len(),
    );
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    std::fs::write(out.join("variables.rs"), code).unwrap();
    std::fs::write(out.join("fmi_variables.rs"), fmi_code).unwrap();
}
