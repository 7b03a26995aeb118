//! The flow channel boundary by the velocity-ratio criterion (RCV; Wang, Lu & Ooi 2015 §4,
//! docs/theory.md §6): a point flows if |v| / v_ref ≥ RCV, v_ref the largest speed at the same
//! level — the centre-line speed.

use crate::snapshot::VelocityGrid;

/// The flow channel found in a velocity grid.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowChannel {
    /// Boundary (r, z) m, one point per grid row that holds material, bottom to top.
    pub boundary: Vec<[f64; 2]>,
    /// Where the flow channel meets the wall, m: the lowest row whose flowing zone reaches the
    /// outermost cell with material above a row with stagnant solid beside the channel. A hopper's
    /// narrow bottom rows flow from the axis to the wall without that being the channel meeting
    /// the wall, so a bottom run of such rows is passed over when a row above has stagnant solid;
    /// when every row reaches the wall (mass flow) it is the lowest row.
    pub wall_intersection_z: Option<f64>,
    /// Volume of material that does not flow, m³ (full circle).
    pub stagnant_volume_m3: f64,
}

/// Applies the RCV criterion row by row. `min_ref_speed` (m/s) ignores rows that barely move.
pub fn flow_channel(grid: &VelocityGrid, rcv: f64, min_ref_speed: f64) -> FlowChannel {
    let dr = grid.r_max / grid.nr as f64;
    let dz = grid.z_max / grid.nz as f64;
    let mut boundary = Vec::new();
    let mut wall_z = None;
    // the lowest row that reaches the wall, and whether a row with stagnant solid came yet
    let mut first_meeting = None;
    let mut seen_stagnant = false;
    let mut stagnant = 0.0;
    for iz in 0..grid.nz {
        let row = iz * grid.nr..(iz + 1) * grid.nr;
        let speed: Vec<f64> =
            row.clone().map(|k| (grid.v_r[k].powi(2) + grid.v_z[k].powi(2)).sqrt()).collect();
        let v_ref = speed.iter().copied().filter(|s| s.is_finite()).fold(0.0, f64::max);
        let last_material = speed.iter().rposition(|s| s.is_finite());
        let Some(last) = last_material else { continue };
        let z = (iz as f64 + 0.5) * dz;
        let ring = |ir: usize| 2.0 * std::f64::consts::PI * (ir as f64 + 0.5) * dr * dr * dz;
        if v_ref < min_ref_speed {
            stagnant += (0..=last).filter(|&ir| speed[ir].is_finite()).map(ring).sum::<f64>();
            continue;
        }
        // Outermost flowing cell (the channel is taken as connected to the axis).
        let outer = speed.iter().rposition(|s| s.is_finite() && *s >= rcv * v_ref).unwrap_or(0);
        boundary.push([(outer as f64 + 1.0) * dr, z]);
        if outer < last {
            seen_stagnant = true;
        } else if first_meeting.is_none() {
            first_meeting = Some(z - 0.5 * dz);
        }
        if outer >= last && seen_stagnant && wall_z.is_none() {
            wall_z = Some(z - 0.5 * dz);
        }
        stagnant += (outer + 1..=last)
            .filter(|&ir| speed[ir].is_finite() && speed[ir] < rcv * v_ref)
            .map(ring)
            .sum::<f64>();
    }
    let wall_intersection_z = if seen_stagnant { wall_z } else { first_meeting };
    FlowChannel { boundary, wall_intersection_z, stagnant_volume_m3: stagnant }
}

/// Where the flow channel met the wall over a run's velocity windows once the flow was steady.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyWallIntersection {
    /// Median height over the windows whose channel met the wall, m.
    pub median_m: f64,
    /// Least height over those windows, m.
    pub min_m: f64,
    /// Greatest height over those windows, m.
    pub max_m: f64,
    /// Windows counted (from the steady start on).
    pub windows: usize,
    /// Windows counted whose channel met the wall.
    pub met: usize,
}

/// Where a run's steady flow is taken to start, s after the outlet opened: once the first fifth
/// of the discharge so far has passed (the end of the last window `(t_end s, z m)`, by 5).
pub fn steady_start_s(windows: &[(f64, Option<f64>)]) -> f64 {
    0.2 * windows.last().map_or(0.0, |w| w.0)
}

