//! Results do not depend on the number of worker threads, and a run repeats
//! bit for bit (the FMU's reset and state contracts rest on this).

mod common;

fn run(threads: usize) -> (Vec<mpldd::core::math::Vector>, Vec<f64>) {
    let mut scene = common::case("falling_blob");
    scene.set("numerics.particle_spacing", "0.01").unwrap();
    scene.set("numerics.threads", &threads.to_string()).unwrap();
    let mut sim = scene.build();
    sim.advance_to(0.02, |_| true).unwrap();
    (sim.cloud.position.clone(), sim.cloud.pressure.clone())
}

/// How many points differ in position or pressure between two runs.
fn differing(
    a: &(Vec<mpldd::core::math::Vector>, Vec<f64>),
    b: &(Vec<mpldd::core::math::Vector>, Vec<f64>),
) -> usize {
    (0..a.0.len())
        .filter(|&i| a.0[i] != b.0[i] || a.1[i] != b.1[i])
        .count()
}

#[test]
fn same_result_for_one_two_and_three_threads() {
    // 10⁴ points: enough that every parallel loop and reduction really splits.
    let one = run(1);
    assert_eq!(differing(&one, &run(1)), 0, "a repeated run differs");
    assert_eq!(differing(&one, &run(2)), 0, "two threads differ from one");
    assert_eq!(differing(&one, &run(3)), 0, "three threads differ from one");
}
