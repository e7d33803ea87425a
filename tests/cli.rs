//! The command-line tool `mpldd run`: what it writes and what it refuses.

use std::path::Path;
use std::process::Command;

fn mpldd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mpldd"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the mpldd binary runs")
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mpldd-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_writes_the_observables_and_the_paraview_files_it_is_asked_for() {
    let dir = scratch("vtk");
    let vtk = dir.join("points");
    let csv = dir.join("out.csv");
    let out = mpldd(&[
        "run",
        "cases/static_droplet.toml",
        "--until",
        "0.05",
        "--set",
        "numerics.particle_spacing=0.05",
        "--set",
        &format!("output.vtk_dir={}", vtk.display()),
        "--set",
        "output.vtk_interval=0.02",
        "--csv",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(&csv).unwrap();
    // The header, t = 0 and the five output steps of 0.01 s.
    assert_eq!(rows.lines().count(), 7, "{rows}");
    // The start, then each 0.02 s of simulated time, and the end.
    let files: Vec<_> = std::fs::read_dir(&vtk)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "vtp"))
        .collect();
    assert_eq!(files.len(), 4, "t = 0, 0.02, 0.04 and the end");
    let collection = std::fs::read_to_string(vtk.join("static_droplet.pvd")).unwrap();
    assert_eq!(collection.matches("<DataSet").count(), files.len());
    let first = std::fs::read_to_string(Path::new(&vtk).join("static_droplet_000000.vtp")).unwrap();
    assert!(first.contains("Name=\"phase\""));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_refuses_a_parameter_it_does_not_know_and_names_it() {
    let out = mpldd(&[
        "run",
        "cases/static_droplet.toml",
        "--set",
        "surface_tension.sigma=2",
    ]);
    assert!(!out.status.success());
    let message = String::from_utf8_lossy(&out.stderr);
    assert!(message.contains("surface_tension.sigma"), "{message}");
}

#[test]
fn run_refuses_a_paraview_directory_it_cannot_create() {
    let dir = scratch("blocked");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "").unwrap();
    let out = mpldd(&[
        "run",
        "cases/static_droplet.toml",
        "--until",
        "0.01",
        "--set",
        "numerics.particle_spacing=0.05",
        "--set",
        &format!("output.vtk_dir={}", file.join("points").display()),
        "--quiet",
    ]);
    assert!(!out.status.success());
    let message = String::from_utf8_lossy(&out.stderr);
    assert!(message.contains("output.vtk_dir"), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}
