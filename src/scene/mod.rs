//! Scenes: geometry, fluids, effects, numerics and the default experiment,
//! read from TOML files. Unknown keys are refused; every value is checked,
//! and an error names the field and what is wrong with it.

pub mod error;
pub mod variables;

use crate::core::domain::Domain;
use crate::core::math::{Real, Shown, Vector, DIM};
use crate::core::points::{lattice, Fluid, PointCloud, CONTINUOUS, DISPERSED};
use crate::geometry2d::rings;
use crate::physics::settings::Seeding;
use crate::physics::settings::{Numerics, Physics};
use crate::physics::walls::{Polyline, WallCondition, Walls};
use crate::scene::error::{error, quoted, SceneError};
use crate::scene::variables::{output_variables, Effects, Kind, Range, Role, Value, Variable};
use crate::simulation::Simulation;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The box.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner, m.
    pub min: [Real; DIM],
    /// Upper corner, m.
    pub max: [Real; DIM],
    /// Periodic wrap per axis.
    #[serde(default)]
    pub periodic: [bool; DIM],
}

/// A wall polyline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Vertices, m.
    pub points: Vec<[Real; DIM]>,
    /// Whether the last vertex joins the first.
    #[serde(default)]
    pub closed: bool,
    /// Velocity condition.
    #[serde(default = "no_slip")]
    pub condition: WallCondition,
    /// Wall velocity, m/s.
    #[serde(default)]
    pub velocity: [Real; DIM],
}

fn no_slip() -> WallCondition {
    WallCondition::NoSlip
}

/// An axis-aligned rectangle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    /// Lower corner, m.
    pub min: [Real; DIM],
    /// Upper corner, m.
    pub max: [Real; DIM],
}

/// A circle (disc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre, m.
    pub center: [Real; DIM],
    /// Radius, m.
    pub radius: Real,
    /// A surface mode on the circle: the boundary r(φ) = R (1 + ε cos nφ)
    /// with `[n, ε]` (φ from the x axis), for oscillations at small amplitude.
    #[serde(default)]
    pub mode: Option<[Real; 2]>,
}

impl Circle {
    /// 1 + ε cos nφ of the mode at `x` (1 without one).
    fn stretch(&self, x: &Vector) -> Real {
        match self.mode {
            Some([n, amplitude]) => {
                let d = x - Vector::from(self.center);
                1.0 + amplitude * (n * d[1].atan2(d[0])).cos()
            }
            None => 1.0,
        }
    }

    /// Whether `x` lies inside the (perturbed) circle.
    fn contains(&self, x: &Vector) -> bool {
        (x - Vector::from(self.center)).norm() <= self.radius * self.stretch(x)
    }

    /// Whether `x` lies where the circle's seeding rings replace the lattice.
    fn in_ring_band(&self, x: &Vector, spacing: Real) -> bool {
        rings::in_ring_band(
            Vector::from(self.center),
            self.radius,
            |x| self.stretch(x),
            x,
            spacing,
        )
    }
}

/// A simple polygon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Polygon {
    /// Vertices in order, m.
    pub points: Vec<[Real; DIM]>,
}

/// A fluid region: exactly one of the shapes, filled with `fluid`. Points are
/// seeded where some region lies; the last region containing a point decides its fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// 1 (continuous) or 2 (dispersed).
    pub fluid: u8,
    /// Rectangle shape.
    #[serde(default)]
    pub rectangle: Option<Rectangle>,
    /// Circle shape.
    #[serde(default)]
    pub circle: Option<Circle>,
    /// Polygon shape.
    #[serde(default)]
    pub polygon: Option<Polygon>,
}

impl Region {
    /// Whether `x` lies inside the region's shape.
    pub fn contains(&self, x: &Vector) -> bool {
        if let Some(r) = &self.rectangle {
            // Half-open, [min, max) on each axis (a point on an edge shared by
            // two rectangles belongs to one of them; a lattice whose points
            // fall on both edges gives the rectangle its width's worth of
            // columns, not one more), with a tolerance of 1e-9 of the side.
            (0..DIM).all(|a| {
                let tolerance = 1e-9 * (r.max[a] - r.min[a]).abs();
                x[a] >= r.min[a] - tolerance && x[a] < r.max[a] - tolerance
            })
        } else if let Some(c) = &self.circle {
            c.contains(x)
        } else if let Some(p) = &self.polygon {
            polygon_contains(&p.points, x)
        } else {
            false
        }
    }

    /// The shape's smallest width, m: a circle's smallest diameter, a
    /// rectangle's shorter side, a polygon's width across its edges (exact
    /// where it is convex).
    fn narrowest(&self) -> Real {
        if let Some(r) = &self.rectangle {
            (0..DIM)
                .map(|a| r.max[a] - r.min[a])
                .fold(Real::INFINITY, Real::min)
        } else if let Some(c) = &self.circle {
            2.0 * c.radius * (1.0 - c.mode.map_or(0.0, |m| m[1].abs()))
        } else if let Some(p) = &self.polygon {
            let vertices: Vec<Vector> = p.points.iter().map(|v| Vector::from(*v)).collect();
            let mut width = Real::INFINITY;
            for (k, a) in vertices.iter().enumerate() {
                let edge = vertices[(k + 1) % vertices.len()] - a;
                if edge.norm() == 0.0 {
                    continue;
                }
                let normal = Vector::new(-edge[1], edge[0]) / edge.norm();
                let reach = vertices
                    .iter()
                    .map(|v| (v - a).dot(&normal).abs())
                    .fold(0.0, Real::max);
                width = width.min(reach);
            }
            width
        } else {
            0.0
        }
    }

    /// What the shape is, in a few words (for messages).
    fn shape(&self) -> String {
        if let Some(r) = &self.rectangle {
            format!("a rectangle {:?}–{:?} m", r.min, r.max)
        } else if let Some(c) = &self.circle {
            format!("a circle of radius {} m", Shown(c.radius))
        } else if let Some(p) = &self.polygon {
            format!("a polygon of {} points", p.points.len())
        } else {
            "no shape".into()
        }
    }

