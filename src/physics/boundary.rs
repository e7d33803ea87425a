//! Values carried by the boundary points (projections of fluid points onto walls).
//!
//! Boundary point b is the mirror image of its source fluid point s through
//! a wall element (unit normal n into the fluid, s at distance d from it).
//! It carries:
//! - in the viscous term, the reflected velocity: no-slip 2u_w − u_s (so the
//!   wall's velocity is the mean), free slip the source's tangential velocity
//!   with the normal part reflected about the wall's;
//! - in the divergence of the predicted velocity u*, the source's tangential
//!   velocity and the normal part reflected about the normal velocity the
//!   wall has before the correction, u_w·n + Δt (g + a)·n, so that after the
//!   correction the wall's normal velocity is its own;
//! - pressure p_b = p_s − 2d ρ_s (g + a)·n, the Neumann condition
//!   ∂p/∂n = ρ (g + a)·n of a wall at rest (method.md), eliminated onto the
//!   source point.
//!
//! Near a corner a point mirrored twice (through two elements) carries the
//! composition of the two rules: each rule applies to the once-mirrored
//! point's value. Values are filled in order, parents first.
//!
//! A fluid at rest under gravity is then in discrete balance, and a flow
//! towards a wall meets the pressure that stops it through the divergence.

use crate::core::math::{Matrix, Real, Vector};
use crate::physics::walls::{BoundaryPoint, WallCondition, Walls, NO_PARENT};

/// The velocity condition at boundary point `b`: its wall's, or free slip
/// where it is marked to slip (next to a moving contact line).
#[inline]
fn condition(seg: &crate::physics::walls::WallSegment, b: &BoundaryPoint) -> WallCondition {
    if b.slip {
        WallCondition::FreeSlip
    } else {
        seg.condition
    }
}

/// Velocity of boundary point `b`, given the velocity of its source point.
#[inline]
pub fn boundary_velocity(walls: &Walls, b: &BoundaryPoint, source_velocity: &Vector) -> Vector {
    let seg = &walls.segments[b.segment as usize];
    match condition(seg, b) {
        WallCondition::NoSlip => 2.0 * seg.velocity - source_velocity,
        WallCondition::FreeSlip => {
            let relative = source_velocity - seg.velocity;
            source_velocity - 2.0 * relative.dot(&b.normal) * b.normal
        }
    }
}

/// Velocity of boundary point `b` in the divergence of u*, for body acceleration
/// `body` = g + a and time step `dt`.
#[inline]
pub fn boundary_velocity_for_divergence(
    walls: &Walls,
    b: &BoundaryPoint,
    source_velocity: &Vector,
    body: &Vector,
    dt: Real,
) -> Vector {
    let seg = &walls.segments[b.segment as usize];
    let wall_normal_velocity = seg.velocity.dot(&b.normal) + dt * body.dot(&b.normal);
    source_velocity + 2.0 * (wall_normal_velocity - source_velocity.dot(&b.normal)) * b.normal
}

/// The constant q_b = −2d_b ρ_s (g + a)·n_b in p_b = p_s + q_b, Pa.
#[inline]
pub fn pressure_offset(b: &BoundaryPoint, source_density: Real, body: &Vector) -> Real {
    -2.0 * b.distance * source_density * body.dot(&b.normal)
}

/// The value a boundary point's rule is applied to: its source's value, or
/// for a twice-mirrored point its parent's (already computed) value.
#[inline]
fn input<'a>(b: &BoundaryPoint, fluid: &'a [Vector], boundary_values: &'a [Vector]) -> &'a Vector {
    if b.parent == NO_PARENT {
        &fluid[b.source as usize]
    } else {
        &boundary_values[b.parent as usize]
    }
}

/// Appends to `out` (which holds the fluid values) the viscous-term velocity
/// of every boundary point.
pub fn fill_velocity(walls: &Walls, boundary: &[BoundaryPoint], out: &mut Vec<Vector>) {
    fill_by_rule(boundary, out, |b, v| boundary_velocity(walls, b, v));
}

/// Appends the value `rule(b, input)` of every boundary point b in order, its
/// input being its source's value or, for a twice-mirrored point, its parent's.
fn fill_by_rule(
    boundary: &[BoundaryPoint],
    out: &mut Vec<Vector>,
    rule: impl Fn(&BoundaryPoint, &Vector) -> Vector,
) {
    let n = out.len();
    for b in boundary {
        let (fluid, values) = out.split_at(n);
        let v = rule(b, input(b, fluid, values));
        out.push(v);
    }
}

/// Appends to `out` (which holds the fluid values of u*) the divergence
/// velocity of every boundary point.
pub fn fill_velocity_for_divergence(
    walls: &Walls,
    boundary: &[BoundaryPoint],
    body: &Vector,
    dt: Real,
    out: &mut Vec<Vector>,
) {
    fill_by_rule(boundary, out, |b, v| {
        boundary_velocity_for_divergence(walls, b, v, body, dt)
    });
}

/// q_b (p_b = p_s + q_b) of every boundary point, into `out`.
pub fn fill_pressure_offsets(
    boundary: &[BoundaryPoint],
    density: &[Real],
    body: &Vector,
    out: &mut Vec<Real>,
) {
    out.clear();
    for b in boundary {
        let own = pressure_offset(b, density[b.source as usize], body);
        let inherited = if b.parent == NO_PARENT {
            0.0
        } else {
            out[b.parent as usize]
        };
        out.push(inherited + own);
    }
}

/// The viscous velocity rule of boundary point `k` as an affine map of its
/// source's velocity, u_b = R u_s + c.
pub fn velocity_map(walls: &Walls, boundary: &[BoundaryPoint], k: usize) -> (Matrix, Vector) {
    let b = &boundary[k];
    let seg = &walls.segments[b.segment as usize];
    let (r, c) = match condition(seg, b) {
        WallCondition::NoSlip => (-Matrix::identity(), 2.0 * seg.velocity),
        WallCondition::FreeSlip => (
            Matrix::identity() - 2.0 * b.normal * b.normal.transpose(),
            2.0 * seg.velocity.dot(&b.normal) * b.normal,
        ),
    };
    if b.parent == NO_PARENT {
        (r, c)
    } else {
        let (rp, cp) = velocity_map(walls, boundary, b.parent as usize);
        (r * rp, r * cp + c)
    }
}
