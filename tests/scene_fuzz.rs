//! A scene-file fuzzer: random mutations of every file in `cases/`, truncated
//! and binary files, and structure-aware mutations of the parsed TOML. Every
//! mutant must give either a scene or a clear error (one naming the field or
//! the line, not empty, not absurdly long, no number printed as hundreds of
//! digits), never a panic. A scene that is accepted may also have parameters
//! set by name (`Scene::set_all`, the CLI's and the FMU's path), is built
//! (where that is cheap) and some are stepped once and measured; none of
//! that may panic. Files that are not UTF-8 go through `Scene::from_file`,
//! which must refuse them naming the file. A few hand-made probes at the
//! edges of what validation accepts are checked on every run.
//!
//! The test fails on any finding, printing for each distinct one (panics by
//! their location) a reproducer shortened by a delta-debugging pass over
//! its lines.
//!
//! Seeded and reproducible:
//!
//! * `MPLDD_FUZZ_SEED`   master seed (default 20240611);
//! * `MPLDD_FUZZ_CASES`  number of mutants (default 5000);
//! * `MPLDD_FUZZ_STEPS`  most mutants stepped once after building (default 16);
//! * `MPLDD_FUZZ_ONLY`   run only mutant number N of the seed, printing it;
//! * `MPLDD_FUZZ_TIMEOUT` seconds one mutant may take before the run aborts
//!   with it printed (default 60);
//! * `MPLDD_FUZZ_REPORT` a file to write the report to as well;
//! * `MPLDD_FUZZ_STRATEGY` run only the mutants of strategies whose name
//!   contains this (`structure`, `gentle`, `text`, `bytes`, `nothing`);
//! * `MPLDD_FUZZ_STEP_POINTS` most points of a scene that is stepped
//!   (default 25000);
//! * `MPLDD_FUZZ_REPLAY` a scene file to check alone (built and stepped),
//!   for instance a reproducer printed by an earlier run.
//!
//! Mutant `i` of seed `s` draws from its own generator (seeded from `s` and
//! `i`), so any mutant can be replayed alone with `MPLDD_FUZZ_ONLY=i`.
//!
//! Guards that keep the run fast (counted and printed, not failures): a
//! scene whose points would exceed `BUILD_POINTS` (the domain's lattice plus
//! the rings of its circles) is not built; one over `STEP_POINTS` is built
//! but not stepped; before building, `numerics.threads` above
//! `MAX_THREADS` is checked against the variable table's bounds as
//! `try_build` checks it and then lowered to 2 (accepting more than 1024 is
//! a finding) and, before stepping,
//! `numerics.ppe_max_iterations` above `MAX_PPE_ITERATIONS` to that (a
//! scene may legitimately ask for 10^18 iterations at a tolerance of 5e-324).
//! A scene that validation accepts although its seeding would make far more
//! points than the domain's lattice that validation bounds (the rings of a
//! circle larger than a periodic domain) is a finding.

use mpldd::scene::error::SceneError;
use mpldd::scene::Scene;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};
use toml::Value;

const DEFAULT_SEED: u64 = 20240611;
const DEFAULT_CASES: usize = 5000;
/// Scenes of more (estimated) points are not built.
const BUILD_POINTS: f64 = 2e5;
/// Scenes of more (estimated) points are built but not stepped.
const STEP_POINTS: f64 = 2.5e4;
/// Of the accepted, buildable mutants, those whose number is a multiple of
/// this are stepped once, up to `MPLDD_FUZZ_STEPS` of them (a step of a few
/// thousand points takes a fraction of a second).
const STEP_EVERY: usize = 2;
const DEFAULT_STEPS: usize = 16;
/// One mutant (that is UTF-8) in this many also goes through `Scene::from_file`.
const FROM_FILE_EVERY: usize = 8;
/// Validation bounds the points of the domain's lattice; a scene whose
/// seeding would make more than this many points, and more than
/// `RING_EXCESS` times its lattice, gets around that bound.
const EXCESS_POINTS: f64 = 2e6;
const RING_EXCESS: f64 = 4.0;
const MAX_THREADS: usize = 4;
const MAX_PPE_ITERATIONS: usize = 3000;
/// An error message longer than this is "absurdly long".
const MAX_MESSAGE: usize = 2000;
/// A run of more digits than this in a message is a number printed in full.
const MAX_DIGITS: usize = 25;
/// Evaluations the line-level minimiser may spend on one finding.
const MINIMISE_BUDGET: usize = 300;

// ---------------------------------------------------------------------------
// Panic capture.

#[derive(Clone, Debug)]
struct PanicRecord {
    location: String,
    message: String,
}

static LAST_PANIC: Mutex<Option<PanicRecord>> = Mutex::new(None);
/// Whether the checks of a mutant are running (else a panic is the fuzzer's
/// own and is reported as usual).
static GUARDING: AtomicBool = AtomicBool::new(false);

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Records the first panic (of any thread) since the last `take_panic`,
/// silently, while a mutant's checks run.
fn install_hook() {
    let default = panic::take_hook();
    panic::set_hook(Box::new(move |info| {
        if !GUARDING.load(Ordering::SeqCst) {
            default(info);
            return;
        }
        let location = info
            .location()
            .map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()))
            .unwrap_or_else(|| "<unknown>".into());
        let payload = info.payload();
        let message = if let Some(s) = payload.downcast_ref::<&str>() {
            s.to_string()
        } else if let Some(s) = payload.downcast_ref::<String>() {
            s.clone()
        } else {
            "<non-string panic payload>".into()
        };
        let mut slot = lock(&LAST_PANIC);
        if slot.is_none() {
            *slot = Some(PanicRecord { location, message });
        }
    }));
}

fn take_panic() -> Option<PanicRecord> {
    lock(&LAST_PANIC).take()
}

/// Runs `f`, turning a panic into the record of where and why.
fn guarded<R>(f: impl FnOnce() -> R) -> Result<R, PanicRecord> {
    take_panic();
    GUARDING.store(true, Ordering::SeqCst);
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    GUARDING.store(false, Ordering::SeqCst);
    let record = take_panic();
    match result {
        Ok(r) => Ok(r),
        Err(payload) => Err(record.unwrap_or_else(|| PanicRecord {
            location: "<unknown>".into(),
            message: payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default(),
        })),
    }
}

// ---------------------------------------------------------------------------
// Watchdog: a mutant that hangs aborts the run with the mutant printed.

struct Current {
    label: String,
    started: Instant,
    text: String,
    active: bool,
}

static CURRENT: Mutex<Option<Current>> = Mutex::new(None);
static DONE: AtomicBool = AtomicBool::new(false);

fn set_current(label: String, text: &[u8]) {
    *lock(&CURRENT) = Some(Current {
        label,
        started: Instant::now(),
        text: shown(text, 6000),
        active: true,
    });
}

fn clear_current() {
    if let Some(c) = lock(&CURRENT).as_mut() {
        c.active = false;
    }
}

fn start_watchdog(timeout: Duration) {
    std::thread::spawn(move || {
        while !DONE.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(500));
            let current = lock(&CURRENT);
            if let Some(c) = current.as_ref() {
                if c.active && c.started.elapsed() > timeout {
                    eprintln!(
                        "\nscene_fuzz: {} has run for more than {} s (a hang?); aborting.\n\
                         --- mutant ---\n{}\n--- end ---",
                        c.label,
                        timeout.as_secs(),
                        c.text
                    );
                    std::process::exit(101);
                }
            }
        }
    });
}

// ---------------------------------------------------------------------------
// Findings.

#[derive(Clone, Debug)]
enum Finding {
    Panic {
        stage: &'static str,
        record: PanicRecord,
    },
    Unclear {
        stage: &'static str,
        why: String,
        error: SceneError,
        /// What else the check was given (the values of a set_all).
        context: String,
    },
    Other {
        stage: &'static str,
        what: String,
    },
}

impl Finding {
    /// What makes two findings the same defect.
    fn signature(&self) -> String {
        match self {
            Finding::Panic { record, .. } => format!("panic at {}", record.location),
            // The stage is left out: from_file repeats from_toml's errors.
            Finding::Unclear { why, error, .. } => {
                let message: String = normalise(&error.message).chars().take(45).collect();
                format!(
                    "unclear error ({}): field '{}': {message}",
                    normalise(why),
                    normalise(&error.field),
                )
            }
            Finding::Other { stage, what } => {
                // Up to the first number: "… make about 1e9 points" is one kind.
                let kind = what.split([',', ':']).next().unwrap_or_default();
                let kind = kind.split(" about ").next().unwrap_or_default();
                format!("{stage}: {kind}")
            }
        }
    }

    fn stage(&self) -> &'static str {
        match self {
            Finding::Panic { stage, .. }
            | Finding::Unclear { stage, .. }
            | Finding::Other { stage, .. } => stage,
        }
    }

    fn describe(&self) -> String {
        match self {
            Finding::Panic { stage, record } => format!(
                "PANIC in {stage} at {}: {}",
                record.location,
                shown(record.message.as_bytes(), 600)
            ),
            Finding::Unclear {
                stage,
                why,
                error,
                context,
            } => format!(
                "UNCLEAR ERROR from {stage} ({why}): field = {:?}, message = {}{}",
                error.field,
                shown(error.message.as_bytes(), 600),
                if context.is_empty() {
                    String::new()
                } else {
                    format!("\n    after {}", shown(context.as_bytes(), 600))
                }
            ),
            Finding::Other { stage, what } => format!("{stage}: {what}"),
        }
    }
}

/// A message with its numbers, quoted parts and location elided, cut short:
/// messages that differ only there are one kind.
fn normalise(message: &str) -> String {
    let mut out = String::new();
    let mut in_quote: Option<char> = None;
    let mut last_hash = false;
    for c in message.chars() {
        if let Some(q) = in_quote {
            if c == q {
                in_quote = None;
                out.push(q);
            }
            continue;
        }
        match c {
            '`' | '\'' | '"' => {
                in_quote = Some(c);
                out.push(c);
                out.push('…');
                last_hash = false;
            }
            '0'..='9' | '.' | '-' | '+' | 'e' | 'E' if last_hash || c.is_ascii_digit() => {
                if !last_hash {
                    out.push('#');
                }
                last_hash = true;
            }
            _ => {
                out.push(c);
                last_hash = false;
            }
        }
        if out.chars().count() > 90 {
            break;
        }
    }
    out
}

