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
    /// The vertical wall.
    Cylinder,
    /// The hopper cone.
    Hopper,
    /// The flat floor's annulus around the outlet.
    Floor,
    /// The outlet gate: removed to start discharge.
    Gate,
    /// A surface of the insert (its cones and underside).
    Insert,
}

/// A wall of revolution: the segment from `a` to `b`, (r, z) in m, swept about the z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    /// Which physical wall it is.
    pub kind: WallKind,
    /// One end of the segment, (r, z) m (the lower end of the silo wall's segments).
    pub a: [f64; 2],
    /// The other end, (r, z) m.
    pub b: [f64; 2],
    /// Whether bodies touch it (false once the gate is removed).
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
    /// The segment of `kind` from `a` to `b`, (r, z) m, active.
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

    /// The unit vector along the surface at the point `p`, m, in `p`'s meridian plane, pointing
    /// from the segment's end `b` to its end `a` — down the silo wall, whose segments run
    /// upwards (the cylinder from the transition, the hopper from the outlet's rim).
    pub fn meridian_tangent(&self, p: V3) -> V3 {
        let (dr, dz) = (self.a[0] - self.b[0], self.a[1] - self.b[1]);
        let len = (dr * dr + dz * dz).sqrt();
        if len <= 0.0 {
            return V3::ZERO;
        }
        let r = (p.x * p.x + p.y * p.y).sqrt();
        let (ux, uy) = if r > 1e-12 { (p.x / r, p.y / r) } else { (1.0, 0.0) };
        V3::new(dr / len * ux, dr / len * uy, dz / len)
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

/// Whether the meridian point (r, z), m, lies inside the solid that the insert's segments bound
/// together with the axis: a ray from it towards larger r crosses them an odd number of times.
pub fn inside_insert(walls: &[WallSegment], r: f64, z: f64) -> bool {
    let mut inside = false;
    for w in walls.iter().filter(|w| w.kind == WallKind::Insert) {
        let (a, b) = (w.a, w.b);
        if (a[1] > z) != (b[1] > z) {
            let r_cross = a[0] + (z - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if r_cross > r {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether a sphere of radius `radius` (m) centred at `p` would touch or stand inside the insert:
/// a body placed there would start pressed into it, or trapped within it.
pub fn blocked_by_insert(walls: &[WallSegment], p: V3, radius: f64) -> bool {
    let r = (p.x * p.x + p.y * p.y).sqrt();
    inside_insert(walls, r, p.z) || walls.iter().any(|w| w.kind == WallKind::Insert && w.distance(p) < radius)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::filling::{InsertionVolume, random_packing};

    /// The filling never places a body in or against an insert that stands in the insertion
    /// volume. It did: the classroom silo with an inverted cone (D 50 mm, widest section at
    /// 0.144 m) started bodies inside the cone, which the walls' two-sided contact then held
    /// there, pressed to 76 % of their radius. Checked against the cone's own closed form: a
    /// centre is inside for h ≤ z ≤ h + (r_w − r) tan 45°, and its distance to the cone's line and
    /// to the underside must be at least the body's radius.
    #[test]
    fn no_body_is_placed_in_or_against_the_insert() {
        let (rw, h) = (0.025, 0.144);
        let walls = [
            WallSegment::new(WallKind::Insert, [0.0, h + rw], [rw, h]),
            WallSegment::new(WallKind::Insert, [0.0, h], [rw, h]),
        ];
        let b = 0.004;
        let vol = InsertionVolume { r_max: 0.1, angle: std::f64::consts::FRAC_PI_2, z_lo: 0.125, z_hi: 0.2 };
        let placed = random_packing(&vol, b, 400, 7, |p| blocked_by_insert(&walls, p, b));
        assert_eq!(placed.len(), 400);
        let near_insert =
            placed.iter().filter(|(p, _)| (p.x * p.x + p.y * p.y).sqrt() < rw + 2.0 * b).count();
        assert!(near_insert > 10, "the test must place bodies round the insert ({near_insert})");
        for (p, _) in &placed {
            let r = (p.x * p.x + p.y * p.y).sqrt();
            let inside = r <= rw && p.z >= h && p.z <= h + (rw - r);
            assert!(!inside, "a body inside the cone at r {r:.4}, z {:.4}", p.z);
            // the cone's surface line r + z = h + r_w, for the part between the axis and the rim
            let t = (((r - 0.0) * rw - (p.z - (h + rw)) * rw) / (2.0 * rw * rw)).clamp(0.0, 1.0);
            let (qr, qz) = (t * rw, h + rw - t * rw);
            let d_cone = ((r - qr).powi(2) + (p.z - qz).powi(2)).sqrt();
            let d_under =
                if r <= rw { (p.z - h).abs() } else { ((r - rw).powi(2) + (p.z - h).powi(2)).sqrt() };
            assert!(d_cone >= b && d_under >= b, "a body against the insert: {d_cone:.4}, {d_under:.4} m");
        }
        assert!(inside_insert(&walls, 0.01, 0.15) && !inside_insert(&walls, 0.01, 0.14));
        assert!(!inside_insert(&walls, 0.03, 0.15));
    }
}
