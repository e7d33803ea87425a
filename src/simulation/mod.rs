//! A run: the point cloud, its walls and settings, and the projection time
//! step that advances it (method.md, "One time step").

pub mod energy;
pub mod time_step;

use crate::core::domain::Domain;
use crate::core::math::{Real, Vector};
use crate::core::neighbours::{NeighbourSearch, Neighbours};
use crate::core::operators::Operators;
use crate::core::points::PointCloud;
use crate::numerics::linear_solver::{CsrMatrix, SolveReport};
use crate::physics::boundary;
use crate::physics::contact_angle::{TripleLine, LINE_SPEED_PERIODS};
use crate::physics::forces::{self, prediction_terms, ForceTerm};
use crate::physics::frame::Geometry;
use crate::physics::interface::InterfaceGeometry;
use crate::physics::pressure::{self, PressureSolver, SurfaceTerms};
use crate::physics::settings::{
    ContactAngle, ContactAngleModel, Numerics, Physics, SurfaceTension, ViscosityScheme,
};
use crate::physics::shifting::Shifting;
use crate::physics::surface_tension::InterfaceTension;
use crate::physics::walls::{BoundaryPoint, Walls};
use rayon::prelude::*;
use std::fmt;
use std::sync::Arc;
use time_step::TimeStepLimits;

/// Why a step could not be completed.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The pressure solve did not reach its tolerance.
    PressureNotConverged {
        /// Simulated time at the start of the step, s.
        time: Real,
        /// Iterations taken.
        iterations: usize,
        /// Relative residual reached.
        residual: Real,
    },
    /// The implicit viscous solve did not reach its tolerance.
    ViscosityNotConverged {
        /// Simulated time at the start of the step, s.
        time: Real,
        /// Relative residual reached.
        residual: Real,
    },
    /// A velocity, pressure or position became NaN or infinite.
    NonFinite {
        /// Simulated time at the start of the step, s.
        time: Real,
        /// Which quantity.
        quantity: &'static str,
        /// Index of the first offending point.
        point: usize,
    },
    /// A point left the domain through a side that is not periodic.
    PointLeftDomain {
        /// Simulated time at the end of the step, s.
        time: Real,
        /// Index of the point.
        point: usize,
        /// Where it went, m.
        position: Vector,
    },
    /// The mechanical energy grew beyond what gravity, the inputs and the
    /// surface energy can supply (see [`crate::simulation::energy`]): the run is unstable.
    EnergyGrowth {
        /// Simulated time, s.
        time: Real,
        /// E(t) − E(0) − W(t), J/m.
        gain: Real,
        /// What the budget allows, J/m.
        allowed: Real,
        /// Kinetic energy now, J/m.
        kinetic: Real,
    },
    /// A point's support holds no other point of its fluid: the flow
    /// splashed, or entrained the other fluid, finer than the spacing resolves.
    StrayPoint {
        /// Simulated time, s.
        time: Real,
        /// Index of the point.
        point: usize,
        /// Its fluid, 1 or 2.
        fluid: u8,
        /// The support radius, in spacings.
        support: Real,
    },
    /// The time step fell below the smallest allowed value.
    TimeStepTooSmall {
        /// Simulated time, s.
        time: Real,
        /// The step that the limits gave, s.
        dt: Real,
    },
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolverError::PressureNotConverged { time, iterations, residual } => write!(
                f,
                "pressure solve did not converge at t = {time:.6e} s: relative residual {residual:.3e} after {iterations} iterations"
            ),
            SolverError::ViscosityNotConverged { time, residual } => write!(
                f,
                "implicit viscosity solve did not converge at t = {time:.6e} s: relative residual {residual:.3e}"
            ),
            SolverError::NonFinite { time, quantity, point } => {
                write!(f, "{quantity} of point {point} is not finite at t = {time:.6e} s")
            }
            SolverError::PointLeftDomain { time, point, position } => write!(
                f,
                "point {point} left the domain at t = {time:.6e} s (at x = {:.6e}, y = {:.6e})",
                position[0], position[1]
            ),
            SolverError::EnergyGrowth { time, gain, allowed, kinetic } => write!(
                f,
                "unstable at t = {time:.6e} s: the mechanical energy grew by {gain:.3e} J/m, more than gravity, the inputs and surface tension can supply (allowed {allowed:.3e} J/m; kinetic energy {kinetic:.3e} J/m); a finer particle_spacing, a smaller max_time_step or more viscosity may help"
            ),
            SolverError::StrayPoint { time, point, fluid, support } => write!(
                f,
                "unresolved at t = {time:.6e} s: point {point} of fluid {fluid} has no point of \
                 its fluid within its support radius ({support} spacings): a splash or an \
                 entrained bubble finer than the particle spacing; a finer particle_spacing, \
                 more viscosity or surface tension may help"
            ),
            SolverError::TimeStepTooSmall { time, dt } if time + dt == *time => write!(
                f,
                "time step {dt:.3e} s is below the resolution of the time t = {time:.6e} s \
                 (t + dt == t in double precision): the run cannot advance"
            ),
            SolverError::TimeStepTooSmall { time, dt } => {
                write!(f, "time step {dt:.3e} s too small at t = {time:.6e} s")
            }
        }
    }
}