/// Why `e` is not a clear error, if it is not. `input` is what the error is
/// about: a run of digits that it holds is quoted, not printed.
fn unclear(e: &SceneError, input: &str) -> Option<String> {
    let m = e.message.trim();
    if m.is_empty() {
        return Some("empty message".into());
    }
    if e.field.trim().is_empty() && !m.contains("line") {
        return Some("names neither the field nor the line".into());
    }
    if e.message.len() > MAX_MESSAGE {
        return Some(format!("message of {} bytes", e.message.len()));
    }
    if let Some(run) = digit_runs(&e.message)
        .into_iter()
        .filter(|r| r.len() > MAX_DIGITS && !input.contains(r.as_str()))
        .max_by_key(|r| r.len())
    {
        return Some(format!("prints a number as {} digits", run.len()));
    }
    None
}

fn digit_runs(s: &str) -> Vec<String> {
    let mut runs = vec![String::new()];
    for c in s.chars() {
        if c.is_ascii_digit() {
            runs.last_mut().unwrap().push(c);
        } else if !runs.last().unwrap().is_empty() {
            runs.push(String::new());
        }
    }
    runs
}

/// Bytes for printing: text as is (control characters escaped), cut to
/// `limit` characters.
fn shown(bytes: &[u8], limit: usize) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut out = String::new();
    for (count, c) in text.chars().enumerate() {
        if count >= limit {
            let _ = write!(out, "… [{} bytes in all]", bytes.len());
            break;
        }
        if c == '\n' || c == '\t' || !c.is_control() {
            out.push(c);
        } else {
            out.extend(c.escape_default());
        }
    }
    if std::str::from_utf8(bytes).is_err() {
        out.push_str("\n[not valid UTF-8; bytes shown lossily]");
    }
    out
}

// ---------------------------------------------------------------------------
// Checking one mutant.

#[derive(Default)]
struct Stats {
    mutants: usize,
    invalid_utf8: usize,
    parse_or_check_errors: usize,
    accepted: usize,
    build_skipped_points: usize,
    threads_lowered: usize,
    build_errors: usize,
    built: usize,
    stepped: usize,
    step_errors: usize,
    ppe_lowered: usize,
    from_file: usize,
    set_calls: usize,
    set_accepted: usize,
    time_parse: Duration,
    time_build: Duration,
    time_step: Duration,
    time_file: Duration,
    error_fields: BTreeMap<String, usize>,
    strategies: BTreeMap<&'static str, usize>,
}

#[derive(Clone, Copy, PartialEq)]
enum StepMode {
    Never,
    Sometimes,
    Always,
}

struct Checker {
    temp: PathBuf,
    max_steps: usize,
    step_points: f64,
}

impl Checker {
    fn new() -> Checker {
        Checker {
            temp: std::env::temp_dir()
                .join(format!("mpldd-scene-fuzz-{}.toml", std::process::id())),
            max_steps: env_parse("MPLDD_FUZZ_STEPS").unwrap_or(DEFAULT_STEPS),
            step_points: env_parse("MPLDD_FUZZ_STEP_POINTS").unwrap_or(STEP_POINTS),
        }
    }

    /// Every finding of `bytes` (at most one per path through the checks).
    fn check(&self, bytes: &[u8], index: usize, step: StepMode, stats: &mut Stats) -> Vec<Finding> {
        let mut findings = Vec::new();
        stats.mutants += 1;
        match std::str::from_utf8(bytes) {
            Ok(text) => {
                self.check_text(text, index, step, stats, &mut findings);
                if index.is_multiple_of(FROM_FILE_EVERY) {
                    self.check_file(bytes, false, stats, &mut findings);
                }
            }
            Err(_) => {
                stats.invalid_utf8 += 1;
                self.check_file(bytes, true, stats, &mut findings);
                let lossy = String::from_utf8_lossy(bytes).into_owned();
                self.check_text(&lossy, index, step, stats, &mut findings);
            }
        }
        findings
    }

    /// `Scene::from_file` on `bytes` written to a file: no panic; invalid
    /// UTF-8 refused with a message naming the file.
    fn check_file(&self, bytes: &[u8], invalid: bool, stats: &mut Stats, out: &mut Vec<Finding>) {
        stats.from_file += 1;
        if let Err(e) = std::fs::write(&self.temp, bytes) {
            panic!("cannot write {}: {e}", self.temp.display());
        }
        let path = self.temp.clone();
        let clock = Instant::now();
        let read = guarded(|| Scene::from_file(&path));
        stats.time_file += clock.elapsed();
        match read {
            Err(record) => out.push(Finding::Panic {
                stage: "Scene::from_file",
                record,
            }),
            Ok(Ok(_)) if invalid => out.push(Finding::Other {
                stage: "Scene::from_file",
                what: "accepted a file that is not valid UTF-8".into(),
            }),
            Ok(Ok(_)) => {}
            Ok(Err(e)) => {
                let names_file = e.message.contains(&path.display().to_string());
                if invalid {
                    if e.message.trim().is_empty() || !names_file {
                        out.push(Finding::Unclear {
                            stage: "Scene::from_file",
                            why: "invalid UTF-8 refused without naming the file".into(),
                            error: e,
                            context: String::new(),
                        });
                    }
                } else if let Some(why) = unclear(&e, &String::from_utf8_lossy(bytes)) {
                    out.push(Finding::Unclear {
                        stage: "Scene::from_file",
                        why,
                        error: e,
                        context: String::new(),
                    });
                } else if !names_file {
                    out.push(Finding::Unclear {
                        stage: "Scene::from_file",
                        why: "error does not name the file".into(),
                        error: e,
                        context: String::new(),
                    });
                }
            }
        }
    }

    fn check_text(
        &self,
        text: &str,
        index: usize,
        step: StepMode,
        stats: &mut Stats,
        out: &mut Vec<Finding>,
    ) {
        let clock = Instant::now();
        let parsed = guarded(|| Scene::from_toml(text));
        stats.time_parse += clock.elapsed();
        let scene = match parsed {
            Err(record) => {
                out.push(Finding::Panic {
                    stage: "Scene::from_toml",
                    record,
                });
                return;
            }
            Ok(Err(e)) => {
                stats.parse_or_check_errors += 1;
                *stats
                    .error_fields
                    .entry(if e.field.is_empty() {
                        "(parse: no field)".into()
                    } else {
                        e.field.clone()
                    })
                    .or_default() += 1;
                if let Some(why) = unclear(&e, text) {
                    out.push(Finding::Unclear {
                        stage: "Scene::from_toml",
                        why,
                        error: e,
                        context: String::new(),
                    });
                }
                return;
            }
            Ok(Ok(scene)) => scene,
        };
        stats.accepted += 1;
        let mut scene = scene;
        if index % 3 == 1 {
            // The CLI's and the FMU's path: parameters set by name from text.
            let mut rng = StdRng::seed_from_u64(index as u64 ^ 0x5eed);
            let sets: Vec<(String, String)> = (0..rng.gen_range(1..4))
                .map(|_| {
                    let name = if rng.gen_bool(0.95) {
                        mpldd::scene::variables::Variable::ALL
                            .choose(&mut rng)
                            .unwrap()
                            .name()
                            .to_string()
                    } else {
                        mangle_key(&mut rng, "numerics.cfl")
                    };
                    let value = if rng.gen_bool(0.5) {
                        TOKENS.choose(&mut rng).unwrap().to_string()
                    } else {
                        match edge_value(&mut rng, None) {
                            Value::String(s) => s,
                            Value::Float(f) => format!("{f:e}"),
                            v => v.to_string(),
                        }
                    };
                    (name, value)
                })
                .collect();
            stats.set_calls += 1;
            let before = scene.clone();
            match guarded(|| scene.set_all(sets.iter().map(|(n, v)| (n.as_str(), v.as_str())))) {
                Err(record) => {
                    out.push(Finding::Panic {
                        stage: "Scene::set_all",
                        record,
                    });
                    return;
                }
                Ok(Err(e)) => {
                    if scene != before {
                        out.push(Finding::Other {
                            stage: "Scene::set_all",
                            what: format!("a refused set_all changed the scene ({sets:?})"),
                        });
                    }
                    if let Some(why) = unclear(&e, &format!("{text}{sets:?}")) {
                        out.push(Finding::Unclear {
                            stage: "Scene::set_all",
                            why,
                            error: e,
                            context: format!("set_all {sets:?}"),
                        });
                    }
                }
                Ok(Ok(())) => stats.set_accepted += 1,
            }
        }
        let points = estimated_points(&scene);
        let lattice = lattice_points(&scene);
        if points > EXCESS_POINTS && points > RING_EXCESS * lattice {
            out.push(Finding::Other {
                stage: "Scene::validate",
                what: format!(
                    "accepted a scene whose seeding would make about {points:.3e} points, \
                     {:.3e} times the {lattice:.0} of the domain's lattice that validation \
                     bounds (the rings of a circle reaching past a periodic domain): \
                     building it runs out of memory or never ends",
                    points / lattice
                ),
            });
        }
        if points > BUILD_POINTS {
            stats.build_skipped_points += 1;
            return;
        }
        let threads = scene.numerics().threads;
        if threads > MAX_THREADS {
            // Checked as try_build checks it, then built with 2 threads.
            match guarded(|| scene.check_bounds()) {
                Err(record) => {
                    out.push(Finding::Panic {
                        stage: "Scene::check_bounds",
                        record,
                    });
                    return;
                }
                Ok(Err(e)) => {
                    stats.build_errors += 1;
                    if let Some(why) = unclear(&e, text) {
                        out.push(Finding::Unclear {
                            stage: "Scene::try_build",
                            why,
                            error: e,
                            context: String::new(),
                        });
                    }
                    return;
                }
                Ok(Ok(())) => {}
            }
            if threads > 1024 {
                out.push(Finding::Other {
                    stage: "Scene::try_build",
                    what: format!(
                        "accepts numerics.threads = {threads}: the build would spawn \
                         min({threads}, 65535) worker threads (and panic at \
                         .expect(\"thread pool\") where the system refuses them)"
                    ),
                });
            }
            stats.threads_lowered += 1;
            scene.numerics.threads = Some(2);
        }
        let clock = Instant::now();
        let built = guarded(|| scene.try_build());
        stats.time_build += clock.elapsed();
        let simulation = match built {
            Err(record) => {
                out.push(Finding::Panic {
                    stage: "Scene::try_build",
                    record,
                });
                return;
            }
            Ok(Err(e)) => {
                stats.build_errors += 1;
                if let Some(why) = unclear(&e, text) {
                    out.push(Finding::Unclear {
                        stage: "Scene::try_build",
                        why,
                        error: e,
                        context: String::new(),
                    });
                }
                return;
            }
            Ok(Ok(s)) => s,
        };
        stats.built += 1;
        let take_step = match step {
            StepMode::Never => false,
            StepMode::Always => points <= self.step_points,
            StepMode::Sometimes => {
                points <= self.step_points
                    && index.is_multiple_of(STEP_EVERY)
                    && stats.stepped < self.max_steps
            }
        };
        let mut simulation = simulation;
        if take_step {
            if scene.numerics().ppe_max_iterations > MAX_PPE_ITERATIONS {
                stats.ppe_lowered += 1;
                // The scene's settings are copied into the run; rebuild with
                // the cap lowered.
                scene.numerics.ppe_max_iterations = Some(MAX_PPE_ITERATIONS);
                drop(guarded(move || drop(simulation)));
                simulation = match guarded(|| scene.build()) {
                    Ok(s) => s,
                    Err(record) => {
                        out.push(Finding::Panic {
                            stage: "Scene::build",
                            record,
                        });
                        return;
                    }
                };
            }
            stats.stepped += 1;
            let dt = scene.experiment.output_step;
            let clock = Instant::now();
            let stepped = guarded(|| {
                let report = simulation.step(dt);
                let observables = mpldd::observables::Observables::measure(&simulation);
                (report, observables)
            });
            stats.time_step += clock.elapsed();
            match stepped {
                Err(record) => {
                    out.push(Finding::Panic {
                        stage: "Simulation::step / Observables::measure",
                        record,
                    });
                    // A run that panicked half-way may be inconsistent; drop
                    // it all the same (its drop must not panic either).
                }
                Ok((Err(_), _)) => stats.step_errors += 1,
                Ok((Ok(_), _)) => {}
            }
        }
        if let Err(record) = guarded(move || drop(simulation)) {
            out.push(Finding::Panic {
                stage: "drop(Simulation)",
                record,
            });
        }
    }
}

