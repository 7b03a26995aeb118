//! `ProbeState`: the DEM's probes between samples — the wall's band profile read from the sampled
//! wall contacts (now, at the end of storage, averaged over the discharge, binned in time), the
//! section stress, the contacts' overlaps, and the velocity grid with its discharge average.

use super::contact_state::{OverlapStats, WallHit};
use super::system::BodyState;
use crate::probes::{
    SectionAverage, SectionSample, VelocityAccumulator, WallAverage, WallBands, filling_state, flow_channel,
};
use crate::scene::Geometry;
use crate::snapshot::{FillingState, Snapshot, VelocityGrid, WallHistory, WallProfile};

/// The discharge's wall and section averages start this long after the outlet opened, s: the
/// switch from the filling's to the flowing state is left out.
const DISCHARGE_AVERAGE_FROM_S: f64 = 0.2;

/// What the DEM's probes have gathered: pressures (Pa), heights (m), speeds (m/s), overlaps as
/// fractions of the smaller radius, energies (J, modelled sector).
pub(super) struct ProbeState {
    /// The wall's bands (`probes::WallBands`) the sampled contacts are binned into.
    bands: WallBands,
    /// The wall profile of the last sample, and the one at the end of storage.
    wall_now: WallProfile,
    wall_filling: Option<WallProfile>,
    /// Wall profiles averaged over the discharge.
    wall_avg: WallAverage,
    /// Wall normal pressure through the discharge, binned in time.
    wall_history: WallHistory,
    /// K and the mobilised wall friction of the stored bed (`probes::filling_state`).
    filling_state: Option<FillingState>,
    /// The discharge's mean section stress (beside `wall_avg`).
    section_avg: SectionAverage,
    /// The velocity grid of the last sample, the discharge's average grid and the samples in it.
    vel_now: VelocityGrid,
    vel_avg: VelocityAccumulator,
    vel_avg_samples: usize,
    /// Overlaps summed over the samples (the largest: of the last sample), and the largest seen.
    overlap: OverlapStats,
    overlap_max_seen: f64,
    /// Kinetic energy of the bodies at the last sample, J (modelled sector).
    ke_last: f64,
}

impl ProbeState {
    /// Probes over the wall's `bands` that have gathered nothing yet, the discharge's velocity
    /// averaged on `vel_avg`'s grid.
    pub(super) fn new(bands: WallBands, vel_avg: VelocityAccumulator) -> ProbeState {
        ProbeState {
            bands,
            wall_now: WallProfile::default(),
            wall_filling: None,
            wall_avg: WallAverage::default(),
            wall_history: WallHistory::default(),
            filling_state: None,
            section_avg: SectionAverage::default(),
            vel_now: VelocityGrid::default(),
            vel_avg,
            vel_avg_samples: 0,
            overlap: OverlapStats::default(),
            overlap_max_seen: 0.0,
            ke_last: 0.0,
        }
    }

    /// Reads a sampled step: its silo-wall contacts into the band profile, its overlaps into their
    /// statistics, its kinetic energy `ke` (J), and the `bodies`' velocities into a fresh grid
    /// `grid` (and, while `discharging`, into the discharge's average).
    pub(super) fn take_sample(
        &mut self,
        hits: &[WallHit],
        stats: OverlapStats,
        ke: f64,
        bodies: impl Iterator<Item = BodyState>,
        mut grid: VelocityAccumulator,
        discharging: bool,
    ) {
        self.bands.clear();
        for h in hits {
            self.bands.add(h.z, h.normal, h.shear, h.slip);
        }
        self.wall_now = self.bands.profile();
        self.overlap.sum_ratio += stats.sum_ratio;
        self.overlap.contacts += stats.contacts;
        self.overlap.max_ratio = stats.max_ratio;
        self.overlap_max_seen = self.overlap_max_seen.max(stats.max_ratio);
        self.ke_last = ke;
        for b in bodies {
            let (p, v) = (b.pos, b.vel);
            let r = (p.x * p.x + p.y * p.y).sqrt();
            let v_r = if r > 0.0 { (p.x * v.x + p.y * v.y) / r } else { 0.0 };
            grid.add(r, p.z, v_r, v.z, 1.0);
            if discharging {
                self.vel_avg.add(r, p.z, v_r, v.z, 1.0);
            }
        }
        if discharging {
            self.vel_avg_samples += 1;
        }
        self.vel_now = grid.grid();
    }

    /// Ends the storage: the last sample's wall profile becomes the filling's, and with the
    /// section's mean vertical stress `section` (the wall profile's bands) the filling state.
    pub(super) fn end_storage(&mut self, g: &Geometry, section: &[SectionSample]) {
        self.wall_filling = Some(self.wall_now.clone());
        self.filling_state = filling_state(g, &self.wall_now, section);
    }

    /// Whether a discharge sample `since_open` s after the outlet opened goes into the discharge's
    /// averages (and so needs the section's stress).
    pub(super) fn averages_due(since_open: f64) -> bool {
        since_open > DISCHARGE_AVERAGE_FROM_S
    }

    /// A discharge sample `since_open` s after the outlet opened: into the wall's history, and
    /// with the section's stress `section` (given when `averages_due`) into the averages.
    pub(super) fn add_discharge_sample(&mut self, since_open: f64, section: Option<&[SectionSample]>) {
        if let Some(section) = section {
            self.wall_avg.add(&self.wall_now);
            self.section_avg.add(section);
        }
        self.wall_history.add(since_open, &self.wall_now);
    }

    /// Mean overlap over the sampled contacts, as a fraction of the smaller radius (0 before one).
    pub(super) fn mean_overlap(&self) -> f64 {
        if self.overlap.contacts > 0 { self.overlap.sum_ratio / self.overlap.contacts as f64 } else { 0.0 }
    }

    /// The largest overlap seen on a sample, as a fraction of the smaller radius.
    pub(super) fn overlap_max_seen(&self) -> f64 {
        self.overlap_max_seen
    }

    /// Kinetic energy at the last sample, J (modelled sector).
    pub(super) fn ke_last(&self) -> f64 {
        self.ke_last
    }

    /// Writes the wall profiles, the filling and discharge states, the wall history and the
    /// velocity grid (the discharge's average, or the last sample's before one) with the flow
    /// channel read from it by the relative-velocity criterion `rcv` into `s`; returns the
    /// stagnant volume, m³, once the discharge's average holds a sample.
    pub(super) fn write_snapshot(&self, s: &mut Snapshot, g: &Geometry, rcv: f64) -> Option<f64> {
        s.wall_now = self.wall_now.clone();
        s.wall_filling = self.wall_filling.clone();
        s.wall_discharge_avg = self.wall_avg.mean();
        s.filling_state = self.filling_state.clone();
        s.discharge_state =
            s.wall_discharge_avg.as_ref().and_then(|w| filling_state(g, w, &self.section_avg.mean()));
        s.wall_history = self.wall_history.clone();
        let grid = if self.vel_avg_samples > 0 { self.vel_avg.grid() } else { self.vel_now.clone() };
        let fc = flow_channel(&grid, rcv, 1e-3);
        s.flow_channel = fc.boundary;
        s.fcb_wall_z_m = fc.wall_intersection_z;
        s.velocity = Some(grid);
        (self.vel_avg_samples > 0).then_some(fc.stagnant_volume_m3)
    }
}
