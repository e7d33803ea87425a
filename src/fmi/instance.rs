//! The safe instance type behind the C functions: one scene, its parameters,
//! its run and its FMI state. Every method checks the state machine first,
//! logs what it refuses through the instance's sink, and returns an FMI status.

use super::logging::{Category, LogFilter, LogSink};
use super::snapshot::{RunSnapshot, Snapshot};
use super::state_machine::{is_allowed, Call, State};
use crate::core::math::{Real, Shown};
use crate::fmi::model_description::guid;
use crate::fmi::variables::{by_value_reference, fmi, Causality};
use crate::observables::Observables;
use crate::output::vtk::VtkSeries;
use crate::scene::variables::{scene_variables, Kind, Value, Variable};
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};

/// fmi2Status.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending.
    Pending = 5,
}

/// The file name of the scene inside an FMU's `resources/` folder.
pub const SCENE_FILE: &str = "scene.toml";

/// The local path of an FMU's resources from fmi2Instantiate's
/// `fmuResourceLocation`: `file:///abs/path`, `file:/abs/path`,
/// `file://localhost/abs/path`, with percent-encoding, or a plain path.
pub fn resource_path(location: &str) -> Result<PathBuf, String> {
    let rest = if let Some(rest) = location.strip_prefix("file://") {
        match rest.find('/') {
            Some(0) => rest,
            Some(k) if &rest[..k] == "localhost" => &rest[k..],
            _ => {
                return Err(format!(
                    "resource location '{location}' names a remote host; only local files are supported"
                ))
            }
        }
    } else if let Some(rest) = location.strip_prefix("file:") {
        rest
    } else if location.contains("://") {
        return Err(format!("resource location '{location}' is not a file URI"));
    } else if location.is_empty() {
        return Err("the resource location is empty".into());
    } else {
        location
    };
    let bytes = rest.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = bytes
                .get(k + 1..k + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| {
                    format!("resource location '{location}' has a bad percent-escape at byte {k}")
                })?;
            decoded.push(hex);
            k += 3;
        } else {
            decoded.push(bytes[k]);
            k += 1;
        }
    }
    let path = String::from_utf8(decoded)
        .map_err(|_| format!("resource location '{location}' is not UTF-8 once decoded"))?;
    let path = PathBuf::from(path);
    if !path.is_absolute() {
        return Err(format!(
            "resource location '{location}' is not an absolute path or file URI"
        ));
    }
    Ok(path)
}

/// A run of the scene: the simulation, its last measured outputs and its ParaView series.
struct Run {
    simulation: Simulation,
    observables: Observables,
    vtk: Option<VtkSeries>,
}

/// What a master asks for with fmi2GetRealStatus / fmi2GetBooleanStatus.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    /// fmi2DoStepStatus.
    DoStepStatus = 0,
    /// fmi2PendingStatus.
    PendingStatus = 1,
    /// fmi2LastSuccessfulTime.
    LastSuccessfulTime = 2,
    /// fmi2Terminated.
    Terminated = 3,
}

/// One FMU instance.
pub struct Instance {
    name: String,
    sink: LogSink,
    log: LogFilter,
    state: State,
    scene_text: String,
    /// The scene as packed: fmi2Reset returns here.
    base: Scene,
    /// Per variable (indexed by `Variable as usize`): whether this FMU has it.
    has: Vec<bool>,
    /// The scene with the parameters and inputs set so far.
    scene: Scene,
    start_time: Real,
    stop_time: Option<Real>,
    time: Real,
    run: Option<Run>,
    terminated: bool,
    last_successful_time: Real,
}