/// Points of the domain's lattice.
fn lattice_points(scene: &Scene) -> f64 {
    let spacing = scene.numerics().particle_spacing;
    let d = &scene.domain;
    (0..d.min.len())
        .map(|a| ((d.max[a] - d.min[a]) / spacing).max(1.0))
        .product()
}

/// Points the scene's seeding would make, about: the domain's lattice, plus
/// the rings of every circle with conforming seeding (those can reach past a
/// periodic domain).
fn estimated_points(scene: &Scene) -> f64 {
    let numerics = scene.numerics();
    let spacing = numerics.particle_spacing;
    let mut points = lattice_points(scene);
    if numerics.seeding == mpldd::physics::settings::Seeding::Conforming {
        for c in scene.regions.iter().filter_map(|r| r.circle.as_ref()) {
            let stretch = 1.0 + c.mode.map_or(0.0, |m| m[1].abs());
            let reach = (c.radius * stretch).abs() / spacing + 4.0;
            points += std::f64::consts::PI * reach * reach + reach;
        }
    }
    if points.is_nan() {
        f64::INFINITY
    } else {
        points
    }
}

// ---------------------------------------------------------------------------
// Mutations.

/// Tokens a value is replaced by in the text.
const TOKENS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "3",
    "0.0",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "-1e-300",
    "5e-324",
    "-5e-324",
    "1.7976931348623157e308",
    "nan",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "18446744073709551616",
    "123456789012345678901234567890",
    "256",
    "-256",
    "255",
    "65535",
    "1.5",
    "0.5",
    "2.5",
    "1e-12",
    "1e12",
    "1e9",
    "180.0",
    "180.0000001",
    "-180",
    "360",
    "1e-9",
    "0x7f",
    "0o17",
    "0b101",
    "1_000",
    "1__0",
    "01",
    "1.",
    ".5",
    "1e",
    "1e400",
    "\"text\"",
    "\"\"",
    "\" \"",
    "'literal'",
    "\"\"\"multi\nline\"\"\"",
    "\"\\u0000\"",
    "\"\\uD800\"",
    "\"\\q\"",
    "\"lattice\"",
    "\"conforming\"",
    "\"implicit\"",
    "\"free_slip\"",
    "\"kd_tree\"",
    "\"brute_force\"",
    "\"csf\"",
    "\"printed\"",
    "\"harmonic\"",
    "\"corrected\"",
    "\"full\"",
    "\"young_laplace\"",
    "true",
    "false",
    "True",
    "[]",
    "[[]]",
    "[1.0]",
    "[1]",
    "[1.0, 2.0, 3.0]",
    "[0.0, 0.0]",
    "[1, 1]",
    "[true, true]",
    "[true, false]",
    "[[0.0, 0.0]]",
    "[[0.0, 0.0], [0.0, 0.0]]",
    "[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]",
    "[\"x\"]",
    "[\"kinetic_energy\", \"kinetic_energy\"]",
    "[nan, nan]",
    "[inf, 0.0]",
    "[1e300, 1e300]",
    "[-1e300, 1e300]",
    "[5e-324, 5e-324]",
    "[2.0, 0.4]",
    "[4.0, 0.49]",
    "[1e300, 0.1]",
    "{}",
    "{ a = 1 }",
    "{ min = [0.0, 0.0], max = [1.0, 1.0] }",
    "{ center = [0.5, 0.5], radius = 1e300 }",
    "{ center = [0.5, 0.5], radius = 5e-324 }",
    "{ points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]] }",
    "{ points = [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]] }",
    "1979-05-27T07:32:00Z",
    "07:32:00",
    "1979-05-27",
    "=",
    "[",
    "]",
    "{",
    "\"unterminated",
    "[1.0,",
    "",
    " ",
];

/// Edge values of the structure-aware mutations.
fn edge_value(rng: &mut StdRng, old: Option<&Value>) -> Value {
    let old_f = old.and_then(|v| match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    });
    match rng.gen_range(0..40) {
        0 => Value::Float(0.0),
        1 => Value::Float(-0.0),
        2 => Value::Float(-1.0),
        3 => Value::Float(1e300),
        4 => Value::Float(-1e300),
        5 => Value::Float(1e-300),
        6 => Value::Float(5e-324),
        7 => Value::Float(f64::NAN),
        8 => Value::Float(f64::INFINITY),
        9 => Value::Float(f64::NEG_INFINITY),
        10 => Value::Integer(0),
        11 => Value::Integer(-1),
        12 => Value::Integer(i64::MAX),
        13 => Value::Integer(i64::MIN),
        14 => Value::Integer(*[2, 3, 255, 256, 65536].choose(rng).unwrap()),
        15 => Value::Float(
            *[0.5, 1.5, 2.5, 1e-12, 1e12, 180.0, 1e-9, 6.0]
                .choose(rng)
                .unwrap(),
        ),
        16 => Value::String(
            [
                "x",
                "",
                " ",
                "lattice",
                "implicit",
                "free_slip",
                "kd_tree",
                "csf",
                "full",
                "\u{0}",
            ]
            .choose(rng)
            .unwrap()
            .to_string(),
        ),
        17 => Value::Boolean(rng.gen()),
        18 => Value::Array(Vec::new()),
        19 => Value::Array(
            (0..*[1usize, 3, 4].choose(rng).unwrap())
                .map(|_| Value::Float(rng.gen_range(-1.0..2.0)))
                .collect(),
        ),
        20 => {
            let mut t = toml::map::Map::new();
            t.insert("x".into(), Value::Integer(1));
            Value::Table(t)
        }
        21 => Value::Table(toml::map::Map::new()),
        22 => Value::Array(vec![Value::Array(vec![
            Value::Float(0.0),
            Value::Float(0.0),
        ])]),
        // Near the old value: scaled, negated, nudged.
        23..=31 => match old_f {
            Some(f) => {
                let factor = *[0.0, -1.0, 0.5, 0.9, 1.1, 2.0, 10.0, 1e-3, 1e3, 1e-6, 1e6]
                    .choose(rng)
                    .unwrap();
                let v = f * factor;
                match old {
                    Some(Value::Integer(_)) if v.abs() < 9e18 && rng.gen_bool(0.7) => {
                        Value::Integer(v.round() as i64)
                    }
                    _ => Value::Float(v),
                }
            }
            None => Value::Float(rng.gen_range(-2.0..2.0)),
        },
        32..=35 => match old_f {
            Some(f) => Value::Float(f + rng.gen_range(-1.0..1.0) * f.abs().max(0.05)),
            None => Value::Float(rng.gen_range(0.0..1.0)),
        },
        // Same type, other type: an integer as a float or a float as an integer.
        36 => match old {
            Some(Value::Integer(i)) => Value::Float(*i as f64),
            Some(Value::Float(f)) if f.is_finite() && f.abs() < 9e18 => Value::Integer(*f as i64),
            Some(Value::Boolean(b)) => Value::Integer(*b as i64),
            _ => Value::Integer(1),
        },
        37 => match old {
            Some(Value::Boolean(b)) => Value::Boolean(!b),
            _ => Value::Boolean(true),
        },
        38 => Value::Float(rng.gen_range(-1e3..1e3)),
        _ => Value::Float(f64::from_bits(rng.gen::<u64>())),
    }
}

#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

/// Paths of every node below `v` (tables, arrays and scalars) and of the
/// scalar leaves among them.
fn walk(v: &Value, path: &mut Vec<Seg>, nodes: &mut Vec<Vec<Seg>>, leaves: &mut Vec<Vec<Seg>>) {
    match v {
        Value::Table(t) => {
            for (k, child) in t {
                path.push(Seg::Key(k.clone()));
                nodes.push(path.clone());
                walk(child, path, nodes, leaves);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                path.push(Seg::Index(i));
                nodes.push(path.clone());
                walk(child, path, nodes, leaves);
                path.pop();
            }
            if a.is_empty() {
                leaves.push(path.clone());
            }
        }
        _ => leaves.push(path.clone()),
    }
}

fn get_mut<'a>(mut v: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    for seg in path {
        v = match (seg, v) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

