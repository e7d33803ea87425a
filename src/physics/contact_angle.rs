//! The dynamic contact angle model at walls (method.md, "Dynamic contact
//! angle"; paper Eq. 11–16; docs/method.md, "Walls that the interface meets").
//!
//! The triple line is the set of interface points whose support reaches a
//! wall and in whose support the wall's first layer of points holds both
//! fluids: the place where the phase changes along the wall. There the
//! current angle θ_curr = acos(−n_wall·n̂) is measured (n̂ the interface normal
//! into fluid 2 where the fitted interface meets the wall, n_wall the wall
//! element's normal into the fluid, so θ is measured inside fluid 2), and the
//! dynamic angle θ_d = θ_s + Δθ (Eq. 11–14) acts: with wall adhesion (the
//! default) through the curvature fit, which continues the interface beyond
//! the wall at θ_d ([`TripleLine::mirrors_near`]); as printed, through the
//! tangential force and pressure jump of Eq. 15–16. Without the model the
//! same triple line continues the interface at 90° (a neutral wall). Points
//! near a contact point slip on the wall ([`TripleLine::let_slip`]).
use crate::core::math::{Real, Vector};
use crate::core::points::PointCloud;
use crate::physics::curvature::{fit_circle, Mirror};
use crate::physics::frame::Geometry;
use crate::physics::interface::phase_of;
use crate::physics::settings::{ContactAngle, ContactAngleModel};
use crate::physics::walls::{boundary_of, BoundaryPoint, NO_PARENT};
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Dynamic angle θ_d = θ_s + Δθ (Eq. 13–14), rad, at a contact line moving
/// at `advance_speed` (m/s, positive where fluid 2 advances over the wall).
/// Δθ = (θ_mda − θ_mdr)·tanh(advance_speed/U_ref); θ_d is kept within
/// [θ_mdr, θ_mda], the most stable receding and advancing angles (the
/// paper's "maximum dynamic" angles bound it).
pub fn dynamic_angle(model: &ContactAngle, advance_speed: Real) -> Real {
    let hysteresis = model.advancing - model.receding;
    let change = hysteresis * (advance_speed / model.velocity_scale).tanh();
    (model.static_angle() + change).clamp(model.receding, model.advancing)
}

/// How far towards its geometric limit the curvature fit's continuation may
/// turn from the current angle θ_curr. The interface mirrored through the
/// line along the normal of θ_m leaves the contact point turned by
/// 2(θ_m − θ_curr) from its straight continuation: beyond the wall while
/// θ_m lies between θ_curr/2 and (θ_curr + π)/2 (the fold limits). At a fold
/// limit the image runs along the wall.
pub const MIRROR_REACH: Real = 0.9;

/// The turn of the continuation towards 180° that is always allowed, rad:
/// 2 × 22.5°, the fold limit's own reach at θ_curr = 130°, so that nothing
/// changes below that (a right angle's turn let a non-wetting droplet
/// overshoot its cap). Where θ_curr is within
/// 22.5° of 180° the continuation reaches 180° itself, past the fold limit:
/// its image then lies on the fluid's side and is kept there
/// ([`fold_limits`]); at 180° the interface and its image are symmetric
/// about the wall's normal through the contact point, and the fit's circle
/// touches the wall there, as a non-wetting droplet's does. Held at the fold
/// limit alone, the reach θ_curr + 0.45(180° − θ_curr) vanishes towards 180°.
pub const OPEN_TURN: Real = PI / 4.0;

/// The continuation angles θ_curr/2 and (θ_curr + π)/2 between which its image
/// of the straight interface lies beyond the wall, rad.
pub fn fold_limits(current: Real) -> (Real, Real) {
    (0.5 * current, 0.5 * (current + PI))
}

/// The angle of the curvature fit's continuation, rad: θ_d kept within
/// [`MIRROR_REACH`] of the fold limits set by θ_curr; towards 180° also
/// within a turn of [`OPEN_TURN`] where that reaches further (above θ_curr =
/// 130°, past the fold limit above 135°), and within π. (Towards 0° the fold
/// limit alone: no angle of the sweep needs more.)
pub fn mirror_angle(dynamic: Real, current: Real) -> Real {
    let (low, high) = fold_limits(current);
    let lower = current - MIRROR_REACH * (current - low);
    let upper = (current + (MIRROR_REACH * (high - current)).max(0.5 * OPEN_TURN)).min(PI);
    dynamic.clamp(lower, upper)
}

