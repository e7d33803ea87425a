//! Conforming seeding of a circle: rings of points along its boundary in
//! place of the lattice, so that a droplet's edge is smooth from the start.
//! The scene decides which circles get them (scene::Scene::seed_points).

use crate::core::math::{Real, Vector};

/// Layers of conforming rings on each side of a circle's boundary.
pub const RING_LAYERS: usize = 3;

/// Whether `x` lies where the rings of the circle about `centre` of radius
/// `radius` replace the lattice: inside the circle and within RING_LAYERS
/// spacings outside it. `stretch` is the circle's 1 + ε cos nφ at a point
/// (1 without a surface mode).
pub fn in_ring_band(
    centre: Vector,
    radius: Real,
    stretch: impl Fn(&Vector) -> Real,
    x: &Vector,
    spacing: Real,
) -> bool {
    let r = (x - centre).norm();
    r < (radius + RING_LAYERS as Real * spacing) * stretch(x)
}

/// Rings at r = R + (k + ½)δr, k < RING_LAYERS, and r = R − (k + ½)δr down
/// to the centre, each of round(2πr/δr) points, every other ring turned by
/// half a spacing. A surface mode stretches every ring radially by its
/// `stretch`, 1 + ε cos nφ.
pub fn ring_points(
    centre: Vector,
    radius: Real,
    stretch: impl Fn(&Vector) -> Real,
    spacing: Real,
) -> Vec<Vector> {
    let mut radii = Vec::new();
    for k in 0..RING_LAYERS {
        radii.push(radius + (k as Real + 0.5) * spacing);
    }
    let mut r = radius - 0.5 * spacing;
    while r > 0.25 * spacing {
        radii.push(r);
        r -= spacing;
    }
    if r > -0.25 * spacing {
        radii.push(0.0);
    }
    let mut out = Vec::new();
    for (k, &r) in radii.iter().enumerate() {
        if r == 0.0 {
            out.push(centre);
            continue;
        }
        // Every ring left has r > δr/4, so at least two points.
        let count = (2.0 * std::f64::consts::PI * r / spacing).round() as usize;
        let turn = if k % 2 == 1 { 0.5 } else { 0.0 };
        for m in 0..count {
            let angle = 2.0 * std::f64::consts::PI * (m as Real + turn) / count as Real;
            let mut x = centre;
            x[0] += r * angle.cos();
            x[1] += r * angle.sin();
            out.push(centre + (x - centre) * stretch(&x));
        }
    }
    out
}
