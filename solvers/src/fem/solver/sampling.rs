//! What the rung measures: energies, the wall pressure profile from the contact forces, the
//! velocity field and the flow channel.

use super::element_state::ElementState;
use super::node_state::NodeState;
use super::probe_state::ProbeState;
use super::{FemSolver, Phase, quad_coords};
use crate::fem::ale;
use crate::fem::element::Kinematics;
use crate::fem::material::DruckerPragerMaterial;
use crate::fem::mesh::Mesh;
use crate::probes::{SectionSample, SectionStress, WallBands};
use crate::scene::{GRAVITY, Geometry};
use crate::snapshot::WarningKind;
use crate::snapshot::{FemMetrics, Material, Rung, RungMetrics, Snapshot};
use std::f64::consts::PI;

impl FemSolver {
    /// Kinetic, elastic strain and hourglass energy, J (full ring; `energies`).
    pub(super) fn energies(&self) -> (f64, f64, f64) {
        let FemSolver { nodes, elements, quads, mat, opts, .. } = self;
        energies(nodes, elements, quads, mat, opts.hourglass)
    }

    /// Turns the accumulated wall contact forces into a wall pressure profile (`sample_wall`).
    pub(super) fn sample_wall(&mut self) {
        let FemSolver { probes, scene, mesh, nodes, .. } = self;
        sample_wall(probes, &scene.geometry, mesh, nodes);
    }

    /// The section's mean vertical stress in the wall profile's bands (`section_stress`).
    pub(super) fn section_stress(&self) -> Vec<SectionSample> {
        let FemSolver { scene, quads, nodes, elements, .. } = self;
        section_stress(&scene.geometry, quads, nodes, elements)
    }

    /// The height of the highest wall node that carries solid, m (`top_wall_z`).
    pub(super) fn top_wall_z(&self) -> f64 {
        let FemSolver { mesh, nodes, .. } = self;
        top_wall_z(mesh, nodes)
    }

    /// Closes the velocity window now and opens the next (`ProbeState::close_velocity_window`).
    pub(super) fn close_velocity_window(&mut self) {
        let since_open = match self.phase {
            Phase::Discharging { since } => Some(self.t - since),
            _ => None,
        };
        let fresh = ProbeState::velocity_grid_for(&self.scene.geometry, self.mesh.nr);
        self.probes.close_velocity_window(self.scene.numerics.rcv, since_open, self.t, fresh);
    }

    pub(super) fn every_sample(&mut self) {
        self.sample_wall();
        match self.phase {
            Phase::Capturing { .. } => self.probes.add_capture_sample(),
            Phase::Discharging { since } => {
                let section = self.probes.section_due().then(|| self.section_stress());
                self.probes.add_discharge_sample(self.t - since, section.as_deref());
                self.discharge.append_sample(self.t - since);
                sample_velocity(&mut self.probes, &self.quads, &self.nodes, &self.elements);
                self.advect_tracers();
                if self.probes.velocity_window_due(self.t, self.opts.fcb_window_s) {
                    self.close_velocity_window();
                }
            }
            _ => {}
        }
    }

    /// The mesh as a field (`field_frame`).
    pub(super) fn field_frame(&self) -> crate::snapshot::FieldFrame {
        let FemSolver { t, mesh, quads, nodes, elements, .. } = self;
        field_frame(*t, mesh, quads, nodes, elements)
    }

    /// The rung's state as the front ends and the probes read it.
    pub(super) fn build_snapshot(&self) -> Snapshot {
        let mut s = Snapshot::empty(Rung::Fem, &self.scene.name);
        s.stage = self.stage();
        s.time_s = self.t;
        s.steps = self.steps;
        s.wall_time_s = self.wall_time.as_secs_f64();
        s.steps_per_s = self.recent_rate;
        s.time_step_s = self.dt;
        s.discharged_fraction = self.discharged_fraction();
        let filled = self.discharge.mass_total();
        s.mass_total_kg = if filled > 0.0 { filled } else { self.mass_in_mesh() };
        self.probes.write_snapshot(&mut s, &self.scene.geometry);
        s.end = self.end;
        s.material = mesh_material(&self.quads, &self.nodes, &self.elements);
        s.tracers = self.tracers();
        s.discharge_series = self.discharge.series().to_vec();
        s.warnings = self.warnings.clone();
        if self.counters.surface_avalanches() > 0 {
            s.warnings.raise(WarningKind::SurfaceAvalanche, format!(
                "free surface steeper than the angle of repose ({:.0}°) evened out in {} of {} ALE remaps (mass-conserving avalanche)",
                self.scene.bulk.repose_angle(),
                self.counters.surface_avalanches(),
                self.counters.remaps().max(self.counters.surface_avalanches())
            ));
        }
        if self.counters.split_remaps() > 0 {
            s.warnings.raise(WarningKind::SplitRemaps, format!(
                "{} of {} ALE remaps split into pieces: a face swept more than {} of its donor element (a squashed element)",
                self.counters.split_remaps(),
                self.counters.remaps(),
                ale::PIECE_COURANT
            ));
        }
        s.metrics = RungMetrics::Fem(Box::new(self.metrics()));
        s
    }