/// One point of the triple line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriplePoint {
    /// The fluid point.
    pub index: u32,
    /// Unit wall tangent pointing out of fluid 2: the direction in which it advances.
    pub advance: Vector,
    /// θ_curr, rad.
    pub current: Real,
    /// The fluid's velocity along `advance`, m/s.
    pub speed: Real,
    /// The speed of its end of the contact line along `advance`, m/s (see
    /// [`ContactLines`]): the u_tan·n_tan of Eq. 13.
    pub line_speed: Real,
    /// θ_d, rad.
    pub dynamic: Real,
    /// Where the interface meets the wall (the fitted circle's contact point), m.
    pub contact: Vector,
    /// The wall's unit normal into the fluid.
    pub wall_normal: Vector,
    /// The angle at which the curvature fit continues the interface beyond
    /// the wall, rad: θ_d with wall adhesion, 90° (a neutral wall) otherwise.
    pub wall_angle: Real,
}

impl TriplePoint {
    /// The line through the contact point along the interface normal of
    /// `wall_angle`: mirrored through it, the interface continues beyond the
    /// wall at that angle (through the wall's own line at 90°).
    pub fn mirror(&self) -> Mirror {
        let angle = self.wall_angle;
        Mirror {
            point: self.contact,
            normal: -angle.cos() * self.advance + angle.sin() * self.wall_normal,
            wall_normal: self.wall_normal,
            fold: {
                // Beyond a fold limit (a turn past it) the image stays on
                // the fluid's side: folded back it would undo the turn.
                let (low, high) = fold_limits(self.current);
                (low - 1e-9..=high + 1e-9).contains(&angle)
            },
        }
    }
}

/// The time over which the contact line's speed is averaged, in capillary
/// periods of one spacing, √(ρ̄δr³/σ). The fluid's velocity at the triple
/// points carries the grid-scale capillary ripple at about that period, as
/// fast as the line's own creep; averaged over a few of them the line's own
/// motion remains.
pub const LINE_SPEED_PERIODS: Real = 4.0;

/// Walls whose normals agree to this cosine (25°) hold the same end of the
/// contact line: one element of a polyline, or the next of a curved wall.
pub const SAME_WALL_COSINE: Real = 0.9;

/// Whether two wall normals belong to the same wall ([`SAME_WALL_COSINE`]).
fn same_wall(normal: &Vector, other: &Vector) -> bool {
    normal.dot(other) > SAME_WALL_COSINE
}

/// One end of the contact line (in 2D a contact point), followed from step to
/// step.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LineEnd {
    /// The normal of the wall it lies on.
    pub wall_normal: Vector,
    /// The mean contact point of its triple points, m.
    pub position: Vector,
    /// Its unit wall tangent out of fluid 2.
    pub advance: Vector,
    /// Its speed along `advance`, m/s: the mean fluid velocity of its triple
    /// points along the wall, averaged over time.
    pub speed: Real,
}

/// The contact line's ends and when they were last seen: run state (it goes
/// into a saved state of the run), since Eq. 13's speed is the line's, averaged
/// over time.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactLines {
    /// The ends as last seen.
    pub ends: Vec<LineEnd>,
    /// When, s.
    pub time: Real,
}

