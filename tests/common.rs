//! Shared helpers of the physics tests.
#![allow(dead_code)]

use mpldd::scene::Scene;

/// A closed no-slip box [0, w] × [0, h] as scene text, with the given extra TOML.
pub fn closed_box(name: &str, width: f64, height: f64, body: &str) -> String {
    format!(
        r#"
name = "{name}"
{body}
[domain]
min = [0.0, 0.0]
max = [{width}, {height}]
[[walls]]
points = [[0.0, 0.0], [{width}, 0.0], [{width}, {height}], [0.0, {height}]]
closed = true
condition = "no_slip"
"#
    )
}

/// Parses a scene, panicking with its error message.
pub fn scene(text: &str) -> Scene {
    Scene::from_toml(text).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene `cases/<name>.toml` of this repository.
pub fn case(name: &str) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(format!("{name}.toml"));
    Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}