impl std::error::Error for SolverError {}

impl SolverError {
    /// Whether the run went unstable (its state is no longer a flow: energy
    /// from nowhere, non-finite values, a point out of the box), as against a
    /// solve that did not converge or a step too small.
    pub fn is_instability(&self) -> bool {
        matches!(
            self,
            SolverError::EnergyGrowth { .. }
                | SolverError::NonFinite { .. }
                | SolverError::PointLeftDomain { .. }
                | SolverError::StrayPoint { .. }
        )
    }
}

/// What the last internal step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepReport {
    /// Time step taken, s.
    pub dt: Real,
    /// Pressure-solve iterations.
    pub ppe_iterations: usize,
    /// Whether the pressure solve built its multigrid hierarchy anew.
    pub ppe_setup: bool,
    /// Relative residual of the pressure solve.
    pub ppe_residual: Real,
    /// Iterations of the implicit viscous solves (0 when explicit).
    pub viscous_iterations: usize,
    /// Boundary points projected on walls.
    pub boundary_points: usize,
    /// Points whose moment matrix needed regularisation.
    pub regularised: usize,
    /// Which limit bounds Δt (a step shortened to land on the requested
    /// time keeps the limit it was shortened from).
    pub limit: TimeStepLimits,
    /// Wall time of each stage, s.
    pub timings: StageTimings,
}

/// Wall time of the stages of one step, s.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageTimings {
    /// Boundary points and neighbour search.
    pub neighbours: Real,
    /// M_i, B_i, o_i, L_ij.
    pub operators: Real,
    /// Interface points, normals and crossing fractions.
    pub interface: Real,
    /// Time step and prediction (viscosity, body forces).
    pub prediction: Real,
    /// Pressure equation: assembly and solve.
    pub pressure: Real,
    /// The multigrid setup, a part of `pressure` (not added to the total).
    pub pressure_setup: Real,
    /// Velocity correction and move.
    pub correction: Real,
    /// Particle shifting and checks.
    pub shifting: Real,
}

impl StageTimings {
    /// Sum of the stages, s.
    pub fn total(&self) -> Real {
        self.neighbours
            + self.operators
            + self.interface
            + self.prediction
            + self.pressure
            + self.correction
            + self.shifting
    }

    /// Adds `other` stage by stage.
    pub fn accumulate(&mut self, other: &StageTimings) {
        self.neighbours += other.neighbours;
        self.operators += other.operators;
        self.interface += other.interface;
        self.prediction += other.prediction;
        self.pressure += other.pressure;
        self.pressure_setup += other.pressure_setup;
        self.correction += other.correction;
        self.shifting += other.shifting;
    }
}

/// Lap timer for [`StageTimings`].
struct StageClock(std::time::Instant);

impl StageClock {
    fn start() -> Self {
        StageClock(std::time::Instant::now())
    }

    /// Seconds since the last lap.
    fn lap(&mut self) -> Real {
        let now = std::time::Instant::now();
        let seconds = (now - self.0).as_secs_f64();
        self.0 = now;
        seconds
    }
}

/// What one step builds of the points before the dynamics: boundary points,
/// neighbours, operators and the interface (kept between steps for their
/// storage, and as the last step's outputs).
#[derive(Default)]
struct StepGeometry {
    boundary: Vec<BoundaryPoint>,
    /// Fluid then boundary point positions, m.
    all_positions: Vec<Vector>,
    neighbours: Neighbours,
    operators: Operators,
    interface: InterfaceGeometry,
}

impl StepGeometry {
    /// The frame's geometry over the points `cloud` in `domain`.
    fn view<'a>(
        &'a self,
        cloud: &'a PointCloud,
        domain: &'a Domain,
        numerics: &Numerics,
    ) -> Geometry<'a> {
        Geometry {
            points: cloud,
            boundary: &self.boundary,
            neighbours: &self.neighbours,
            operators: &self.operators,
            interface: &self.interface,
            domain,
            spacing: numerics.particle_spacing,
            radius: numerics.support_radius(),
        }
    }
}

