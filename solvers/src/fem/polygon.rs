//! Plane geometry of the (r, z) half-plane shared by the mesh, the remap, the walls and the
//! insert: a polygon's first moment (its volume of revolution per radian) and the closest point
//! of a polyline.

/// First moment ∫ r dA (volume per radian, m³/rad) of a polygon, signed (counter-clockwise positive):
/// (1/6) Σ (r_i + r_{i+1}) (r_i z_{i+1} − r_{i+1} z_i).
#[inline]
pub fn polygon_moment(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for k in 0..n {
        let a = p[k];
        let b = p[(k + 1) % n];
        s += (a[0] + b[0]) * (a[0] * b[1] - b[0] * a[1]);
    }
    s / 6.0
}

/// Closest point to x on a polyline whose solid lies on the left of each segment, the unit
/// normal there pointing from the solid into the rigid body, and the signed gap (positive: x in
/// the solid, off the surface; negative: penetration), m.
pub fn polyline_closest(points: &[[f64; 2]], x: [f64; 2]) -> ([f64; 2], [f64; 2], f64) {
    let mut best = (f64::INFINITY, [0.0; 2], [1.0, 0.0]);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let t = [b[0] - a[0], b[1] - a[1]];
        let len2 = t[0] * t[0] + t[1] * t[1];
        if len2 <= 0.0 {
            continue;
        }
        let s = (((x[0] - a[0]) * t[0] + (x[1] - a[1]) * t[1]) / len2).clamp(0.0, 1.0);
        let c = [a[0] + s * t[0], a[1] + s * t[1]];
        let d2 = (x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2);
        if d2 < best.0 {
            // the right-hand normal of the segment: out of the solid on its left
            let l = len2.sqrt();
            best = (d2, c, [t[1] / l, -t[0] / l]);
        }
    }
    let (_, c, n) = best;
    let gap = (c[0] - x[0]) * n[0] + (c[1] - x[1]) * n[1];
    (c, n, gap)
}