fn remove(root: &mut Value, path: &[Seg]) -> Option<Value> {
    let (last, parent) = path.split_last()?;
    match (last, get_mut(root, parent)?) {
        (Seg::Key(k), Value::Table(t)) => t.remove(k),
        (Seg::Index(i), Value::Array(a)) if *i < a.len() => Some(a.remove(*i)),
        _ => None,
    }
}

/// Sets `root.a.b.c` (dotted; tables made where missing).
fn set_dotted(root: &mut Value, dotted: &str, value: Value) {
    let mut v = root;
    let keys: Vec<&str> = dotted.split('.').collect();
    for (n, key) in keys.iter().enumerate() {
        let Value::Table(t) = v else { return };
        if n + 1 == keys.len() {
            t.insert(key.to_string(), value);
            return;
        }
        v = t
            .entry(key.to_string())
            .or_insert_with(|| Value::Table(toml::map::Map::new()));
    }
}

fn float_array(values: &[f64]) -> Value {
    Value::Array(values.iter().map(|&f| Value::Float(f)).collect())
}

fn domain_box(root: &Value) -> ([f64; 2], [f64; 2]) {
    let get = |key: &str, default: [f64; 2]| {
        root.get("domain")
            .and_then(|d| d.get(key))
            .and_then(|a| a.as_array())
            .filter(|a| a.len() == 2)
            .map(|a| {
                let f = |v: &Value| v.as_float().or(v.as_integer().map(|i| i as f64));
                [
                    f(&a[0]).unwrap_or(default[0]),
                    f(&a[1]).unwrap_or(default[1]),
                ]
            })
            .unwrap_or(default)
    };
    (get("min", [0.0, 0.0]), get("max", [1.0, 1.0]))
}

/// A random point of the domain, sometimes a little outside it.
fn point_in(rng: &mut StdRng, lo: [f64; 2], hi: [f64; 2]) -> [f64; 2] {
    let t = |rng: &mut StdRng| {
        if rng.gen_bool(0.1) {
            rng.gen_range(-0.2..1.2)
        } else {
            rng.gen_range(0.0..1.0)
        }
    };
    [
        lo[0] + t(rng) * (hi[0] - lo[0]),
        lo[1] + t(rng) * (hi[1] - lo[1]),
    ]
}

/// Inserts a key the schema knows, with a plausible or an edge value.
fn insert_known(rng: &mut StdRng, root: &mut Value) {
    let choose_str = |rng: &mut StdRng, options: &[&str]| {
        if rng.gen_bool(0.85) {
            Value::String(options.choose(rng).unwrap().to_string())
        } else {
            edge_value(rng, None)
        }
    };
    let num = |rng: &mut StdRng, plausible: &[f64]| {
        if rng.gen_bool(0.7) {
            Value::Float(*plausible.choose(rng).unwrap())
        } else {
            edge_value(rng, None)
        }
    };
    let int = |rng: &mut StdRng, plausible: &[i64]| {
        if rng.gen_bool(0.7) {
            Value::Integer(*plausible.choose(rng).unwrap())
        } else {
            edge_value(rng, None)
        }
    };
    let regions = root
        .get("regions")
        .and_then(|r| r.as_array())
        .map_or(0, |r| r.len());
    let walls = root
        .get("walls")
        .and_then(|r| r.as_array())
        .map_or(0, |r| r.len());
    match rng.gen_range(0..34) {
        0 => {
            let v = if rng.gen_bool(0.8) {
                Value::Array(vec![Value::Boolean(rng.gen()), Value::Boolean(rng.gen())])
            } else {
                edge_value(rng, None)
            };
            set_dotted(root, "domain.periodic", v)
        }
        1 => set_dotted(
            root,
            "numerics.seeding",
            choose_str(rng, &["lattice", "conforming"]),
        ),
        2 => set_dotted(root, "numerics.threads", int(rng, &[0, 1, 2, 3])),
        3 => set_dotted(
            root,
            "numerics.neighbour_search",
            choose_str(rng, &["cell_list", "kd_tree", "brute_force"]),
        ),
        4 => set_dotted(
            root,
            "numerics.laplacian",
            choose_str(rng, &["ldd", "corrected"]),
        ),
        5 => set_dotted(
            root,
            "numerics.pressure_mean",
            choose_str(rng, &["sharp", "harmonic", "arithmetic"]),
        ),
        6 => set_dotted(
            root,
            "numerics.viscosity_mean",
            choose_str(rng, &["sharp", "harmonic", "arithmetic"]),
        ),
        7 => set_dotted(
            root,
            "numerics.viscosity",
            choose_str(rng, &["explicit", "implicit"]),
        ),
        8 => set_dotted(
            root,
            "numerics.viscous_stress",
            choose_str(rng, &["laplacian", "full"]),
        ),
        9 => set_dotted(
            root,
            "numerics.support_factor",
            num(rng, &[1.5, 2.0, 3.0, 6.0, 1.4999, 6.0001]),
        ),
        10 => set_dotted(
            root,
            "numerics.ppe_tolerance",
            num(rng, &[1e-3, 1e-12, 0.999, 5e-324]),
        ),
        11 => set_dotted(
            root,
            "numerics.ppe_max_iterations",
            int(rng, &[1, 2, 10, 100000, i64::MAX]),
        ),
        12 => set_dotted(root, "numerics.cfl", num(rng, &[1.0, 1e-6, 0.5])),
        13 => set_dotted(
            root,
            "numerics.viscous_number",
            num(rng, &[1e-6, 1.0, 100.0]),
        ),
        14 => set_dotted(
            root,
            "numerics.max_time_step",
            num(rng, &[1e-9, 1.0, f64::INFINITY]),
        ),
        15 => set_dotted(root, "numerics.shifting", num(rng, &[0.0, 1.0, 0.5])),
        16 => set_dotted(
            root,
            "numerics.volume_correction",
            num(rng, &[0.0, 1.0, 0.5]),
        ),
        17 => set_dotted(
            root,
            "numerics.particle_spacing",
            num(rng, &[0.01, 0.02, 0.05, 0.1, 0.25, 0.4, 0.5, 1e-3]),
        ),
        18 => set_dotted(root, "effects.surface_tension", Value::Boolean(rng.gen())),
        19 => set_dotted(root, "effects.contact_angle", Value::Boolean(rng.gen())),
        20 => set_dotted(
            root,
            "surface_tension.sigma",
            num(rng, &[0.0, 0.07, 24.5, 1e6]),
        ),
        21 => set_dotted(
            root,
            "surface_tension.model",
            choose_str(rng, &["jump", "csf"]),
        ),
        22 => set_dotted(
            root,
            "surface_tension.initial_guess",
            choose_str(rng, &["none", "young_laplace", "printed"]),
        ),
        23 => {
            let key = *["advancing", "receding"].choose(rng).unwrap();
            set_dotted(
                root,
                &format!("contact_angle.{key}"),
                num(rng, &[0.0, 30.0, 90.0, 180.0, 179.999]),
            )
        }
        24 => set_dotted(
            root,
            "contact_angle.model",
            choose_str(rng, &["adhesion", "printed"]),
        ),
        25 => set_dotted(
            root,
            "contact_angle.velocity_scale",
            num(rng, &[1e-9, 1.0, 1e9]),
        ),
        26 => set_dotted(
            root,
            "output.observables",
            Value::Array(
                (0..rng.gen_range(0..4))
                    .map(|_| {
                        Value::String(
                            [
                                "kinetic_energy",
                                "fluid2.area",
                                "fluid2.contact_angle_left",
                                "solver.dt",
                                "max_speed",
                                "nope",
                                "",
                            ]
                            .choose(rng)
                            .unwrap()
                            .to_string(),
                        )
                    })
                    .collect(),
            ),
        ),
        27 => set_dotted(root, "output.vtk_interval", num(rng, &[0.0, 0.1, -0.1])),
        28 => {
            let key = *["gravity", "body_acceleration"].choose(rng).unwrap();
            let v = if rng.gen_bool(0.7) {
                float_array(&[rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0)])
            } else {
                edge_value(rng, None)
            };
            set_dotted(root, key, v)
        }
        29 if rng.gen_bool(0.2) => {
            let key = *["max_points", "max_internal_steps"].choose(rng).unwrap();
            set_dotted(
                root,
                &format!("numerics.{key}"),
                int(rng, &[0, 1, 100, 1000000]),
            )
        }
        29 => {
            let key = *["stop_time", "output_step"].choose(rng).unwrap();
            set_dotted(
                root,
                &format!("experiment.{key}"),
                num(rng, &[1e-9, 0.01, 1.0, 1e9]),
            )
        }
        30 if regions > 0 => {
            let k = rng.gen_range(0..regions);
            let mode = if rng.gen_bool(0.7) {
                let plausible = rng.gen_bool(0.6);
                let n = if plausible {
                    *[2.0, 3.0, 4.0, 8.0].choose(rng).unwrap()
                } else {
                    *[1.0, 2.5, 0.0, -2.0, 1e15, 1e300, -1e300, 5e-324, f64::NAN]
                        .choose(rng)
                        .unwrap()
                };
                let amplitude = if plausible || rng.gen_bool(0.5) {
                    *[0.0, 0.1, 0.49, -0.49, 0.4999999].choose(rng).unwrap()
                } else {
                    *[0.5, -0.5, 1e300, -1e300, 5e-324, f64::INFINITY]
                        .choose(rng)
                        .unwrap()
                };
                float_array(&[n, amplitude])
            } else {
                edge_value(rng, None)
            };
            if let Some(Value::Table(r)) = root.get_mut("regions").and_then(|r| r.get_mut(k)) {
                if let Some(Value::Table(c)) = r.get_mut("circle") {
                    c.insert("mode".into(), mode);
                } else {
                    r.insert("circle".into(), edge_value(rng, None));
                }
            }
        }
        31 if walls > 0 => {
            let k = rng.gen_range(0..walls);
            let (key, value) = match rng.gen_range(0..3) {
                0 => ("closed", Value::Boolean(rng.gen())),
                1 => ("condition", choose_str(rng, &["no_slip", "free_slip"])),
                _ => (
                    "velocity",
                    float_array(&[rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)]),
                ),
            };
            if let Some(Value::Table(w)) = root.get_mut("walls").and_then(|r| r.get_mut(k)) {
                w.insert(key.into(), value);
            }
        }
        32 => add_region(rng, root),
        _ => add_wall(rng, root),
    }
}