    /// Bounding box of the shape.
    fn bounds(&self) -> (Vector, Vector) {
        if let Some(r) = &self.rectangle {
            (Vector::from(r.min), Vector::from(r.max))
        } else if let Some(c) = &self.circle {
            let centre = Vector::from(c.center);
            let reach = c.radius * (1.0 + c.mode.map_or(0.0, |m| m[1].abs()));
            (centre.add_scalar(-reach), centre.add_scalar(reach))
        } else if let Some(p) = &self.polygon {
            let mut lo = Vector::repeat(Real::INFINITY);
            let mut hi = Vector::repeat(Real::NEG_INFINITY);
            for v in &p.points {
                let v = Vector::from(*v);
                lo = lo.inf(&v);
                hi = hi.sup(&v);
            }
            (lo, hi)
        } else {
            (Vector::zeros(), Vector::zeros())
        }
    }
}

/// The fewest particle spacings across a fluid region's narrowest width: a
/// coarser lattice does not resolve its shape (a droplet of one or two points).
pub const REGION_SPACINGS: Real = 4.0;

fn polygon_contains(points: &[[Real; DIM]], x: &Vector) -> bool {
    let mut inside = false;
    let n = points.len();
    for k in 0..n {
        let a = points[k];
        let b = points[(k + 1) % n];
        if (a[1] > x[1]) != (b[1] > x[1]) {
            let cross = a[0] + (x[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x[0] < cross {
                inside = !inside;
            }
        }
    }
    inside
}

/// Numerical settings a scene may override (the rest keep their defaults).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NumericsSpec {
    /// δr, m.
    pub particle_spacing: Option<Real>,
    /// r_s/δr.
    pub support_factor: Option<Real>,
    /// Relative residual of the pressure solve.
    pub ppe_tolerance: Option<Real>,
    /// Iteration cap of the pressure solve.
    pub ppe_max_iterations: Option<usize>,
    /// Courant number.
    pub cfl: Option<Real>,
    /// Viscous number.
    pub viscous_number: Option<Real>,
    /// Largest internal step, s.
    pub max_time_step: Option<Real>,
    /// "auto", "explicit" or "implicit".
    pub viscosity: Option<crate::physics::settings::ViscosityScheme>,
    /// "ldd" (as printed) or "corrected".
    pub laplacian: Option<crate::core::operators::LaplacianKind>,
    /// "sharp", "harmonic" or "arithmetic".
    pub pressure_mean: Option<crate::physics::settings::InterfaceMean>,
    /// "sharp", "harmonic" or "arithmetic".
    pub viscosity_mean: Option<crate::physics::settings::InterfaceMean>,
    /// Shifting coefficient.
    pub shifting: Option<Real>,
    /// See [`Numerics::volume_correction`].
    pub volume_correction: Option<Real>,
    /// Worker threads (0 = all cores).
    pub threads: Option<usize>,
    /// "cell_list", "kd_tree" or "brute_force".
    pub neighbour_search: Option<crate::core::neighbours::NeighbourAlgorithm>,
    /// "conforming" (rings along circle boundaries) or "lattice".
    pub seeding: Option<crate::physics::settings::Seeding>,
    /// See [`Numerics::seeding_jitter`].
    pub seeding_jitter: Option<Real>,
    /// "laplacian" or "full".
    pub viscous_stress: Option<crate::physics::settings::ViscousStress>,
    /// Most points a run may seed.
    pub max_points: Option<usize>,
    /// Most internal steps of one communication step.
    pub max_internal_steps: Option<usize>,
}

/// The default experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// End time, s.
    pub stop_time: Real,
    /// Time between outputs, s.
    pub output_step: Real,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            stop_time: 1.0,
            output_step: 0.01,
        }
    }
}

/// What the scene reports.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Observable names (outputs of [`crate::scene::variables::Variable`]); empty = all that apply.
    #[serde(default)]
    pub observables: Vec<String>,
    /// Directory for ParaView files of the points; empty = none.
    #[serde(default)]
    pub vtk_dir: String,
    /// Simulated time between ParaView files, s (0 = one per communication step).
    #[serde(default)]
    pub vtk_interval: Real,
}

/// Surface tension of the fluid 1 – fluid 2 interface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceTensionSpec {
    /// Surface tension coefficient σ, N/m.
    pub sigma: Real,
    /// "jump" (Young–Laplace jump in the pressure equation) or "csf".
    #[serde(default)]
    pub model: crate::physics::settings::SurfaceTensionModel,
    /// "young_laplace", "none" or "printed".
    #[serde(default)]
    pub initial_guess: crate::physics::settings::PressureGuess,
    /// "circle", "height" or "divergence".
    #[serde(default)]
    pub curvature: crate::physics::settings::CurvatureFit,
}

/// The dynamic contact angle model's parameters (method.md, Eq. 11–16).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactAngleSpec {
    /// Most stable advancing angle θ_mda, degrees.
    pub advancing: Real,
    /// Most stable receding angle θ_mdr, degrees.
    pub receding: Real,
    /// Reference speed U_ref of the velocity correction (Eq. 13), m/s.
    #[serde(default = "unit_speed")]
    pub velocity_scale: Real,
    /// How the angle acts at the triple line.
    #[serde(default)]
    pub model: crate::physics::settings::ContactAngleModel,
}

fn unit_speed() -> Real {
    1.0
}

/// A scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name.
    pub name: String,
    /// What the scene shows.
    #[serde(default)]
    pub description: String,
    /// The box.
    pub domain: DomainSpec,
    /// Wall polylines.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Fluid 1 (continuous phase).
    pub fluid1: Fluid,
    /// Fluid 2 (dispersed phase).
    pub fluid2: Fluid,
    /// Fluid regions, in order.
    pub regions: Vec<Region>,
    /// Gravity g, m/s².
    #[serde(default)]
    pub gravity: [Real; DIM],
    /// Constant extra body acceleration a, m/s².
    #[serde(default)]
    pub body_acceleration: [Real; DIM],
    /// Effects the scene has.
    #[serde(default)]
    pub effects: Effects,
    /// Surface tension parameters (needed when the scene has the effect).
    #[serde(default)]
    pub surface_tension: Option<SurfaceTensionSpec>,
    /// Contact angle parameters (needed when the scene has the effect).
    #[serde(default)]
    pub contact_angle: Option<ContactAngleSpec>,
    /// Numerical settings.
    #[serde(default)]
    pub numerics: NumericsSpec,
    /// Default experiment.
    #[serde(default)]
    pub experiment: Experiment,
    /// Reported observables.
    #[serde(default)]
    pub output: OutputSpec,
}

