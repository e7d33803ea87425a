//! Command-line tool: run a scene and write its observables over time.
//!
//! ```text
//! mpldd run <scene.toml> [--until T] [--set name=value]... [--csv out.csv] [--quiet]
//!     (output.vtk_dir / output.vtk_interval: ParaView files as the FMU writes them)
//! mpldd profile <scene.toml> [--steps N] [--set name=value]... [--csv out.csv]
//! mpldd pack <scene.toml> [-o scene.fmu] [--library libmpldd.so]
//! ```
//!
//! `profile` takes five warm-up steps, then `N` steps (20 by default), and
//! prints point-steps per second, peak memory per point and each stage's share
//! (with `--csv`, also as one row of a table, for scripts/perf.py).

use mpldd::observables::Observables;
use mpldd::scene::variables::{scene_variables, Role, Variable};
use mpldd::scene::Scene;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str =
    "usage: mpldd run <scene.toml> [--until T] [--set name=value]... [--csv out.csv] [--quiet]
       mpldd profile <scene.toml> [--steps N] [--set name=value]... [--csv out.csv]
       mpldd pack <scene.toml> [-o scene.fmu] [--library libmpldd.so]";

struct RunArgs {
    profile: bool,
    steps: usize,
    scene: PathBuf,
    until: Option<f64>,
    sets: Vec<(String, String)>,
    csv: Option<PathBuf>,
    quiet: bool,
}

fn parse(args: &[String]) -> Result<RunArgs, String> {
    let mut it = args.iter();
    let profile = match it.next().map(String::as_str) {
        Some("run") => false,
        Some("profile") => true,
        Some(other) => return Err(format!("unknown command '{other}'\n{USAGE}")),
        None => return Err(USAGE.to_string()),
    };
    let mut run = RunArgs {
        profile,
        steps: 20,
        scene: PathBuf::new(),
        until: None,
        sets: Vec::new(),
        csv: None,
        quiet: false,
    };
    let mut scene = None;
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))
        };
        match arg.as_str() {
            "--until" => {
                let v = value("--until")?;
                run.until = Some(
                    v.parse()
                        .map_err(|_| format!("--until: '{v}' is not a number"))?,
                );
            }
            "--set" => {
                let v = value("--set")?;
                let (name, val) = v
                    .split_once('=')
                    .ok_or_else(|| format!("--set: '{v}' is not name=value"))?;
                run.sets
                    .push((name.trim().to_string(), val.trim().to_string()));
            }
            "--steps" => {
                let v = value("--steps")?;
                run.steps = v
                    .parse()
                    .map_err(|_| format!("--steps: '{v}' is not a whole number"))?;
            }
            "--csv" => run.csv = Some(PathBuf::from(value("--csv")?)),
            "--quiet" => run.quiet = true,
            other if other.starts_with("--") => {
                return Err(format!("unknown option '{other}'\n{USAGE}"))
            }
            other => {
                if scene.replace(PathBuf::from(other)).is_some() {
                    return Err(format!("more than one scene file given\n{USAGE}"));
                }
            }
        }
    }
    run.scene = scene.ok_or_else(|| format!("no scene file given\n{USAGE}"))?;
    Ok(run)
}

