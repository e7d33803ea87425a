use mpldd::scene::Scene;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut scene = Scene::from_file(std::path::Path::new(&args[1])).unwrap();
    for kv in &args[3..] { let (k, v) = kv.split_once('=').unwrap(); scene.set(k, v).unwrap(); }
    let steps: usize = args[2].parse().unwrap();
    let mut sim = scene.build();
    for s in 0..steps {
        let r = sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{e}"));
        println!("{} dt {:.3e} it {} res {:.2e} umax {:.3e} bp {} reg {} ", s, r.dt, r.ppe_iterations, r.ppe_residual, sim.cloud.velocity.iter().map(|u| u.norm()).fold(0.0, f64::max), r.boundary_points, r.regularised);
    }
    let mut idx: Vec<usize> = (0..sim.cloud.len()).collect();
    idx.sort_by(|&a, &b| sim.cloud.velocity[b].norm().partial_cmp(&sim.cloud.velocity[a].norm()).unwrap());
    for &i in idx.iter().take(8) { println!("  {:?} u {:?} p {:.4}", sim.cloud.position[i].as_slice(), sim.cloud.velocity[i].as_slice(), sim.cloud.pressure[i]); }
}
