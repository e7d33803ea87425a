//! The variables of a scene: the one table (`modelDescription/variables.toml`,
//! turned into [`Variable`] and [`TABLE`] by build.rs) with each variable's
//! kind of value, unit, bounds, role and effect; the [`Range`] a number must
//! lie in and the one message that refuses a value outside it; which
//! variables a scene has; and what each output measures. The scene file, the
//! command line's `--set` and the FMU all read it; how a scene's fields map
//! onto the variables is [`crate::scene::Scene::value`] and
//! [`crate::scene::Scene::set_value`].

use crate::core::math::{Real, Shown};
use crate::observables::Observables;
use crate::scene::error::{error, quoted, SceneError};
use serde::{Deserialize, Serialize};

/// The kind of value a variable holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Real,
    /// A whole number.
    Integer,
    /// True or false.
    Boolean,
    /// Text.
    String,
}

/// What a variable is to a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Set before the run, fixed during it.
    Parameter,
    /// Computed from the parameters; read, never set.
    Calculated,
    /// May change between steps of the run.
    Input,
    /// Measured from the run.
    Output,
}

impl Role {
    /// Whether a variable of this role takes a value from outside (parameters and inputs).
    pub fn is_set(self) -> bool {
        matches!(self, Role::Parameter | Role::Input)
    }
}

/// A physical effect that only some scenes have; its variables exist only there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// Surface tension at the fluid–fluid interface.
    SurfaceTension,
    /// The dynamic contact angle at the triple line.
    ContactAngle,
}

/// Which physical effects a scene has.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Effects {
    /// Surface tension at the fluid–fluid interface.
    #[serde(default)]
    pub surface_tension: bool,
    /// Dynamic contact angle at the triple line.
    #[serde(default)]
    pub contact_angle: bool,
}

impl Effects {
    /// Whether `effect` is among them.
    pub fn has(&self, effect: Effect) -> bool {
        match effect {
            Effect::SurfaceTension => self.surface_tension,
            Effect::ContactAngle => self.contact_angle,
        }
    }
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariableInfo {
    /// Name (the scene file's dotted path where it has one).
    pub name: &'static str,
    /// Kind of value.
    pub kind: Kind,
    /// What it is to the scene.
    pub role: Role,
    /// SI unit, if any.
    pub unit: Option<&'static str>,
    /// Smallest allowed value, itself allowed unless `min_open`.
    pub min: Option<Real>,
    /// Largest allowed value, itself allowed unless `max_open`.
    pub max: Option<Real>,
    /// Whether `min` itself is refused (a density or a spacing of 0).
    pub min_open: bool,
    /// Whether `max` itself is refused (a relative tolerance of 1).
    pub max_open: bool,
    /// The effect the variable belongs to (None: every scene has it).
    pub effect: Option<Effect>,
    /// What it is, in physical terms.
    pub description: &'static str,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

impl Variable {
    /// Its row of the table.
    pub fn info(self) -> &'static VariableInfo {
        &TABLE[self as usize]
    }

    /// Name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The variable called `name`.
    pub fn by_name(name: &str) -> Option<Variable> {
        Variable::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// The numbers a Real or Integer variable accepts: the table's bounds
    /// (none: every finite number), open where the table says the bound itself
    /// means nothing.
    pub fn range(self) -> Range {
        let info = self.info();
        Range {
            low: info.min.unwrap_or(Real::NEG_INFINITY),
            high: info.max.unwrap_or(Real::INFINITY),
            open_low: info.min_open,
            open_high: info.max_open,
        }
    }

    /// Refuses `value` of this variable unless it lies in its [`Variable::range`].
    pub fn check(self, value: Real) -> Result<(), SceneError> {
        self.range().check(self.name(), value, self.info().unit)
    }

    /// Parses the text form of a value of this variable (as given on a command line).
    pub fn parse(self, text: &str) -> Result<Value, SceneError> {
        let t = text.trim();
        let bad = |what: &str| error(self.name(), format!("'{}' is not {what}", quoted(text)));
        Ok(match self.info().kind {
            Kind::Real => Value::Real(t.parse().map_err(|_| bad("a number"))?),
            Kind::Integer => Value::Integer(t.parse().map_err(|_| bad("an integer"))?),
            Kind::Boolean => Value::Boolean(match t {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("true or false")),
            }),
            Kind::String => Value::String(text.to_string()),
        })
    }

    /// What this output measures in `observables`; None for a variable that
    /// is not an output or that this build does not measure (the pressure
    /// jump, until it is measured).
    pub fn measured(self, observables: &Observables) -> Option<Real> {
        use Variable as V;
        let o = observables;
        Some(match self {
            V::Fluid2CentroidX => o.centroid[0],
            V::Fluid2CentroidY => o.centroid[1],
            V::Fluid2VelocityX => o.velocity[0],
            V::Fluid2VelocityY => o.velocity[1],
            V::Fluid2Area => o.area,
            V::Fluid2Width => o.width,
            V::Fluid2Height => o.height,
            V::Fluid2Mode4 => o.mode4,
            V::Fluid2Circularity => o.circularity,
            V::Fluid2PressureJump if !o.pressure_jump.is_nan() => o.pressure_jump,
            V::Fluid1Area => o.continuous_area,
            V::Fluid2WettedLength => o.wetted_length,
            V::Fluid2ContactAngleLeft => o.contact_angle[0],
            V::Fluid2ContactAngleRight => o.contact_angle[1],
            V::KineticEnergy => o.kinetic_energy,
            V::MaxSpeed => o.max_speed,
            V::SolverSteps => o.steps as Real,
            V::SolverPoints => o.points as Real,
            V::SolverPpeIterations => o.ppe_iterations as Real,
            V::SolverDt => o.dt,
            V::SolverDtLimit => o.dt_limit.code() as Real,
            _ => return None,
        })
    }
}

/// The variables a scene with `effects`, listing the outputs `listed`, has,
/// in table order: those of its effects and, of the outputs, those it lists
/// (all when it lists none) that this build measures. The FMU's description
/// and instance and the command line's columns all take the set from here.
pub fn scene_variables(effects: &Effects, listed: &[String]) -> Vec<Variable> {
    let probe = Observables {
        pressure_jump: 0.0,
        ..Observables::default()
    };
    Variable::ALL
        .iter()
        .copied()
        .filter(|v| {
            let info = v.info();
            let effect = info.effect.is_none_or(|e| effects.has(e));
            let output = info.role != Role::Output
                || ((listed.is_empty() || listed.iter().any(|o| o == info.name))
                    && v.measured(&probe).is_some());
            effect && output
        })
        .collect()
}

/// The finite numbers between `low` and `high`, each end included unless it is open.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub low: Real,
    /// Upper end.
    pub high: Real,
    /// Whether `low` itself is refused.
    pub open_low: bool,
    /// Whether `high` itself is refused.
    pub open_high: bool,
}