    /// The rung's figures: its cost, subcycling, time step and the element that sets it,
    /// energies, mass balance, remaps, loads and the discharge's reference rate.
    fn metrics(&self) -> FemMetrics {
        let wall = self.wall_time.as_secs_f64();
        let (ke, el, hg) = self.energies();
        // where the stable step is set: the element's (i, j), density and length
        let e = self.dt_element.min(self.quads.len() - 1);
        let (r, z) = self.coords(e);
        let k = Kinematics::of(&r, &z);
        let with_insert = self.mesh.cut.is_some();
        let (insert_now, insert_filling, insert_discharge) = self.probes.insert_loads();
        let (stagnant_volume, rcv_reference_speed) = self.probes.stagnant_zone();
        FemMetrics {
            elements: self.quads.len() as u64,
            element_steps: self.counters.element_steps(),
            element_steps_per_s: if wall > 0.0 { self.counters.element_steps() as f64 / wall } else { 0.0 },
            // subcycling (see `subcycle`): the highest level, and the element updates made as a
            // fraction of what stepping every element at the fine step would have made
            subcycle_levels: u32::from(self.sub.max_level),
            subcycle_overshoots: self.sub.overshoots,
            own_step_element_updates: self.sub.own_step_updates,
            element_update_fraction: self.counters.element_steps() as f64
                / (self.quads.len() as f64 * self.steps.max(1) as f64),
            stagnant_volume_m3: stagnant_volume,
            rcv_reference_speed_m_s: rcv_reference_speed,
            rcv: self.scene.numerics.rcv,
            stiffness_scale: self.scene.numerics.fem_stiffness(),
            time_step_limit_s: self.dt_limit,
            time_step_safety: self.safety,
            dt_element_i: (e % self.mesh.nr) as u64,
            dt_element_j: (e / self.mesh.nr) as u64,
            dt_element_density: self.elements.emass[e] / k.volume().max(1e-300),
            dt_element_length_m: k.characteristic_length(&r, &z),
            dt_element_dkk: self.dt_element_dkk,
            kinetic_energy_j: ke,
            elastic_energy_j: el,
            hourglass_energy_ratio: if el > 0.0 { hg / el } else { 0.0 },
            mass_in_mesh_kg: self.mass_in_mesh(),
            mass_out_kg: self.discharge.mass_out(),
            mass_balance_error: self.discharge.balance_error(self.mass_in_mesh()),
            remap_courant_max: self.ale.max_courant(),
            surface_avalanche_remaps: self.counters.surface_avalanches(),
            ale_remaps: self.counters.remaps(),
            ale_remaps_split: self.counters.split_remaps(),
            inverted_element_steps: self.counters.inverted_element_steps(),
            tracers: self.tracers.len() as u64,
            disconnected_elements: self.disconnected_now,
            support_load_n: self.probes.support_load(),
            weight_n: 2.0 * PI * GRAVITY * self.elements.emass.iter().sum::<f64>(),
            insert_load_n: with_insert.then_some(insert_now),
            insert_load_filling_n: with_insert.then_some(insert_filling),
            insert_load_discharge_n: with_insert.then_some(insert_discharge),
            last_outflow_time_s: self.discharge.last_outflow_t(),
            free_fall_arch_rate_kg_s: self.walls.outlet().flux() * self.scene.bulk.density(),
        }
    }
}

/// Bands of the FEM's wall pressure profile, outlet plane to the top of the wall.
const WALL_BANDS: usize = 120;