/// The solvers and buffers of the step's dynamics (prediction, pressure,
/// correction, shifting), built when the run is made.
struct Dynamics {
    /// The prediction's terms, in order (forces.rs).
    forces: Vec<Box<dyn ForceTerm>>,
    pressure: PressureSolver,
    shifting: Shifting,
    /// The one sparse-matrix buffer: the implicit viscous solve and the
    /// pressure solve fill it in turn.
    matrix: CsrMatrix,
    /// Fluid then boundary point velocities: uⁿ for the prediction, u* for
    /// the divergence, m/s.
    all_velocity: Vec<Vector>,
    /// u*, then uⁿ⁺¹, of each fluid point, m/s.
    predicted: Vec<Vector>,
}

impl Dynamics {
    fn new(physics: &Physics, numerics: &Numerics) -> Dynamics {
        Dynamics {
            forces: prediction_terms(physics, numerics),
            pressure: PressureSolver::default(),
            shifting: Shifting::new(numerics.particle_spacing, numerics.support_radius()),
            matrix: CsrMatrix::default(),
            all_velocity: Vec::new(),
            predicted: Vec::new(),
        }
    }
}

/// The interface effects of a run, decided when it is made.
#[derive(Clone, Copy)]
struct InterfaceEffects {
    /// Surface tension, where σ > 0.
    surface_tension: Option<SurfaceTension>,
    /// The contact angle model, where its σ > 0.
    contact_angle: Option<ContactAngle>,
    /// Whether the triple line is found: walls, and either effect.
    wetting: bool,
    /// The time over which Eq. 13's line speed is averaged, s: a few
    /// capillary periods of a spacing (0 without the contact angle model).
    line_filter_time: Real,
}

impl InterfaceEffects {
    fn new(physics: &Physics, numerics: &Numerics, walls: &Walls) -> InterfaceEffects {
        let spacing = numerics.particle_spacing;
        let contact_angle = physics.contact_angle.filter(|c| c.sigma > 0.0);
        let surface_tension = physics.surface_tension.filter(|s| s.sigma > 0.0);
        InterfaceEffects {
            surface_tension,
            contact_angle,
            wetting: !walls.is_empty() && (contact_angle.is_some() || surface_tension.is_some()),
            line_filter_time: contact_angle.map_or(0.0, |m| {
                LINE_SPEED_PERIODS * (physics.mean_density() * spacing.powi(3) / m.sigma).sqrt()
            }),
        }
    }

    /// What surface tension brings to the pressure solve, with this step's `tension`.
    fn surface_terms<'a>(
        &self,
        tension: &'a InterfaceTension,
        spacing: Real,
    ) -> Option<SurfaceTerms<'a>> {
        self.surface_tension.map(|settings| SurfaceTerms {
            tension,
            settings,
            spacing,
        })
    }
}

/// A two-phase flow run.
pub struct Simulation {
    /// The box and its periodic axes.
    pub domain: Domain,
    /// The wall elements.
    pub walls: Walls,
    /// Fluids and body forces (which effects the step has is read from them
    /// when the run is made; only `body_acceleration` may change after).
    pub physics: Physics,
    /// Numerical settings (read when the run is made; see
    /// [`Simulation::set_viscosity_scheme`]).
    pub numerics: Numerics,
    /// The fluid points.
    pub cloud: PointCloud,
    /// Simulated time, s.
    pub time: Real,
    /// Internal steps taken.
    pub steps: u64,
    /// What the last step did.
    pub last_step: StepReport,
    search: Box<dyn NeighbourSearch>,
    geometry: StepGeometry,
    /// Curvature and Young–Laplace jumps (scenes with surface tension).
    tension: InterfaceTension,
    /// Where the interface meets a wall (scenes with walls and surface
    /// tension or the contact angle model).
    triple_line: TripleLine,
    effects: InterfaceEffects,
    dynamics: Dynamics,
    pool: WorkerPool,
    /// E(0) of the energy budget, from the state of the first step (None
    /// before it and where the budget cannot be checked: moving walls).
    energy_budget: Option<energy::Budget>,
    /// Work of the inputs so far, J/m.
    input_work: Real,
    /// The fluids' mean number densities at the first step (volume.rs).
    volume_reference: Option<crate::physics::volume::Reference>,
    /// The contact line's ends and their speeds (scenes with the contact angle model).
    contact_lines: crate::physics::contact_angle::ContactLines,
}