impl ContactLines {
    /// Groups `points` into the line's ends (a wall facing the same way
    /// within [`SAME_WALL_COSINE`], the same advancing direction, contact
    /// points within `radius` of the group's first: the two ends of a base
    /// shorter than `radius` stay apart), carries each end's speed over from
    /// the nearest end of the last update within `2·radius` that matches it
    /// so (a new end starts at rest), moves it towards the mean speed of its
    /// points by the weight 1 − exp(−Δt/`filter_time`) (none where Δt ≤ 0),
    /// and gives each point its end's speed.
    pub fn track(
        &mut self,
        points: &mut [TriplePoint],
        time: Real,
        filter_time: Real,
        radius: Real,
    ) {
        // One end: the same wall (or the next element of a curved one) and direction.
        let same_end =
            |normal: &Vector, advance: &Vector, other_normal: &Vector, other: &Vector| {
                same_wall(normal, other_normal) && advance.dot(other) > 0.0
            };
        struct Group {
            first: Vector,
            first_advance: Vector,
            wall_normal: Vector,
            contact: Vector,
            advance: Vector,
            speed: Real,
            count: usize,
        }
        let mut groups: Vec<Group> = Vec::new();
        let mut group_of = Vec::with_capacity(points.len());
        for p in points.iter() {
            let found = groups.iter().position(|g| {
                same_end(&g.wall_normal, &g.first_advance, &p.wall_normal, &p.advance)
                    && (g.first - p.contact).norm_squared() < radius * radius
            });
            let k = found.unwrap_or_else(|| {
                groups.push(Group {
                    first: p.contact,
                    first_advance: p.advance,
                    wall_normal: p.wall_normal,
                    contact: Vector::zeros(),
                    advance: Vector::zeros(),
                    speed: 0.0,
                    count: 0,
                });
                groups.len() - 1
            });
            let g = &mut groups[k];
            g.contact += p.contact;
            g.advance += p.advance;
            g.speed += p.speed;
            g.count += 1;
            group_of.push(k);
        }
        let weight = if filter_time > 0.0 {
            1.0 - (-(time - self.time).max(0.0) / filter_time).exp()
        } else {
            1.0
        };
        let ends: Vec<LineEnd> = groups
            .iter()
            .map(|g| {
                let count = g.count as Real;
                let position = g.contact / count;
                let advance = g.advance.try_normalize(1e-12).unwrap_or(g.advance);
                let sample = g.speed / count;
                let before = self
                    .ends
                    .iter()
                    .filter(|e| same_end(&e.wall_normal, &e.advance, &g.wall_normal, &advance))
                    .map(|e| ((e.position - position).norm_squared(), e.speed))
                    .filter(|(d, _)| *d < 4.0 * radius * radius)
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let speed = match before {
                    Some((_, speed)) => speed + weight * (sample - speed),
                    None => 0.0,
                };
                LineEnd {
                    wall_normal: g.wall_normal,
                    position,
                    advance,
                    speed,
                }
            })
            .collect();
        for (p, &k) in points.iter_mut().zip(&group_of) {
            p.line_speed = ends[k].speed;
        }
        self.ends = ends;
        self.time = time;
    }
}

/// The triple line of one step.
#[derive(Clone, Debug, Default)]
pub struct TripleLine {
    /// Its points, in index order.
    pub points: Vec<TriplePoint>,
}

/// The wall element nearest to fluid point `i` within the support radius, as
/// its boundary point (first reflections only).
fn nearest_wall(boundary: &[BoundaryPoint], i: usize) -> Option<&BoundaryPoint> {
    boundary[boundary_of(boundary, i)]
        .iter()
        .filter(|b| b.parent == NO_PARENT)
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
}