/// Peak resident memory of this process, bytes (Linux), if known.
fn peak_memory() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Runs `steps` steps after five warm-up steps and prints where the time
/// goes; with `csv`, writes the same as a header and one row there.
fn profile(scene: &Scene, steps: usize, csv: Option<&PathBuf>) -> Result<(), String> {
    let before = peak_memory().unwrap_or(0.0);
    let mut sim = scene.try_build().map_err(|e| e.to_string())?;
    let n = sim.cloud.len();
    for _ in 0..5 {
        sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let mut total = mpldd::simulation::StageTimings::default();
    let mut iterations = 0usize;
    let mut viscous_iterations = 0usize;
    let mut setups = 0usize;
    let started = Instant::now();
    for _ in 0..steps.max(1) {
        let report = sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
        total.accumulate(&report.timings);
        iterations += report.ppe_iterations;
        viscous_iterations += report.viscous_iterations;
        setups += usize::from(report.ppe_setup);
    }
    let wall = started.elapsed().as_secs_f64();
    let memory = peak_memory().map(|m| (m - before).max(0.0) / n as f64);
    let steps = steps.max(1);
    let per_step = |v: f64| v / steps as f64;
    let (ppe_iterations, viscous_iterations) = (
        per_step(iterations as f64),
        per_step(viscous_iterations as f64),
    );
    let (rate, ms_per_step) = ((n * steps) as f64 / wall, 1e3 * per_step(wall));
    let threads = sim.install(|_| rayon::current_num_threads());
    let setup_ms = 1e3 * total.pressure_setup / setups.max(1) as f64;
    let boundary_points = sim.last_step.boundary_points;
    println!(
        "{}: {n} points, {boundary_points} boundary points, {steps} steps, {ppe_iterations:.1} PPE iterations per step, {viscous_iterations:.1} viscous iterations per step",
        scene.name,
    );
    println!("{rate:.3e} point-steps/s ({ms_per_step:.2} ms per step), threads {threads}");
    if let Some(m) = memory {
        println!("peak memory {:.0} bytes per point", m);
    }
    println!("multigrid hierarchy built in {setups} of {steps} steps, {setup_ms:.3} ms per setup");
    let t = total.total().max(1e-12);
    let stages = [
        ("neighbours", total.neighbours),
        ("operators", total.operators),
        ("interface", total.interface),
        ("prediction", total.prediction),
        ("pressure", total.pressure),
        ("correction", total.correction),
        ("shifting", total.shifting),
    ];
    for (name, v) in stages {
        println!(
            "  {name:<11} {:6.1} %  {:8.3} ms/step",
            100.0 * v / t,
            1e3 * v / steps as f64
        );
    }
    if let Some(path) = csv {
        let mut columns: Vec<(String, String)> = [
            ("points", n.to_string()),
            ("boundary_points", boundary_points.to_string()),
            ("steps", steps.to_string()),
            ("threads", threads.to_string()),
            ("point_steps_per_s", format!("{rate:.1}")),
            ("ms_per_step", format!("{ms_per_step:.4}")),
            ("ppe_iterations", format!("{ppe_iterations:.3}")),
            ("viscous_iterations", format!("{viscous_iterations:.3}")),
            ("setups", setups.to_string()),
            ("setup_ms", format!("{setup_ms:.4}")),
            (
                "peak_bytes_per_point",
                memory.map_or("".into(), |m| format!("{m:.0}")),
            ),
            (
                "ppe_nonzeros",
                sim.pressure_system().0.values.len().to_string(),
            ),
        ]
        .map(|(name, value)| (name.to_string(), value))
        .into();
        columns.extend(
            stages
                .iter()
                .map(|&(s, v)| (format!("{s}_ms"), format!("{:.6}", 1e3 * per_step(v)))),
        );
        let (header, row): (Vec<String>, Vec<String>) = columns.into_iter().unzip();
        std::fs::write(path, format!("{}\n{}\n", header.join(","), row.join(",")))
            .map_err(|e| format!("--csv {}: {e}", path.display()))?;
    }
    Ok(())
}

fn run(args: RunArgs) -> Result<(), String> {
    let mut scene = Scene::from_file(&args.scene).map_err(|e| e.to_string())?;
    scene
        .set_all(args.sets.iter().map(|(n, v)| (n.as_str(), v.as_str())))
        .map_err(|e| e.to_string())?;
    if args.profile {
        return profile(&scene, args.steps, args.csv.as_ref());
    }
    let stop = args.until.unwrap_or(scene.experiment.stop_time);
    if !(stop > 0.0 && stop.is_finite()) {
        return Err(format!("--until: {stop} must be a positive time"));
    }
    let outputs: Vec<Variable> = scene_variables(&scene.effects, &scene.output.observables)
        .into_iter()
        .filter(|v| v.info().role == Role::Output)
        .collect();
    let with_jump = outputs.contains(&Variable::Fluid2PressureJump);
    let columns: Vec<&str> = outputs.iter().map(|v| v.name()).collect();
    let mut out: Box<dyn Write> = match &args.csv {
        Some(path) => {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
            Box::new(std::io::BufWriter::new(
                std::fs::File::create(path)
                    .map_err(|e| format!("cannot write {}: {e}", path.display()))?,
            ))
        }
        None => Box::new(std::io::stdout()),
    };
    let write_row = |out: &mut Box<dyn Write>, o: &Observables| -> Result<(), String> {
        let mut line = format!("{:.9e}", o.time);
        for v in &outputs {
            line.push_str(&format!(",{:.9e}", v.measured(o).unwrap_or(f64::NAN)));
        }
        writeln!(out, "{line}").map_err(|e| e.to_string())
    };
    writeln!(out, "time,{}", columns.join(",")).map_err(|e| e.to_string())?;
    let mut sim = scene.try_build().map_err(|e| e.to_string())?;
    if !args.quiet {
        eprintln!(
            "{}: {} points, δr = {} m, until t = {stop} s",
            scene.name,
            sim.cloud.len(),
            sim.numerics.particle_spacing
        );
    }
    write_row(
        &mut out,
        &sim.install(|s| Observables::measure_with(s, with_jump)),
    )?;
    // ParaView files as the FMU writes them (output.vtk_dir, every
    // output.vtk_interval of simulated time; 0: at each output step).
    let vtk_dir = &scene.output.vtk_dir;
    let vtk_failed = |e: std::io::Error| format!("output.vtk_dir = '{vtk_dir}': {e}");
    let mut vtk = if vtk_dir.is_empty() {
        None
    } else {
        let mut series = mpldd::output::vtk::VtkSeries::new(
            std::path::Path::new(vtk_dir),
            &scene.name,
            scene.output.vtk_interval,
        )
        .map_err(|e| format!("output.vtk_dir = '{vtk_dir}' cannot be used: {e}"))?;
        series.write(&sim).map_err(vtk_failed)?;
        Some(series)
    };
    let mut vtk_error = None;
    let started = Instant::now();
    let mut last_report = Instant::now();
    let step = scene.experiment.output_step;
    let mut k = 1u64;
    loop {
        let target = (k as f64 * step).min(stop);
        // The running status line only on a terminal; logs get the summary.
        let quiet = args.quiet || !std::io::stderr().is_terminal();
        sim.advance_to(target, |s| {
            if !quiet && last_report.elapsed().as_secs_f64() > 1.0 {
                let rate = s.steps as f64 * s.cloud.len() as f64 / started.elapsed().as_secs_f64();
                eprint!("\rt = {:.4} / {stop} s  steps {}  Δt {:.2e} s ({})  PPE it {}  {:.2e} point-steps/s   ", s.time, s.steps, s.last_step.dt, s.last_step.limit.describe(), s.last_step.ppe_iterations, rate);
                last_report = Instant::now();
            }
            if let Some(series) = vtk.as_mut() {
                vtk_error = series.write_if_due(s).err();
            }
            vtk_error.is_none()
        })
        .map_err(|e| format!("\nstopped: {e}"))?;
        if let Some(e) = vtk_error.take() {
            return Err(vtk_failed(e));
        }
        // An interval of 0: a file at each output step, as the FMU writes
        // one at each communication point.
        if let Some(series) = vtk.as_mut().filter(|v| v.interval == 0.0) {
            series.write(&sim).map_err(vtk_failed)?;
        }
        write_row(
            &mut out,
            &sim.install(|s| Observables::measure_with(s, with_jump)),
        )?;
        if target >= stop {
            break;
        }
        k += 1;
    }
    // The end of the run, if it fell between two files.
    if let Some(series) = vtk
        .as_mut()
        .filter(|v| v.files.last().is_some_and(|&(t, _)| t < sim.time))
    {
        series.write(&sim).map_err(vtk_failed)?;
    }
    out.flush().map_err(|e| e.to_string())?;
    if !args.quiet {
        let wall = started.elapsed().as_secs_f64();
        eprintln!(
            "\rdone: t = {} s, {} steps, {:.2} s wall, {:.3e} point-steps/s                    ",
            sim.time,
            sim.steps,
            wall,
            sim.steps as f64 * sim.cloud.len() as f64 / wall.max(1e-9)
        );
    }
    Ok(())
}

/// `mpldd pack`: the scene as an FMU with this build's binary.
fn pack(args: &[String]) -> Result<(), String> {
    let mut it = args.iter();
    let mut scene = None;
    let mut output = None;
    let mut library = None;
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-o" | "--output" => {
                output = Some(PathBuf::from(
                    it.next()
                        .ok_or_else(|| format!("{arg} needs a file\n{USAGE}"))?,
                ))
            }
            "--library" => {
                library = Some(PathBuf::from(
                    it.next()
                        .ok_or_else(|| format!("--library needs a file\n{USAGE}"))?,
                ))
            }
            other if other.starts_with('-') => {
                return Err(format!("unknown option '{other}'\n{USAGE}"))
            }
            other => {
                if scene.replace(PathBuf::from(other)).is_some() {
                    return Err(format!("more than one scene file given\n{USAGE}"));
                }
            }
        }
    }
    let scene = scene.ok_or_else(|| format!("no scene file given\n{USAGE}"))?;
    let output = output.unwrap_or_else(|| {
        PathBuf::from(scene.file_stem().unwrap_or_default()).with_extension("fmu")
    });
    let library = library
        .or_else(mpldd::fmi::package::default_library)
        .ok_or("cannot locate the FMU binary; pass --library")?;
    mpldd::fmi::package::pack(&scene, &library, &output)?;
    eprintln!("packed {} -> {}", scene.display(), output.display());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = if args.first().map(String::as_str) == Some("pack") {
        pack(&args[1..])
    } else {
        parse(&args).and_then(run)
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mpldd: {message}");
            ExitCode::FAILURE
        }
    }
}