impl Scene {
    /// Parses and checks a scene from TOML text.
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let field = e.span().map(|_| String::new()).unwrap_or_default();
            error(
                field,
                format!("scene does not parse: {}", tidy(e.message().trim()))
                    + &location(text, e.span()),
            )
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads a scene file.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            error(
                "",
                format!("cannot read scene file {}: {e}", path.display()),
            )
        })?;
        Scene::from_toml(&text).map_err(|e| SceneError {
            field: e.field,
            message: format!("{} ({})", e.message, path.display()),
        })
    }

    /// The numerical settings: scene values over the defaults.
    pub fn numerics(&self) -> Numerics {
        let d = Numerics::default();
        let s = &self.numerics;
        Numerics {
            particle_spacing: s.particle_spacing.unwrap_or(d.particle_spacing),
            support_factor: s.support_factor.unwrap_or(d.support_factor),
            ppe_tolerance: s.ppe_tolerance.unwrap_or(d.ppe_tolerance),
            ppe_max_iterations: s.ppe_max_iterations.unwrap_or(d.ppe_max_iterations),
            cfl: s.cfl.unwrap_or(d.cfl),
            viscous_number: s.viscous_number.unwrap_or(d.viscous_number),
            max_time_step: s.max_time_step.unwrap_or(d.max_time_step),
            viscosity: s.viscosity.unwrap_or(d.viscosity),
            laplacian: s.laplacian.unwrap_or(d.laplacian),
            pressure_mean: s.pressure_mean.unwrap_or(d.pressure_mean),
            viscosity_mean: s.viscosity_mean.unwrap_or(d.viscosity_mean),
            shifting: s.shifting.unwrap_or(d.shifting),
            volume_correction: s.volume_correction.unwrap_or(d.volume_correction),
            threads: s.threads.unwrap_or(d.threads),
            neighbour_search: s.neighbour_search.unwrap_or(d.neighbour_search),
            seeding: s.seeding.unwrap_or(d.seeding),
            seeding_jitter: s.seeding_jitter.unwrap_or(d.seeding_jitter),
            viscous_stress: s.viscous_stress.unwrap_or(d.viscous_stress),
            max_points: s.max_points.unwrap_or(d.max_points),
            max_internal_steps: s.max_internal_steps.unwrap_or(d.max_internal_steps),
        }
    }

    /// The fluids and body forces.
    pub fn physics(&self) -> Physics {
        Physics {
            fluids: [self.fluid1, self.fluid2],
            gravity: Vector::from(self.gravity),
            body_acceleration: Vector::from(self.body_acceleration),
            surface_tension: match (&self.surface_tension, self.effects.surface_tension) {
                (Some(st), true) => Some(crate::physics::settings::SurfaceTension {
                    sigma: st.sigma,
                    model: st.model,
                    initial_guess: st.initial_guess,
                    curvature: st.curvature,
                }),
                _ => None,
            },
            contact_angle: match (&self.contact_angle, self.effects.contact_angle) {
                (Some(ca), true) => Some(crate::physics::settings::ContactAngle {
                    advancing: ca.advancing.to_radians(),
                    receding: ca.receding.to_radians(),
                    velocity_scale: ca.velocity_scale,
                    sigma: self.surface_tension.as_ref().map_or(0.0, |s| s.sigma),
                    model: ca.model,
                }),
                _ => None,
            },
        }
    }

    /// The box.
    pub fn domain(&self) -> Domain {
        Domain {
            min: Vector::from(self.domain.min),
            max: Vector::from(self.domain.max),
            periodic: self.domain.periodic,
        }
    }

    /// The wall elements.
    pub fn walls(&self) -> Walls {
        let domain = self.domain();
        let lines: Vec<Polyline> = self
            .walls
            .iter()
            .map(|w| Polyline {
                points: w.points.iter().map(|p| Vector::from(*p)).collect(),
                closed: w.closed,
                condition: w.condition,
                velocity: Vector::from(w.velocity),
            })
            .collect();
        Walls::from_polylines(&lines, 0.5 * (domain.min + domain.max))
    }

    /// Points of spacing δr inside the regions, at rest, p = 0: the lattice,
    /// and with conforming seeding rings along each circle's boundary.
    pub fn seed_points(&self) -> PointCloud {
        let domain = self.domain();
        let numerics = self.numerics();
        let spacing = numerics.particle_spacing;
        let physics = self.physics();
        let circles: Vec<&Circle> = match numerics.seeding {
            Seeding::Lattice => Vec::new(),
            Seeding::Conforming => self
                .regions
                .iter()
                .filter_map(|r| r.circle.as_ref())
                .collect(),
        };
        let mut positions: Vec<Vector> = lattice(&domain.min, &domain.max, spacing)
            .into_iter()
            .filter(|x| circles.iter().all(|c| !c.in_ring_band(x, spacing)))
            .collect();
        for c in &circles {
            positions.extend(
                rings::ring_points(Vector::from(c.center), c.radius, |x| c.stretch(x), spacing)
                    .into_iter()
                    .filter(|x| {
                        (0..DIM).all(|a| {
                            x[a] >= domain.min[a] + 0.5 * spacing
                                && x[a] <= domain.max[a] - 0.5 * spacing
                        })
                    })
                    .filter(|x| {
                        circles
                            .iter()
                            .all(|o| std::ptr::eq(*o, *c) || !o.in_ring_band(x, spacing))
                    }),
            );
        }
        // A point's fluid is its seeded place's; the jitter moves it after.
        let mut jitter = Jitter::new(numerics.seeding_jitter * spacing);
        let mut cloud = PointCloud::default();
        for x in positions {
            if let Some(region) = self.regions.iter().rev().find(|r| r.contains(&x)) {
                let phase = if region.fluid == 2 {
                    DISPERSED
                } else {
                    CONTINUOUS
                };
                cloud.push(x + jitter.offset(), phase, physics.fluid(phase));
            }
        }
        cloud
    }

    /// A fresh run of this scene at t = 0.
    pub fn build(&self) -> Simulation {
        Simulation::new(
            self.domain(),
            self.walls(),
            self.physics(),
            self.numerics(),
            self.seed_points(),
        )
    }

    /// Sets a parameter or input by its name in the variable table (e.g.
    /// `fluid2.density`, `numerics.particle_spacing`, `gravity_y`) from its
    /// text form, then re-checks the scene. A value that is refused leaves
    /// the scene as it was.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), SceneError> {
        self.set_all([(name, value)])
    }

    /// Sets several parameters as [`Scene::set`] does, checking the scene once
    /// they are all in: values that only agree together (the advancing and
    /// the receding angle) may come in any order. A refusal leaves the scene
    /// as it was.
    pub fn set_all<'a>(
        &mut self,
        values: impl IntoIterator<Item = (&'a str, &'a str)>,
    ) -> Result<(), SceneError> {
        let before = self.clone();
        let apply = || {
            for (name, value) in values {
                let variable = Variable::by_name(name).ok_or_else(|| {
                    let field = if name.trim().is_empty() {
                        "parameter name"
                    } else {
                        name
                    };
                    error(field, format!("no such parameter '{}'", quoted(name)))
                })?;
                let value = variable.parse(value)?;
                self.set_value(variable, value)?;
            }
            self.validate()
        };
        let checked = apply();
        if checked.is_err() {
            *self = before;
        }
        checked
    }

    /// A fresh run of this scene at t = 0, after checking every value.
    pub fn try_build(&self) -> Result<Simulation, SceneError> {
        self.validate()?;
        Ok(self.build())
    }

    /// Checks every Real and Integer parameter and input against its
    /// [`Variable::range`], the table's bounds: those of an effect switched
    /// off too (it may be switched on again). A scene without an effect
    /// reads that effect's defaults, which are within bounds.
    pub fn check_bounds(&self) -> Result<(), SceneError> {
        for &variable in Variable::ALL {
            if !variable.info().role.is_set() {
                continue;
            }
            if let Some(value) = self.value(variable).and_then(|v| v.real()) {
                variable.check(value)?;
            }
        }
        Ok(())
    }

    /// Checks every value: the variables against the table's bounds
    /// ([`Scene::check_bounds`]), then the rules that bind several fields
    /// or fields the table does not hold (the domain, the walls, the
    /// regions, the spacing against them, the angles' order, the tables
    /// an effect needs); the first problem found is returned.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.check_bounds()?;
        let positive =
            |field: &str, v: Real, unit: Option<&str>| Range::POSITIVE.check(field, v, unit);
        let finite = |field: &str, v: &[Real]| {
            if v.iter().all(|c| c.is_finite()) {
                Ok(())
            } else {
                Err(error(field, format!("must be finite, got {v:?}")))
            }
        };
        if self.name.trim().is_empty() {
            return Err(error("name", "must not be empty"));
        }
        finite("domain.min", &self.domain.min)?;
        finite("domain.max", &self.domain.max)?;
        for a in 0..DIM {
            if self.domain.max[a] <= self.domain.min[a] {
                return Err(error(
                    "domain.max",
                    format!(
                        "must exceed domain.min along axis {a}, got {:?} vs {:?}",
                        self.domain.max, self.domain.min
                    ),
                ));
            }
        }
        let numerics = self.numerics();
        positive("numerics.viscous_number", numerics.viscous_number, None)?;
        positive("experiment.stop_time", self.experiment.stop_time, Some("s"))?;
        positive(
            "experiment.output_step",
            self.experiment.output_step,
            Some("s"),
        )?;
        let extent = self.domain().extent();
        let spacing = numerics.particle_spacing;
        if (0..DIM).any(|a| extent[a] < 2.0 * spacing) {
            return Err(error(
                "numerics.particle_spacing",
                format!(
                    "{} m does not fit two points across the domain",
                    Shown(spacing)
                ),
            ));
        }
        for (k, w) in self.walls.iter().enumerate() {
            let field = format!("walls[{k}]");
            if w.points.len() < 2 {
                return Err(error(
                    format!("{field}.points"),
                    format!("needs at least 2 points, got {}", w.points.len()),
                ));
            }
            for (m, p) in w.points.iter().enumerate() {
                finite(&format!("{field}.points[{m}]"), p)?;
                if m > 0 && w.points[m - 1] == *p {
                    return Err(error(
                        format!("{field}.points[{m}]"),
                        format!("repeats the previous point {p:?}"),
                    ));
                }
            }
            finite(&format!("{field}.velocity"), &w.velocity)?;
        }
        if self.regions.is_empty() {
            return Err(error("regions", "at least one fluid region is needed"));
        }
        let domain = self.domain();
        let slack = 1e-9 * extent.norm();
        for (k, r) in self.regions.iter().enumerate() {
            let field = format!("regions[{k}]");
            if r.fluid != 1 && r.fluid != 2 {
                return Err(error(
                    format!("{field}.fluid"),
                    format!("must be 1 or 2, got {}", r.fluid),
                ));
            }
            let shapes =
                r.rectangle.is_some() as u8 + r.circle.is_some() as u8 + r.polygon.is_some() as u8;
            if shapes != 1 {
                return Err(error(
                    field,
                    format!("needs exactly one of rectangle, circle, polygon; got {shapes}"),
                ));
            }
            if let Some(c) = &r.circle {
                finite(&format!("{field}.circle.center"), &c.center)?;
                positive(&format!("{field}.circle.radius"), c.radius, Some("m"))?;
                if let Some([n, amplitude]) = c.mode {
                    if !(n >= 2.0 && n.fract() == 0.0 && amplitude.abs() < 0.5) {
                        return Err(error(
                            format!("{field}.circle.mode"),
                            format!(
                                        "must be [n, amplitude] with a whole n ≥ 2 and |amplitude| < 0.5, got [{}, {}]",
                                Shown(n),
                                Shown(amplitude)
                            ),
                        ));
                    }
                }
            }
            if let Some(rect) = &r.rectangle {
                finite(&format!("{field}.rectangle.min"), &rect.min)?;
                finite(&format!("{field}.rectangle.max"), &rect.max)?;
                if (0..DIM).any(|a| rect.max[a] <= rect.min[a]) {
                    return Err(error(
                        format!("{field}.rectangle"),
                        format!("max {:?} must exceed min {:?}", rect.max, rect.min),
                    ));
                }
            }
            if let Some(p) = &r.polygon {
                if p.points.len() < 3 {
                    return Err(error(
                        format!("{field}.polygon.points"),
                        format!("needs at least 3 points, got {}", p.points.len()),
                    ));
                }
                for (m, v) in p.points.iter().enumerate() {
                    finite(&format!("{field}.polygon.points[{m}]"), v)?;
                }
            }
            let (lo, hi) = r.bounds();
            // Along a periodic axis a region may reach past the sides, by at most a period.
            let reach = |a: usize| if domain.periodic[a] { extent[a] } else { 0.0 } + slack;
            if (0..DIM)
                .any(|a| lo[a] < domain.min[a] - reach(a) || hi[a] > domain.max[a] + reach(a))
            {
                return Err(error(
                    field,
                    format!(
                        "extends outside the domain (by more than a period along a periodic axis): \
                         its bounds {:?}–{:?} are not within {:?}–{:?}",
                        lo.as_slice(),
                        hi.as_slice(),
                        self.domain.min,
                        self.domain.max
                    ),
                ));
            }
        }
        // The lattice over the box, and the rings of each circle, seeded
        // whole before those outside the box are dropped.
        let rings: Real = match numerics.seeding {
            Seeding::Lattice => 0.0,
            Seeding::Conforming => self
                .regions
                .iter()
                .filter_map(|r| r.circle.as_ref())
                .map(|c| {
                    let reach = c.radius * (1.0 + c.mode.map_or(0.0, |m| m[1].abs()))
                        + rings::RING_LAYERS as Real * spacing;
                    std::f64::consts::PI * (reach / spacing).powi(2)
                })
                .sum(),
        };
        let points = (0..DIM).map(|a| extent[a] / spacing).product::<Real>() + rings;
        if points > numerics.max_points as Real {
            return Err(error(
                "numerics.particle_spacing",
                format!(
                    "{} m gives about {} points, more than numerics.max_points = {}; \
                     take a coarser spacing or raise numerics.max_points",
                    Shown(spacing),
                    Shown(points.round()),
                    numerics.max_points
                ),
            ));
        }
        // The narrowest region decides: its message gives the spacing that resolves them all.
        if let Some((k, r)) = self
            .regions
            .iter()
            .enumerate()
            .filter(|(_, r)| r.narrowest() < REGION_SPACINGS * spacing)
            .min_by(|a, b| a.1.narrowest().total_cmp(&b.1.narrowest()))
        {
            return Err(error(
                "numerics.particle_spacing",
                format!(
                    "{} m leaves regions[{k}] ({}) {} spacings across, fewer than the {} a \
                     fluid region needs to be resolved; take a spacing of at most {} m",
                    Shown(spacing),
                    r.shape(),
                    Shown((r.narrowest() / spacing * 100.0).floor() / 100.0),
                    REGION_SPACINGS,
                    Shown(r.narrowest() / REGION_SPACINGS)
                ),
            ));
        }
        let outputs: Vec<&str> = Variable::ALL
            .iter()
            .filter(|v| v.info().role == Role::Output)
            .map(|v| v.name())
            .collect();
        if let Some(bad) = self
            .output
            .observables
            .iter()
            .find(|o| !outputs.contains(&o.as_str()))
        {
            return Err(error(
                "output.observables",
                format!("unknown observable '{bad}'; known: {}", outputs.join(", ")),
            ));
        }
        if let (true, None) = (self.effects.surface_tension, &self.surface_tension) {
            return Err(error(
                "surface_tension",
                "the scene has effects.surface_tension but no [surface_tension] table with sigma",
            ));
        }
        if let (true, None) = (self.effects.contact_angle, &self.contact_angle) {
            return Err(error(
                "contact_angle",
                "the scene has effects.contact_angle but no [contact_angle] table",
            ));
        }
        // The angles' order is checked with the effect switched off too:
        // contact_angle.static is read from them.
        if let Some(ca) = &self.contact_angle {
            if ca.advancing < ca.receding {
                return Err(error(
                    "contact_angle.advancing",
                    format!(
                        "must not be below contact_angle.receding ({}), got {}",
                        Shown(ca.receding),
                        Shown(ca.advancing)
                    ),
                ));
            }
            if self.effects.contact_angle
                && self.surface_tension.as_ref().is_none_or(|s| s.sigma <= 0.0)
            {
                return Err(error(
                    "effects.contact_angle",
                    "the contact angle model takes σ of the [surface_tension] table, \
                     which the scene lacks or sets to 0",
                ));
            }
        }
        Ok(())
    }
}

