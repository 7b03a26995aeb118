//! `ProbeState`: the FEM's probes between samples — the wall and support forces accumulated per
//! band since the last sample, the wall profiles read from them (now, at the end of storage,
//! averaged over the discharge, binned in time), the insert's load, and the velocity window with
//! the flow channel and stagnant zone read from it.

use std::f64::consts::PI;

use crate::probes::{
    SectionAverage, SectionSample, VelocityAccumulator, WallAverage, WallBands, filling_state, flow_channel,
};
use crate::scene::Geometry;
use crate::snapshot::{FillingState, Snapshot, VelocityGrid, WallHistory, WallProfile};

/// The discharge's section stress is averaged over every this many wall samples.
const SECTION_EVERY: u64 = 10;

/// What the FEM's probes have gathered: forces per radian while they accumulate (N/rad), loads of
/// the full ring (N), pressures (Pa), speeds (m/s), heights (m).
pub(super) struct ProbeState {
    /// Normal and shear contact force on each wall node (by row) summed over the steps since the
    /// last sample, N/rad, and the number of steps summed.
    acc_n: Vec<f64>,
    acc_s: Vec<f64>,
    acc_count: u64,
    /// Σ normal force × slip speed of each wall node over the same steps, N/rad m/s.
    acc_slip: Vec<f64>,
    /// Vertical force of the solid on the insert accumulated since the last wall sample, N/rad (the
    /// radial part cancels round the ring).
    insert_force_z: f64,
    /// Upward force of all rigid surfaces (walls, floor, closed outlet, insert) on the solid
    /// accumulated since the last wall sample, N/rad; and its last sample, N (full ring).
    support_force: f64,
    support_load_now: f64,
    /// Downward force of the solid on the insert over the last wall sample, N (full ring).
    insert_load_now: f64,
    /// Sums and counts of the insert load over the filling capture and over the discharge.
    insert_load_fill: (f64, u64),
    insert_load_discharge: (f64, u64),
    /// The wall profile of the last sample, and the one at the end of storage.
    wall_now: WallProfile,
    wall_filling: Option<WallProfile>,
    /// K and the mobilised wall friction of the stored solid (`probes::filling_state`).
    filling_state: Option<FillingState>,
    /// The discharge's mean section stress (beside `discharge_avg`), of every
    /// `SECTION_EVERY`-th discharge sample, and the discharge samples taken.
    section_avg: SectionAverage,
    discharge_samples: u64,
    /// Wall profiles averaged over the end-of-storage capture and over the discharge.
    capture: WallAverage,
    discharge_avg: WallAverage,
    /// Wall normal pressure through the discharge, binned in time.
    wall_history: WallHistory,
    /// The velocity grid averaged over the current window (opened at `velocity_window_start`, s),
    /// and the last closed window's grid.
    velocity_window: VelocityAccumulator,
    velocity_window_start: f64,
    velocity: Option<VelocityGrid>,
    /// The flow channel boundary read from the last grid, (r, z) bottom to top, and where it meets
    /// the wall.
    flow_channel: Vec<[f64; 2]>,
    fcb_wall_z: Option<f64>,
    /// Each closed velocity window's wall intersection: (end after the outlet opened, s; m).
    fcb_windows: Vec<(f64, Option<f64>)>,
    /// Volume of the solid that does not flow, m³ (full ring), and the reference speed of the
    /// relative-velocity criterion that decides it, m/s.
    stagnant_volume: f64,
    rcv_reference_speed: f64,
}

impl ProbeState {
    /// Probes over `wall_nodes` wall nodes (one a mesh row, outlet plane up) that have gathered
    /// nothing yet, the velocity averaged on `velocity_window`'s grid from t = 0.
    pub(super) fn new(wall_nodes: usize, velocity_window: VelocityAccumulator) -> ProbeState {
        ProbeState {
            acc_n: vec![0.0; wall_nodes],
            acc_s: vec![0.0; wall_nodes],
            acc_slip: vec![0.0; wall_nodes],
            acc_count: 0,
            insert_force_z: 0.0,
            support_force: 0.0,
            support_load_now: 0.0,
            insert_load_now: 0.0,
            insert_load_fill: (0.0, 0),
            insert_load_discharge: (0.0, 0),
            wall_now: WallProfile::default(),
            wall_filling: None,
            filling_state: None,
            section_avg: SectionAverage::default(),
            discharge_samples: 0,
            capture: WallAverage::default(),
            discharge_avg: WallAverage::default(),
            wall_history: WallHistory::default(),
            velocity_window,
            velocity_window_start: 0.0,
            velocity: None,
            flow_channel: Vec::new(),
            fcb_wall_z: None,
            fcb_windows: Vec::new(),
            stagnant_volume: 0.0,
            rcv_reference_speed: 0.0,
        }
    }