/// Appends a random region: rectangle, circle or polygon inside (or near)
/// the domain.
fn add_region(rng: &mut StdRng, root: &mut Value) {
    let (lo, hi) = domain_box(root);
    let mut region = toml::map::Map::new();
    region.insert(
        "fluid".into(),
        Value::Integer(*[1, 2, 2, 0, 3].choose(rng).unwrap()),
    );
    let mut shape = toml::map::Map::new();
    let kind = match rng.gen_range(0..3) {
        0 => {
            let a = point_in(rng, lo, hi);
            let b = point_in(rng, lo, hi);
            shape.insert("min".into(), float_array(&[a[0].min(b[0]), a[1].min(b[1])]));
            shape.insert("max".into(), float_array(&[a[0].max(b[0]), a[1].max(b[1])]));
            "rectangle"
        }
        1 => {
            let c = point_in(rng, lo, hi);
            let extent = (hi[0] - lo[0]).min(hi[1] - lo[1]).abs();
            shape.insert("center".into(), float_array(&c));
            let radius = if rng.gen_bool(0.8) {
                Value::Float(rng.gen_range(0.0..0.5) * extent)
            } else {
                edge_value(rng, None)
            };
            shape.insert("radius".into(), radius);
            if rng.gen_bool(0.3) {
                shape.insert(
                    "mode".into(),
                    float_array(&[rng.gen_range(2..9) as f64, rng.gen_range(-0.5..0.5)]),
                );
            }
            "circle"
        }
        _ => {
            let n = rng.gen_range(0..8);
            let mut points: Vec<Value> = (0..n)
                .map(|_| float_array(&point_in(rng, lo, hi)))
                .collect();
            if n > 0 && rng.gen_bool(0.2) {
                let p = points[0].clone();
                points.push(p);
            }
            shape.insert("points".into(), Value::Array(points));
            "polygon"
        }
    };
    region.insert(kind.into(), Value::Table(shape));
    push_to(root, "regions", Value::Table(region));
}

/// Appends a random wall polyline (possibly degenerate).
fn add_wall(rng: &mut StdRng, root: &mut Value) {
    let (lo, hi) = domain_box(root);
    let mut wall = toml::map::Map::new();
    let n = rng.gen_range(0..6);
    let mut points: Vec<Value> = Vec::new();
    for _ in 0..n {
        let p = if !points.is_empty() && rng.gen_bool(0.15) {
            points[0].clone()
        } else {
            float_array(&point_in(rng, lo, hi))
        };
        points.push(p);
    }
    wall.insert("points".into(), Value::Array(points));
    if rng.gen_bool(0.5) {
        wall.insert("closed".into(), Value::Boolean(rng.gen()));
    }
    if rng.gen_bool(0.3) {
        wall.insert(
            "condition".into(),
            Value::String(["no_slip", "free_slip"].choose(rng).unwrap().to_string()),
        );
    }
    if rng.gen_bool(0.3) {
        wall.insert(
            "velocity".into(),
            float_array(&[rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)]),
        );
    }
    push_to(root, "walls", Value::Table(wall));
}

fn push_to(root: &mut Value, key: &str, item: Value) {
    if let Value::Table(t) = root {
        match t
            .entry(key.to_string())
            .or_insert_with(|| Value::Array(Vec::new()))
        {
            Value::Array(a) => a.push(item),
            other => *other = Value::Array(vec![item]),
        }
    }
}

/// One structure-aware mutation of the parsed scene.
fn mutate_value(rng: &mut StdRng, root: &mut Value) -> &'static str {
    let mut nodes = Vec::new();
    let mut leaves = Vec::new();
    walk(root, &mut Vec::new(), &mut nodes, &mut leaves);
    if leaves.is_empty() || nodes.is_empty() {
        insert_known(rng, root);
        return "insert known key";
    }
    match rng.gen_range(0..16) {
        0..=4 => {
            let path = leaves.choose(rng).unwrap().clone();
            if let Some(v) = get_mut(root, &path) {
                let new = edge_value(rng, Some(v));
                *v = new;
            }
            "set leaf to edge value"
        }
        5 => {
            let path = nodes.choose(rng).unwrap().clone();
            remove(root, &path);
            "delete node"
        }
        6 => {
            // Duplicate or drop an array element.
            let arrays: Vec<&Vec<Seg>> = nodes
                .iter()
                .filter(|p| matches!(p.last(), Some(Seg::Index(_))))
                .collect();
            if let Some(path) = arrays.choose(rng) {
                let path = (*path).clone();
                let (last, parent) = path.split_last().unwrap();
                if let (Seg::Index(i), Some(Value::Array(a))) = (last, get_mut(root, parent)) {
                    if rng.gen_bool(0.5) {
                        let copy = a[*i].clone();
                        a.insert(*i, copy);
                    } else {
                        a.remove(*i);
                    }
                }
            }
            "duplicate or drop array element"
        }
        7 => {
            // Replace a whole table or array by a scalar or the other way round.
            let path = nodes.choose(rng).unwrap().clone();
            let new = edge_value(rng, None);
            if let Some(v) = get_mut(root, &path) {
                *v = new;
            }
            "replace node"
        }
        8 => {
            let a = leaves.choose(rng).unwrap().clone();
            let b = leaves.choose(rng).unwrap().clone();
            let va = get_mut(root, &a).cloned();
            let vb = get_mut(root, &b).cloned();
            if let (Some(va), Some(vb)) = (va, vb) {
                if let Some(x) = get_mut(root, &a) {
                    *x = vb;
                }
                if let Some(x) = get_mut(root, &b) {
                    *x = va;
                }
            }
            "swap two leaves"
        }
        9 => {
            let path = nodes.choose(rng).unwrap().clone();
            if let Some(v) = get_mut(root, &path) {
                let inner = v.clone();
                *v = Value::Array(vec![inner]);
            }
            "wrap in array"
        }
        10 => {
            // Rename a key.
            let keyed: Vec<&Vec<Seg>> = nodes
                .iter()
                .filter(|p| matches!(p.last(), Some(Seg::Key(_))))
                .collect();
            if let Some(path) = keyed.choose(rng) {
                let path = (*path).clone();
                if let Some(Seg::Key(k)) = path.last() {
                    let new = mangle_key(rng, k);
                    if let Some(v) = remove(root, &path) {
                        let parent = &path[..path.len() - 1];
                        if let Some(Value::Table(t)) = get_mut(root, parent) {
                            t.insert(new, v);
                        }
                    }
                }
            }
            "rename key"
        }
        11..=13 => {
            insert_known(rng, root);
            "insert known key"
        }
        14 => {
            add_region(rng, root);
            "add region"
        }
        _ => {
            add_wall(rng, root);
            "add wall"
        }
    }
}

/// A mutation that keeps the scene plausible (so that the build and the
/// step are reached): a number scaled or nudged, a boolean flipped, a known
/// key set to a plausible value, a region or wall added, the lattice coarsened.
fn mutate_value_gently(rng: &mut StdRng, root: &mut Value) -> &'static str {
    let mut nodes = Vec::new();
    let mut leaves = Vec::new();
    walk(root, &mut Vec::new(), &mut nodes, &mut leaves);
    match rng.gen_range(0..10) {
        0..=2 => {
            let numbers: Vec<&Vec<Seg>> = leaves
                .iter()
                .filter(|p| {
                    matches!(
                        get_mut(&mut root.clone(), p),
                        Some(Value::Float(_)) | Some(Value::Integer(_))
                    )
                })
                .collect();
            if let Some(path) = numbers.choose(rng) {
                let path = (*path).clone();
                if let Some(v) = get_mut(root, &path) {
                    let f = v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap();
                    let new = match rng.gen_range(0..4) {
                        0 => {
                            f * *[0.5, 0.9, 0.99, 1.01, 1.1, 2.0, -1.0, 0.0]
                                .choose(rng)
                                .unwrap()
                        }
                        1 => f + rng.gen_range(-0.1..0.1) * f.abs().max(0.01),
                        2 => f + rng.gen_range(-1.0..1.0) * f.abs().max(0.1),
                        _ => {
                            f + *[1e-12, -1e-12, 1e-9, -1e-9].choose(rng).unwrap()
                                * f.abs().max(1.0)
                        }
                    };
                    *v = match v {
                        Value::Integer(_) => Value::Integer(new.round() as i64),
                        _ => Value::Float(new),
                    };
                }
            }
            "nudge a number"
        }
        3 => {
            let bools: Vec<&Vec<Seg>> = leaves
                .iter()
                .filter(|p| matches!(get_mut(&mut root.clone(), p), Some(Value::Boolean(_))))
                .collect();
            if let Some(path) = bools.choose(rng) {
                let path = (*path).clone();
                if let Some(Value::Boolean(b)) = get_mut(root, &path) {
                    *b = !*b;
                }
                "flip a boolean"
            } else {
                insert_known(rng, root);
                "insert known key"
            }
        }
        4..=6 => {
            insert_known(rng, root);
            "insert known key"
        }
        7 => {
            add_region(rng, root);
            "add region"
        }
        8 => {
            add_wall(rng, root);
            "add wall"
        }
        _ => {
            // A coarser lattice: 8 to 60 spacings across the domain's
            // shorter side (cheaper to build and step).
            let (lo, hi) = domain_box(root);
            let side = (hi[0] - lo[0]).min(hi[1] - lo[1]).abs();
            let spacing = side / rng.gen_range(8..60) as f64;
            set_dotted(root, "numerics.particle_spacing", Value::Float(spacing));
            "coarsen the lattice"
        }
    }
}

/// Keys of the scene schema (for renames into another valid key).
const KNOWN_KEYS: &[&str] = &[
    "name",
    "description",
    "domain",
    "min",
    "max",
    "periodic",
    "walls",
    "points",
    "closed",
    "condition",
    "velocity",
    "fluid1",
    "fluid2",
    "density",
    "viscosity",
    "regions",
    "fluid",
    "rectangle",
    "circle",
    "center",
    "radius",
    "mode",
    "polygon",
    "gravity",
    "body_acceleration",
    "effects",
    "surface_tension",
    "contact_angle",
    "sigma",
    "model",
    "initial_guess",
    "advancing",
    "receding",
    "velocity_scale",
    "numerics",
    "particle_spacing",
    "support_factor",
    "ppe_tolerance",
    "ppe_max_iterations",
    "cfl",
    "viscous_number",
    "max_time_step",
    "laplacian",
    "pressure_mean",
    "viscosity_mean",
    "shifting",
    "volume_correction",
    "threads",
    "neighbour_search",
    "seeding",
    "seeding_jitter",
    "viscous_stress",
    "max_points",
    "max_internal_steps",
    "experiment",
    "stop_time",
    "output_step",
    "output",
    "observables",
    "vtk_dir",
    "vtk_interval",
];

