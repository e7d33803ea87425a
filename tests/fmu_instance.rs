//! The FMU's safe instance type driven directly from Rust (the C edge and
//! FMPy are covered by tests/python).

use mpldd::fmi::instance::{Instance, Status, SCENE_FILE};
use mpldd::fmi::model_description::guid;
use mpldd::fmi::state_machine::State;
use mpldd::scene::variables::{Kind, Value, Variable};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

type Log = Arc<Mutex<Vec<(Status, String, String)>>>;

/// The falling blob at 400 points in a fresh resources folder.
fn resources(tag: &str) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("mpldd-instance-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("cases/falling_blob.toml")
        .unwrap()
        .replace("particle_spacing = 0.0125", "particle_spacing = 0.05");
    std::fs::write(dir.join(SCENE_FILE), &text).unwrap();
    (dir, text)
}

fn instance(tag: &str) -> (Instance, Log) {
    let (dir, text) = resources(tag);
    let log: Log = Arc::default();
    let sink_log = Arc::clone(&log);
    let sink = Box::new(move |s: Status, c: &str, m: &str| {
        sink_log
            .lock()
            .unwrap()
            .push((s, c.to_string(), m.to_string()))
    });
    let location = format!("file://{}", dir.display()).replace(' ', "%20");
    let i = Instance::instantiate("test", &guid(&text), &location, sink, false).unwrap();
    (i, log)
}

fn vr(v: Variable) -> u32 {
    mpldd::fmi::variables::value_reference(v)
}

fn real(i: &mut Instance, v: Variable) -> f64 {
    let mut out = f64::NAN;
    assert_eq!(
        i.get(
            Kind::Real,
            &[vr(v)],
            &mut |_, value| if let Value::Real(x) = value {
                out = x
            }
        ),
        Status::Ok
    );
    out
}

fn errors(log: &Log) -> String {
    log.lock()
        .unwrap()
        .iter()
        .filter(|(s, _, _)| *s >= Status::Discard)
        .map(|(_, _, m)| m.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

fn run(i: &mut Instance, steps: usize) -> Vec<f64> {
    let mut t = 0.0;
    let mut out = Vec::new();
    for _ in 0..steps {
        assert_eq!(i.do_step(t, 0.02), Status::Ok);
        t += 0.02;
        out.push(real(i, Variable::Fluid2CentroidY));
        out.push(real(i, Variable::KineticEnergy));
    }
    out
}

fn initialise(i: &mut Instance) {
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), State::StepComplete);
}

#[test]
fn a_wrong_guid_or_an_empty_name_is_refused_with_a_message() {
    let (dir, _) = resources("guid");
    let log: Log = Arc::default();
    let l = Arc::clone(&log);
    let sink = Box::new(move |s: Status, c: &str, m: &str| {
        l.lock().unwrap().push((s, c.into(), m.into()))
    });
    let location = format!("file:{}", dir.display());
    assert!(Instance::instantiate("x", "{nope}", &location, sink, false).is_err());
    assert!(errors(&log).contains("GUID"));
    let sink = Box::new(|_: Status, _: &str, _: &str| {});
    assert!(Instance::instantiate("  ", "{nope}", &location, sink, false).is_err());
}

#[test]
fn life_cycle_and_illegal_calls() {
    let (mut i, log) = instance("cycle");
    assert_eq!(i.do_step(0.0, 0.01), Status::Error);
    assert!(errors(&log).contains("illegal call sequence"));
    assert_eq!(i.state(), State::Instantiated);
    initialise(&mut i);
    assert_eq!(i.do_step(1.0, 0.01), Status::Error);
    assert_eq!(i.do_step(0.0, f64::NAN), Status::Error);
    let y0 = real(&mut i, Variable::Fluid2CentroidY);
    run(&mut i, 3);
    assert!(real(&mut i, Variable::Fluid2CentroidY) < y0);
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.do_step(0.06, 0.01), Status::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.state(), State::Instantiated);
}

#[test]
fn a_bad_parameter_is_named_at_exit_of_initialisation_and_reset_recovers() {
    let (mut i, log) = instance("bad");
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let spacing = vr(Variable::NumericsParticleSpacing);
    assert_eq!(
        i.set(Kind::Real, &[spacing], &[Value::Real(-0.5)]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_eq!(i.state(), State::Error);
    let e = errors(&log);
    assert!(
        e.contains("numerics.particle_spacing") && e.contains("-0.5"),
        "{e}"
    );
    assert_eq!(i.reset(), Status::Ok);
    initialise(&mut i);
    // A variable of another effect is not one of this scene's.
    let sigma = vr(Variable::Sigma);
    assert_eq!(
        i.set(Kind::Real, &[sigma], &[Value::Real(1.0)]),
        Status::Error
    );
    assert!(errors(&log).contains("is not a variable of scene 'falling_blob'"));
}

#[test]
fn reset_and_snapshots_repeat_the_run_bit_for_bit() {
    let (mut i, log) = instance("snap");
    initialise(&mut i);
    let first = run(&mut i, 4);
    i.reset();
    initialise(&mut i);
    assert_eq!(run(&mut i, 4), first);

    i.reset();
    initialise(&mut i);
    run(&mut i, 2);
    let snapshot = i.snapshot().unwrap();
    let bytes = i.serialize(&snapshot).unwrap();
    let later: Vec<f64> = {
        let mut t = 0.04;
        let mut out = Vec::new();
        for _ in 0..2 {
            assert_eq!(i.do_step(t, 0.02), Status::Ok);
            t += 0.02;
            out.push(real(&mut i, Variable::Fluid2CentroidY));
        }
        out
    };
    // Steps 3 and 4 of the first run (centroid entries 4 and 6).
    assert_eq!(later, vec![first[4], first[6]]);
    // Restore into a fresh instance from the bytes.
    let (mut fresh, _) = instance("snap-fresh");
    let restored = fresh.deserialize(&bytes).unwrap();
    assert_eq!(fresh.restore(&restored), Status::Ok);
    let mut t = 0.04;
    for expected in &later {
        assert_eq!(fresh.do_step(t, 0.02), Status::Ok);
        t += 0.02;
        assert_eq!(real(&mut fresh, Variable::Fluid2CentroidY), *expected);
    }
    // Corrupt bytes are refused and say so.
    let mut broken = bytes.clone();
    let middle = broken.len() / 2;
    broken[middle] ^= 1;
    assert!(i.deserialize(&broken).is_err());
    assert!(i.deserialize(&bytes[..bytes.len() - 1]).is_err());
    assert!(errors(&log).contains("serialised state"));
}