/// How the scene's fields map onto the variable table: the value each
/// parameter, calculated value and input has, and setting one.
impl Scene {
    /// The value this scene gives a parameter, calculated value or input
    /// (None for outputs).
    pub fn value(&self, variable: Variable) -> Option<Value> {
        use Variable as V;
        let numerics = self.numerics();
        let angles = self.contact_angle.as_ref();
        let tension = self.surface_tension.as_ref();
        Some(match variable {
            V::Fluid1Density => Value::Real(self.fluid1.density),
            V::Fluid1Viscosity => Value::Real(self.fluid1.viscosity),
            V::Fluid2Density => Value::Real(self.fluid2.density),
            V::Fluid2Viscosity => Value::Real(self.fluid2.viscosity),
            V::GravityX => Value::Real(self.gravity[0]),
            V::GravityY => Value::Real(self.gravity[1]),
            V::AccelerationX => Value::Real(self.body_acceleration[0]),
            V::AccelerationY => Value::Real(self.body_acceleration[1]),
            V::EffectsSurfaceTension => Value::Boolean(self.effects.surface_tension),
            V::Sigma => Value::Real(tension.map_or(0.0, |s| s.sigma)),
            V::SurfaceTensionModel => keyword(&tension.map(|s| s.model).unwrap_or_default()),
            V::SurfaceTensionInitialGuess => {
                keyword(&tension.map(|s| s.initial_guess).unwrap_or_default())
            }
            V::SurfaceTensionCurvature => {
                keyword(&tension.map(|s| s.curvature).unwrap_or_default())
            }
            V::EffectsContactAngle => Value::Boolean(self.effects.contact_angle),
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
            V::NumericsSeedingJitter => Value::Real(numerics.seeding_jitter),
            V::NumericsViscousStress => keyword(&numerics.viscous_stress),
            V::OutputVtkDir => Value::String(self.output.vtk_dir.clone()),
            V::OutputVtkInterval => Value::Real(self.output.vtk_interval),
            output_variables!() => return None,
        })
    }

