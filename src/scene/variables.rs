//! The FMI variables of the unit: the one table (`modelDescription/variables.toml`,
//! turned into [`Variable`] and [`TABLE`] by build.rs) and how each parameter
//! and input maps onto a [`Scene`]. The FMU, the command line's `--set` and the
//! generated modelDescription.xml all go through here.

use crate::core::math::{Real, Shown};
use crate::scene::{ContactAngleSpec, Scene, SceneError, SurfaceTensionSpec};

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set before the run, fixed during it.
    Parameter,
    /// Computed from parameters at the end of initialisation.
    CalculatedParameter,
    /// Set by the master between communication steps.
    Input,
    /// Measured by the unit.
    Output,
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation.
    Fixed,
    /// May change between communication steps (not used yet).
    Tunable,
    /// A Real that changes continuously in time.
    Continuous,
    /// Changes only at communication points.
    Discrete,
}

/// A physical effect that only some scenes have; its variables exist only there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// Surface tension at the fluid–fluid interface.
    SurfaceTension,
    /// The dynamic contact angle at the triple line.
    ContactAngle,
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariableInfo {
    /// FMI name.
    pub name: &'static str,
    /// FMI value reference.
    pub value_reference: u32,
    /// Base type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// SI unit, if any.
    pub unit: Option<&'static str>,
    /// Smallest allowed value (inclusive).
    pub min: Option<Real>,
    /// Largest allowed value (inclusive).
    pub max: Option<Real>,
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

    /// FMI name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The variable called `name`.
    pub fn by_name(name: &str) -> Option<Variable> {
        Variable::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// The variable with value reference `vr`.
    pub fn by_value_reference(vr: u32) -> Option<Variable> {
        Variable::ALL
            .iter()
            .copied()
            .find(|v| v.info().value_reference == vr)
    }

    /// Whether `scene` has this variable: its effect is one the scene has and,
    /// for an output, the scene lists it (or lists none).
    pub fn applies_to(self, scene: &Scene) -> bool {
        let info = self.info();
        let effect = match info.effect {
            None => true,
            Some(Effect::SurfaceTension) => scene.effects.surface_tension,
            Some(Effect::ContactAngle) => scene.effects.contact_angle,
        };
        let listed = info.causality != Causality::Output
            || scene.output.observables.is_empty()
            || scene.output.observables.iter().any(|o| o == info.name);
        effect && listed
    }

    /// Parses the text form of a value of this variable (as given on a command line).
    pub fn parse(self, text: &str) -> Result<Value, SceneError> {
        let name = self.name();
        let t = text.trim();
        let bad = |what: &str| SceneError {
            field: name.into(),
            message: format!("'{}' is not {what}", crate::scene::quoted(text)),
        };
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
}

/// A value of a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(Real),
    /// fmi2Integer.
    Integer(i64),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

impl Value {
    fn real(&self) -> Option<Real> {
        match self {
            Value::Real(v) => Some(*v),
            Value::Integer(v) => Some(*v as Real),
            _ => None,
        }
    }
}

/// A setting's keyword, as the scene file spells it (its serde name).
fn keyword<T: serde::Serialize>(setting: &T) -> Value {
    match toml::Value::try_from(setting) {
        Ok(toml::Value::String(name)) => Value::String(name),
        other => unreachable!("a setting's keyword is a string, got {other:?}"),
    }
}

fn type_error(variable: Variable, value: &Value) -> SceneError {
    SceneError {
        field: variable.name().into(),
        message: format!(
            "is of type {:?}, cannot take {value:?}",
            variable.info().kind
        ),
    }
}

fn surface_tension(scene: &mut Scene) -> &mut SurfaceTensionSpec {
    scene.surface_tension.get_or_insert(SurfaceTensionSpec {
        sigma: 0.0,
        model: Default::default(),
        initial_guess: Default::default(),
    })
}

fn contact_angle(scene: &mut Scene) -> &mut ContactAngleSpec {
    scene.contact_angle.get_or_insert(ContactAngleSpec {
        advancing: 90.0,
        receding: 90.0,
        velocity_scale: 1.0,
        model: Default::default(),
    })
}

/// The value a scene gives a parameter, calculated parameter or input (None for outputs).
pub fn scene_value(scene: &Scene, variable: Variable) -> Option<Value> {
    use Variable as V;
    let numerics = scene.numerics();
    let angles = scene.contact_angle.as_ref();
    Some(match variable {
        V::Fluid1Density => Value::Real(scene.fluid1.density),
        V::Fluid1Viscosity => Value::Real(scene.fluid1.viscosity),
        V::Fluid2Density => Value::Real(scene.fluid2.density),
        V::Fluid2Viscosity => Value::Real(scene.fluid2.viscosity),
        V::GravityX => Value::Real(scene.gravity[0]),
        V::GravityY => Value::Real(scene.gravity[1]),
        V::AccelerationX => Value::Real(scene.body_acceleration[0]),
        V::AccelerationY => Value::Real(scene.body_acceleration[1]),
        V::EffectsSurfaceTension => Value::Boolean(scene.effects.surface_tension),
        V::Sigma => Value::Real(scene.surface_tension.as_ref().map_or(0.0, |s| s.sigma)),
        V::SurfaceTensionModel => keyword(
            &scene
                .surface_tension
                .as_ref()
                .map(|s| s.model)
                .unwrap_or_default(),
        ),
        V::SurfaceTensionInitialGuess => keyword(
            &scene
                .surface_tension
                .as_ref()
                .map(|s| s.initial_guess)
                .unwrap_or_default(),
        ),
        V::EffectsContactAngle => Value::Boolean(scene.effects.contact_angle),
        V::ContactAngleAdvancing => Value::Real(angles.map_or(90.0, |a| a.advancing)),
        V::ContactAngleReceding => Value::Real(angles.map_or(90.0, |a| a.receding)),
        V::ContactAngleStatic => Value::Real(angles.map_or(90.0, |a| {
            crate::physics::settings::static_angle(
                a.advancing.to_radians(),
                a.receding.to_radians(),
            )
            .to_degrees()
        })),
        V::ContactAngleVelocityScale => Value::Real(angles.map_or(1.0, |a| a.velocity_scale)),
        V::NumericsParticleSpacing => Value::Real(numerics.particle_spacing),
        V::NumericsSupportFactor => Value::Real(numerics.support_factor),
        V::NumericsPpeTolerance => Value::Real(numerics.ppe_tolerance),
        V::NumericsPpeMaxIterations => Value::Integer(numerics.ppe_max_iterations as i64),
        V::NumericsCfl => Value::Real(numerics.cfl),
        V::NumericsMaxTimeStep => Value::Real(numerics.max_time_step),
        V::NumericsShifting => Value::Real(numerics.shifting),
        V::NumericsVolumeCorrection => Value::Real(numerics.volume_correction),
        V::NumericsViscosity => keyword(&numerics.viscosity),
        V::NumericsLaplacian => keyword(&numerics.laplacian),
        V::NumericsThreads => Value::Integer(numerics.threads as i64),
        V::NumericsMaxPoints => Value::Integer(numerics.max_points as i64),
        V::NumericsMaxInternalSteps => Value::Integer(numerics.max_internal_steps as i64),
        V::NumericsSeeding => keyword(&numerics.seeding),
        V::NumericsViscousStress => keyword(&numerics.viscous_stress),
        V::OutputVtkDir => Value::String(scene.output.vtk_dir.clone()),
        V::OutputVtkInterval => Value::Real(scene.output.vtk_interval),
        output_variables!() => return None,
    })
}

/// Sets a parameter or input of `scene`. Only the type is checked here; the
/// ranges are checked by [`check_bounds`] and [`Scene::validate`] when the run
/// is built, so that parameters may be set in any order.
pub fn set_scene_value(
    scene: &mut Scene,
    variable: Variable,
    value: Value,
) -> Result<(), SceneError> {
    use Variable as V;
    let info = variable.info();
    if !matches!(info.causality, Causality::Parameter | Causality::Input) {
        return Err(SceneError {
            field: info.name.into(),
            message: format!("is a {:?} and cannot be set", info.causality),
        });
    }
    let real = || value.real().ok_or_else(|| type_error(variable, &value));
    let count = || -> Result<usize, SceneError> {
        match value {
            Value::Integer(v) if v >= 0 => Ok(v as usize),
            Value::Integer(v) => Err(SceneError {
                field: info.name.into(),
                message: format!("must be zero or positive, got {v}"),
            }),
            _ => Err(type_error(variable, &value)),
        }
    };
    let boolean = || match value {
        Value::Boolean(b) => Ok(b),
        _ => Err(type_error(variable, &value)),
    };
    let text = || match &value {
        Value::String(s) => Ok(s.trim().to_string()),
        _ => Err(type_error(variable, &value)),
    };
    // A setting named by its keyword, read as the scene file reads it.
    fn from_keyword<T: serde::de::DeserializeOwned>(
        field: &str,
        text: &str,
    ) -> Result<T, SceneError> {
        use serde::de::IntoDeserializer;
        T::deserialize(text.into_deserializer()).map_err(|e: serde::de::value::Error| {
            // serde says "unknown variant `x`, expected `a` or `b`": keep what it expects.
            let e = e.to_string();
            let expected = e
                .split_once(", expected ")
                .map_or(e.as_str(), |(_, tail)| tail);
            SceneError {
                field: field.into(),
                message: format!(
                    "'{}' is not one of its keywords; expected {expected}",
                    crate::scene::quoted(text)
                ),
            }
        })
    }
    match variable {
        V::Fluid1Density => scene.fluid1.density = real()?,
        V::Fluid1Viscosity => scene.fluid1.viscosity = real()?,
        V::Fluid2Density => scene.fluid2.density = real()?,
        V::Fluid2Viscosity => scene.fluid2.viscosity = real()?,
        V::GravityX => scene.gravity[0] = real()?,
        V::GravityY => scene.gravity[1] = real()?,
        V::AccelerationX => scene.body_acceleration[0] = real()?,
        V::AccelerationY => scene.body_acceleration[1] = real()?,
        V::EffectsSurfaceTension => scene.effects.surface_tension = boolean()?,
        V::Sigma => surface_tension(scene).sigma = real()?,
        V::SurfaceTensionModel => surface_tension(scene).model = from_keyword(info.name, &text()?)?,
        V::SurfaceTensionInitialGuess => {
            surface_tension(scene).initial_guess = from_keyword(info.name, &text()?)?
        }
        V::EffectsContactAngle => scene.effects.contact_angle = boolean()?,
        V::ContactAngleAdvancing => contact_angle(scene).advancing = real()?,
        V::ContactAngleReceding => contact_angle(scene).receding = real()?,
        V::ContactAngleVelocityScale => contact_angle(scene).velocity_scale = real()?,
        V::NumericsParticleSpacing => scene.numerics.particle_spacing = Some(real()?),
        V::NumericsSupportFactor => scene.numerics.support_factor = Some(real()?),
        V::NumericsPpeTolerance => scene.numerics.ppe_tolerance = Some(real()?),
        V::NumericsPpeMaxIterations => scene.numerics.ppe_max_iterations = Some(count()?),
        V::NumericsCfl => scene.numerics.cfl = Some(real()?),
        V::NumericsMaxTimeStep => scene.numerics.max_time_step = Some(real()?),
        V::NumericsShifting => scene.numerics.shifting = Some(real()?),
        V::NumericsVolumeCorrection => scene.numerics.volume_correction = Some(real()?),
        V::NumericsViscosity => scene.numerics.viscosity = Some(from_keyword(info.name, &text()?)?),
        V::NumericsLaplacian => scene.numerics.laplacian = Some(from_keyword(info.name, &text()?)?),
        V::NumericsThreads => scene.numerics.threads = Some(count()?),
        V::NumericsMaxPoints => scene.numerics.max_points = Some(count()?),
        V::NumericsMaxInternalSteps => scene.numerics.max_internal_steps = Some(count()?),
        V::NumericsSeeding => scene.numerics.seeding = Some(from_keyword(info.name, &text()?)?),
        V::NumericsViscousStress => {
            scene.numerics.viscous_stress = Some(from_keyword(info.name, &text()?)?)
        }
        V::OutputVtkDir => scene.output.vtk_dir = text()?,
        V::OutputVtkInterval => scene.output.vtk_interval = real()?,
        V::ContactAngleStatic | output_variables!() => {
            unreachable!("causality checked above")
        }
    }
    Ok(())
}

/// Checks every Real and Integer parameter and input against the table's
/// bounds (and for NaN), those of an effect switched off too (a master may
/// switch it on again); the error names the variable and the value. A scene
/// without an effect reads that effect's defaults, which are within bounds.
pub fn check_bounds(scene: &Scene) -> Result<(), SceneError> {
    for &variable in Variable::ALL {
        let info = variable.info();
        if !matches!(info.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let Some(value) = scene_value(scene, variable).and_then(|v| v.real()) else {
            continue;
        };
        let low = info.min.unwrap_or(Real::NEG_INFINITY);
        let high = info.max.unwrap_or(Real::INFINITY);
        if value.is_nan() || value < low || value > high || value.is_infinite() {
            return Err(SceneError {
                field: info.name.into(),
                message: format!(
                    "{} is not allowed: it must be a finite number in [{}, {}]{}",
                    Shown(value),
                    Shown(low),
                    Shown(high),
                    info.unit.map(|u| format!(" {u}")).unwrap_or_default()
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_references_are_unique_and_found() {
        for &v in Variable::ALL {
            assert_eq!(Variable::by_name(v.name()), Some(v));
            assert_eq!(
                Variable::by_value_reference(v.info().value_reference),
                Some(v)
            );
        }
        assert_eq!(TABLE_DIGEST.len(), 64);
    }

    #[test]
    fn every_parameter_round_trips_through_a_scene() {
        let mut scene = Scene::from_file(std::path::Path::new("cases/falling_blob.toml")).unwrap();
        for &v in Variable::ALL {
            if v.info().causality != Causality::Parameter && v.info().causality != Causality::Input
            {
                continue;
            }
            let value = scene_value(&scene, v).unwrap();
            set_scene_value(&mut scene, v, value.clone()).unwrap();
            assert_eq!(scene_value(&scene, v).unwrap(), value, "{}", v.name());
        }
    }
}

#[cfg(test)]
mod keyword_tests {
    use super::*;

    /// Each string parameter reads back the keyword it was set to (the scene
    /// file's spelling), and refuses an unknown one naming the variable and
    /// the value; the scene keeps what it had.
    #[test]
    fn string_parameters_take_their_keywords() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/cases/static_droplet.toml"
        ))
        .unwrap();
        let mut scene = Scene::from_toml(&text).unwrap();
        for (variable, keywords) in [
            (Variable::SurfaceTensionModel, &["csf", "jump"][..]),
            (
                Variable::SurfaceTensionInitialGuess,
                &["young_laplace", "printed", "none"],
            ),
            (Variable::NumericsViscosity, &["explicit", "implicit"]),
            (Variable::NumericsLaplacian, &["corrected", "ldd"]),
            (Variable::NumericsSeeding, &["lattice", "conforming"]),
            (Variable::NumericsViscousStress, &["full", "laplacian"]),
        ] {
            for keyword in keywords {
                set_scene_value(&mut scene, variable, Value::String(format!(" {keyword} ")))
                    .unwrap();
                assert_eq!(
                    scene_value(&scene, variable),
                    Some(Value::String(keyword.to_string())),
                    "{}",
                    variable.name()
                );
            }
            let e = set_scene_value(&mut scene, variable, Value::String("hexagonal".into()))
                .expect_err("an unknown keyword passed");
            assert_eq!(e.field, variable.name());
            assert!(e.message.contains("hexagonal"), "{}", e.message);
            assert_eq!(
                scene_value(&scene, variable),
                Some(Value::String(keywords.last().unwrap().to_string()))
            );
        }
    }
}