impl Instance {
    /// fmi2Instantiate for the FMU whose resources are at `resource_location`.
    /// Fails (the C edge returns NULL) on an empty name, a GUID that is not
    /// this scene's, or a scene that cannot be read; the reason is logged.
    pub fn instantiate(
        name: &str,
        guid_given: &str,
        resource_location: &str,
        sink: LogSink,
        logging_on: bool,
    ) -> Result<Instance, String> {
        let fail = |message: String| {
            sink(Status::Error, Category::Error.name(), &message);
            Err(message)
        };
        if name.trim().is_empty() {
            return fail("fmi2Instantiate: the instance name is empty".into());
        }
        let directory = match resource_path(resource_location) {
            Ok(d) => d,
            Err(e) => return fail(format!("fmi2Instantiate: {e}")),
        };
        let scene_file = directory.join(SCENE_FILE);
        let scene_text = match std::fs::read_to_string(&scene_file) {
            Ok(t) => t,
            Err(e) => {
                return fail(format!(
                    "fmi2Instantiate: cannot read the scene {}: {e}",
                    scene_file.display()
                ))
            }
        };
        let expected = guid(&scene_text);
        if guid_given != expected {
            return fail(format!(
                "fmi2Instantiate: GUID {guid_given} does not match this binary and scene ({expected}); \
                 the FMU's modelDescription.xml and binary or scene come from different builds"
            ));
        }
        let scene = match Scene::from_toml(&scene_text) {
            Ok(s) => s,
            Err(e) => return fail(format!("fmi2Instantiate: the scene does not load: {e}")),
        };
        let mut has = vec![false; Variable::ALL.len()];
        for v in scene_variables(&scene.effects, &scene.output.observables) {
            has[v as usize] = true;
        }
        let instance = Instance {
            name: name.to_string(),
            has,
            sink,
            log: LogFilter::new(logging_on),
            state: State::Instantiated,
            scene_text,
            base: scene.clone(),
            scene,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            run: None,
            terminated: false,
            last_successful_time: 0.0,
        };
        instance.log(
            Category::Events,
            Status::Ok,
            &format!(
                "fmi2Instantiate: {} of scene '{}' from {}",
                instance.name,
                instance.scene.name,
                directory.display()
            ),
        );
        Ok(instance)
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The scene with the parameters set so far.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The GUID of this instance's FMU.
    pub fn guid(&self) -> String {
        guid(&self.scene_text)
    }

    /// Sends `message` under `category` if the filter passes it.
    pub fn log(&self, category: Category, status: Status, message: &str) {
        if self.log.passes(category) {
            (self.sink)(status, category.name(), message);
        }
    }

    /// Logs an error and returns fmi2Error.
    pub(crate) fn error(&self, message: &str) -> Status {
        self.log(Category::Error, Status::Error, message);
        Status::Error
    }

    /// Logs why a request cannot be answered and returns fmi2Discard.
    pub(crate) fn discard(&self, message: &str) -> Status {
        self.log(Category::Discard, Status::Discard, message);
        Status::Discard
    }

    /// Refuses `call` (as `function`) unless the state machine allows it now.
    fn check(&self, call: Call, function: &str) -> Result<(), Status> {
        if is_allowed(call, self.state) {
            Ok(())
        } else {
            Err(self.error(&format!(
                "{function}: illegal call sequence: not allowed in state {:?}",
                self.state
            )))
        }
    }

    /// A panic caught at the C edge: the instance cannot be trusted to continue.
    pub fn panicked(&mut self, function: &str, message: &str) {
        self.state = State::Error;
        self.log(
            Category::Error,
            Status::Error,
            &format!(
                "{function}: internal error: {message}; fmi2Reset or fmi2SetFMUstate to continue"
            ),
        );
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        if let Err(s) = self.check(Call::SetDebugLogging, "fmi2SetDebugLogging") {
            return s;
        }
        match self.log.set(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("fmi2SetDebugLogging: {e}")),
        }
    }