    /// An empty velocity grid over the silo `g` meshed with `mesh_columns` element columns: twice
    /// as many grid columns (at least 10), rows of about the same size up to the higher of the
    /// wall's top and the fill's surface (20 to 400 rows).
    pub(super) fn velocity_grid_for(g: &Geometry, mesh_columns: usize) -> VelocityAccumulator {
        let z_grid = g.top_z().max(g.surface_z());
        let nr_g = (2 * mesh_columns).max(10);
        // (at most 400 rows, as the DEM's grid: a very slender silo would ask for millions)
        let nz_g = ((z_grid / g.radius_m * nr_g as f64) / 2.0).round().clamp(20.0, 400.0) as usize;
        VelocityAccumulator::new(nr_g, nz_g, g.radius_m, z_grid)
    }

    /// Adds wall node `j`'s contact on a step: its normal force (compression positive) and its
    /// shear force (positive upwards on the solid), N/rad, each already weighted by the fine steps
    /// the node's step stands for, and its slip along the wall (m/s, positive downwards).
    #[inline]
    pub(super) fn add_wall_contact(&mut self, j: usize, normal: f64, shear: f64, slip: f64) {
        self.acc_n[j] += normal;
        self.acc_slip[j] += normal * slip;
        // friction on the wall, positive downwards (the solid drags the wall down)
        self.acc_s[j] -= shear;
    }

    /// Adds a step's (or a subcycled cycle's) forces of the insert (vertical, on the solid) and
    /// of all rigid surfaces (upward, on the solid), N/rad.
    pub(super) fn add_step_forces(&mut self, insert_z: f64, support: f64) {
        self.insert_force_z += insert_z;
        self.support_force += support;
    }

    /// Counts one fine step into the accumulation the next sample divides by.
    #[inline]
    pub(super) fn count_step(&mut self) {
        self.acc_count += 1;
    }

    /// Whether any step has been accumulated since the last sample.
    pub(super) fn has_steps(&self) -> bool {
        self.acc_count > 0
    }

    /// Turns the forces accumulated since the last sample into the readings — the wall profile
    /// in `bands` (empty, full ring), the insert's and the supports' loads (N) — and clears the
    /// accumulation. `stretches` holds each wall node that carries solid as (row, lowest z,
    /// highest z of the wall it stands for, m); only the bands below `top_z` (the solid's top at
    /// the wall, m) or with a pressure are kept. Does nothing before a step has been accumulated.
    pub(super) fn take_wall_sample(
        &mut self,
        mut bands: WallBands,
        stretches: &[(usize, f64, f64)],
        top_z: f64,
    ) {
        if self.acc_count == 0 {
            return;
        }
        let inv = 2.0 * PI / self.acc_count as f64;
        for &(j, lo, hi) in stretches {
            let slip = if self.acc_n[j] > 0.0 { self.acc_slip[j] / self.acc_n[j] } else { f64::NAN };
            bands.add_spread(lo, hi, self.acc_n[j] * inv, self.acc_s[j] * inv, slip);
        }
        let mut p = bands.profile();
        p.samples.retain(|s| s.z_m <= top_z + 1e-9 || s.p_normal_pa != 0.0);
        self.wall_now = p;
        self.insert_load_now = -self.insert_force_z * inv;
        self.insert_force_z = 0.0;
        self.support_load_now = self.support_force * inv;
        self.support_force = 0.0;
        self.acc_n.iter_mut().for_each(|x| *x = 0.0);
        self.acc_s.iter_mut().for_each(|x| *x = 0.0);
        self.acc_slip.iter_mut().for_each(|x| *x = 0.0);
        self.acc_count = 0;
    }

    /// Starts the end-of-storage capture: its average of wall profiles restarts empty.
    pub(super) fn start_capture(&mut self) {
        self.capture = WallAverage::default();
    }