impl TripleLine {
    /// Finds the triple line and its angles for the current interface at
    /// `time`; with the model, the line's ends in `lines` follow it.
    pub fn update(
        &mut self,
        model: Option<&ContactAngle>,
        lines: &mut ContactLines,
        time: Real,
        filter_time: Real,
        step: &Geometry,
    ) {
        let (geometry, neighbours) = (step.interface, step.neighbours);
        let (cloud, boundary) = (step.points, step.boundary);
        let (spacing, radius) = (step.spacing, step.radius);
        self.points.clear();
        if boundary.is_empty() || geometry.interface_points == 0 {
            return;
        }
        let n = cloud.len();
        // Phase of each point's first wall layer (nearer the wall than one spacing).
        let wall_layer =
            |j: usize| -> bool { nearest_wall(boundary, j).is_some_and(|b| b.distance < spacing) };
        let found: Vec<TriplePoint> = (0..n)
            .into_par_iter()
            .filter_map(|i| {
                if !geometry.is_interface_point[i] {
                    return None;
                }
                let wall = nearest_wall(boundary, i)?;
                // Both fluids on the wall's first layer within i's support.
                let mut seen = [false; 2];
                for j in std::iter::once(i).chain(neighbours.of(i).iter().map(|&j| j as usize)) {
                    if j < n && wall_layer(j) {
                        seen[crate::core::points::fluid_index(phase_of(cloud, boundary, j))] = true;
                    }
                }
                if !(seen[0] && seen[1]) {
                    return None;
                }
                let n_wall = wall.normal;
                // The interface's normal where it meets the wall: from the
                // circle fitted through it around i, carried to the wall.
                // (The point's own normal is that of the line fitted through
                // the interface within its support: the direction of a chord
                // above the wall, not the interface's at the wall, and it
                // differs between points a row apart on the same cap.)
                let circle = fit_circle(step, i, &[])?;
                let (hit, normal) = circle.meets_line(wall.foot - cloud.position[i], n_wall)?;
                // −n̂ projected on the wall: out of fluid 2, along the wall.
                let along = -(normal - normal.dot(&n_wall) * n_wall);
                let length = along.norm();
                if length < 1e-6 {
                    return None;
                }
                let advance = along / length;
                Some(TriplePoint {
                    index: i as u32,
                    advance,
                    current: (-n_wall.dot(&normal)).clamp(-1.0, 1.0).acos(),
                    speed: cloud.velocity[i].dot(&advance),
                    line_speed: 0.0,
                    dynamic: FRAC_PI_2,
                    contact: cloud.position[i] + hit,
                    wall_normal: n_wall,
                    wall_angle: FRAC_PI_2,
                })
            })
            .collect();
        self.points = found;
        if let Some(model) = model {
            lines.track(&mut self.points, time, filter_time, radius);
            for p in &mut self.points {
                p.dynamic = dynamic_angle(model, p.line_speed);
                if model.model == ContactAngleModel::Adhesion {
                    p.wall_angle = mirror_angle(p.dynamic, p.current);
                }
            }
        }
    }

    /// The mirrors through which the curvature fit at `x` continues the
    /// interface beyond the walls: that of the nearest contact point within
    /// `reach` on each wall (walls told apart as the line's ends are, by
    /// [`SAME_WALL_COSINE`]: the elements of a curved wall are one wall).
    pub fn mirrors_near(&self, x: Vector, reach: Real) -> Vec<Mirror> {
        let mut nearest: Vec<(Real, &TriplePoint)> = Vec::new();
        for p in &self.points {
            let d = (p.contact - x).norm_squared();
            if d >= reach * reach {
                continue;
            }
            match nearest
                .iter_mut()
                .find(|(_, q)| same_wall(&q.wall_normal, &p.wall_normal))
            {
                Some(best) if best.0 <= d => {}
                Some(best) => *best = (d, p),
                None => nearest.push((d, p)),
            }
        }
        nearest.into_iter().map(|(_, p)| p.mirror()).collect()
    }

    /// Marks the boundary points whose source lies within `reach` of a
    /// contact point as slipping: the contact line moves over a no-slip wall
    /// with a slip length of the resolution (the usual regularisation of the
    /// moving contact line's stress singularity; with no slip at all a
    /// receding line left a cavity of fluid 1 behind it, which collapsed).
    pub fn let_slip(&self, cloud: &PointCloud, reach: Real, boundary: &mut [BoundaryPoint]) {
        if self.points.is_empty() {
            return;
        }
        let reach2 = reach * reach;
        for b in boundary.iter_mut() {
            let x = cloud.position[b.source as usize];
            b.slip = self
                .points
                .iter()
                .any(|p| (p.contact - x).norm_squared() < reach2);
        }
    }

    /// Adds the contact angle's pressure jump σ(θ_d − θ_curr)/δr (Eq. 16 in
    /// its consistent reading) to the Young–Laplace jump of each triple point.
    pub fn add_jumps(&self, model: &ContactAngle, spacing: Real, jump: &mut [Real]) {
        for p in &self.points {
            jump[p.index as usize] += model.sigma * (p.dynamic - p.current) / spacing;
        }
    }