    /// Sets a parameter or input. Only the kind of value is checked here (and
    /// that a count is not negative); the ranges are checked by
    /// [`Scene::validate`] when the run is built, so that parameters may be
    /// set in any order.
    pub fn set_value(&mut self, variable: Variable, value: Value) -> Result<(), SceneError> {
        use Variable as V;
        let info = variable.info();
        if !info.role.is_set() {
            return Err(error(
                info.name,
                match info.role {
                    Role::Calculated => "is calculated from other parameters and cannot be set",
                    _ => "is measured from the run and cannot be set",
                },
            ));
        }
        let real = || value.real().ok_or_else(|| type_error(variable, &value));
        let count = || -> Result<usize, SceneError> {
            match value {
                Value::Integer(v) if v >= 0 => Ok(v as usize),
                Value::Integer(v) => Err(variable
                    .check(v as Real)
                    .expect_err("build.rs gives every Integer parameter a min of 0 or more")),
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
        match variable {
            V::Fluid1Density => self.fluid1.density = real()?,
            V::Fluid1Viscosity => self.fluid1.viscosity = real()?,
            V::Fluid2Density => self.fluid2.density = real()?,
            V::Fluid2Viscosity => self.fluid2.viscosity = real()?,
            V::GravityX => self.gravity[0] = real()?,
            V::GravityY => self.gravity[1] = real()?,
            V::AccelerationX => self.body_acceleration[0] = real()?,
            V::AccelerationY => self.body_acceleration[1] = real()?,
            V::EffectsSurfaceTension => self.effects.surface_tension = boolean()?,
            V::Sigma => self.surface_tension_spec().sigma = real()?,
            V::SurfaceTensionModel => {
                self.surface_tension_spec().model = from_keyword(info.name, &text()?)?
            }
            V::SurfaceTensionInitialGuess => {
                self.surface_tension_spec().initial_guess = from_keyword(info.name, &text()?)?
            }
            V::SurfaceTensionCurvature => {
                self.surface_tension_spec().curvature = from_keyword(info.name, &text()?)?
            }
            V::EffectsContactAngle => self.effects.contact_angle = boolean()?,
            V::ContactAngleAdvancing => self.contact_angle_spec().advancing = real()?,
            V::ContactAngleReceding => self.contact_angle_spec().receding = real()?,
            V::ContactAngleVelocityScale => self.contact_angle_spec().velocity_scale = real()?,
            V::NumericsParticleSpacing => self.numerics.particle_spacing = Some(real()?),
            V::NumericsSupportFactor => self.numerics.support_factor = Some(real()?),
            V::NumericsPpeTolerance => self.numerics.ppe_tolerance = Some(real()?),
            V::NumericsPpeMaxIterations => self.numerics.ppe_max_iterations = Some(count()?),
            V::NumericsCfl => self.numerics.cfl = Some(real()?),
            V::NumericsMaxTimeStep => self.numerics.max_time_step = Some(real()?),
            V::NumericsShifting => self.numerics.shifting = Some(real()?),
            V::NumericsVolumeCorrection => self.numerics.volume_correction = Some(real()?),
            V::NumericsViscosity => {
                self.numerics.viscosity = Some(from_keyword(info.name, &text()?)?)
            }
            V::NumericsLaplacian => {
                self.numerics.laplacian = Some(from_keyword(info.name, &text()?)?)
            }
            V::NumericsThreads => self.numerics.threads = Some(count()?),
            V::NumericsMaxPoints => self.numerics.max_points = Some(count()?),
            V::NumericsMaxInternalSteps => self.numerics.max_internal_steps = Some(count()?),
            V::NumericsSeeding => self.numerics.seeding = Some(from_keyword(info.name, &text()?)?),
            V::NumericsSeedingJitter => self.numerics.seeding_jitter = Some(real()?),
            V::NumericsViscousStress => {
                self.numerics.viscous_stress = Some(from_keyword(info.name, &text()?)?)
            }
            V::OutputVtkDir => self.output.vtk_dir = text()?,
            V::OutputVtkInterval => self.output.vtk_interval = real()?,
            V::ContactAngleStatic | output_variables!() => {
                unreachable!("role checked above")
            }
        }
        Ok(())
    }

    /// The surface tension table, made with σ = 0 and the default model if
    /// the scene has none.
    fn surface_tension_spec(&mut self) -> &mut SurfaceTensionSpec {
        self.surface_tension.get_or_insert(SurfaceTensionSpec {
            sigma: 0.0,
            model: Default::default(),
            initial_guess: Default::default(),
            curvature: Default::default(),
        })
    }

    /// The contact angle table, made with the defaults [`Scene::value`]
    /// reads if the scene has none.
    fn contact_angle_spec(&mut self) -> &mut ContactAngleSpec {
        self.contact_angle.get_or_insert(ContactAngleSpec {
            advancing: 90.0,
            receding: 90.0,
            velocity_scale: 1.0,
            model: Default::default(),
        })
    }
}

/// A setting's keyword, as the scene file spells it (its serde name).
fn keyword<T: serde::Serialize>(setting: &T) -> Value {
    match toml::Value::try_from(setting) {
        Ok(toml::Value::String(name)) => Value::String(name),
        other => unreachable!("a setting's keyword is a string, got {other:?}"),
    }
}

/// A setting named by its keyword, read as the scene file reads it.
fn from_keyword<T: serde::de::DeserializeOwned>(field: &str, text: &str) -> Result<T, SceneError> {
    use serde::de::IntoDeserializer;
    T::deserialize(text.into_deserializer()).map_err(|e: serde::de::value::Error| {
        // serde says "unknown variant `x`, expected `a` or `b`": keep what it expects.
        let e = e.to_string();
        let expected = e
            .split_once(", expected ")
            .map_or(e.as_str(), |(_, tail)| tail);
        error(
            field,
            format!(
                "'{}' is not one of its keywords; expected {expected}",
                quoted(text)
            ),
        )
    })
}

fn type_error(variable: Variable, value: &Value) -> SceneError {
    let kind: Kind = variable.info().kind;
    error(
        variable.name(),
        format!("is of type {kind:?}, cannot take {value:?}"),
    )
}

/// The parser's message with each `quoted` value as [`quoted`] and
/// [`Shown`] show it: a float of 301 digits becomes 1e300, a string of
/// 3000 characters its start and length.
fn tidy(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(512));
    let mut rest = message;
    while let Some(open) = rest.find('`') {
        let Some(close) = rest[open + 1..].find('`') else {
            break;
        };
        let value = &rest[open + 1..open + 1 + close];
        out.push_str(&rest[..=open]);
        match value.parse::<Real>() {
            Ok(x) if value.len() > 20 => out.push_str(&Shown(x).to_string()),
            _ => out.push_str(&quoted(value)),
        }
        out.push('`');
        rest = &rest[open + close + 2..];
    }
    out.push_str(&quoted(rest));
    out
}

/// " at line L, column C" for a byte span of `text`.
fn location(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    match span {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before
                .rsplit('\n')
                .next()
                .map(|l| l.chars().count())
                .unwrap_or(0)
                + 1;
            format!(" (line {line}, column {column})")
        }
        None => String::new(),
    }
}