    /// Adds the last sample to the end-of-storage capture (wall profile and insert load).
    pub(super) fn add_capture_sample(&mut self) {
        self.capture.add(&self.wall_now);
        self.insert_load_fill.0 += self.insert_load_now;
        self.insert_load_fill.1 += 1;
    }

    /// Ends the capture: its mean profile becomes the filling (end-of-storage) wall profile, and
    /// with the section's mean vertical stress `section` (the wall profile's bands) the filling
    /// state.
    pub(super) fn end_capture(&mut self, g: &Geometry, section: &[SectionSample]) {
        self.wall_filling = self.capture.mean();
        self.filling_state = self.wall_filling.as_ref().and_then(|w| filling_state(g, w, section));
    }

    /// Whether the next discharge sample should bring the section's stress (every
    /// `SECTION_EVERY`-th: a time average needs no more, and the section costs a pass over the
    /// elements).
    pub(super) fn section_due(&self) -> bool {
        self.discharge_samples.is_multiple_of(SECTION_EVERY)
    }

    /// Adds the last sample, taken `since_open_s` s after the outlet opened, to the discharge's
    /// average and time history of the wall profile, to its insert load and, with the section's
    /// mean vertical stress `section` then (when it was due), to the discharge's section average.
    pub(super) fn add_discharge_sample(&mut self, since_open_s: f64, section: Option<&[SectionSample]>) {
        self.discharge_avg.add(&self.wall_now);
        if let Some(section) = section {
            self.section_avg.add(section);
        }
        self.discharge_samples += 1;
        self.wall_history.add(since_open_s, &self.wall_now);
        self.insert_load_discharge.0 += self.insert_load_now;
        self.insert_load_discharge.1 += 1;
    }

    /// Drops what the discharge averaged (a diverged run's averages are not a result).
    pub(super) fn drop_discharge_results(&mut self) {
        self.discharge_avg = WallAverage::default();
        self.wall_history = WallHistory::default();
        self.section_avg = SectionAverage::default();
    }

    /// Adds a velocity sample (r, z in m; v_r, v_z in m/s) of weight `w` (a mass) to the window.
    #[inline]
    pub(super) fn add_velocity(&mut self, r: f64, z: f64, vr: f64, vz: f64, w: f64) {
        self.velocity_window.add(r, z, vr, vz, w);
    }

    /// The current velocity window restarts its time at `t_s` (its grid kept as it is).
    pub(super) fn restart_velocity_window_at(&mut self, t_s: f64) {
        self.velocity_window_start = t_s;
    }

    /// Whether the current velocity window, at `t_s`, has lasted `window_s` s or longer.
    pub(super) fn velocity_window_due(&self, t_s: f64, window_s: f64) -> bool {
        t_s - self.velocity_window_start >= window_s
    }

    /// Whether any cell of the current velocity window holds a velocity.
    pub(super) fn velocity_window_holds_flow(&self) -> bool {
        self.velocity_window.grid().v_r.iter().any(|v| v.is_finite())
    }

    /// Closes the velocity window at `t_s` and opens `fresh` from then: the window's grid is read
    /// for the flow channel by the relative-velocity criterion `rcv` (its boundary, wall
    /// intersection, stagnant volume, and the reference speed: the fastest cell in the row where
    /// the boundary meets the wall, or the lowest row), recorded against `since_open_s` (s after
    /// the outlet opened; `None` before it opened, then not recorded).
    pub(super) fn close_velocity_window(
        &mut self,
        rcv: f64,
        since_open_s: Option<f64>,
        t_s: f64,
        fresh: VelocityAccumulator,
    ) {
        let grid = self.velocity_window.grid();
        let fc = flow_channel(&grid, rcv, 1e-7);
        self.fcb_wall_z = fc.wall_intersection_z;
        if let Some(since) = since_open_s {
            self.fcb_windows.push((since, fc.wall_intersection_z));
        }
        self.stagnant_volume = fc.stagnant_volume_m3;
        self.flow_channel = fc.boundary;
        // reference: the centre-line (row-maximum) speed in the row where the boundary meets the
        // wall, or the lowest row with material
        let dz = grid.z_max / grid.nz as f64;
        let row = self.fcb_wall_z.map_or(0, |z| ((z / dz) as usize).min(grid.nz - 1));
        self.rcv_reference_speed = (0..grid.nr)
            .map(|i| {
                let k = row * grid.nr + i;
                (grid.v_r[k].powi(2) + grid.v_z[k].powi(2)).sqrt()
            })
            .filter(|s| s.is_finite())
            .fold(0.0, f64::max);
        self.velocity = Some(grid);
        self.velocity_window = fresh;
        self.velocity_window_start = t_s;
    }

