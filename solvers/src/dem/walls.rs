//! Walls as analytic primitives: every wall of an axisymmetric silo (cylinder, hopper cone, flat
//! floor annulus, outlet gate disc, the insert's cones and underside) is a straight segment in the
//! (r, z) meridian half-plane swept about the silo axis — a cone frustum, cylinder, annulus or disc.
//!
//! The nearest point of such a surface to a sphere centre lies in the sphere's own meridian plane
//! and is the nearest point of the segment there (closed form). Segment end points give the rims
//! (outlet edge, transition, insert edge) exactly, so a sphere touching an edge gets one contact
//! with the edge, and one touching two walls in a concave corner gets one from each.

use super::math::V3;

/// Which physical wall a segment is; the silo wall (cylinder and hopper) collects wall pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallKind {
    Cylinder,
    Hopper,
    Floor,
    /// The outlet gate: removed to start discharge.
    Gate,
    Insert,
}

/// A wall of revolution: the segment from `a` to `b`, (r, z) in m, swept about the z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    pub kind: WallKind,
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub active: bool,
}

/// A sphere touching a wall.
#[derive(Debug, Clone, Copy)]
pub struct WallTouch {
    /// Overlap δ, m.
    pub overlap: f64,
    /// Unit normal from the wall towards the sphere centre.
    pub normal: V3,
    /// Contact point on the wall surface, m.
    pub point: V3,
}

impl WallSegment {
    pub fn new(kind: WallKind, a: [f64; 2], b: [f64; 2]) -> Self {
        WallSegment { kind, a, b, active: true }
    }

    /// True for the walls whose contact forces make the silo wall pressure.
    pub fn is_silo_wall(&self) -> bool {
        matches!(self.kind, WallKind::Cylinder | WallKind::Hopper)
    }

    /// Nearest point of the segment to (r, z) and the distance to it, m.
    #[inline]
    fn nearest(&self, r: f64, z: f64) -> ([f64; 2], f64) {
        let (dr, dz) = (self.b[0] - self.a[0], self.b[1] - self.a[1]);
        let len2 = dr * dr + dz * dz;
        let t = if len2 > 0.0 {
            (((r - self.a[0]) * dr + (z - self.a[1]) * dz) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [self.a[0] + t * dr, self.a[1] + t * dz];
        (q, ((r - q[0]).powi(2) + (z - q[1]).powi(2)).sqrt())
    }

    /// Distance from a point to the surface, m.
    pub fn distance(&self, p: V3) -> f64 {
        self.nearest((p.x * p.x + p.y * p.y).sqrt(), p.z).1
    }

    /// The contact of a sphere (centre `p`, radius `radius`, m), if it overlaps the surface.
    #[inline]
    pub fn touch(&self, p: V3, radius: f64) -> Option<WallTouch> {
        let r = (p.x * p.x + p.y * p.y).sqrt();
        let (q, d) = self.nearest(r, p.z);
        if d >= radius || d <= 0.0 {
            return None;
        }
        // Radial unit vector of the sphere's meridian plane (any direction on the axis).
        let (ux, uy) = if r > 1e-12 { (p.x / r, p.y / r) } else { (1.0, 0.0) };
        let point = V3::new(q[0] * ux, q[0] * uy, q[1]);
        let normal = (p - point) / d;
        Some(WallTouch { overlap: radius - d, normal, point })
    }
}