    /// Applies the tangential force σ(θ_d − θ_curr)/δr² per volume (Eq. 15 in
    /// its consistent reading), directed against the advance where θ_curr <
    /// θ_d (the line recedes) and along it where θ_curr > θ_d, as an
    /// acceleration over the mean density ρ̄ (an interface force shared by
    /// both fluids' rows), for `dt`, to `velocity`.
    pub fn apply_force(
        &self,
        model: &ContactAngle,
        spacing: Real,
        mean_density: Real,
        dt: Real,
        velocity: &mut [Vector],
    ) {
        let scale = model.sigma / (spacing * spacing * mean_density);
        for p in &self.points {
            velocity[p.index as usize] -= dt * scale * (p.dynamic - p.current) * p.advance;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mirror_angle_stays_within_reach_of_the_current_one() {
        let deg = Real::to_radians;
        // Within reach: θ_d itself.
        assert_eq!(mirror_angle(1.2, 1.0), 1.2);
        // 180° against a line at 90°: 0.9 of the way to the fold limit 135°
        // (at the limit a turn of 180°, a cusp back along the interface).
        assert!((mirror_angle(PI, FRAC_PI_2) - deg(130.5)).abs() < 1e-12);
        // Against 140°: the open turn, 22.5°, past the fold limit 160°.
        assert!((mirror_angle(PI, deg(140.0)) - deg(162.5)).abs() < 1e-12);
        // Against 166° (a non-wetting droplet's last stretch of base): 180°
        // itself, where the fold limit alone held it at 172.3°.
        assert_eq!(mirror_angle(PI, deg(166.0)), PI);
        // 30° against 90°: 0.9 of the way to the fold limit 45°.
        assert!((mirror_angle(deg(30.0), FRAC_PI_2) - (FRAC_PI_2 - 0.9 * PI / 4.0)).abs() < 1e-12);
    }

    #[test]
    fn past_the_fold_limit_the_image_is_kept_on_the_fluids_side() {
        let deg = Real::to_radians;
        let at = |current: Real, wall_angle: Real| TriplePoint {
            current,
            wall_angle,
            ..triple(0.0, 1.0, 0.0)
        };
        assert!(at(FRAC_PI_2, FRAC_PI_2).mirror().fold);
        assert!(at(FRAC_PI_2, deg(135.0)).mirror().fold);
        assert!(at(deg(166.0), deg(173.0)).mirror().fold);
        assert!(!at(deg(166.0), PI).mirror().fold);
        // At 180° the mirror line is the wall's normal through the contact
        // point: the interface's image is its reflection across it.
        let m = at(deg(166.0), PI).mirror();
        assert!(
            (m.normal - Vector::new(1.0, 0.0)).norm() < 1e-12,
            "{:?}",
            m.normal
        );
    }

    fn triple(contact: Real, advance: Real, speed: Real) -> TriplePoint {
        TriplePoint {
            index: 0,
            advance: Vector::from([advance, 0.0]),
            current: FRAC_PI_2,
            speed,
            line_speed: Real::NAN,
            dynamic: FRAC_PI_2,
            contact: Vector::from([contact, 0.0]),
            wall_normal: Vector::from([0.0, 1.0]),
            wall_angle: FRAC_PI_2,
        }
    }

    #[test]
    fn the_line_ends_are_followed_and_their_speeds_averaged_over_time() {
        let (radius, tau) = (0.01, 0.1);
        // A droplet's two ends on the floor, the left one of two points.
        let mut points = vec![
            triple(0.100, -1.0, 0.002),
            triple(0.101, -1.0, 0.004),
            triple(0.200, 1.0, 0.010),
        ];
        let mut lines = ContactLines::default();
        lines.track(&mut points, 0.0, tau, radius);
        assert_eq!(lines.ends.len(), 2);
        // New ends start at rest.
        assert!(points.iter().all(|p| p.line_speed == 0.0));
        // After ln 2 · τ half way to the ends' mean speeds.
        let later = tau * std::f64::consts::LN_2;
        lines.track(&mut points, later, tau, radius);
        let speeds: Vec<Real> = points.iter().map(|p| p.line_speed).collect();
        for (got, expected) in speeds.iter().zip([0.0015, 0.0015, 0.005]) {
            assert!((got - expected).abs() < 1e-12, "{speeds:?}");
        }
        // A clock set back (a state restored from elsewhere) moves nothing.
        lines.track(&mut points, 0.5 * later, tau, radius);
        assert_eq!(
            points.iter().map(|p| p.line_speed).collect::<Vec<_>>(),
            speeds
        );
        // An end further than 2 r_s from any of the last step's starts at rest.
        let mut moved = vec![triple(0.130, -1.0, 0.002), triple(0.200, 1.0, 0.010)];
        lines.track(&mut moved, 2.0 * later, tau, radius);
        assert_eq!(moved[0].line_speed, 0.0);
        assert!(moved[1].line_speed > 0.005);
        // The two ends of a base shorter than r_s stay two ends.
        let mut short = vec![triple(0.100, -1.0, -0.001), triple(0.104, 1.0, 0.003)];
        let mut fresh = ContactLines::default();
        fresh.track(&mut short, 0.0, tau, radius);
        assert_eq!(fresh.ends.len(), 2);
    }

    #[test]
    fn the_curvature_fit_takes_one_mirror_per_wall_and_the_elements_of_a_curved_one_are_one_wall() {
        let on_wall = |x: Real, y: Real, normal_degrees: Real| {
            let a = normal_degrees.to_radians();
            TriplePoint {
                contact: Vector::from([x, y]),
                wall_normal: Vector::from([a.cos(), a.sin()]),
                ..triple(0.0, 1.0, 0.0)
            }
        };
        let line = |points| TripleLine { points };
        let x = Vector::from([0.1, 0.01]);
        // Both ends on the floor: the nearer one's mirror only.
        let floor = line(vec![on_wall(0.2, 0.0, 90.0), on_wall(0.09, 0.0, 90.0)]);
        let mirrors = floor.mirrors_near(x, 0.5);
        assert_eq!(mirrors.len(), 1);
        assert_eq!(mirrors[0].point, Vector::from([0.09, 0.0]));
        // Two elements of a curved floor 10° apart hold one end: one mirror,
        // the nearer element's.
        let curved = line(vec![on_wall(0.095, 0.0, 85.0), on_wall(0.09, 0.0, 95.0)]);
        let mirrors = curved.mirrors_near(x, 0.5);
        assert_eq!(mirrors.len(), 1);
        assert_eq!(mirrors[0].point, Vector::from([0.095, 0.0]));
        // In a corner the floor and the side wall each give theirs.
        let corner = line(vec![on_wall(0.09, 0.0, 90.0), on_wall(0.08, 0.02, 0.0)]);
        assert_eq!(corner.mirrors_near(x, 0.5).len(), 2);
        // Nothing beyond the reach.
        assert!(corner.mirrors_near(x, 0.001).is_empty());
    }

    fn model(advancing: Real, receding: Real) -> ContactAngle {
        ContactAngle {
            advancing: advancing.to_radians(),
            receding: receding.to_radians(),
            velocity_scale: 0.01,
            sigma: 0.02,
            model: ContactAngleModel::Adhesion,
        }
    }

    #[test]
    fn the_dynamic_angle_rises_when_advancing_within_the_hysteresis() {
        let m = model(100.0, 60.0);
        let s = m.static_angle();
        assert!((dynamic_angle(&m, 0.0) - s).abs() < 1e-12);
        let (fast_on, fast_off) = (dynamic_angle(&m, 1.0), dynamic_angle(&m, -1.0));
        assert!(
            (fast_on - m.advancing).abs() < 1e-9,
            "{}",
            fast_on.to_degrees()
        );
        assert!(
            (fast_off - m.receding).abs() < 1e-9,
            "{}",
            fast_off.to_degrees()
        );
        let slow = dynamic_angle(&m, 0.001);
        assert!(slow > s && slow < m.advancing);
        // Without hysteresis the line's speed changes nothing.
        let fixed = model(75.0, 75.0);
        assert!((dynamic_angle(&fixed, 5.0) - 75f64.to_radians()).abs() < 1e-12);
    }
}