    /// fmi2SetupExperiment. The tolerance is not used: the pressure solve's
    /// is `numerics.ppe_tolerance`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<Real>,
        start: Real,
        stop: Option<Real>,
    ) -> Status {
        if let Err(s) = self.check(Call::SetupExperiment, "fmi2SetupExperiment") {
            return s;
        }
        if !start.is_finite() {
            return self.error(&format!(
                "fmi2SetupExperiment: startTime = {} is not finite",
                Shown(start)
            ));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return self.error(&format!(
                    "fmi2SetupExperiment: stopTime = {} is before startTime = {}",
                    Shown(stop),
                    Shown(start)
                ));
            }
        }
        if let Some(t) = tolerance {
            if !(t.is_finite() && t > 0.0) {
                return self.error(&format!(
                    "fmi2SetupExperiment: tolerance = {} is not allowed: a defined tolerance must be a positive finite number",
                    Shown(t)
                ));
            }
            self.log(
                Category::Events,
                Status::Ok,
                &format!(
                    "fmi2SetupExperiment: tolerance {} not used; the pressure solve's is numerics.ppe_tolerance",
                    Shown(t)
                ),
            );
        }
        self.start_time = start;
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        Status::Ok
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Call::EnterInitializationMode, "fmi2EnterInitializationMode") {
            return s;
        }
        self.state = State::InitializationMode;
        Status::Ok
    }

    /// Builds the run from the parameters set so far (if not built yet).
    fn ensure_run(&mut self, function: &str) -> Result<(), Status> {
        if self.run.is_some() {
            return Ok(());
        }
        let mut simulation = match self.scene.try_build() {
            Ok(s) => s,
            Err(e) => {
                return Err(self.error(&format!("{function}: {e}")));
            }
        };
        simulation.time = self.start_time;
        let vtk = if self.scene.output.vtk_dir.is_empty() {
            None
        } else {
            match VtkSeries::new(
                Path::new(&self.scene.output.vtk_dir),
                &self.scene.name,
                self.scene.output.vtk_interval,
            ) {
                Ok(v) => Some(v),
                Err(e) => {
                    return Err(self.error(&format!(
                        "{function}: output.vtk_dir = '{}' cannot be used: {e}",
                        self.scene.output.vtk_dir
                    )))
                }
            }
        };
        let observables = self.measure(&simulation);
        self.run = Some(Run {
            simulation,
            observables,
            vtk,
        });
        Ok(())
    }

    /// The outputs of `simulation` now, measured in its own thread pool.
    fn measure(&self, simulation: &Simulation) -> Observables {
        let with_jump = self.has[Variable::Fluid2PressureJump as usize];
        simulation.install(|s| Observables::measure_with(s, with_jump))
    }

    /// fmi2ExitInitializationMode: checks every parameter (the error names
    /// the variable and its value), computes the calculated parameters and
    /// builds the run.
    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Call::ExitInitializationMode, "fmi2ExitInitializationMode") {
            return s;
        }
        if let Err(s) = self.ensure_run("fmi2ExitInitializationMode") {
            self.state = State::Error;
            return s;
        }
        // The first ParaView file is written now: a directory that takes no
        // file is refused here, before the run, like one that cannot be made.
        if let Some(run) = self.run.as_mut() {
            if let Some(vtk) = run.vtk.as_mut() {
                if let Err(e) = vtk.write(&run.simulation) {
                    let message = format!(
                        "fmi2ExitInitializationMode: output.vtk_dir = '{}' cannot be written: {e}",
                        self.scene.output.vtk_dir
                    );
                    self.state = State::Error;
                    return self.error(&message);
                }
            }
        }
        self.state = State::StepComplete;
        let run = self.run.as_ref().expect("built above");
        self.log(
            Category::Events,
            Status::Ok,
            &format!(
                "fmi2ExitInitializationMode: {} points, spacing {} m, t = {}",
                run.simulation.cloud.len(),
                Shown(run.simulation.numerics.particle_spacing),
                Shown(self.time)
            ),
        );
        Status::Ok
    }

    /// Writes a ParaView file now if a series is open; a failure during the
    /// run (a full disk) stops the series with a warning, the run goes on.
    fn write_vtk_now(&mut self, function: &str) -> Status {
        let Some(run) = self.run.as_mut() else {
            return Status::Ok;
        };
        let Some(vtk) = run.vtk.as_mut() else {
            return Status::Ok;
        };
        match vtk.write(&run.simulation) {
            Ok(()) => Status::Ok,
            Err(e) => {
                let directory = vtk.directory.display().to_string();
                run.vtk = None;
                self.log(
                    Category::Warning,
                    Status::Warning,
                    &format!("{function}: ParaView output to {directory} stopped: {e}"),
                );
                Status::Warning
            }
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check(Call::Terminate, "fmi2Terminate") {
            return s;
        }
        self.state = State::Terminated;
        Status::Ok
    }

    /// fmi2Reset: back to the state after fmi2Instantiate, every value at its start.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check(Call::Reset, "fmi2Reset") {
            return s;
        }
        self.scene = self.base.clone();
        self.run = None;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.terminated = false;
        self.last_successful_time = 0.0;
        self.state = State::Instantiated;
        Status::Ok
    }

    /// The variable with value reference `vr`, if this FMU has it and it is of `kind`.
    fn variable(&self, vr: u32, kind: Kind, function: &str) -> Result<Variable, Status> {
        match by_value_reference(vr) {
            Some(v) if self.has[v as usize] => {
                if v.info().kind == kind {
                    Ok(v)
                } else {
                    Err(self.error(&format!(
                        "{function}: {} (value reference {vr}) is of type {:?}, not {kind:?}",
                        v.name(),
                        v.info().kind
                    )))
                }
            }
            _ => Err(self.error(&format!(
                "{function}: value reference {vr} is not a variable of scene '{}'",
                self.base.name
            ))),
        }
    }

    /// The value of `variable` now.
    fn value_of(&mut self, variable: Variable, function: &str) -> Result<Value, Status> {
        if fmi(variable).causality == Causality::Output {
            if self.state == State::InitializationMode {
                self.ensure_run(function)?;
            }
            let Some(run) = self.run.as_ref() else {
                return Err(self.error(&format!(
                    "{function}: {} has no value: the run was not initialised",
                    variable.name()
                )));
            };
            let value = variable.measured(&run.observables).ok_or_else(|| {
                self.error(&format!("{function}: {} is not measured", variable.name()))
            })?;
            return Ok(match variable.info().kind {
                Kind::Integer => Value::Integer(value as i64),
                _ => Value::Real(value),
            });
        }
        Ok(self
            .scene
            .value(variable)
            .expect("parameters and inputs have values"))
    }

    /// fmi2GetReal / fmi2GetInteger / fmi2GetBoolean / fmi2GetString.
    pub fn get(&mut self, kind: Kind, vrs: &[u32], out: &mut dyn FnMut(usize, Value)) -> Status {
        let function = getter_name(kind);
        if let Err(s) = self.check(Call::GetValues, function) {
            return s;
        }
        for (k, &vr) in vrs.iter().enumerate() {
            let variable = match self.variable(vr, kind, function) {
                Ok(v) => v,
                Err(s) => return s,
            };
            match self.value_of(variable, function) {
                Ok(value) => out(k, value),
                Err(s) => return s,
            }
        }
        Status::Ok
    }

    /// fmi2SetReal / fmi2SetInteger / fmi2SetBoolean / fmi2SetString. Fixed
    /// parameters only before the end of initialisation, inputs also between
    /// steps; the values are range-checked at fmi2ExitInitializationMode, an
    /// input set between steps at once. A call with one refused value changes
    /// nothing: its values are applied together or not at all.
    pub fn set(&mut self, kind: Kind, vrs: &[u32], values: &[Value]) -> Status {
        let function = setter_name(kind);
        if let Err(s) = self.check(Call::SetValues, function) {
            return s;
        }
        let stepping = self.state == State::StepComplete;
        let mut scene = self.scene.clone();
        for (&vr, value) in vrs.iter().zip(values) {
            let variable = match self.variable(vr, kind, function) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let info = variable.info();
            match fmi(variable).causality {
                Causality::Parameter if stepping => {
                    return self.error(&format!(
                    "{function}: {} is a fixed parameter; set it before fmi2ExitInitializationMode",
                    info.name
                ))
                }
                Causality::Parameter | Causality::Input => {}
                other => {
                    return self.error(&format!(
                        "{function}: {} is {} and cannot be set",
                        info.name,
                        match other {
                            Causality::CalculatedParameter => "a calculated parameter",
                            _ => "an output",
                        }
                    ))
                }
            }
            if let Err(e) = scene.set_value(variable, value.clone()) {
                return self.error(&format!("{function}: {e}"));
            }
        }
        if stepping {
            // Inputs between steps: checked now, applied to the run.
            if let Err(e) = scene.check_bounds() {
                return self.error(&format!("{function}: {e}"));
            }
            if let Some(run) = self.run.as_mut() {
                run.simulation.physics.body_acceleration =
                    crate::core::math::Vector::from(scene.body_acceleration);
            }
        } else if scene != self.scene {
            // A parameter changed before the run starts: rebuild it when needed.
            self.run = None;
        }
        self.scene = scene;
        Status::Ok
    }

    /// "name (value reference N)" of `vr`, or "value reference N" where this FMU has no such variable.
    pub fn describe(&self, vr: u32) -> String {
        match by_value_reference(vr).filter(|v| self.has[*v as usize]) {
            Some(v) => format!("{} (value reference {vr})", v.name()),
            None => format!("value reference {vr}"),
        }
    }

    /// fmi2DoStep from `current` over `step` seconds, landing exactly on
    /// `current + step` by internal sub-steps, at most
    /// `numerics.max_internal_steps` of them.
    pub fn do_step(&mut self, current: Real, step: Real) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.check(Call::DoStep, F) {
            return s;
        }
        if !(step.is_finite() && step > 0.0) {
            return self.error(&format!(
                "{F}: communicationStepSize = {} is not allowed: it must be a positive finite number",
                Shown(step)
            ));
        }
        let slack = 1e-9 * self.time.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > slack {
            return self.error(&format!(
                "{F}: currentCommunicationPoint = {} does not match the unit's time {}",
                Shown(current),
                Shown(self.time)
            ));
        }
        let end = self.time + step;
        if end == self.time {
            return self.error(&format!(
                "{F}: communicationStepSize = {} is below the resolution of the time t = {} \
                 (t + h == t in double precision)",
                Shown(step),
                Shown(self.time)
            ));
        }
        if let Some(stop) = self.stop_time {
            if end > stop + 1e-9 * stop.abs().max(1.0) {
                return self.error(&format!(
                    "{F}: a step to t = {} goes past the stop time {} set in fmi2SetupExperiment",
                    Shown(end),
                    Shown(stop)
                ));
            }
        }
        let run = self.run.as_mut().expect("a run exists in stepComplete");
        let limit = run.simulation.numerics.max_internal_steps;
        // Bounded work: a step that would take more internal steps than the
        // limit at today's stable Δt is refused before any is taken.
        let stable = run.simulation.stable_time_step();
        let needed = step / stable;
        if needed > limit as Real {
            return self.error(&format!(
                "{F}: a step of {} s would take about {} internal steps of {:.3e} s, more than \
                 numerics.max_internal_steps = {limit}; take shorter communication steps or raise the limit",
                Shown(step),
                Shown(needed.ceil()),
                stable
            ));
        }
        let interval = run.vtk.as_ref().map(|v| v.interval);
        let mut vtk_error = None;
        let steps_at_start = run.simulation.steps;
        let result = {
            let Run {
                simulation, vtk, ..
            } = run;
            simulation.advance_to(end, |s| {
                if let Some(series) = vtk.as_mut().filter(|_| vtk_error.is_none()) {
                    vtk_error = series.write_if_due(s).err();
                }
                s.steps - steps_at_start < limit as u64
            })
        };
        let steps_before = run.observables.steps;
        let reached = run.simulation.time;
        match result {
            Ok(()) if reached < end => {
                // The limit stopped it: a valid state, short of the end.
                self.last_successful_time = reached;
                self.state = State::StepFailed;
                let observables = self.measure(&self.run.as_ref().expect("run").simulation);
                self.run.as_mut().expect("run").observables = observables;
                self.log(
                    Category::Discard,
                    Status::Discard,
                    &format!(
                        "{F}: the step from t = {} to {} stopped at t = {reached:.9e} after \
                         numerics.max_internal_steps = {limit} internal steps (the stable step \
                         shrank to {:.3e} s); the outputs are those at t = {reached:.9e}",
                        Shown(current),
                        Shown(end),
                        self.run.as_ref().expect("run").observables.dt
                    ),
                );
                Status::Discard
            }
            Ok(()) => {
                run.simulation.time = end;
                self.time = end;
                self.last_successful_time = end;
                let observables = {
                    let run = self.run.as_ref().expect("run");
                    self.measure(&run.simulation)
                };
                let run = self.run.as_mut().expect("run");
                run.observables = observables;
                let message = format!(
                    "{F}: t = {end:.6e} s after {} internal steps (last dt {:.3e} s, steps bounded by {}; \
                     {} pressure iterations)",
                    run.observables.steps - steps_before,
                    run.observables.dt,
                    run.observables.dt_limit.describe(),
                    run.observables.ppe_iterations
                );
                self.log(Category::Solver, Status::Ok, &message);
                let mut status = Status::Ok;
                if let Some(e) = vtk_error {
                    if let Some(run) = self.run.as_mut() {
                        run.vtk = None;
                    }
                    self.log(
                        Category::Warning,
                        Status::Warning,
                        &format!("{F}: ParaView output stopped: {e}"),
                    );
                    status = Status::Warning;
                } else if interval == Some(0.0) {
                    status = self.write_vtk_now(F);
                }
                status
            }
            Err(e) => {
                self.last_successful_time = run.simulation.time;
                self.terminated = true;
                let message = format!(
                    "{F}: the step from t = {} to {} could not be completed: {e}; \
                     the run stopped at t = {}",
                    Shown(current),
                    Shown(end),
                    Shown(self.last_successful_time)
                );
                if e.is_instability() {
                    // The state is no longer a flow: nothing to continue from.
                    self.state = State::Error;
                    self.log(Category::Error, Status::Error, &message);
                    Status::Error
                } else {
                    self.state = State::StepFailed;
                    self.log(Category::Discard, Status::Discard, &message);
                    Status::Discard
                }
            }
        }
    }

    /// fmi2CancelStep: there is never a step to cancel.
    pub fn cancel_step(&mut self) -> Status {
        if let Err(s) = self.check(Call::CancelStep, "fmi2CancelStep") {
            return s;
        }
        self.error("fmi2CancelStep: steps do not run asynchronously, so there is none to cancel")
    }

    /// fmi2GetStatus and its typed siblings: the last successful time and
    /// whether the unit asks to terminate; there are no pending steps.
    pub fn status(&self, kind: StatusKind, function: &str) -> Result<Value, Status> {
        self.check(Call::GetStatus, function)?;
        match kind {
            StatusKind::LastSuccessfulTime => Ok(Value::Real(self.last_successful_time)),
            StatusKind::Terminated => Ok(Value::Boolean(self.terminated)),
            // FMI 2.0 (4.2.3): a status the slave cannot give is answered fmi2Discard.
            StatusKind::DoStepStatus | StatusKind::PendingStatus => Err(self.discard(&format!(
                "{function}: {kind:?} is not available: steps never return fmi2Pending"
            ))),
        }
    }

    /// An FMI function this unit does not provide (the XML says so).
    pub fn unsupported(&self, call: Call, function: &str, why: &str) -> Status {
        if let Err(s) = self.check(call, function) {
            return s;
        }
        self.error(&format!("{function}: not supported: {why}"))
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&self) -> Result<Snapshot, Status> {
        self.check(Call::GetFmuState, "fmi2GetFMUstate")?;
        Ok(Snapshot {
            state: self.state,
            scene: self.scene.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            run: self.run.as_ref().map(|r| RunSnapshot {
                state: r.simulation.snapshot(),
                observables: r.observables.clone(),
                vtk: r.vtk.clone(),
            }),
            terminated: self.terminated,
            last_successful_time: self.last_successful_time,
        })
    }

    /// fmi2SetFMUstate: continues exactly from `snapshot`.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Status {
        const F: &str = "fmi2SetFMUstate";
        if let Err(s) = self.check(Call::SetFmuState, F) {
            return s;
        }
        if snapshot.scene.name != self.base.name {
            return self.error(&format!(
                "{F}: the state belongs to scene '{}', this instance runs '{}'",
                snapshot.scene.name, self.base.name
            ));
        }
        let run = match &snapshot.run {
            None => None,
            Some(saved) => {
                // Reuse the run (and its threads) when the settings agree.
                let reusable = self.scene == snapshot.scene && self.run.is_some();
                let mut run = if reusable {
                    self.run.take().expect("checked")
                } else {
                    match snapshot.scene.try_build() {
                        Ok(simulation) => Run {
                            simulation,
                            observables: Observables::default(),
                            vtk: None,
                        },
                        Err(e) => {
                            return self
                                .error(&format!("{F}: the state's scene does not build: {e}"))
                        }
                    }
                };
                run.simulation.restore(saved.state.clone());
                run.observables = saved.observables.clone();
                run.vtk = saved.vtk.clone();
                Some(run)
            }
        };
        self.state = snapshot.state;
        self.scene = snapshot.scene.clone();
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.time = snapshot.time;
        self.run = run;
        self.terminated = snapshot.terminated;
        self.last_successful_time = snapshot.last_successful_time;
        Status::Ok
    }

    /// fmi2SerializeFMUstate's bytes of `snapshot`.
    pub fn serialize(&self, snapshot: &Snapshot) -> Result<Vec<u8>, Status> {
        self.check(Call::SerializeFmuState, "fmi2SerializeFMUstate")?;
        super::snapshot::serialize(snapshot)
            .map_err(|e| self.error(&format!("fmi2SerializeFMUstate: {e}")))
    }

    /// fmi2DeSerializeFMUstate.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot, Status> {
        self.check(Call::SerializeFmuState, "fmi2DeSerializeFMUstate")?;
        super::snapshot::deserialize(bytes)
            .map_err(|e| self.error(&format!("fmi2DeSerializeFMUstate: {e}")))
    }
}

/// The FMI getter of values of `kind`.
pub(crate) fn getter_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "fmi2GetReal",
        Kind::Integer => "fmi2GetInteger",
        Kind::Boolean => "fmi2GetBoolean",
        Kind::String => "fmi2GetString",
    }
}

/// The FMI setter of values of `kind`.
pub(crate) fn setter_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "fmi2SetReal",
        Kind::Integer => "fmi2SetInteger",
        Kind::Boolean => "fmi2SetBoolean",
        Kind::String => "fmi2SetString",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_locations_in_every_spelling() {
        for (location, path) in [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file:/tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file://localhost/tmp/x", "/tmp/x"),
            ("/tmp/plain", "/tmp/plain"),
            ("file:///tmp/%C3%A9t%C3%A9", "/tmp/été"),
        ] {
            assert_eq!(
                resource_path(location).unwrap(),
                PathBuf::from(path),
                "{location}"
            );
        }
        assert!(resource_path("file://host/x").is_err());
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file:///tmp/%zz")
            .unwrap_err()
            .contains("percent"));
    }
}