    /// Writes the probes' readings into the snapshot: the wall profiles (now, filling, discharge
    /// mean, history), the filling and discharge states of the silo `g`, the last velocity grid
    /// and the flow channel with its windows.
    pub(super) fn write_snapshot(&self, s: &mut Snapshot, g: &Geometry) {
        s.wall_now = self.wall_now.clone();
        s.wall_filling = self.wall_filling.clone();
        s.filling_state = self.filling_state.clone();
        s.discharge_state =
            self.discharge_avg.mean().and_then(|w| filling_state(g, &w, &self.section_avg.mean()));
        s.wall_discharge_avg = self.discharge_avg.mean();
        s.wall_history = self.wall_history.clone();
        s.velocity = self.velocity.clone();
        s.flow_channel = self.flow_channel.clone();
        s.fcb_wall_z_m = self.fcb_wall_z;
        s.fcb_windows = self.fcb_windows.clone();
    }

    /// The insert's load, N (full ring): over the last sample, and its means over the
    /// end-of-storage capture and over the discharge (NaN where no sample was taken).
    pub(super) fn insert_loads(&self) -> (f64, f64, f64) {
        let mean = |(sum, n): (f64, u64)| if n > 0 { sum / n as f64 } else { f64::NAN };
        (self.insert_load_now, mean(self.insert_load_fill), mean(self.insert_load_discharge))
    }

    /// The upward load of all rigid surfaces on the solid over the last sample, N (full ring).
    pub(super) fn support_load(&self) -> f64 {
        self.support_load_now
    }