/// Kinetic, elastic strain and hourglass energy of `nodes` (at their inertial masses) and of the
/// active `elements` of `quads` (the material `mat`, the hourglass stiffness coefficient
/// `hourglass`), J (full ring).
fn energies(
    nodes: &NodeState,
    elements: &ElementState,
    quads: &[[usize; 4]],
    mat: &DruckerPragerMaterial,
    hourglass: f64,
) -> (f64, f64, f64) {
    let ke: f64 =
        nodes.v.iter().zip(&nodes.imass).map(|(v, m)| 0.5 * m * (v[0] * v[0] + v[1] * v[1])).sum::<f64>();
    let mut el = 0.0;
    let mut hg = 0.0;
    let m_mod = mat.p_wave_modulus();
    for e in 0..quads.len() {
        if !elements.active[e] {
            continue;
        }
        let (r, z) = quad_coords(quads[e], &nodes.x);
        let k = Kinematics::of(&r, &z);
        el += k.volume().max(0.0) * mat.elastic_energy_density(&elements.stress[e]);
        let kh = k.hourglass_stiffness(hourglass, m_mod);
        if kh > 0.0 {
            hg += 0.5 * (elements.hg[e][0].powi(2) + elements.hg[e][1].powi(2)) / kh;
        }
    }
    (2.0 * PI * ke, 2.0 * PI * el, 2.0 * PI * hg)
}

/// Turns the wall contact forces accumulated in `probes` into a wall pressure profile of the
/// silo `g` (full ring), in `WALL_BANDS` bands, and the insert's and the supports' loads
/// (`ProbeState::take_wall_sample`), from the wall nodes of `mesh` that carry solid.
fn sample_wall(probes: &mut ProbeState, g: &Geometry, mesh: &Mesh, nodes: &NodeState) {
    if !probes.has_steps() {
        return;
    }
    // bands finer than the wall's rows (each wall node's force spread over its own stretch of
    // wall), so that a level reads the pressure at its height: bands as tall as half the
    // silo's radius averaged the transition's cylinder side with the hopper below it (corn,
    // T1 with the insert: 6.36 kPa in 0.2 m bands, 3.12 resolved)
    let bands = WallBands::new(g, WALL_BANDS, 1.0);
    let stretches = wall_stretches(mesh, nodes);
    // only bands below the solid surface at the wall carry a pressure
    let top = top_wall_z(mesh, nodes);
    probes.take_wall_sample(bands, &stretches, top);
}