/// The offsets of a jittered seeding: uniform in [−a, a] along each axis,
/// drawn in seeding order from a fixed seed, so that a scene seeds the same
/// points every run and on every machine (ChaCha8 is portable).
struct Jitter {
    amplitude: Real,
    source: rand_chacha::ChaCha8Rng,
}

impl Jitter {
    fn new(amplitude: Real) -> Jitter {
        use rand::SeedableRng;
        Jitter {
            amplitude,
            source: rand_chacha::ChaCha8Rng::seed_from_u64(0x006d_706c_6464),
        }
    }

    fn offset(&mut self) -> Vector {
        use rand::Rng;
        if self.amplitude == 0.0 {
            return Vector::zeros();
        }
        Vector::from_fn(|_, _| self.source.gen_range(-self.amplitude..=self.amplitude))
    }
}

#[cfg(test)]
mod seeding_tests {
    use super::*;

    fn disc_scene(radius: Real, spacing: Real) -> Scene {
        Scene::from_toml(&format!(
            r#"
name = "disc"
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
[fluid1]
density = 1.0
viscosity = 0.1
[fluid2]
density = 1.0
viscosity = 0.1
[[regions]]
fluid = 1
rectangle = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
[[regions]]
fluid = 2
circle = {{ center = [0.5, 0.5], radius = {radius} }}
[numerics]
particle_spacing = {spacing}
"#
        ))
        .unwrap()
    }