/// What a run needs to continue exactly where it was: the points, the clock
/// and the last step's report (settings and geometry come from the scene).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunState {
    /// The fluid points.
    pub cloud: PointCloud,
    /// Simulated time, s.
    pub time: Real,
    /// Internal steps taken.
    pub steps: u64,
    /// What the last step did.
    pub last_step: StepReport,
    /// Extra body acceleration a(t) at that time, m/s² (an input a master may drive).
    pub body_acceleration: Vector,
    /// Work of the inputs so far, J/m (the energy budget's W).
    pub input_work: Real,
    /// The fluids' mean number densities that the volume correction keeps.
    pub volume_reference: Option<crate::physics::volume::Reference>,
    /// The contact line's ends and their speeds.
    pub contact_lines: crate::physics::contact_angle::ContactLines,
    /// The pressure solve's multigrid hierarchy, kept between steps.
    pub pressure_hierarchy: pressure::HierarchyReuse,
}

/// The run's own worker threads. Dropping it ends them and waits until each
/// has exited, so that no thread of this library outlives its instance (and a
/// host may unload the library after freeing the instance).
struct WorkerPool {
    pool: Option<Arc<rayon::ThreadPool>>,
    workers: Vec<std::thread::JoinHandle<()>>,
}

impl WorkerPool {
    fn new(threads: usize) -> WorkerPool {
        let mut workers = Vec::new();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .spawn_handler(|thread| {
                let name = format!("mpldd-worker-{}", thread.index());
                workers.push(
                    std::thread::Builder::new()
                        .name(name)
                        .spawn(|| thread.run())?,
                );
                Ok(())
            })
            .build()
            .expect("thread pool");
        WorkerPool {
            pool: Some(Arc::new(pool)),
            workers,
        }
    }

    fn pool(&self) -> Arc<rayon::ThreadPool> {
        Arc::clone(self.pool.as_ref().expect("pool is alive until drop"))
    }
}

impl Drop for WorkerPool {
    fn drop(&mut self) {
        // The last reference to the pool: dropping it tells the workers to exit.
        drop(self.pool.take());
        for worker in self.workers.drain(..) {
            let _ = worker.join();
        }
    }
}

impl Simulation {
    /// A run of `cloud` in `domain` with `walls`, starting at t = 0; the
    /// terms of its step are chosen here from `physics` and `numerics`.
    pub fn new(
        domain: Domain,
        walls: Walls,
        physics: Physics,
        numerics: Numerics,
        cloud: PointCloud,
    ) -> Self {
        let pool = WorkerPool::new(numerics.threads);
        Simulation {
            search: numerics.neighbour_search.build(),
            effects: InterfaceEffects::new(&physics, &numerics, &walls),
            dynamics: Dynamics::new(&physics, &numerics),
            domain,
            walls,
            physics,
            numerics,
            cloud,
            time: 0.0,
            steps: 0,
            last_step: StepReport::default(),
            geometry: StepGeometry::default(),
            tension: InterfaceTension::default(),
            triple_line: TripleLine::default(),
            pool,
            energy_budget: None,
            input_work: 0.0,
            volume_reference: None,
            contact_lines: Default::default(),
        }
    }

    /// Switches the viscous scheme (explicit or implicit) of the steps to come.
    pub fn set_viscosity_scheme(&mut self, scheme: ViscosityScheme) {
        self.numerics.viscosity = scheme;
        self.dynamics.forces = prediction_terms(&self.physics, &self.numerics);
    }