/// The section's mean vertical stress in the wall profile's bands of the silo `g`
/// (`probes::SectionStress`): each active element's −σ_zz times its ring volume, spread over the
/// heights it spans.
fn section_stress(
    g: &Geometry,
    quads: &[[usize; 4]],
    nodes: &NodeState,
    elements: &ElementState,
) -> Vec<SectionSample> {
    let mut section = SectionStress::new(g, WALL_BANDS, 1.0);
    for e in 0..quads.len() {
        if !elements.active[e] {
            continue;
        }
        let (r, z) = quad_coords(quads[e], &nodes.x);
        let volume = 2.0 * PI * Kinematics::of(&r, &z).volume().max(0.0);
        let (lo, hi) = (
            z.iter().copied().fold(f64::INFINITY, f64::min),
            z.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        section.add_spread(lo, hi, -elements.stress[e][1] * volume);
    }
    section.profile()
}

/// The wall nodes of `mesh` that carry solid, each with the stretch of wall it stands for: (row
/// j, z half-way to the node below or the lowest node's own, z half-way to the node above or the
/// highest node's own), m.
fn wall_stretches(mesh: &Mesh, nodes: &NodeState) -> Vec<(usize, f64, f64)> {
    let nz = mesh.nz;
    let nr = mesh.nr;
    let zs: Vec<f64> = (0..=nz).map(|j| nodes.x[mesh.node(nr, j)][1]).collect();
    let mut stretches = Vec::with_capacity(nz + 1);
    for j in 0..=nz {
        if nodes.mass[mesh.node(nr, j)] <= 0.0 {
            continue;
        }
        let lo = if j == 0 { zs[0] } else { 0.5 * (zs[j - 1] + zs[j]) };
        let hi = if j == nz { zs[nz] } else { 0.5 * (zs[j] + zs[j + 1]) };
        stretches.push((j, lo, hi));
    }
    stretches
}

/// The height of the highest wall node of `mesh` that carries solid, m (0 while none does).
fn top_wall_z(mesh: &Mesh, nodes: &NodeState) -> f64 {
    let nr = mesh.nr;
    (0..=mesh.nz)
        .rev()
        .map(|j| mesh.node(nr, j))
        .find(|&n| nodes.mass[n] > 0.0)
        .map_or(0.0, |n| nodes.x[n][1])
}

/// Adds the velocity of the active `elements` of `quads` to the `probes`' velocity window: at
/// 3 × 3 points of each element, the velocity interpolated from `nodes`, weighted by a ninth of
/// the element's mass.
fn sample_velocity(
    probes: &mut ProbeState,
    quads: &[[usize; 4]],
    nodes: &NodeState,
    elements: &ElementState,
) {
    const PTS: [f64; 3] = [-2.0 / 3.0, 0.0, 2.0 / 3.0];
    let xi = [-1.0, 1.0, 1.0, -1.0];
    let eta = [-1.0, -1.0, 1.0, 1.0];
    for e in 0..quads.len() {
        if !elements.active[e] {
            continue;
        }
        let q = quads[e];
        let w = elements.emass[e] / 9.0;
        for &a in &PTS {
            for &b in &PTS {
                let mut p = [0.0; 4];
                for n in 0..4 {
                    let sh = 0.25 * (1.0 + a * xi[n]) * (1.0 + b * eta[n]);
                    p[0] += sh * nodes.x[q[n]][0];
                    p[1] += sh * nodes.x[q[n]][1];
                    p[2] += sh * nodes.v[q[n]][0];
                    p[3] += sh * nodes.v[q[n]][1];
                }
                probes.add_velocity(p[0], p[1], p[2], p[3], w);
            }
        }
    }
}

/// The mesh at time `t`, s, as a field: `nodes` in the (r, z) half-plane of `mesh` with their
/// velocity, the active `elements` of `quads` with their stress (σ_rr, σ_zz, σ_θθ, σ_rz, Pa,
/// tension positive), pressure (−trace / 3, Pa, compression positive), equivalent plastic strain
/// and density (kg/m³).
fn field_frame(
    t: f64,
    mesh: &Mesh,
    quads: &[[usize; 4]],
    nodes: &NodeState,
    elements: &ElementState,
) -> crate::snapshot::FieldFrame {
    use crate::snapshot::{FieldArray, FieldCells, FieldFrame};
    let live: Vec<usize> = (0..quads.len()).filter(|&e| elements.active[e]).collect();
    let cells = live.iter().map(|&e| quads[e].map(|n| n as u32)).collect();
    let per_cell = |name, components, f: &dyn Fn(usize) -> Vec<f64>| FieldArray {
        name,
        components,
        values: live.iter().flat_map(|&e| f(e)).collect(),
    };
    FieldFrame {
        time_s: t,
        points: nodes.x.iter().map(|p| [p[0], 0.0, p[1]]).collect(),
        cells: FieldCells::Quads(cells),
        point_data: vec![FieldArray {
            name: "velocity",
            components: 3,
            values: nodes.v.iter().flat_map(|v| [v[0], 0.0, v[1]]).collect(),
        }],
        cell_data: vec![
            per_cell("stress", 4, &|e| elements.stress[e].to_vec()),
            per_cell("pressure", 1, &|e| {
                let s = elements.stress[e];
                vec![-(s[0] + s[1] + s[2]) / 3.0]
            }),
            per_cell("plastic_strain", 1, &|e| vec![elements.eps_p[e]]),
            per_cell("density", 1, &|e| {
                vec![elements.emass[e] / ale::element_volume(mesh, &nodes.x, e).max(1e-300)]
            }),
        ],
    }
}

/// The solid as the snapshot draws it: the positions of `nodes`, the active `elements` of
/// `quads`, and each one's speed at its centroid (the mean of its nodes' velocities), m/s.
fn mesh_material(quads: &[[usize; 4]], nodes: &NodeState, elements: &ElementState) -> Material {
    let live: Vec<[u32; 4]> =
        (0..quads.len()).filter(|&e| elements.active[e]).map(|e| quads[e].map(|n| n as u32)).collect();
    let speed = (0..quads.len())
        .filter(|&e| elements.active[e])
        .map(|e| {
            let q = quads[e];
            let (a, b) =
                q.iter().fold((0.0, 0.0), |(a, b), &n| (a + 0.25 * nodes.v[n][0], b + 0.25 * nodes.v[n][1]));
            (a * a + b * b).sqrt()
        })
        .collect();
    Material::Mesh { nodes: nodes.x.clone(), quads: live, speed_m_s: speed }
}