fn mangle_key(rng: &mut StdRng, key: &str) -> String {
    let mut chars: Vec<char> = key.chars().collect();
    match rng.gen_range(0..8) {
        0 => KNOWN_KEYS.choose(rng).unwrap().to_string(),
        1 if !chars.is_empty() => {
            let i = rng.gen_range(0..chars.len());
            chars.remove(i);
            chars.into_iter().collect()
        }
        2 => {
            let i = rng.gen_range(0..=chars.len());
            chars.insert(i, rng.gen_range(b'a'..=b'z') as char);
            chars.into_iter().collect()
        }
        3 => key.to_uppercase(),
        4 => format!("{key}_"),
        5 => format!("{key}.x"),
        6 => String::new(),
        _ => format!("\"{key} \""),
    }
}

fn lines_of(text: &str) -> Vec<String> {
    text.split('\n').map(String::from).collect()
}

fn is_header(line: &str) -> bool {
    line.trim_start().starts_with('[')
}

fn key_line(line: &str) -> Option<(usize, usize)> {
    // (end of the key, position of '=') of a `key = value` line.
    let t = line.trim_start();
    if t.starts_with('#') || t.starts_with('[') {
        return None;
    }
    let eq = line.find('=')?;
    Some((line[..eq].trim_end().len(), eq))
}

/// Byte spans of the number-like tokens of `text`.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'+' | b'.') && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let start = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || matches!(b[i], b'.' | b'_' | b'e' | b'E')
                    || (matches!(b[i], b'-' | b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// Characters inserted by the text mutations.
const SPICE: &[&str] = &[
    "\"", "'", "[", "]", "{", "}", "=", "\n", "\r", "\r\n", "\t", "#", "\\", "\u{0}", ".", ",",
    "é", "€", "😀", "\u{FEFF}", "\u{202E}", "\u{7f}", " ", "\"\"\"", "[[", "]]", "\\u",
];

fn char_boundary(text: &str, rng: &mut StdRng) -> usize {
    if text.is_empty() {
        return 0;
    }
    let mut i = rng.gen_range(0..=text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// One line- or token-level mutation of the text.
fn mutate_text(rng: &mut StdRng, text: &mut String, other: &str) -> &'static str {
    let mut lines = lines_of(text);
    let n = lines.len();
    let pick = |rng: &mut StdRng| rng.gen_range(0..n.max(1));
    let name = match rng.gen_range(0..20) {
        0 if n > 0 => {
            lines.remove(pick(rng));
            "delete line"
        }
        1 if n > 0 => {
            let line = lines[pick(rng)].clone();
            lines.insert(rng.gen_range(0..=n), line);
            "duplicate line"
        }
        2 if n > 1 => {
            let (a, b) = (pick(rng), pick(rng));
            lines.swap(a, b);
            "swap lines"
        }
        3 | 4 => {
            let candidates: Vec<usize> =
                (0..n).filter(|&i| key_line(&lines[i]).is_some()).collect();
            if let Some(&i) = candidates.choose(rng) {
                let (_, eq) = key_line(&lines[i]).unwrap();
                let token = TOKENS.choose(rng).unwrap();
                lines[i] = format!("{}= {token}", &lines[i][..eq]);
            }
            "replace value"
        }
        5 | 6 => {
            let joined = lines.join("\n");
            let spans = number_spans(&joined);
            if let Some(&(a, b)) = spans.choose(rng) {
                let token = TOKENS.choose(rng).unwrap();
                *text = format!("{}{token}{}", &joined[..a], &joined[b..]);
                return "replace number";
            }
            "replace number (none)"
        }
        7 => {
            let candidates: Vec<usize> =
                (0..n).filter(|&i| key_line(&lines[i]).is_some()).collect();
            if let Some(&i) = candidates.choose(rng) {
                let (end, _) = key_line(&lines[i]).unwrap();
                let line = &lines[i];
                let indent = (line.len() - line.trim_start().len()).min(end);
                let key = line[indent..end].to_string();
                let new = mangle_key(rng, &key);
                lines[i] = format!("{}{new}{}", &line[..indent], &line[end..]);
            }
            "rename key"
        }
        8 => {
            let headers: Vec<usize> = (0..n).filter(|&i| is_header(&lines[i])).collect();
            if let Some(&i) = headers.choose(rng) {
                lines.remove(i);
            }
            "drop header"
        }
        9 => {
            let headers: Vec<usize> = (0..n).filter(|&i| is_header(&lines[i])).collect();
            if let Some(&i) = headers.choose(rng) {
                let line = lines[i].clone();
                let at = if rng.gen_bool(0.5) {
                    i
                } else {
                    rng.gen_range(0..=n)
                };
                lines.insert(at, line);
            }
            "duplicate header"
        }
        10 => {
            let headers: Vec<usize> = (0..n).filter(|&i| is_header(&lines[i])).collect();
            if let Some(&i) = headers.choose(rng) {
                let t = lines[i].trim().to_string();
                lines[i] = if t.starts_with("[[") {
                    t.replacen("[[", "[", 1).replacen("]]", "]", 1)
                } else {
                    format!("[{t}]")
                };
            }
            "toggle array-of-tables header"
        }
        11 => {
            let headers: Vec<usize> = (0..n).filter(|&i| is_header(&lines[i])).collect();
            if let Some(&i) = headers.choose(rng) {
                let t = lines[i]
                    .trim()
                    .trim_matches(|c| c == '[' || c == ']')
                    .to_string();
                let new = mangle_key(rng, &t);
                lines[i] = if lines[i].contains("[[") {
                    format!("[[{new}]]")
                } else {
                    format!("[{new}]")
                };
            }
            "rename header"
        }
        12 => {
            let at = rng.gen_range(0..=n);
            let line = format!(
                "{} = {}",
                KNOWN_KEYS.choose(rng).unwrap(),
                TOKENS.choose(rng).unwrap()
            );
            lines.insert(at, line);
            "insert key line"
        }
        13 => {
            let others = lines_of(other);
            if let Some(line) = others.choose(rng) {
                lines.insert(rng.gen_range(0..=n), line.clone());
            }
            "splice line of another case"
        }
        14 => {
            let joined = lines.join("\n");
            let at = char_boundary(&joined, rng);
            let spice: String = (0..rng.gen_range(1..6))
                .map(|_| *SPICE.choose(rng).unwrap())
                .collect();
            *text = format!("{}{spice}{}", &joined[..at], &joined[at..]);
            return "insert characters";
        }
        15 => {
            let joined = lines.join("\n");
            let at = char_boundary(&joined, rng);
            *text = joined[..at].to_string();
            return "truncate at a character";
        }
        16 if n > 0 => {
            let i = pick(rng);
            lines[i] = format!("# {}", lines[i]);
            "comment out line"
        }
        17 => {
            let joined = lines.join("\n");
            let a = char_boundary(&joined, rng);
            let b = char_boundary(&joined, rng);
            let (a, b) = (a.min(b), a.max(b));
            let b = joined[a..]
                .char_indices()
                .map(|(k, _)| a + k)
                .find(|&k| k >= b.min(a + 40))
                .unwrap_or(joined.len());
            *text = format!("{}{}", &joined[..a], &joined[b..]);
            return "delete characters";
        }
        18 => {
            let joined = lines.join("\n");
            *text = match rng.gen_range(0..4) {
                0 => joined.replace('\n', "\r\n"),
                1 => format!("\u{FEFF}{joined}"),
                2 => joined.replace(" = ", "="),
                _ => joined.replace('\n', "\r"),
            };
            return "line endings / BOM / spacing";
        }
        _ => {
            // A long value.
            let long = "x".repeat(rng.gen_range(100..6000));
            let candidates: Vec<usize> =
                (0..n).filter(|&i| key_line(&lines[i]).is_some()).collect();
            if let Some(&i) = candidates.choose(rng) {
                let (_, eq) = key_line(&lines[i]).unwrap();
                lines[i] = match rng.gen_range(0..3) {
                    0 => format!("{}= \"{long}\"", &lines[i][..eq]),
                    1 => format!("{}= {}", &lines[i][..eq], "9".repeat(long.len().min(400))),
                    _ => format!(
                        "{}= 0.{}1",
                        &lines[i][..eq],
                        "0".repeat(long.len().min(400))
                    ),
                };
            }
            "long value"
        }
    };
    *text = lines.join("\n");
    name
}

/// One byte-level mutation (the result may not be UTF-8).
fn mutate_bytes(rng: &mut StdRng, bytes: &mut Vec<u8>) -> &'static str {
    match rng.gen_range(0..5) {
        0 if !bytes.is_empty() => {
            for _ in 0..rng.gen_range(1..9) {
                let i = rng.gen_range(0..bytes.len());
                bytes[i] ^= 1 << rng.gen_range(0..8);
            }
            "flip bits"
        }
        1 => {
            let at = rng.gen_range(0..=bytes.len());
            let count = rng.gen_range(1..17);
            let insert: Vec<u8> = (0..count).map(|_| rng.gen()).collect();
            bytes.splice(at..at, insert);
            "insert random bytes"
        }
        2 => {
            let at = rng.gen_range(0..=bytes.len());
            bytes.truncate(at);
            "truncate at a byte"
        }
        3 if !bytes.is_empty() => {
            for _ in 0..rng.gen_range(1..5) {
                let i = rng.gen_range(0..bytes.len());
                bytes[i] = *[0u8, 0xff, 0x80, 0xc3, 0xe2, 0xf0, b'"', b'[', b'\n', b'=']
                    .choose(rng)
                    .unwrap();
            }
            "overwrite bytes"
        }
        _ => {
            // Cut a multi-byte character in half, where there is one.
            let positions: Vec<usize> = (0..bytes.len()).filter(|&i| bytes[i] >= 0xc0).collect();
            if let Some(&i) = positions.choose(rng) {
                bytes.truncate(i + 1);
                "truncate inside a character"
            } else {
                let at = rng.gen_range(0..=bytes.len());
                bytes.insert(at, 0xc3);
                "insert a lone lead byte"
            }
        }
    }
}

/// Inputs made from nothing.
fn random_input(rng: &mut StdRng) -> (Vec<u8>, &'static str) {
    match rng.gen_range(0..9) {
        0 => (Vec::new(), "empty"),
        1 => (
            (0..rng.gen_range(1..50))
                .map(|_| *b" \t\n\r".choose(rng).unwrap())
                .collect(),
            "whitespace",
        ),
        2 => {
            let n = rng.gen_range(1..3000);
            ((0..n).map(|_| rng.gen()).collect(), "random binary")
        }
        3 => {
            let n = rng.gen_range(1..2000);
            (
                (0..n).map(|_| rng.gen_range(0x20u8..0x7f)).collect(),
                "random printable ASCII",
            )
        }
        4 => {
            let mut s = String::new();
            for _ in 0..rng.gen_range(1..60) {
                match rng.gen_range(0..6) {
                    0 => s.push_str(KNOWN_KEYS.choose(rng).unwrap()),
                    1 => s.push_str(" = "),
                    2 => s.push_str(TOKENS.choose(rng).unwrap()),
                    3 => s.push('\n'),
                    4 => {
                        let _ = write!(s, "\n[{}]\n", KNOWN_KEYS.choose(rng).unwrap());
                    }
                    _ => s.push_str(SPICE.choose(rng).unwrap()),
                }
            }
            (s.into_bytes(), "random TOML-ish tokens")
        }
        5 => {
            let depth = rng.gen_range(50..5000);
            let open = *["[", "{ a = ", "[[", "a = ["].choose(rng).unwrap();
            (
                format!("x = {}", open.repeat(depth)).into_bytes(),
                "deep nesting",
            )
        }
        6 => (
            [
                "\u{FEFF}",
                "\0",
                "#",
                "[",
                "[[",
                "name =",
                "=",
                "\"",
                "[]",
                "[[regions]]",
                "name = \"x\"",
            ]
            .choose(rng)
            .unwrap()
            .as_bytes()
            .to_vec(),
            "tiny",
        ),
        7 => (
            format!("name = \"{}\"", "y".repeat(rng.gen_range(1000..200_000))).into_bytes(),
            "long line",
        ),
        _ => (
            b"\xff\xfe\x00n\x00a\x00m\x00e\x00 \x00=\x00 \x00\"\x00x\x00\"\x00".to_vec(),
            "UTF-16 text",
        ),
    }
}

/// Mutant `index` of `seed`: its bytes and how it was made.
fn make_mutant(
    seed: u64,
    index: usize,
    cases: &[(String, String)],
) -> (Vec<u8>, String, &'static str) {
    let mut rng = StdRng::seed_from_u64(
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (index as u64).wrapping_mul(0xBF58_476D_1CE4_E5B9)
            ^ 0x94D0_49BB_1331_11EB,
    );
    let (base_name, base) = &cases[index % cases.len()];
    let other = &cases[rng.gen_range(0..cases.len())].1;
    let mut ops: Vec<&'static str> = Vec::new();
    let strategy = match rng.gen_range(0..100) {
        0..=29 => "structure",
        30..=49 => "gentle structure",
        50..=71 => "text",
        72..=84 => "structure + text",
        85..=94 => "bytes",
        _ => "from nothing",
    };
    let bytes = match strategy {
        "from nothing" => {
            let (b, what) = random_input(&mut rng);
            ops.push(what);
            b
        }
        _ => {
            let mut text = base.clone();
            if strategy.contains("structure") {
                let mut value: Value = toml::from_str(&text).expect("cases parse");
                for _ in 0..rng.gen_range(1..4) {
                    ops.push(if strategy == "gentle structure" {
                        mutate_value_gently(&mut rng, &mut value)
                    } else {
                        mutate_value(&mut rng, &mut value)
                    });
                }
                match toml::to_string(&value) {
                    Ok(t) => text = t,
                    Err(_) => ops.push("(not serialisable; base kept)"),
                }
            }
            if strategy.ends_with("text") {
                for _ in 0..rng.gen_range(1..4) {
                    ops.push(mutate_text(&mut rng, &mut text, other));
                }
            }
            let mut bytes = text.into_bytes();
            if strategy == "bytes" {
                for _ in 0..rng.gen_range(1..3) {
                    ops.push(mutate_bytes(&mut rng, &mut bytes));
                }
            }
            bytes
        }
    };
    let label = format!(
        "mutant {index} of seed {seed} (MPLDD_FUZZ_SEED={seed} MPLDD_FUZZ_ONLY={index}): {strategy} of cases/{base_name}: {}",
        ops.join(", ")
    );
    (bytes, label, strategy)
}

// ---------------------------------------------------------------------------
// Minimising a reproducer.

/// Drops lines (then characters of lines) of `text` while `keeps` holds:
/// a simple delta-debugging pass within `budget` evaluations.
fn minimise(text: &str, mut keeps: impl FnMut(&str) -> bool, budget: usize) -> String {
    let mut lines = lines_of(text);
    let mut spent = 0;
    let mut chunk = lines.len().div_ceil(2).max(1);
    loop {
        let mut progress = false;
        let mut start = 0;
        while start < lines.len() && spent < budget {
            let end = (start + chunk).min(lines.len());
            let candidate: Vec<String> = lines[..start]
                .iter()
                .chain(&lines[end..])
                .cloned()
                .collect();
            spent += 1;
            if keeps(&candidate.join("\n")) {
                lines = candidate;
                progress = true;
            } else {
                start = end;
            }
        }
        if spent >= budget {
            break;
        }
        if !progress {
            if chunk == 1 {
                break;
            }
            chunk = chunk.div_ceil(2);
        }
    }
    // Trailing parts of long lines (comments, descriptions).
    for i in 0..lines.len() {
        while spent < budget && lines[i].chars().count() > 60 {
            let cut: String = lines[i]
                .chars()
                .take(lines[i].chars().count() / 2)
                .collect();
            let mut candidate = lines.clone();
            candidate[i] = cut;
            spent += 1;
            if keeps(&candidate.join("\n")) {
                lines = candidate;
            } else {
                break;
            }
        }
    }
    lines.join("\n")
}

// ---------------------------------------------------------------------------
// The test.

fn env_parse<T: std::str::FromStr>(name: &str) -> Option<T> {
    let v = std::env::var(name).ok()?;
    Some(
        v.trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v} is not a valid value")),
    )
}

fn read_cases() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut cases: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no scenes in {}", dir.display());
    cases
}

