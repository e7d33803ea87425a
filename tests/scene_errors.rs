//! Each kind of bad scene gets its own clear message naming the field.

use mpldd::scene::Scene;

const GOOD: &str = r#"
name = "box"
gravity = [0.0, -9.81]
[domain]
min = [0.0, 0.0]
max = [1.0, 2.0]
[[walls]]
points = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]]
closed = true
[fluid1]
density = 1000.0
viscosity = 10.0
[fluid2]
density = 100.0
viscosity = 1.0
[[regions]]
fluid = 1
rectangle = { min = [0.0, 0.0], max = [1.0, 2.0] }
[[regions]]
fluid = 2
circle = { center = [0.5, 0.5], radius = 0.25 }
[numerics]
particle_spacing = 0.05
"#;

fn error_of(text: &str) -> String {
    match Scene::from_toml(text) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_good_scene_parses_and_seeds_both_fluids() {
    // On the lattice: every node of the box, a staircase disc.
    let scene = Scene::from_toml(&GOOD.replace(
        "particle_spacing = 0.05",
        "particle_spacing = 0.05\nseeding = \"lattice\"",
    ))
    .unwrap();
    let cloud = scene.seed_points();
    assert_eq!(cloud.len(), 20 * 40);
    let inside = cloud.count(mpldd::core::points::DISPERSED);
    // A disc of radius 0.25 on a lattice of 0.05: about π·25 = 78.5 points.
    assert!((70..=88).contains(&inside), "{inside} points of fluid 2");

    // Conforming (the default): rings along the circle, one point per δr².
    let scene = Scene::from_toml(GOOD).unwrap();
    let cloud = scene.seed_points();
    let inside = cloud.count(mpldd::core::points::DISPERSED);
    assert!((77..=80).contains(&inside), "{inside} points of fluid 2");
    assert!(
        (cloud.len() as f64 / 800.0 - 1.0).abs() < 0.02,
        "{} points",
        cloud.len()
    );
}

#[test]
fn unknown_key() {
    let e = error_of(&GOOD.replace("viscosity = 10.0", "viscosity = 10.0\nviscocity = 3.0"));
    assert!(
        e.contains("unknown field `viscocity`") && e.contains("line"),
        "{e}"
    );
}

#[test]
fn negative_density() {
    let e = error_of(&GOOD.replace("density = 100.0", "density = -100.0"));
    assert!(e.contains("fluid2.density") && e.contains("-100"), "{e}");
}

#[test]
fn region_outside_the_domain() {
    let e = error_of(&GOOD.replace("center = [0.5, 0.5]", "center = [0.9, 0.5]"));
    assert!(
        e.contains("regions[1]") && e.contains("outside the domain"),
        "{e}"
    );
}

#[test]
fn malformed_number() {
    let e = error_of(&GOOD.replace("particle_spacing = 0.05", "particle_spacing = 0.0.5"));
    assert!(e.contains("does not parse") && e.contains("line 23"), "{e}");
}

#[test]
fn wrong_type_and_missing_section() {
    let e = error_of(&GOOD.replace("density = 1000.0", "density = \"heavy\""));
    assert!(e.contains("invalid type") || e.contains("expected"), "{e}");
    let e = error_of(&GOOD.replace("[fluid2]\ndensity = 100.0\nviscosity = 1.0\n", ""));
    assert!(e.contains("fluid2"), "{e}");
}

#[test]
fn bad_values_set_by_name_are_refused_and_named() {
    let mut scene = Scene::from_toml(GOOD).unwrap();
    let e = scene
        .set("numerics.particle_spacing", "-0.01")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("numerics.particle_spacing") && e.contains("-0.01"),
        "{e}"
    );
    let e = scene
        .set("numerics.volume_correction", "1.5")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("numerics.volume_correction") && e.contains("1.5"),
        "{e}"
    );
    let e = scene.set("fluid1.density", "abc").unwrap_err().to_string();
    assert!(e.contains("fluid1.density") && e.contains("abc"), "{e}");
    let e = scene.set("no.such", "1").unwrap_err().to_string();
    assert!(e.contains("no.such"), "{e}");
    // Nothing refused was kept: the scene is as it was and still runs.
    assert_eq!(scene, Scene::from_toml(GOOD).unwrap());
    scene.try_build().unwrap();
}

#[test]
fn the_contact_angle_model_needs_sigma() {
    let text = format!(
        "{GOOD}\n[effects]\ncontact_angle = true\n[contact_angle]\nadvancing = 60.0\nreceding = 60.0\n"
    );
    let message = error_of(&text);
    assert!(
        message.contains("effects.contact_angle") && message.contains("[surface_tension]"),
        "{message}"
    );
}
