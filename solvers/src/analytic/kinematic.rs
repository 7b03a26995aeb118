//! The kinematic model of funnel flow (Nedderman & Tüzün 1979): where the flow channel runs and
//! where it meets the wall (the effective transition), with the widening an insert gives it.
//!
//! Point-outlet solution v = Q/(4πBz) exp(−r²/(4Bz)) ⇒ the RCV boundary is the paraboloid
//! r_b(z) = √(4 B z ln(1/RCV)) (docs/theory.md §6). An insert of radius r_i at height h_i splits the
//! flow: above it the channel starts from the insert's rim, r_b = r_i + √(4 B (z − h_i) ln(1/RCV)),
//! which is Johanson's reason for inserts — a wider channel that meets the wall lower down.
//! This is a teaching model (B ≈ 2–3 grain diameters), not a design rule.

/// Default kinematic constant B as a multiple of the grain diameter (docs/theory.md §6: B ≈ 2–3 d).
pub const B_PER_GRAIN_DIAMETER: f64 = 2.5;

/// Nedderman & Tüzün (1979): RCV boundary radius at height `dz` above a point source, m.
pub fn paraboloid_radius(b: f64, rcv: f64, dz: f64) -> f64 {
    (4.0 * b * dz.max(0.0) * (1.0 / rcv).ln()).sqrt()
}

/// The flow channel of the kinematic model in a silo of wall radius `wall(z)`, from the outlet
/// (z = 0, radius `r_outlet`) to the surface `z_top`, with an optional insert (r_i, h_i).
/// Returns the boundary polyline (r, z) and the effective transition — the height above which the
/// channel touches the wall all the way up (near a hopper outlet the channel fills the hopper, then
/// leaves stagnant solid beside it, then meets the wall again) — both in m.
pub fn flow_channel(
    wall: impl Fn(f64) -> f64,
    r_outlet: f64,
    z_top: f64,
    b: f64,
    rcv: f64,
    insert: Option<(f64, f64)>,
    points: usize,
) -> (Vec<[f64; 2]>, Option<f64>) {
    let n = points.max(2);
    let mut line = Vec::with_capacity(n);
    let mut meets = None;
    for i in 0..n {
        let z = z_top * i as f64 / (n - 1) as f64;
        let mut r = r_outlet + paraboloid_radius(b, rcv, z);
        if let Some((r_i, h_i)) = insert
            && z > h_i
        {
            r = r.max(r_i + paraboloid_radius(b, rcv, z - h_i));
        }
        let w = wall(z);
        if r < w {
            meets = None;
        } else if meets.is_none() {
            meets = Some(z);
        }
        line.push([r.min(w), z]);
    }
    (line, meets)
}