/// Hand-made scenes at the edges of what validation accepts (small, so
/// that each is built and stepped).
fn probes() -> Vec<(&'static str, String)> {
    let scene = |top: &str, domain: &str, region: &str, numerics: &str| {
        format!(
            "name = \"probe\"\n{top}\n[domain]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n{domain}\n\
             [fluid1]\ndensity = 1000.0\nviscosity = 1.0\n[fluid2]\ndensity = 100.0\nviscosity = 0.1\n\
             [[regions]]\nfluid = 1\nrectangle = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}\n\
             [[regions]]\nfluid = 2\n{region}\n[numerics]\nparticle_spacing = 0.05\n{numerics}\n"
        )
    };
    let walls =
        "[[walls]]\npoints = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]\nclosed = true";
    let circle = "circle = { center = [0.5, 0.5], radius = 0.25 }";
    vec![
        (
            "probe: a circle much larger than a periodic domain",
            scene(
                "",
                "periodic = [true, true]",
                "circle = { center = [0.5, 0.5], radius = 1000.0 }",
                "",
            ),
        ),
        (
            "probe: a circle of radius 1e300 in a periodic domain",
            scene(
                "",
                "periodic = [true, true]",
                "circle = { center = [0.5, 0.5], radius = 1e300 }",
                "",
            ),
        ),
        (
            "probe: a closed wall whose last point is its first",
            scene(
                "",
                "[[walls]]\npoints = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]\nclosed = true",
                circle,
                "",
            ),
        ),
        (
            "probe: a self-intersecting polygon",
            scene(
                "",
                walls,
                "polygon = { points = [[0.2, 0.2], [0.8, 0.8], [0.8, 0.2], [0.2, 0.8]] }",
                "",
            ),
        ),
        (
            "probe: a wall far outside the domain, 1e300 long",
            scene("", "[[walls]]\npoints = [[0.0, 0.5], [1e300, 0.5]]", circle, ""),
        ),
        (
            "probe: a wall 1e-11 long",
            scene("", "[[walls]]\npoints = [[0.5, 0.5], [0.5, 0.50000000001]]", circle, ""),
        ),
        (
            "probe: a circle across the edge of a periodic domain",
            scene(
                "",
                "periodic = [true, false]",
                "circle = { center = [0.0, 0.5], radius = 0.3 }",
                "",
            ),
        ),
        (
            "probe: contact angle and surface tension without walls",
            scene(
                "[effects]\ncontact_angle = true\nsurface_tension = true\n\
                 [surface_tension]\nsigma = 1.0\n[contact_angle]\nadvancing = 90.0\nreceding = 90.0",
                "",
                circle,
                "",
            ),
        ),
        (
            "probe: inviscid fluids, implicit viscosity, other schemes",
            scene(
                "",
                walls,
                circle,
                "viscosity = \"implicit\"\nneighbour_search = \"brute_force\"\n\
                 laplacian = \"corrected\"\nviscous_stress = \"full\"\n\
                 pressure_mean = \"arithmetic\"\nviscosity_mean = \"harmonic\"",
            )
            .replace("viscosity = 1.0", "viscosity = 0.0")
            .replace("viscosity = 0.1", "viscosity = 0.0"),
        ),
        (
            "probe: a denormal density and time steps",
            scene("", walls, circle, "max_time_step = 5e-324")
                .replace("density = 100.0", "density = 5e-324"),
        ),
        (
            "probe: extreme but valid numerics",
            scene(
                "gravity = [0.0, -1e300]",
                walls,
                "circle = { center = [0.5, 0.5], radius = 0.25, mode = [2.0, 0.4999999] }",
                "support_factor = 1.5\nshifting = 1.0\nvolume_correction = 1.0\ncfl = 1.0\n\
                 neighbour_search = \"kd_tree\"\nppe_tolerance = 5e-324\nppe_max_iterations = 100000",
            ),
        ),
        (
            "probe: a circle mode of amplitude 1e300",
            scene(
                "",
                walls,
                "circle = { center = [0.5, 0.5], radius = 0.25, mode = [2.0, 1e300] }",
                "",
            ),
        ),
        (
            "probe: an advancing angle of 1e-300 below the receding one",
            scene(
                "[effects]\ncontact_angle = true\nsurface_tension = true\n\
                 [surface_tension]\nsigma = 1.0\n[contact_angle]\nadvancing = 1e-300\nreceding = 60.0",
                walls,
                circle,
                "",
            ),
        ),
        (
            "probe: a huge number of threads",
            scene("", walls, circle, "threads = 1000000000"),
        ),
    ]
}