    /// What the energy budget measures of the run now.
    fn energy_system(&self) -> energy::System<'_> {
        energy::System {
            domain: &self.domain,
            physics: &self.physics,
            cloud: &self.cloud,
            spacing: self.numerics.particle_spacing,
        }
    }

    /// Starts the energy budget from the current state where it can be
    /// checked (no moving walls).
    fn start_energy_budget(&mut self) {
        self.energy_budget = energy::checkable(&self.walls)
            .then(|| self.install(|s| energy::Budget::start(&s.energy_system())));
    }

    /// Runs `work` in this run's thread pool (so that nothing of it uses
    /// rayon's global pool).
    pub fn install<R: Send>(&self, work: impl FnOnce(&Simulation) -> R + Send) -> R {
        self.pool.pool().install(|| work(self))
    }

    /// The state to continue from later (see [`Simulation::restore`]).
    pub fn snapshot(&self) -> RunState {
        RunState {
            cloud: self.cloud.clone(),
            time: self.time,
            steps: self.steps,
            last_step: self.last_step,
            body_acceleration: self.physics.body_acceleration,
            input_work: self.input_work,
            volume_reference: self.volume_reference,
            contact_lines: self.contact_lines.clone(),
            pressure_hierarchy: self.dynamics.pressure.hierarchy.clone(),
        }
    }

    /// Continues from `state`, taken from a run of the same scene: the next
    /// steps repeat those that followed the snapshot, bit for bit.
    pub fn restore(&mut self, state: RunState) {
        if self.steps == 0 {
            // Still at the scene's t = 0: the budget starts from here.
            self.start_energy_budget();
        }
        self.cloud = state.cloud;
        self.time = state.time;
        self.steps = state.steps;
        self.last_step = state.last_step;
        self.physics.body_acceleration = state.body_acceleration;
        self.input_work = state.input_work;
        self.volume_reference = state.volume_reference;
        self.contact_lines = state.contact_lines;
        self.dynamics.pressure.hierarchy = state.pressure_hierarchy;
    }

    /// Support radius r_s, m.
    pub fn support_radius(&self) -> Real {
        self.numerics.support_radius()
    }

    /// The neighbour lists of the last step (fluid rows; indices ≥ cloud.len() are boundary points).
    pub fn neighbours(&self) -> &Neighbours {
        &self.geometry.neighbours
    }

    /// Interface curvature κ of the last step at points with a neighbour of the
    /// other fluid, 1/m (0 elsewhere; empty without surface tension).
    pub fn curvature(&self) -> &[Real] {
        &self.tension.curvature
    }

    /// The triple line of the last step (empty without the contact angle model).
    pub fn triple_line(&self) -> &TripleLine {
        &self.triple_line
    }

    /// The boundary points of the last step.
    pub fn boundary_points(&self) -> &[BoundaryPoint] {
        &self.geometry.boundary
    }

    /// The last step's pressure system: its matrix and right-hand side (the
    /// warm start was the pressure before that step). For benchmarks and
    /// studies of the solve.
    pub fn pressure_system(&self) -> (&CsrMatrix, &[Real]) {
        (&self.dynamics.matrix, self.dynamics.pressure.rhs())
    }

    /// Advances to exactly `end_time`, sub-stepping with the adaptive Δt.
    /// `on_step` is called after each step and may stop the run by returning false.
    pub fn advance_to(
        &mut self,
        end_time: Real,
        mut on_step: impl FnMut(&Simulation) -> bool,
    ) -> Result<(), SolverError> {
        // What is left below `tiny` is rounding, not a step to take; it is at
        // most a millionth of the stretch, so that a run far from t = 0 still
        // takes the steps it is asked for (or fails to resolve them, below).
        let tiny = (1e-12 * end_time.abs().max(1.0)).min(1e-6 * (end_time - self.time));
        while end_time - self.time > tiny {
            self.take_step(end_time - self.time, true)?;
            if end_time - self.time <= tiny {
                self.time = end_time;
            }
            if !on_step(self) {
                break;
            }
        }
        // The last step checked already where it was one of every CHECK_EVERY.
        if self.steps.is_multiple_of(energy::CHECK_EVERY) {
            Ok(())
        } else {
            self.check_energy()
        }
    }

    /// The largest stable internal step now, s (the limits of
    /// [`time_step::limits`], without an end time).
    pub fn stable_time_step(&self) -> Real {
        self.install(|s| time_step::limits(&s.cloud, &s.physics, &s.numerics).0)
    }

    /// The energy budget's check (see [`crate::simulation::energy`]): Err where the run
    /// has gained energy that no physical source supplied.
    pub fn check_energy(&self) -> Result<(), SolverError> {
        let Some(budget) = &self.energy_budget else {
            return Ok(());
        };
        let now = self.install(|s| energy::measure(&s.energy_system()));
        match budget.excess(&now, self.input_work) {
            None => Ok(()),
            Some((gain, allowed)) => Err(SolverError::EnergyGrowth {
                time: self.time,
                gain,
                allowed,
                kinetic: now.kinetic,
            }),
        }
    }

    /// Takes one projection step of at most `dt_limit` seconds.
    pub fn step(&mut self, dt_limit: Real) -> Result<StepReport, SolverError> {
        self.take_step(dt_limit, false)
    }

    /// One step of at most `dt_limit` seconds, in this run's thread pool. With
    /// `split_last`, a `dt_limit` between one and two stable steps is halved, so
    /// that a run towards an end time does not finish with a sliver of a step.
    fn take_step(&mut self, dt_limit: Real, split_last: bool) -> Result<StepReport, SolverError> {
        if self.steps == 0 {
            // E(0) from the state the run starts from (set up after `new`).
            self.start_energy_budget();
        }
        let pool = self.pool.pool();
        let report = pool.install(|| self.step_in_pool(dt_limit, split_last))?;
        self.last_step = report;
        if self.steps.is_multiple_of(energy::CHECK_EVERY) {
            self.check_energy()?;
        }
        Ok(report)
    }

    /// One step in the order of the method: boundary points and
    /// neighbours, operators, the interface, Δt, the prediction, the
    /// pressure equation, the correction and move, particle shifting.
    fn step_in_pool(
        &mut self,
        dt_limit: Real,
        split_last: bool,
    ) -> Result<StepReport, SolverError> {
        let start_time = self.time;
        let body = self.physics.total_body_acceleration();
        let mut clock = StageClock::start();
        let mut timings = StageTimings::default();

        // 1. Boundary points, neighbours, operators, the interface.
        self.find_neighbours(start_time)?;
        timings.neighbours = clock.lap();
        self.build_operators();
        timings.operators = clock.lap();
        self.locate_interface(start_time);
        timings.interface = clock.lap();

        // 2. Time step.
        let (dt, limit, courant_dt) = self.choose_time_step(dt_limit, split_last, start_time)?;

        // 3. Predict u* = uⁿ + Δt [(1/ρ)∇·(μ∇u) + g + a].
        let viscous_iterations = self.predict(dt, body, start_time)?;
        timings.prediction = clock.lap();

        // 4. Pressure Poisson equation ∇·(∇p/ρ) = ∇·u*/Δt (Eq. 3).
        let solve = self.solve_pressure(dt, body, courant_dt, start_time)?;
        timings.pressure = clock.lap();
        timings.pressure_setup = self.dynamics.pressure.last_setup.unwrap_or(0.0);

        // 5. Correct uⁿ⁺¹ = u* − Δt ∇p/ρ, move xⁿ⁺¹ = xⁿ + Δt uⁿ⁺¹.
        self.correct_and_move(dt);
        timings.correction = clock.lap();

        // 6. Particle shifting.
        self.shift_points(dt, courant_dt);
        timings.shifting = clock.lap();

        let report = StepReport {
            timings,
            dt,
            ppe_iterations: solve.iterations,
            ppe_setup: self.dynamics.pressure.last_setup.is_some(),
            ppe_residual: solve.relative_residual,
            viscous_iterations,
            boundary_points: self.geometry.boundary.len(),
            regularised: self.geometry.operators.regularised,
            limit,
        };
        if self.energy_budget.is_some() {
            let system = self.energy_system();
            let a = energy::working_acceleration(&system);
            if a.norm_squared() > 0.0 {
                self.input_work += dt * energy::power(&system, &a);
            }
        }
        self.time += dt;
        self.steps += 1;
        self.check(start_time)?;
        Ok(report)
    }

    /// Boundary points on the walls and the neighbour lists over fluid and
    /// boundary points; Err where a point has no neighbour of its fluid.
    fn find_neighbours(&mut self, start_time: Real) -> Result<(), SolverError> {
        let n = self.cloud.len();
        let radius = self.support_radius();
        let g = &mut self.geometry;
        self.walls
            .project(&self.cloud.position, radius, &mut g.boundary);
        g.all_positions.clear();
        g.all_positions.extend_from_slice(&self.cloud.position);
        g.all_positions
            .extend(g.boundary.iter().map(|b| b.position));
        self.search
            .search(&g.all_positions, n, &self.domain, radius, &mut g.neighbours);
        if let Some(point) = stray_point(&self.cloud, &g.neighbours) {
            return Err(SolverError::StrayPoint {
                time: start_time,
                point,
                fluid: self.cloud.phase[point],
                support: self.numerics.support_factor,
            });
        }
        Ok(())
    }

    /// M_i, B_i, o_i and L_ij (Eq. 5, 6).
    fn build_operators(&mut self) {
        let radius = self.support_radius();
        let g = &mut self.geometry;
        g.operators.laplacian = self.numerics.laplacian;
        g.operators
            .update(&g.all_positions, &g.neighbours, &self.domain, radius);
    }

    /// Interface points, normals and crossing fractions; where the run has
    /// them, the triple line (the contact angle model sets how the interface
    /// continues beyond the wall in the curvature fit) and the curvature
    /// with its Young–Laplace jumps.
    fn locate_interface(&mut self, time: Real) {
        let spacing = self.numerics.particle_spacing;
        let radius = self.support_radius();
        let effects = self.effects;
        let g = &mut self.geometry;
        g.interface.update(
            &g.operators,
            &g.neighbours,
            &self.cloud,
            &g.boundary,
            spacing,
        );
        if !effects.wetting {
            self.triple_line.points.clear();
        } else {
            let step = self
                .geometry
                .view(&self.cloud, &self.domain, &self.numerics);
            self.triple_line.update(
                effects.contact_angle.as_ref(),
                &mut self.contact_lines,
                time,
                effects.line_filter_time,
                &step,
            );
            if effects.contact_angle.is_some() {
                self.triple_line
                    .let_slip(&self.cloud, radius, &mut self.geometry.boundary);
            }
        }
        if let Some(st) = &effects.surface_tension {
            let step = self
                .geometry
                .view(&self.cloud, &self.domain, &self.numerics);
            self.tension
                .update(st, &step, effects.wetting.then_some(&self.triple_line));
        }
        if let Some(model) = &effects.contact_angle {
            if effects.surface_tension.is_some() && model.model == ContactAngleModel::Printed {
                self.triple_line
                    .add_jumps(model, spacing, &mut self.tension.jump);
            }
        }
    }

    /// Δt, the limit that set it and the Courant step alone; Err where it is
    /// too small to advance.
    fn choose_time_step(
        &self,
        dt_limit: Real,
        split_last: bool,
        start_time: Real,
    ) -> Result<(Real, TimeStepLimits, Real), SolverError> {
        let spacing = self.numerics.particle_spacing;
        // A step shortened to land on the requested time keeps the limit it
        // was shortened from: that is what bounds the run's steps.
        let (natural_dt, limit, courant_dt) =
            time_step::limits(&self.cloud, &self.physics, &self.numerics);
        let mut dt = natural_dt;
        let dt_limit = if split_last && natural_dt < dt_limit && dt_limit < 2.0 * natural_dt {
            0.5 * dt_limit
        } else {
            dt_limit
        };
        if dt_limit < dt {
            dt = dt_limit;
        }
        if dt.is_nan()
            || dt <= 1e-14 * spacing.max(1e-300)
            || !dt.is_finite()
            || start_time + dt == start_time
        {
            return Err(SolverError::TimeStepTooSmall {
                time: start_time,
                dt,
            });
        }
        Ok((dt, limit, courant_dt))
    }

    /// u* from uⁿ by the run's force terms; the iterations of their solves.
    fn predict(&mut self, dt: Real, body: Vector, start_time: Real) -> Result<usize, SolverError> {
        let n = self.cloud.len();
        let d = &mut self.dynamics;
        d.all_velocity.clear();
        d.all_velocity.extend_from_slice(&self.cloud.velocity);
        boundary::fill_velocity(&self.walls, &self.geometry.boundary, &mut d.all_velocity);
        d.predicted.resize(n, Vector::zeros());
        let frame = self
            .geometry
            .view(&self.cloud, &self.domain, &self.numerics)
            .at(dt);
        let sources = forces::Sources {
            velocity: &d.all_velocity,
            body,
            walls: &self.walls,
            tension: &self.tension,
            triple_line: &self.triple_line,
        };
        let mut iterations = 0;
        for term in &mut d.forces {
            iterations += term
                .predict(&frame, &sources, &mut d.matrix, &mut d.predicted)
                .map_err(|e| SolverError::ViscosityNotConverged {
                    time: start_time,
                    residual: e.residual,
                })?;
        }
        Ok(iterations)
    }

    /// The new pressure from u*, written to the points where the solve converged.
    fn solve_pressure(
        &mut self,
        dt: Real,
        body: Vector,
        courant_dt: Real,
        start_time: Real,
    ) -> Result<SolveReport, SolverError> {
        let n = self.cloud.len();
        let d = &mut self.dynamics;
        d.all_velocity.truncate(n);
        d.all_velocity.copy_from_slice(&d.predicted);
        boundary::fill_velocity_for_divergence(
            &self.walls,
            &self.geometry.boundary,
            &body,
            dt,
            &mut d.all_velocity,
        );
        // Each fluid keeps its volume: a uniform divergence source per fluid
        // that returns its volume, Σ δr²/C_i over its points, to the initial
        // one (volume.rs).
        let volume_source = (self.numerics.volume_correction > 0.0)
            .then(|| {
                crate::physics::volume::NumberDensity::measure(
                    &self.geometry.operators,
                    &self.geometry.neighbours,
                    &self.cloud.phase,
                    d.shifting.lattice_weight_sum(),
                )
            })
            .flatten()
            .and_then(|now| {
                let reference = *self.volume_reference.get_or_insert(now.mean);
                courant_dt
                    .is_finite()
                    .then(|| now.source(&reference, self.numerics.volume_correction / courant_dt))
            });
        let frame = self
            .geometry
            .view(&self.cloud, &self.domain, &self.numerics)
            .at(dt);
        let sources = pressure::Sources {
            velocity: &d.all_velocity,
            body,
            surface: self
                .effects
                .surface_terms(&self.tension, self.numerics.particle_spacing),
            volume_source,
        };
        let solve = d
            .pressure
            .solve(&frame, &mut d.matrix, &sources, &self.numerics);
        if !solve.converged {
            return Err(SolverError::PressureNotConverged {
                time: start_time,
                iterations: solve.iterations,
                residual: solve.relative_residual,
            });
        }
        d.pressure.store(&mut self.cloud.pressure);
        Ok(solve)
    }

    /// uⁿ⁺¹ = u* − Δt ∇p/ρ and xⁿ⁺¹ = xⁿ + Δt uⁿ⁺¹, kept off the walls.
    fn correct_and_move(&mut self, dt: Real) {
        let spacing = self.numerics.particle_spacing;
        let d = &mut self.dynamics;
        let frame = self
            .geometry
            .view(&self.cloud, &self.domain, &self.numerics)
            .at(dt);
        d.pressure.correct(
            &frame,
            self.numerics.pressure_mean,
            self.effects.surface_terms(&self.tension, spacing),
            &mut d.predicted,
        );
        std::mem::swap(&mut self.cloud.velocity, &mut d.predicted);
        let domain = &self.domain;
        self.cloud
            .position
            .par_iter_mut()
            .zip(self.cloud.velocity.par_iter())
            .for_each(|(x, u)| *x = domain.wrap(*x + dt * u));
        keep_off_walls(
            &self.walls,
            &self.geometry.boundary,
            &mut self.cloud,
            spacing,
        );
    }

    /// Particle shifting, tangential to interfaces and walls, by the
    /// fraction of a Courant step this step is: the shift per unit time
    /// does not depend on which limit set Δt (docs/method.md).
    fn shift_points(&mut self, dt: Real, courant_dt: Real) {
        let shifting = self.numerics.shifting * (dt / courant_dt).min(1.0);
        if shifting > 0.0 {
            let step = self
                .geometry
                .view(&self.cloud, &self.domain, &self.numerics);
            self.dynamics.shifting.plan(&step, shifting);
            self.dynamics
                .shifting
                .apply(&mut self.cloud.position, &self.domain);
        }
    }

    fn check(&self, start_time: Real) -> Result<(), SolverError> {
        let c = &self.cloud;
        let finite = |x: &Vector| x.iter().all(|v| v.is_finite());
        for (quantity, point) in [
            ("velocity", c.velocity.iter().position(|u| !finite(u))),
            ("pressure", c.pressure.iter().position(|p| !p.is_finite())),
            ("position", c.position.iter().position(|x| !finite(x))),
        ] {
            if let Some(point) = point {
                return Err(SolverError::NonFinite {
                    time: start_time,
                    quantity,
                    point,
                });
            }
        }
        let slack = self.numerics.particle_spacing;
        if let Some(i) = c
            .position
            .iter()
            .position(|x| !self.domain.contains(x, slack))
        {
            return Err(SolverError::PointLeftDomain {
                time: self.time,
                point: i,
                position: c.position[i],
            });
        }
        Ok(())
    }
}