    /// Conforming rings: the disc's points carry its area to a fraction of a
    /// point, and no two points come closer than 0.45 δr (where rings meet
    /// the lattice) for droplets from 4 to 25 spacings across.
    #[test]
    fn rings_carry_the_area_and_keep_points_apart() {
        for (radius, spacing) in [(0.25, 0.02), (0.25, 0.01), (0.1, 0.025), (0.04, 0.02)] {
            let cloud = disc_scene(radius, spacing).seed_points();
            let inside = cloud.count(DISPERSED) as Real;
            let exact = std::f64::consts::PI * radius * radius / (spacing * spacing);
            assert!(
                (inside - exact).abs() <= 0.02 * exact + 1.0,
                "R = {radius}, δr = {spacing}: {inside} points for {exact:.1}"
            );
            let mut closest = Real::INFINITY;
            for (i, a) in cloud.position.iter().enumerate() {
                for b in &cloud.position[i + 1..] {
                    closest = closest.min((a - b).norm());
                }
            }
            assert!(
                closest > 0.45 * spacing,
                "R = {radius}, δr = {spacing}: two points {:.3} δr apart",
                closest / spacing
            );
        }
    }

    /// A jittered seeding moves each point of the regular one by at most the
    /// jitter along each axis, keeps its fluid, spreads the offsets over the
    /// whole range, and is the same on every call.
    #[test]
    fn a_jittered_seeding_stays_within_its_amplitude_and_repeats() {
        let mut scene = disc_scene(0.25, 0.02);
        scene.numerics.seeding = Some(Seeding::Lattice);
        let regular = scene.seed_points();
        scene.set("numerics.seeding_jitter", "0.1").unwrap();
        let jittered = scene.seed_points();
        assert_eq!(jittered.len(), regular.len());
        assert_eq!(jittered.phase, regular.phase);
        let offsets: Vec<Vector> = (jittered.position.iter().zip(&regular.position))
            .map(|(a, b)| (a - b) / 0.02)
            .collect();
        let largest = offsets.iter().map(|d| d.amax()).fold(0.0, Real::max);
        assert!(
            largest <= 0.1 + 1e-12 && largest > 0.099,
            "largest offset {largest} δr"
        );
        let mean = offsets.iter().sum::<Vector>() / offsets.len() as Real;
        assert!(mean.amax() < 0.01, "mean offset {mean:?} δr");
        assert_eq!(scene.seed_points().position, jittered.position);
        assert!(scene.set("numerics.seeding_jitter", "0.3").is_err());
    }

