//! The flow-correcting insert as the FEM mesh sees it: a rigid axisymmetric body on the axis whose
//! section is cut out of the structured mesh (its elements are void) and whose outline is a rigid
//! frictional surface for the solid around it (node-to-surface contact, as the walls).
//!
//! The structured mesh needs the cut to be a block of elements `i < column`, `row_bottom ≤ j <
//! row_top`: the outline therefore has a flat underside and a flat top. A cone tip on the axis is
//! cut off at a quarter of the insert's radius (the cap it removes is 1/64 of the cone's volume),
//! and a lower cone that would end in a point on the axis likewise; the run states both.

use super::polygon::{polygon_moment, polyline_closest};
use crate::scene::{Insert, InsertKind};

/// Fraction of the insert's radius at which a cone point on the axis is flattened for the mesh.
pub const FLAT_FRACTION: f64 = 0.25;

/// The insert's section in (r, z) as meshed: from the flat top down the upper cone to the widest
/// section, down the lower cone (if any) to the flat underside.
#[derive(Debug, Clone, PartialEq)]
pub struct InsertOutline {
    /// Vertices (r, z), m, from the top on the axis round the outside to the underside on the
    /// axis; the solid lies on the left of each segment (outside the insert).
    pub points: Vec<[f64; 2]>,
    /// Radius of the widest section, m.
    pub radius: f64,
    /// Height of the widest section, m.
    pub widest_z: f64,
    /// What the mesh changed of the scene's shape (for the run's warnings).
    pub simplifications: Vec<String>,
}

impl InsertOutline {
    /// The meshed outline of a scene's insert.
    pub fn of(ins: &Insert) -> InsertOutline {
        let rw = 0.5 * ins.diameter_m;
        let zw = ins.height_m;
        let flat = FLAT_FRACTION * rw;
        let tan_top = ins.top_angle_deg.to_radians().tan();
        let mut simplifications = Vec::new();
        // upper cone cut at r = flat: z = z_w + (r_w − r) tan θ_top
        let z_top = zw + (rw - flat) * tan_top;
        simplifications.push(format!(
            "the FEM mesh flattens the insert's tip at r = {:.0} mm, z = {:.3} m (the cone's top {:.1} mm cut off)",
            1e3 * flat,
            z_top,
            1e3 * flat * tan_top
        ));
        let mut points = vec![[0.0, z_top], [flat, z_top], [rw, zw]];
        if let InsertKind::ConeTopTruncatedBottom { bottom_angle_deg, bottom_diameter_m } = ins.kind {
            let tan_b = bottom_angle_deg.to_radians().tan();
            let rb_scene = 0.5 * bottom_diameter_m;
            let rb = rb_scene.max(flat);
            if rb > rb_scene {
                simplifications.push(format!(
                    "the FEM mesh gives the insert's lower cone a flat underside of r = {:.0} mm (scene: {:.0} mm)",
                    1e3 * rb,
                    1e3 * rb_scene
                ));
            }
            let zb = zw - (rw - rb) * tan_b;
            points.push([rb, zb]);
            points.push([0.0, zb]);
        } else {
            points.push([0.0, zw]);
        }
        InsertOutline { points, radius: rw, widest_z: zw, simplifications }
    }

    /// Height of the flat top, m.
    pub fn top_z(&self) -> f64 {
        self.points[0][1]
    }
    /// Height of the flat underside, m.
    pub fn bottom_z(&self) -> f64 {
        self.points[self.points.len() - 1][1]
    }
    /// Radius of the flat top, m.
    pub fn top_radius(&self) -> f64 {
        self.points[1][0]
    }
    /// Radius of the flat underside, m.
    pub fn bottom_radius(&self) -> f64 {
        self.points[self.points.len() - 2][0]
    }
    /// Heights where the outline has a corner (underside, widest section if a lower cone, top),
    /// bottom up: the mesh puts an element row boundary at each.
    pub fn corner_heights(&self) -> Vec<f64> {
        let mut z: Vec<f64> = self.points[1..self.points.len() - 1].iter().map(|p| p[1]).collect();
        z.reverse();
        z.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        z
    }