/// The first point whose support holds no other point of its fluid (a
/// splash, or a bubble of the other fluid, finer than the spacing resolves:
/// the operators no longer see it as part of its fluid). `neighbours` are
/// those of the current positions.
fn stray_point(cloud: &PointCloud, neighbours: &Neighbours) -> Option<usize> {
    use rayon::prelude::*;
    let n = cloud.len();
    (0..n).into_par_iter().find_first(|&i| {
        !neighbours
            .of(i)
            .iter()
            .any(|&j| (j as usize) < n && cloud.phase[j as usize] == cloud.phase[i])
    })
}

/// Keeps each point at least a small gap from the walls it was projected on,
/// removing any velocity into the wall: a safety net that should rarely act.
fn keep_off_walls(
    walls: &Walls,
    boundary: &[BoundaryPoint],
    cloud: &mut PointCloud,
    spacing: Real,
) {
    let gap = 0.1 * spacing;
    for b in boundary
        .iter()
        .filter(|b| b.parent == crate::physics::walls::NO_PARENT)
    {
        let s = b.source as usize;
        let seg = &walls.segments[b.segment as usize];
        let d = (cloud.position[s] - seg.start).dot(&seg.normal);
        if d < gap {
            cloud.position[s] += (gap - d) * seg.normal;
            let relative = (cloud.velocity[s] - seg.velocity).dot(&seg.normal);
            if relative < 0.0 {
                cloud.velocity[s] -= relative * seg.normal;
            }
        }
    }
}
