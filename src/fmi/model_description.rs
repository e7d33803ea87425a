//! Writes a scene's `modelDescription.xml` from the variable table
//! (`modelDescription/variables.toml`, via [`crate::scene::variables`] and
//! [`crate::fmi::variables`]): the
//! variables the scene has (filtered to its effects and listed outputs), the
//! scene's values as start values, every unit declared, the log categories,
//! the default experiment and the GUID.
//!
//! The GUID is a hash of the variable table and the scene's text, so a binary
//! built from another table, or a scene edited after packing, is refused at
//! instantiation (the binary recomputes it from the scene in `resources/`).

use crate::core::math::Real;
use crate::fmi::variables::{fmi, type_name, Causality, Variability, TABLE_DIGEST};
use crate::scene::variables::{scene_variables, Kind, Value};
use crate::scene::Scene;
use sha2::{Digest, Sha256};
use std::fmt::Write as _;

/// The identifier of the one binary every FMU carries (`binaries/<platform>/mpldd.so`).
pub const MODEL_IDENTIFIER: &str = "mpldd";

/// The GUID of an FMU of the scene whose file text is `scene_text`.
pub fn guid(scene_text: &str) -> String {
    let mut hash = Sha256::new();
    hash.update(TABLE_DIGEST.as_bytes());
    hash.update(b"\n");
    hash.update(scene_text.as_bytes());
    let h: Vec<String> = hash.finalize()[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let h = h.concat();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// Base-unit exponents (kg, m, s, rad) and factor of each unit the table uses.
fn base_unit(unit: &str) -> Option<(&'static str, Real)> {
    Some(match unit {
        "1" => ("", 1.0),
        "m" => ("m=\"1\"", 1.0),
        "m2" => ("m=\"2\"", 1.0),
        "s" => ("s=\"1\"", 1.0),
        "m/s" => ("m=\"1\" s=\"-1\"", 1.0),
        "m/s2" => ("m=\"1\" s=\"-2\"", 1.0),
        "kg/m3" => ("kg=\"1\" m=\"-3\"", 1.0),
        "Pa" => ("kg=\"1\" m=\"-1\" s=\"-2\"", 1.0),
        "Pa.s" => ("kg=\"1\" m=\"-1\" s=\"-1\"", 1.0),
        "N/m" => ("kg=\"1\" s=\"-2\"", 1.0),
        "J/m" => ("kg=\"1\" m=\"1\" s=\"-2\"", 1.0),
        "deg" => ("rad=\"1\"", std::f64::consts::PI / 180.0),
        _ => return None,
    })
}

/// XML attribute text.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// Shortest text that reads back as `v` (xs:double).
fn real(v: Real) -> String {
    format!("{v:?}")
}

/// The description of an FMU of `scene` (file text `scene_text`).
/// Fails with the name of a unit the table uses but this writer does not know.
pub fn model_description(scene: &Scene, scene_text: &str) -> Result<String, String> {
    let variables = scene_variables(&scene.effects, &scene.output.observables);
    let mut xml = String::new();
    writeln!(xml, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>").unwrap();
    writeln!(
        xml,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" \
         author=\"mpldd\" version=\"{}\" generationTool=\"mpldd {}\" variableNamingConvention=\"structured\" \
         numberOfEventIndicators=\"0\">",
        escape(&scene.name),
        guid(scene_text),
        escape(&scene.description),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    )
    .unwrap();
    writeln!(
        xml,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" \
         providesDirectionalDerivative=\"false\"/>"
    )
    .unwrap();

    let mut units: Vec<&str> = variables.iter().filter_map(|v| v.info().unit).collect();
    units.sort_unstable();
    units.dedup();
    xml.push_str("  <UnitDefinitions>\n");
    for unit in units {
        let (base, factor) =
            base_unit(unit).ok_or_else(|| format!("unit '{unit}' has no base-unit definition"))?;
        if base.is_empty() {
            writeln!(xml, "    <Unit name=\"{}\"/>", escape(unit)).unwrap();
        } else if factor == 1.0 {
            writeln!(
                xml,
                "    <Unit name=\"{}\"><BaseUnit {base}/></Unit>",
                escape(unit)
            )
            .unwrap();
        } else {
            writeln!(
                xml,
                "    <Unit name=\"{}\"><BaseUnit {base} factor=\"{factor:e}\"/></Unit>",
                escape(unit)
            )
            .unwrap();
        }
    }
    xml.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
    for (name, description) in crate::fmi::logging::CATEGORIES {
        writeln!(
            xml,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            escape(description)
        )
        .unwrap();
    }
    xml.push_str("  </LogCategories>\n");
    writeln!(
        xml,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        real(scene.experiment.stop_time),
        real(scene.experiment.output_step)
    )
    .unwrap();

    xml.push_str("  <ModelVariables>\n");
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (k, &v) in variables.iter().enumerate() {
        let info = v.info();
        let fmi = fmi(v);
        let index = k + 1;
        let causality = match fmi.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let variability = match fmi.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
            Variability::Discrete => "discrete",
        };
        let initial = match fmi.causality {
            Causality::Parameter => " initial=\"exact\"",
            Causality::CalculatedParameter | Causality::Output => " initial=\"calculated\"",
            Causality::Input => "",
        };
        match fmi.causality {
            Causality::Output => {
                outputs.push(index);
                initial_unknowns.push(index);
            }
            Causality::CalculatedParameter => initial_unknowns.push(index),
            _ => {}
        }
        writeln!(
            xml,
            "    <!-- index {index} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" \
             causality=\"{causality}\" variability=\"{variability}\"{initial}>",
            escape(info.name),
            fmi.value_reference,
            escape(info.description)
        )
        .unwrap();
        let start = match fmi.causality {
            Causality::Parameter | Causality::Input => scene.value(v),
            _ => None,
        };
        let mut attributes = String::new();
        let integer = info.kind == Kind::Integer;
        let bound = |b: Real| {
            if integer {
                format!("{}", b as i64)
            } else {
                real(b)
            }
        };
        if let Some(unit) = info.unit {
            write!(attributes, " unit=\"{}\"", escape(unit)).unwrap();
        }
        if let Some(min) = info.min {
            write!(attributes, " min=\"{}\"", bound(min)).unwrap();
        }
        if let Some(max) = info.max {
            write!(attributes, " max=\"{}\"", bound(max)).unwrap();
        }
        match start {
            Some(Value::Real(x)) => write!(attributes, " start=\"{}\"", real(x)).unwrap(),
            Some(Value::Integer(x)) => write!(attributes, " start=\"{x}\"").unwrap(),
            Some(Value::Boolean(x)) => write!(attributes, " start=\"{x}\"").unwrap(),
            Some(Value::String(x)) => write!(attributes, " start=\"{}\"", escape(&x)).unwrap(),
            None => {}
        }
        let element = type_name(info.kind);
        writeln!(xml, "      <{element}{attributes}/>\n    </ScalarVariable>").unwrap();
    }
    xml.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for index in &outputs {
        writeln!(xml, "      <Unknown index=\"{index}\"/>").unwrap();
    }
    xml.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for index in &initial_unknowns {
        writeln!(xml, "      <Unknown index=\"{index}\"/>").unwrap();
    }
    xml.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    Ok(xml)
}