struct Group {
    finding: Finding,
    count: usize,
    first_label: String,
    first_bytes: Vec<u8>,
    index: usize,
}

#[test]
fn scene_files_give_a_scene_or_a_clear_error_never_a_panic() {
    let seed: u64 = env_parse("MPLDD_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
    let total: usize = env_parse("MPLDD_FUZZ_CASES").unwrap_or(DEFAULT_CASES);
    let only: Option<usize> = env_parse("MPLDD_FUZZ_ONLY");
    let timeout: u64 = env_parse("MPLDD_FUZZ_TIMEOUT").unwrap_or(60);
    let cases = read_cases();
    let checker = Checker::new();
    let mut stats = Stats::default();
    let mut groups: BTreeMap<String, Group> = BTreeMap::new();
    let started = Instant::now();
    install_hook();
    start_watchdog(Duration::from_secs(timeout));

    // Every case as it is: accepted, and built.
    for (name, text) in &cases {
        set_current(format!("cases/{name} unchanged"), text.as_bytes());
        let mut case_stats = Stats::default();
        let step = if std::env::var_os("MPLDD_FUZZ_VERBOSE").is_some() {
            StepMode::Always
        } else {
            StepMode::Never
        };
        let findings = checker.check(text.as_bytes(), 0, step, &mut case_stats);
        if std::env::var_os("MPLDD_FUZZ_VERBOSE").is_some() {
            println!(
                "cases/{name}: about {:.0} points, build {:.2} s, step {:.2} s",
                Scene::from_toml(text).map_or(0.0, |s| estimated_points(&s)),
                case_stats.time_build.as_secs_f64(),
                case_stats.time_step.as_secs_f64()
            );
        }
        match Scene::from_toml(text) {
            Ok(_) => {}
            Err(e) => panic!("cases/{name} is refused: {e}"),
        }
        for f in findings {
            record(
                &mut groups,
                f,
                format!("cases/{name} unchanged"),
                text.as_bytes(),
                0,
            );
        }
    }

    // Files that cannot be read, and invalid UTF-8 through Scene::from_file.
    let mut special: Vec<(String, Vec<u8>)> = vec![
        (
            "invalid UTF-8 (lone 0xff)".into(),
            b"name = \"\xff\"\n".to_vec(),
        ),
        (
            "invalid UTF-8 (overlong, surrogate)".into(),
            b"name = \"\xc0\xaf\xed\xa0\x80\"".to_vec(),
        ),
        (
            "invalid UTF-8 (truncated character)".into(),
            "name = \"é".as_bytes()[..9].to_vec(),
        ),
    ];
    for (name, text) in &cases {
        let mut b = text.clone().into_bytes();
        let mid = b.len() / 2;
        b.insert(mid, 0xfe);
        special.push((format!("cases/{name} with a 0xfe byte"), b));
    }
    for (what, text) in probes() {
        special.push((what.to_string(), text.into_bytes()));
    }
    for (what, bytes) in &special {
        set_current(what.clone(), bytes);
        for f in checker.check(bytes, 1, StepMode::Always, &mut stats) {
            record(&mut groups, f, what.clone(), bytes, 1);
        }
    }
    for missing in [
        checker.temp.with_extension("does-not-exist"),
        std::env::temp_dir(),
    ] {
        let label = format!("Scene::from_file({})", missing.display());
        set_current(label.clone(), b"");
        match guarded(|| Scene::from_file(&missing)) {
            Err(record_) => record(
                &mut groups,
                Finding::Panic {
                    stage: "Scene::from_file",
                    record: record_,
                },
                label,
                b"",
                0,
            ),
            Ok(Ok(_)) => panic!("{label} gave a scene"),
            Ok(Err(e)) => assert!(
                e.message.contains(&missing.display().to_string()),
                "{label}: {e}"
            ),
        }
    }

    // The mutants.
    let indices: Vec<usize> = match only {
        Some(i) => vec![i],
        None => (0..total).collect(),
    };
    let filter = std::env::var("MPLDD_FUZZ_STRATEGY").ok();
    if let Some(path) = std::env::var_os("MPLDD_FUZZ_REPLAY") {
        let bytes = std::fs::read(&path).expect("cannot read MPLDD_FUZZ_REPLAY");
        let label = format!("replay of {}", Path::new(&path).display());
        set_current(label.clone(), &bytes);
        for f in checker.check(&bytes, 0, StepMode::Always, &mut stats) {
            println!("{}", f.describe());
            record(&mut groups, f, label.clone(), &bytes, 0);
        }
    }
    let indices = if std::env::var_os("MPLDD_FUZZ_REPLAY").is_some() {
        Vec::new()
    } else {
        indices
    };
    for &index in &indices {
        let (bytes, label, strategy) = make_mutant(seed, index, &cases);
        if filter
            .as_ref()
            .is_some_and(|f| !strategy.contains(f.as_str()))
        {
            continue;
        }
        *stats.strategies.entry(strategy).or_default() += 1;
        if only.is_some() {
            println!(
                "{label}\n--- mutant ---\n{}\n--- end ---",
                shown(&bytes, 100_000)
            );
        }
        set_current(label.clone(), &bytes);
        let step = if only.is_some() {
            StepMode::Always
        } else {
            StepMode::Sometimes
        };
        for f in checker.check(&bytes, index, step, &mut stats) {
            if only.is_some() {
                println!("{}", f.describe());
            }
            record(&mut groups, f, label.clone(), &bytes, index);
        }
    }
    clear_current();
    let fuzz_time = started.elapsed();
    let _ = std::fs::remove_file(&checker.temp);

    // Minimal reproducers, one per distinct finding.
    let mut report = String::new();
    let _ = writeln!(
        report,
        "scene_fuzz: seed {seed}, {} mutants of {} cases in {:.1} s",
        indices.len(),
        cases.len(),
        fuzz_time.as_secs_f64()
    );
    let _ = writeln!(
        report,
        "  strategies {:?}\n  checked {} inputs ({} not UTF-8, {} through from_file): \
         {} refused, {} accepted; of those {} not built (over {BUILD_POINTS:e} points), \
         {} refused by try_build, {} built ({} with threads lowered), {} stepped \
         ({} solver errors, {} with the PPE cap lowered); {} set_all calls on accepted \
         scenes, {} of them accepted",
        stats.strategies,
        stats.mutants,
        stats.invalid_utf8,
        stats.from_file,
        stats.parse_or_check_errors,
        stats.accepted,
        stats.build_skipped_points,
        stats.build_errors,
        stats.built,
        stats.threads_lowered,
        stats.stepped,
        stats.step_errors,
        stats.ppe_lowered,
        stats.set_calls,
        stats.set_accepted,
    );
    let _ = writeln!(
        report,
        "  time: parse {:.1} s, build {:.1} s, step {:.1} s, from_file {:.1} s",
        stats.time_parse.as_secs_f64(),
        stats.time_build.as_secs_f64(),
        stats.time_step.as_secs_f64(),
        stats.time_file.as_secs_f64()
    );
    let mut fields: Vec<(&String, &usize)> = stats.error_fields.iter().collect();
    fields.sort_by(|a, b| b.1.cmp(a.1));
    let _ = writeln!(
        report,
        "  most refused fields: {}",
        fields
            .iter()
            .take(25)
            .map(|(f, n)| format!("{f} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(report, "  {} distinct findings", groups.len());
    for (k, (signature, g)) in groups.iter().enumerate() {
        let minimal = match std::str::from_utf8(&g.first_bytes) {
            Ok(text) if !text.is_empty() => {
                let step = if g.finding.stage().starts_with("Simulation::step") {
                    StepMode::Always
                } else {
                    StepMode::Never
                };
                set_current(format!("minimising {}", g.first_label), text.as_bytes());
                let m = minimise(
                    text,
                    |candidate| {
                        checker
                            .check(candidate.as_bytes(), g.index, step, &mut Stats::default())
                            .iter()
                            .any(|f| f.signature() == *signature)
                    },
                    MINIMISE_BUDGET,
                );
                clear_current();
                shown(m.as_bytes(), 4000)
            }
            _ => shown(&g.first_bytes, 2000),
        };
        let _ = writeln!(
            report,
            "\n[{}] {} ({} mutants)\n    first: {}\n    {}\n--- minimal reproducer ---\n{}\n--- end ---",
            k + 1,
            signature,
            g.count,
            g.first_label,
            g.finding.describe(),
            minimal
        );
    }
    let _ = writeln!(
        report,
        "\nscene_fuzz: {:.1} s in all",
        started.elapsed().as_secs_f64()
    );
    DONE.store(true, Ordering::Relaxed);
    let _ = panic::take_hook();
    println!("{report}");
    if let Some(path) = std::env::var_os("MPLDD_FUZZ_REPORT") {
        std::fs::write(&path, &report).expect("cannot write the report");
    }
    assert!(
        groups.is_empty(),
        "{} distinct panics or unclear errors (see the report above)",
        groups.len()
    );
}

fn record(
    groups: &mut BTreeMap<String, Group>,
    finding: Finding,
    label: String,
    bytes: &[u8],
    index: usize,
) {
    let signature = finding.signature();
    groups
        .entry(signature)
        .and_modify(|g| {
            g.count += 1;
            // Keep the shortest example: it minimises fastest.
            if bytes.len() < g.first_bytes.len() && std::str::from_utf8(bytes).is_ok() {
                g.finding = finding.clone();
                g.first_bytes = bytes.to_vec();
                g.first_label = label.clone();
                g.index = index;
            }
        })
        .or_insert_with(|| Group {
            finding,
            count: 1,
            first_label: label,
            first_bytes: bytes.to_vec(),
            index,
        });
}