    /// A rectangle whose edges fall on lattice points gets its width's worth
    /// of columns: the sessile square (0.06 m) at δr 0.004 has 15 × 15
    /// points of fluid 2 (with both edges inside it had 16 × 15, +6.7 % area),
    /// and the square droplet (0.075 m) at δr 0.005 15 × 15 (was 16 × 16).
    #[test]
    fn a_rectangle_on_the_lattice_seeds_its_area() {
        for (case, spacing, expected) in [
            ("sessile_droplet", 0.004, 225),
            ("square_droplet", 0.005, 225),
            ("sessile_droplet", 0.002, 900),
        ] {
            let text = std::fs::read_to_string(format!("cases/{case}.toml")).unwrap();
            let mut scene = Scene::from_toml(&text).unwrap();
            scene.numerics.particle_spacing = Some(spacing);
            assert_eq!(
                scene.seed_points().count(DISPERSED),
                expected,
                "{case} at {spacing}"
            );
        }
    }

    /// The CLI's --set values are checked together: both angles lowered in
    /// either order, where one at a time the first is refused.
    #[test]
    fn values_that_agree_only_together_may_be_set_in_any_order() {
        let text = std::fs::read_to_string("cases/sessile_droplet.toml").unwrap();
        let mut scene = Scene::from_toml(&text).unwrap();
        let error = scene.set("contact_angle.advancing", "30").unwrap_err();
        assert!(
            error.to_string().contains("contact_angle.advancing"),
            "{error}"
        );
        assert_eq!(scene.contact_angle.as_ref().unwrap().advancing, 60.0);
        let both = [
            ("contact_angle.advancing", "30"),
            ("contact_angle.receding", "30"),
        ];
        scene.set_all(both).unwrap();
        assert_eq!(scene.contact_angle.as_ref().unwrap().advancing, 30.0);
        // A refusal among several leaves every value as it was.
        let error = scene
            .set_all([("contact_angle.receding", "20"), ("fluid2.density", "-1")])
            .unwrap_err();
        assert!(error.to_string().contains("fluid2.density"), "{error}");
        assert_eq!(scene.contact_angle.as_ref().unwrap().receding, 30.0);
    }

    #[test]
    fn a_surface_mode_shapes_the_circle_and_its_rings() {
        let (radius, spacing, amplitude) = (0.25, 0.01, 0.05);
        let text = toml::to_string(&disc_scene(radius, spacing))
            .unwrap()
            .replace(
                &format!("radius = {radius}"),
                &format!("radius = {radius}\nmode = [4.0, {amplitude}]"),
            );
        let scene = Scene::from_toml(&text).unwrap();
        let c = scene.regions[1].circle.as_ref().unwrap();
        assert_eq!(c.mode, Some([4.0, amplitude]));
        // The boundary r(φ) = R (1 + ε cos 4φ): out along the axes, in along the diagonals.
        let centre = Vector::from([0.5, 0.5]);
        let along = |phi: Real, r: Real| centre + r * Vector::from([phi.cos(), phi.sin()]);
        assert!(c.contains(&along(0.0, 1.04 * radius)));
        assert!(!c.contains(&along(std::f64::consts::FRAC_PI_4, 0.96 * radius)));
        // The points carry the area πR²(1 + ε²/2), to within a ring's rounding.
        let cloud = scene.seed_points();
        let inside = cloud.count(DISPERSED) as Real;
        let exact = std::f64::consts::PI * radius * radius * (1.0 + 0.5 * amplitude * amplitude)
            / (spacing * spacing);
        assert!(
            (inside - exact).abs() <= 0.01 * exact,
            "{inside} points for {exact:.1}"
        );
        // The outermost dispersed points follow the mode.
        let reach = |phi: Real| {
            cloud
                .position
                .iter()
                .zip(&cloud.phase)
                .filter(|(x, &p)| {
                    let d = *x - centre;
                    p == DISPERSED && (d[1].atan2(d[0]) - phi).abs() < 0.05
                })
                .map(|(x, _)| (x - centre).norm())
                .fold(0.0, Real::max)
        };
        let (out, inward) = (reach(0.0), reach(std::f64::consts::FRAC_PI_4));
        assert!(
            (out - (1.0 + amplitude) * radius).abs() < spacing
                && (inward - (1.0 - amplitude) * radius).abs() < spacing,
            "outermost points at {out:.4} and {inward:.4} m"
        );
        // A mode that is not a whole number, or too large, is refused by name.
        let bad = text.replace("mode = [4.0, 0.05]", "mode = [2.5, 0.05]");
        let e = Scene::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("circle.mode") && e.contains("2.5"), "{e}");
    }
}

#[cfg(test)]
mod variable_tests {
    use super::*;

    #[test]
    fn every_parameter_round_trips_through_a_scene() {
        let mut scene = Scene::from_file(std::path::Path::new("cases/falling_blob.toml")).unwrap();
        for &v in Variable::ALL {
            if !v.info().role.is_set() {
                continue;
            }
            let value = scene.value(v).unwrap();
            scene.set_value(v, value.clone()).unwrap();
            assert_eq!(scene.value(v).unwrap(), value, "{}", v.name());
        }
    }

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
            (
                Variable::SurfaceTensionCurvature,
                &["circle", "height", "divergence"],
            ),
            (
                Variable::NumericsViscosity,
                &["explicit", "implicit", "auto"],
            ),
            (Variable::NumericsLaplacian, &["corrected", "ldd"]),
            (Variable::NumericsSeeding, &["lattice", "conforming"]),
            (Variable::NumericsViscousStress, &["full", "laplacian"]),
        ] {
            for keyword in keywords {
                scene
                    .set_value(variable, Value::String(format!(" {keyword} ")))
                    .unwrap();
                assert_eq!(
                    scene.value(variable),
                    Some(Value::String(keyword.to_string())),
                    "{}",
                    variable.name()
                );
            }
            let e = scene
                .set_value(variable, Value::String("hexagonal".into()))
                .expect_err("an unknown keyword passed");
            assert_eq!(e.field, variable.name());
            assert!(e.message.contains("hexagonal"), "{}", e.message);
            assert_eq!(
                scene.value(variable),
                Some(Value::String(keywords.last().unwrap().to_string()))
            );
        }
    }
}