impl Range {
    /// The positive finite numbers.
    pub const POSITIVE: Range = Range {
        low: 0.0,
        high: Real::INFINITY,
        open_low: true,
        open_high: false,
    };

    /// Whether `value` lies in the range (NaN and infinities never do).
    pub fn contains(&self, value: Real) -> bool {
        let above = if self.open_low {
            value > self.low
        } else {
            value >= self.low
        };
        let below = if self.open_high {
            value < self.high
        } else {
            value <= self.high
        };
        value.is_finite() && above && below
    }

    /// The one refusal of a number out of bounds, wherever it was set (scene
    /// file, command line, FMU): it names `field` and the value, and gives
    /// the range in `unit`.
    pub fn check(&self, field: &str, value: Real, unit: Option<&str>) -> Result<(), SceneError> {
        if self.contains(value) {
            return Ok(());
        }
        Err(error(
            field,
            format!(
                "{} is not allowed: it must be a finite number in {}{}, {}{}{}",
                Shown(value),
                // A finite number never reaches an infinite end.
                if self.open_low || self.low.is_infinite() {
                    "("
                } else {
                    "["
                },
                Shown(self.low),
                Shown(self.high),
                if self.open_high || self.high.is_infinite() {
                    ")"
                } else {
                    "]"
                },
                // "1" is the table's unit of a ratio: nothing to print.
                unit.filter(|u| *u != "1")
                    .map(|u| format!(" {u}"))
                    .unwrap_or_default()
            ),
        ))
    }
}

/// A value of a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Real(Real),
    /// A whole number.
    Integer(i64),
    /// True or false.
    Boolean(bool),
    /// Text.
    String(String),
}

impl Value {
    /// The number it holds (a Real or an Integer).
    pub fn real(&self) -> Option<Real> {
        match self {
            Value::Real(v) => Some(*v),
            Value::Integer(v) => Some(*v as Real),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        for &v in Variable::ALL {
            assert_eq!(Variable::by_name(v.name()), Some(v));
        }
    }

    /// A closed end takes its bound, an open end refuses it; NaN and the
    /// infinities are refused everywhere.
    #[test]
    fn ranges_take_their_ends_as_the_table_and_the_open_ends_say() {
        let spacing = Variable::NumericsParticleSpacing.range();
        assert!(!spacing.contains(0.0) && spacing.contains(1e-3));
        let viscosity = Variable::Fluid1Viscosity.range();
        assert!(viscosity.contains(0.0) && !viscosity.contains(-1e-3));
        let tolerance = Variable::NumericsPpeTolerance.range();
        assert!(!tolerance.contains(0.0) && !tolerance.contains(1.0) && tolerance.contains(0.5));
        for v in [Real::NAN, Real::INFINITY, Real::NEG_INFINITY] {
            assert!(!Variable::GravityY.range().contains(v));
        }
        let e = Variable::NumericsParticleSpacing.check(-0.01).unwrap_err();
        assert_eq!(
            e.to_string(),
            "numerics.particle_spacing: -0.01 is not allowed: it must be a finite number in (0, inf) m"
        );
    }
}