    /// The volume of the solid that does not flow, m³ (full ring), and the reference speed of the
    /// relative-velocity criterion, m/s, from the last closed velocity window.
    pub(super) fn stagnant_zone(&self) -> (f64, f64) {
        (self.stagnant_volume, self.rcv_reference_speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Bottom;

    /// A flat-bottomed cylinder 0.5 m in radius and 1.2 m tall: in 120 bands each band is
    /// Δ = 0.01 m tall with a wall area of 2π R Δ.
    fn cylinder() -> Geometry {
        Geometry {
            radius_m: 0.5,
            cylinder_height_m: 1.2,
            fill_height_m: None,
            bottom: Bottom::Flat { outlet_diameter_m: 0.1 },
            insert: None,
        }
    }
    const BANDS: usize = 120;
    const DZ: f64 = 0.01;

    /// The stretches of wall nodes at the band edges z_j = j Δ (j = 0 … `top`): each node stands
    /// for the wall half-way to its neighbours, the ends for the half-stretch inside.
    fn stretches(top: usize) -> Vec<(usize, f64, f64)> {
        (0..=top)
            .map(|j| {
                let z = j as f64 * DZ;
                let lo = if j == 0 { 0.0 } else { z - 0.5 * DZ };
                let hi = if j == top { z } else { z + 0.5 * DZ };
                (j, lo, hi)
            })
            .collect()
    }

    /// Forces that stay the same over 7 steps, f = 3 N/rad normal and s = 0.4 N/rad shear on each
    /// of the 121 wall nodes, are read as the closed form: an interior band takes half of each of
    /// its two nodes, 2π f over 2π R Δ, so p = f / (R Δ) = 600 Pa and a shear of −s / (R Δ) = −80
    /// Pa; an end band takes a whole end node and half the next, 1.5 times that. The insert's and
    /// the supports' loads are the mean per radian times 2π.
    #[test]
    fn steady_wall_forces_read_as_the_pressure_of_their_bands() {
        let g = cylinder();
        let mut p = ProbeState::new(BANDS + 1, ProbeState::velocity_grid_for(&g, 5));
        assert!(!p.has_steps());
        let (f, s, w, u) = (3.0, 0.4, 2.5, 7.0);
        for _ in 0..7 {
            for j in 0..=BANDS {
                p.add_wall_contact(j, f, s, 0.0);
            }
            p.add_step_forces(-w, u);
            p.count_step();
        }
        p.take_wall_sample(WallBands::new(&g, BANDS, 1.0), &stretches(BANDS), 1.2);
        let band = f / (g.radius_m * DZ);
        let samples = &p.wall_now.samples;
        assert_eq!(samples.len(), BANDS);
        for (i, b) in samples.iter().enumerate() {
            let end = if i == 0 || i == BANDS - 1 { 1.5 } else { 1.0 };
            assert!((b.z_m - (i as f64 + 0.5) * DZ).abs() < 1e-12, "band {i} at {}", b.z_m);
            assert!((b.p_normal_pa / (end * band) - 1.0).abs() < 1e-12, "band {i}: {} Pa", b.p_normal_pa);
            assert!((b.p_shear_pa / (-end * band * s / f) - 1.0).abs() < 1e-12, "band {i}: {}", b.p_shear_pa);
        }
        let (insert, _, _) = p.insert_loads();
        assert!((insert / (2.0 * PI * w) - 1.0).abs() < 1e-12, "{insert}");
        assert!((p.support_load() / (2.0 * PI * u) - 1.0).abs() < 1e-12, "{}", p.support_load());
        assert!(!p.has_steps());
    }

    /// A sample reads only the steps since the previous one: a step at twice the force after a
    /// sample reads twice the pressure, and with the solid's top at the wall at 0.6 m (the nodes
    /// up to row 60 carrying solid) the bands above it are dropped but for the one that takes the
    /// upper half of node 60's stretch: 61 bands.
    #[test]
    fn a_sample_clears_the_accumulation_and_drops_the_bands_above_the_solid() {
        let g = cylinder();
        let mut p = ProbeState::new(BANDS + 1, ProbeState::velocity_grid_for(&g, 5));
        let f = 3.0;
        for j in 0..=BANDS {
            p.add_wall_contact(j, f, 0.0, 0.0);
        }
        p.count_step();
        p.take_wall_sample(WallBands::new(&g, BANDS, 1.0), &stretches(BANDS), 1.2);
        for j in 0..=60 {
            p.add_wall_contact(j, 2.0 * f, 0.0, 0.0);
        }
        p.count_step();
        p.take_wall_sample(WallBands::new(&g, BANDS, 1.0), &stretches(BANDS)[..=60], 0.6);
        let samples = &p.wall_now.samples;
        assert_eq!(samples.len(), 61, "{:?}", samples.last());
        let band = 2.0 * f / (g.radius_m * DZ);
        assert!((samples[30].p_normal_pa / band - 1.0).abs() < 1e-12, "{}", samples[30].p_normal_pa);
        // a sample with no step since the last one changes nothing
        let before = p.wall_now.clone();
        p.take_wall_sample(WallBands::new(&g, BANDS, 1.0), &stretches(BANDS), 1.2);
        assert_eq!(p.wall_now, before);
    }

    /// The capture's mean is the filling profile: two captured samples of the same forces give
    /// that profile, and the mean insert load over them is the load of each.
    #[test]
    fn the_capture_averages_its_samples_into_the_filling_profile() {
        let g = cylinder();
        let mut p = ProbeState::new(BANDS + 1, ProbeState::velocity_grid_for(&g, 5));
        p.start_capture();
        for _ in 0..2 {
            for j in 0..=BANDS {
                p.add_wall_contact(j, 3.0, 0.0, 0.0);
            }
            p.add_step_forces(-1.0, 0.0);
            p.count_step();
            p.take_wall_sample(WallBands::new(&g, BANDS, 1.0), &stretches(BANDS), 1.2);
            p.add_capture_sample();
        }
        p.end_capture(&g, &[]);
        let filling = p.wall_filling.clone().unwrap();
        for (a, b) in filling.samples.iter().zip(&p.wall_now.samples) {
            assert!((a.p_normal_pa / b.p_normal_pa - 1.0).abs() < 1e-12 && a.z_m == b.z_m);
        }
        let (_, fill, discharge) = p.insert_loads();
        assert!((fill / (2.0 * PI) - 1.0).abs() < 1e-12, "{fill}");
        assert!(discharge.is_nan());
    }
}