    /// Radius of the outline's outside at height z between the underside and the top, m.
    pub fn radius_at(&self, z: f64) -> f64 {
        let side = &self.points[1..self.points.len() - 1];
        // side runs downwards: top rim … underside rim
        for w in side.windows(2) {
            let (hi, lo) = (w[0], w[1]);
            if z >= lo[1] - 1e-12 && z <= hi[1] + 1e-12 {
                if hi[1] - lo[1] <= 1e-15 {
                    return hi[0].max(lo[0]);
                }
                let s = (z - lo[1]) / (hi[1] - lo[1]);
                return lo[0] + s * (hi[0] - lo[0]);
            }
        }
        if z < self.bottom_z() { self.bottom_radius() } else { self.top_radius() }
    }

    /// Whether the point (r, z) lies inside the insert.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[1] > self.bottom_z() && p[1] < self.top_z() && p[0] < self.radius_at(p[1])
    }

    /// Closest point on the outline to x, the unit normal there pointing from the solid into the
    /// insert, and the signed gap (positive: x is in the solid, off the insert; negative: inside).
    pub fn closest(&self, x: [f64; 2]) -> ([f64; 2], [f64; 2], f64) {
        polyline_closest(&self.points, x)
    }

    /// Volume of the meshed insert, m³ (Pappus: 2π ∫ r dA of the section).
    pub fn volume(&self) -> f64 {
        // the section closed along the axis is clockwise (top → rim → underside → axis)
        -2.0 * std::f64::consts::PI * polygon_moment(&self.points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;

    /// The corn insert (the CTC of docs/theory.md §5(b)): the meshed section is the scene's shape
    /// with the cone tip cut at a quarter radius; its volume is the two cones' frusta (closed form), and the normal
    /// points into the insert on every face.
    #[test]
    fn the_corn_insert_outline_is_the_scenes_double_cone_with_a_flattened_tip() {
        let s = resolve_preset("corn-hopper-insert").unwrap();
        let ins = s.geometry.insert.clone().unwrap();
        let o = InsertOutline::of(&ins);
        let t60 = 60f64.to_radians().tan();
        assert!((o.top_z() - (0.3252 + 0.075 * t60)).abs() < 1e-12);
        assert!((o.bottom_z() - (0.3252 - 0.05 * t60)).abs() < 1e-12);
        assert_eq!(o.corner_heights().len(), 3);
        // frustum volume π h (R² + R r + r²) / 3, top and bottom
        let frustum = |h: f64, a: f64, b: f64| std::f64::consts::PI * h * (a * a + a * b + b * b) / 3.0;
        let v = frustum(0.075 * t60, 0.1, 0.025) + frustum(0.05 * t60, 0.1, 0.05);
        assert!((o.volume() / v - 1.0).abs() < 1e-12, "{} vs {v}", o.volume());
        assert!((o.radius_at(0.3252) - 0.1).abs() < 1e-12);
        assert!(o.contains([0.05, 0.33]) && !o.contains([0.11, 0.33]) && !o.contains([0.01, 0.2]));
        // above the top: normal down; beside the lower cone: into the insert; below: normal up
        let (_, n, gap) = o.closest([0.01, o.top_z() + 0.01]);
        assert!(gap > 0.0 && n[1] < -0.999, "{n:?}");
        let (_, n, gap) = o.closest([0.12, 0.28]);
        assert!(gap > 0.0 && n[0] < 0.0 && n[1] > 0.0, "{n:?}");
        let (_, n, gap) = o.closest([0.02, o.bottom_z() - 0.01]);
        assert!(gap > 0.0 && n[1] > 0.999, "{n:?}");
        let (_, _, gap) = o.closest([0.05, 0.33]);
        assert!(gap < 0.0);
    }
}
