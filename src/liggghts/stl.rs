//! ASCII STL of the silo's walls: each wall of revolution (a segment in (r, z) swept about the
//! axis, as `dem::walls::WallSegment` holds it) triangulated into rows and facets.

use std::f64::consts::TAU;
use std::fmt::Write;

/// Facets per turn: 5° each, so a facet's chord lies within 0.1 % of the radius of the true
/// surface (1 − cos 2.5°).
pub const FACETS_PER_TURN: usize = 72;

/// The surface swept by the segment from `a` to `b` ((r, z), m) about the z axis, cut into `rows`
/// rings of `FACETS_PER_TURN` quads, two triangles each (one where a ring edge lies on the axis),
/// as an ASCII STL solid named `name`. Normals are left zero: LIGGGHTS computes its own.
pub fn revolve(name: &str, a: [f64; 2], b: [f64; 2], rows: usize) -> String {
    let rows = rows.max(1);
    let mut out = format!("solid {name}\n");
    let ring = |k: usize| {
        let f = k as f64 / rows as f64;
        (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)
    };
    for k in 0..rows {
        let ((r0, z0), (r1, z1)) = (ring(k), ring(k + 1));
        for i in 0..FACETS_PER_TURN {
            let (t0, t1) =
                (TAU * i as f64 / FACETS_PER_TURN as f64, TAU * (i + 1) as f64 / FACETS_PER_TURN as f64);
            let p = [
                [r0 * t0.cos(), r0 * t0.sin(), z0],
                [r0 * t1.cos(), r0 * t1.sin(), z0],
                [r1 * t1.cos(), r1 * t1.sin(), z1],
                [r1 * t0.cos(), r1 * t0.sin(), z1],
            ];
            if r0 > 0.0 {
                facet(&mut out, [p[0], p[1], p[2]]);
            }
            if r1 > 0.0 {
                facet(&mut out, [p[0], p[2], p[3]]);
            }
        }
    }
    out.push_str(&format!("endsolid {name}\n"));
    out
}

fn facet(out: &mut String, v: [[f64; 3]; 3]) {
    out.push_str("facet normal 0 0 0\n outer loop\n");
    for p in v {
        let _ = writeln!(out, "  vertex {:.9e} {:.9e} {:.9e}", p[0], p[1], p[2]);
    }
    out.push_str(" endloop\nendfacet\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The triangulated cone's area approaches the frustum's lateral area π (r1 + r2) s from below
    /// as chords do (ratio sin(π/n)/(π/n) = 0.99968 for 72 facets), and a disc's facets meet at
    /// the axis without degenerate triangles.
    #[test]
    fn a_revolved_segment_has_the_area_of_its_surface_of_revolution() {
        let area = |stl: &str| {
            let v: Vec<[f64; 3]> = stl
                .lines()
                .filter_map(|l| l.trim().strip_prefix("vertex "))
                .map(|l| {
                    let x: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
                    [x[0], x[1], x[2]]
                })
                .collect();
            v.chunks(3)
                .map(|t| {
                    let (u, w) = (
                        [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]],
                        [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]],
                    );
                    let c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
                    0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
                })
                .sum::<f64>()
        };
        let n = FACETS_PER_TURN as f64;
        let chord = (std::f64::consts::PI / n).sin() / (std::f64::consts::PI / n);
        let (r1, r2, h) = (0.03, 0.1, 0.12);
        let exact = std::f64::consts::PI * (r1 + r2) * ((r2 - r1).powi(2) + h * h).sqrt();
        let cone = area(&revolve("hopper", [r1, 0.0], [r2, h], 4));
        assert!((cone / exact - chord).abs() < 2e-3, "{} vs {}", cone / exact, chord);
        let disc = revolve("gate", [0.0, 0.0], [0.03, 0.0], 1);
        assert_eq!(disc.matches("facet normal").count(), FACETS_PER_TURN);
        assert!(
            (area(&disc) / (std::f64::consts::PI * 0.03 * 0.03) - (TAU / n).sin() / (TAU / n)).abs() < 1e-9
        );
    }
}
