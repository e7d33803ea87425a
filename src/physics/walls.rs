//! Walls as surface meshes (polylines in 2D) and the boundary points made
//! from them each step (paper section 2: "solid points are determined by
//! projecting fluid points that are adjacent to the solid").
//!
//! Each fluid point within the support radius of a wall element is projected
//! onto it; its boundary point is placed at the mirror image of the fluid
//! point through that foot, x_b = 2 x_foot − x_s, so that a point near the
//! wall sees a full support and the wall conditions are imposed
//! symmetrically (boundary points on the wall itself make the approximate
//! projection unstable next to walls: docs/method.md).
//!
//! The geometry of an element, its normal and the projection of a point onto
//! it, is [`geometry2d::segment`](crate::geometry2d::segment); the conditions
//! a wall imposes are here. Only the mirroring near a corner, through the
//! element's line, is written for any dimension.

use crate::core::math::{Real, Vector};
use crate::geometry2d::segment;

/// The velocity condition a wall imposes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallCondition {
    /// The fluid sticks: u = u_wall.
    NoSlip,
    /// Only the normal velocity is imposed; the tangential one slips.
    FreeSlip,
}

/// One straight wall element, with the fluid on the side of `normal`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallSegment {
    /// First end, m.
    pub start: Vector,
    /// Second end, m.
    pub end: Vector,
    /// Unit normal pointing into the fluid.
    pub normal: Vector,
    /// Velocity condition.
    pub condition: WallCondition,
    /// Velocity of the wall, m/s.
    pub velocity: Vector,
    /// Index of the polyline this element belongs to.
    pub wall: usize,
}

/// A polyline wall as given in a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// Vertices, m.
    pub points: Vec<Vector>,
    /// Whether the last vertex joins the first.
    pub closed: bool,
    /// Velocity condition.
    pub condition: WallCondition,
    /// Velocity of the wall, m/s.
    pub velocity: Vector,
}

/// A boundary point: the mirror image, through a wall element, of a fluid
/// point within the support radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPoint {
    /// Position (mirror image of the source through the wall), m.
    pub position: Vector,
    /// Foot of the projection on the wall, m.
    pub foot: Vector,
    /// Unit wall normal into the fluid (the element's normal).
    pub normal: Vector,
    /// The fluid point it was projected from.
    pub source: u32,
    /// Distance from the source point to the wall, m.
    pub distance: Real,
    /// Index of the wall element.
    pub segment: u32,
    /// For a point mirrored twice (near a corner, through two elements): the
    /// index of the once-mirrored point it is the mirror image of; [`NO_PARENT`] otherwise.
    /// `foot`, `normal`, `distance` and `segment` then describe the second reflection.
    pub parent: u32,
    /// Whether the wall lets its source slip here though it is a no-slip
    /// wall (next to a moving contact line, see contact_angle.rs).
    pub slip: bool,
}

/// Index range of the boundary points made from fluid point `i`:
/// [`Walls::project`] stores them grouped by source, in ascending order.
pub fn boundary_of(boundary: &[BoundaryPoint], i: usize) -> std::ops::Range<usize> {
    let start = boundary.partition_point(|b| (b.source as usize) < i);
    let end = start + boundary[start..].partition_point(|b| b.source as usize == i);
    start..end
}

/// [`BoundaryPoint::parent`] of a point mirrored once.
pub const NO_PARENT: u32 = u32::MAX;

impl BoundaryPoint {
    /// Mirror image of `x` through this point's (last) wall line.
    #[inline]
    pub fn reflect(&self, x: &Vector) -> Vector {
        x - 2.0 * (x - self.foot).dot(&self.normal) * self.normal
    }
}

/// All wall elements of a scene.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Walls {
    /// The straight elements.
    pub segments: Vec<WallSegment>,
}

impl Walls {
    /// Elements of the given polylines. Each element's normal points to the
    /// side facing `interior`, a point inside the fluid (the domain centre for
    /// the box-shaped scenes).
    pub fn from_polylines(lines: &[Polyline], interior: Vector) -> Walls {
        let mut segments = Vec::new();
        for (w, line) in lines.iter().enumerate() {
            let n = line.points.len();
            let count = if line.closed { n } else { n.saturating_sub(1) };
            for k in 0..count {
                let a = line.points[k];
                let b = line.points[(k + 1) % n];
                segments.push(WallSegment {
                    start: a,
                    end: b,
                    normal: segment::normal_towards(a, b, interior),
                    condition: line.condition,
                    velocity: line.velocity,
                    wall: w,
                });
            }
        }
        Walls { segments }
    }

    /// Whether the scene has walls.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Projects every fluid point within `radius` of a wall element (in front
    /// of it, with the foot inside the element) onto that element.
    pub fn project(&self, positions: &[Vector], radius: Real, out: &mut Vec<BoundaryPoint>) {
        out.clear();
        if self.segments.is_empty() {
            return;
        }
        for (i, x) in positions.iter().enumerate() {
            let first = out.len();
            for (s, seg) in self.segments.iter().enumerate() {
                let Some((foot, d)) = segment::project(seg.start, seg.end, seg.normal, x, radius)
                else {
                    continue;
                };
                out.push(BoundaryPoint {
                    position: 2.0 * foot - x,
                    foot,
                    normal: seg.normal,
                    source: i as u32,
                    distance: d,
                    segment: s as u32,
                    parent: NO_PARENT,
                    slip: false,
                });
            }
            // Near a corner: the image of each once-mirrored point through the
            // other walls' lines, so that the support is complete there too.
            let last = out.len();
            for k in first..last {
                for m in first..last {
                    if m <= k || out[m].segment == out[k].segment {
                        continue;
                    }
                    let parent = out[k];
                    let other = out[m];
                    let d = (parent.position - other.foot).dot(&other.normal);
                    if !(0.0..radius).contains(&d) {
                        continue;
                    }
                    let foot = parent.position - d * other.normal;
                    let position = parent.position - 2.0 * d * other.normal;
                    out.push(BoundaryPoint {
                        position,
                        foot,
                        normal: other.normal,
                        source: i as u32,
                        distance: d,
                        segment: other.segment,
                        parent: k as u32,
                        slip: false,
                    });
                }
            }
        }
    }
}