/// The wall intersections of the windows `(t_end s, z m)` that ended at `steady_from_s` or later:
/// one window can read far from the others (the medium Edinburgh mesh's last 2 s window read
/// 0.30 m after windows of 0.45–0.93 m), so a run reports their median and range. `None` when no
/// window from then on met the wall.
pub fn steady_wall_intersection(
    windows: &[(f64, Option<f64>)],
    steady_from_s: f64,
) -> Option<SteadyWallIntersection> {
    let counted: Vec<Option<f64>> =
        windows.iter().filter(|(t, _)| *t >= steady_from_s).map(|&(_, z)| z).collect();
    let mut z: Vec<f64> = counted.iter().flatten().copied().filter(|z| z.is_finite()).collect();
    if z.is_empty() {
        return None;
    }
    z.sort_by(f64::total_cmp);
    let k = z.len();
    let median_m = if k % 2 == 1 { z[k / 2] } else { 0.5 * (z[k / 2 - 1] + z[k / 2]) };
    Some(SteadyWallIntersection { median_m, min_m: z[0], max_m: z[k - 1], windows: counted.len(), met: k })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Windows before the steady start are left out, a window that did not meet the wall counts
    /// as a window but not in the median, and the median of an even count is the mean of the
    /// middle two.
    #[test]
    fn the_steady_wall_intersection_is_the_median_of_the_windows_from_the_steady_start() {
        let w = [(2.0, Some(0.1)), (4.0, Some(0.9)), (6.0, None), (8.0, Some(0.5)), (10.0, Some(0.7))];
        let s = steady_wall_intersection(&w, 4.0).unwrap();
        assert_eq!((s.windows, s.met), (4, 3));
        assert_eq!((s.median_m, s.min_m, s.max_m), (0.7, 0.5, 0.9));
        let s = steady_wall_intersection(&w[..4], 1.0).unwrap();
        assert!((s.median_m - 0.5).abs() < 1e-15 && s.min_m == 0.1);
        assert_eq!(steady_wall_intersection(&w, 11.0), None);
        assert_eq!(steady_wall_intersection(&[(3.0, None)], 0.0), None);
    }

    /// A plug of speed 1 m/s for r < 0.15 m inside a bin of radius 0.5 m: the boundary lies at 0.15 m
    /// in every row, nothing reaches the wall, and the stagnant annulus has volume π (0.5² − 0.15²) h.
    #[test]
    fn a_central_plug_gives_its_radius_and_the_annulus_volume() {
        let (nr, nz) = (10, 4);
        let mut v_z = vec![0.0; nr * nz];
        for iz in 0..nz {
            for ir in 0..3 {
                v_z[iz * nr + ir] = -1.0;
            }
        }
        let grid = VelocityGrid { nr, nz, r_max: 0.5, z_max: 1.0, v_r: vec![0.0; nr * nz], v_z };
        let fc = flow_channel(&grid, 0.001, 1e-9);
        assert_eq!(fc.boundary.len(), 4);
        assert!(fc.boundary.iter().all(|p| (p[0] - 0.15).abs() < 1e-12));
        assert_eq!(fc.wall_intersection_z, None);
        let expected = std::f64::consts::PI * (0.25 - 0.0225) * 1.0;
        assert!((fc.stagnant_volume_m3 - expected).abs() < 1e-9 * expected.max(1.0));
    }

    /// A hopper in funnel flow (rows of 0.25 m): the two bottom rows flow from the axis to the wall
    /// (the narrow hopper), the next two carry stagnant solid at the wall, the top two flow full
    /// width. The channel meets the wall at 1.0 m, not at the outlet; with the stagnant rows gone
    /// (mass flow) it meets it at the bottom.
    #[test]
    fn a_hoppers_narrow_bottom_rows_are_not_the_channel_meeting_the_wall() {
        let (nr, nz) = (4, 6);
        let mut v_z = vec![-1.0; nr * nz];
        for iz in 2..4 {
            v_z[iz * nr + 3] = 0.0;
        }
        let grid = VelocityGrid { nr, nz, r_max: 0.4, z_max: 1.5, v_r: vec![0.0; nr * nz], v_z: v_z.clone() };
        let fc = flow_channel(&grid, 0.01, 1e-9);
        assert_eq!(fc.wall_intersection_z, Some(1.0));
        let all = VelocityGrid {
            nr,
            nz,
            r_max: 0.4,
            z_max: 1.5,
            v_r: vec![0.0; nr * nz],
            v_z: vec![-1.0; nr * nz],
        };
        assert_eq!(flow_channel(&all, 0.01, 1e-9).wall_intersection_z, Some(0.0));
    }
}
