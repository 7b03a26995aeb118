//! `AnalyticModel`: the analytic rung applied to one `Scene` — wall pressures at any height, the
//! preset's levels and a height grid, flow pattern and discharge rate, as one `AnalyticReport`.

use serde::Serialize;

use super::discharge_rate::{self, BEVERLOO_C, BEVERLOO_K, OLDAL_DELTA, STAGNANT_ANGLE_DEG};
use super::drucker_prager::{self, DruckerPrager, Match};
use super::en1991::{self, DischargeFactors, PatchLoads, Slenderness};
use super::flow_pattern::{self, FlowPattern};
use super::hopper::{self, HopperClass, HopperState};
use super::janssen::{self, JanssenPressures};
use super::kinematic;
use super::wall_stress::{self, MembraneStress};
use crate::scene::Scene;

/// Where a height lies in the silo.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Region {
    /// In the hopper, below the transition.
    Hopper,
    /// On the vertical wall (or over a flat floor), up to the solid surface.
    Cylinder,
    /// Above the solid surface: no pressure.
    AboveSolid,
}

/// The analytic wall loads at one height, SI units (Pa, N/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPoint {
    /// Height above the outlet plane, m.
    pub z: f64,
    /// Where the height lies: hopper, cylinder or above the solid.
    pub region: Region,
    /// Janssen with the scene's K and filling μ (cylinder only).
    pub janssen: Option<JanssenPressures>,
    /// Janssen with the discharge K (if given) and discharge μ (cylinder only), p_hf, Pa.
    pub janssen_discharge_p_hf: Option<f64>,
    /// EN 1991-4 filling normal pressure (p_hf on the wall, p_nf in the hopper), Pa.
    pub en_fill: f64,
    /// EN 1991-4 discharge normal pressure (p_he, p_ne), Pa.
    pub en_discharge: f64,
    /// EN 1991-4 filling wall friction (p_wf, p_tf), Pa.
    pub en_fill_friction: f64,
    /// EN 1991-4 discharge wall friction (p_we, p_te), Pa.
    pub en_discharge_friction: f64,
    /// Mean vertical stress in the solid at this height (filling), Pa.
    pub p_v: f64,
    /// Wall membrane stresses under the EN discharge pressure, where the scene gives a wall.
    pub wall_stress: Option<MembraneStress>,
    /// Insert-aware discharge pressure from the kinematic flow channel, Pa: the EN discharge
    /// pressure where the channel touches the wall (above the effective transition), the filling
    /// pressure where stagnant solid shields the wall.
    pub kinematic_discharge: f64,
}

/// The hopper part of the analytic model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopperModel {
    /// Steep or shallow, EN 1991-4 (6.1).
    pub class: HopperClass,
    /// Apex half-angle β, degrees.
    pub beta_deg: f64,
    /// Apex-to-transition height h_h, m.
    pub h_h: f64,
    /// Height of the outlet plane above the virtual apex, m.
    pub x_outlet: f64,
    /// Mean vertical stress at the transition p_vft = C_b p_vf(h_c), Pa (C_b = 1.0).
    pub p_vft: f64,
    /// Pressure ratio F_f and exponent n of filling, EN 1991-4 §6.3.2 / §6.4.
    pub filling: HopperState,
    /// Pressure ratio F_e and exponent n of discharge, EN 1991-4 §6.3.3 (a shallow hopper's is
    /// its filling state, §6.4.3).
    pub discharge: HopperState,
}

/// The analytic rung set up for one scene. Uses the scene's mean K and μ (no characteristic
/// factors), so that the curves compare directly with the simulated rungs.
#[derive(Debug, Clone)]
pub struct AnalyticModel {
    /// The scene it was set up for.
    pub scene: Scene,
    /// Bulk unit weight γ, N/m³.
    pub gamma: f64,
    /// Cross-section area over perimeter A/U of the cylinder, m (d_c / 4).
    pub a_over_u: f64,
    /// Lateral pressure ratio K of filling (the scene's, or EN 1991-4 (4.7)).
    pub k: f64,
    /// Wall friction coefficient μ of filling on the vertical wall.
    pub mu: f64,
    /// Aspect ratio h_c / d_c: fill height over cylinder diameter.
    pub hc_over_dc: f64,
    /// EN 1991-4 §5.1 slenderness class by `hc_over_dc`.
    pub slenderness: Slenderness,
    /// EN 1991-4 discharge factors C_h and C_w for the slenderness.
    pub factors: DischargeFactors,
    /// Janssen characteristic depth z_o = A / (K μ U), m, EN 1991-4 (5.5).
    pub z_o: f64,
    /// Janssen asymptotic horizontal pressure p_ho = γ K z_o, Pa, EN 1991-4 (5.4).
    pub p_ho: f64,
    /// The hopper's model (`None` for a flat floor).
    pub hopper: Option<HopperModel>,
    /// Mass or funnel flow by the Jenike boundary (Leung et al. 2019).
    pub flow_pattern: FlowPattern,
    /// Jenike critical half-angle θ_c, degrees.
    pub critical_half_angle_deg: f64,
    /// Beverloo's discharge rate with the Rose–Tanaka factor, kg/s (Beverloo et al. 1961, C 0.58,
    /// k 1.5).
    pub beverloo_kg_s: f64,
    /// Rose–Tanaka factor on Beverloo's rate (Rose & Tanaka 1959): 1 for a flat floor or a hopper
    /// half-angle of at least 90° − φ_d (45°).
    pub rose_tanaka: f64,
    /// Oldal's free-fall arch discharge rate, kg/s (Oldal et al. 2012, Adv. Powder Technol. 23).
    pub oldal_kg_s: f64,
    /// The bulk's Mohr–Coulomb φ, c matched to Drucker–Prager (Abaqus plane strain with the
    /// scene's dilation angle).
    pub drucker_prager: DruckerPrager,
    /// EN 1991-4 patch loads, where the scene gives a patch load factor C_op.
    pub patch: Option<PatchLoads>,
    /// Kinematic-model flow channel boundary (r, z), m, bottom to top.
    pub flow_channel: Vec<[f64; 2]>,
    /// Where the kinematic flow channel meets the wall, m (the effective transition).
    pub effective_transition: Option<f64>,
    /// Kinematic constant B used, m.
    pub kinematic_b: f64,
    /// Where the scene leaves the closed forms' range (a narrow outlet, a narrow silo, an insert),
    /// in words.
    pub warnings: Vec<String>,
}

impl AnalyticModel {
    /// Sets up the analytic rung for a validated scene.
    pub fn new(scene: &Scene) -> Self {
        let g = &scene.geometry;
        let b = &scene.bulk;
        let gamma = b.unit_weight();
        let d_c = g.diameter();
        let a_over_u = janssen::area_over_perimeter_circle(d_c);
        let k = b.k_filling();
        let mu = b.wall_friction_filling;
        let h_c = g.fill_height();
        let hc_over_dc = h_c / d_c;
        let slenderness = Slenderness::of(hc_over_dc);
        let factors = en1991::discharge_factors(hc_over_dc);
        let z_o = janssen::characteristic_depth(a_over_u, k, mu);
        let p_ho = janssen::asymptotic_pressure(gamma, a_over_u, k, mu);
        let vertical_at_transition =
            en1991::wall_filling(slenderness, a_over_u, gamma, k, mu, d_c, b.repose_angle(), h_c).p_vf;
        let hopper = g.hopper_half_angle().map(|beta| {
            let tb = beta.to_radians().tan();
            let mu_h = b.mu_hopper();
            HopperModel {
                class: HopperClass::of(beta, k, mu_h),
                beta_deg: beta,
                h_h: g.radius_m / tb,
                x_outlet: 0.5 * g.outlet_diameter() / tb,
                p_vft: vertical_at_transition,
                filling: hopper::filling(beta, k, mu_h),
                discharge: hopper::discharge(beta, k, mu_h, b.friction_angle_deg),
            }
        });
        let phi_w = match g.hopper_half_angle() {
            Some(_) => b.mu_hopper().atan().to_degrees(),
            None => b.wall_friction_filling.atan().to_degrees(),
        };
        let critical =
            flow_pattern::jenike_critical_half_angle(b.friction_angle_deg, phi_w.min(b.friction_angle_deg));
        let pattern = flow_pattern::flow_pattern(
            g.hopper_half_angle(),
            b.friction_angle_deg,
            phi_w.min(b.friction_angle_deg),
        );
        let rho_b = b.density();
        let d0 = g.outlet_diameter();
        let d = b.grain_diameter_m;
        let rose_tanaka =
            g.hopper_half_angle().map_or(1.0, |t| discharge_rate::rose_tanaka(t, STAGNANT_ANGLE_DEG));
        let beverloo_kg_s = discharge_rate::beverloo(BEVERLOO_C, rho_b, d0, BEVERLOO_K, d) * rose_tanaka;
        let oldal_kg_s = discharge_rate::oldal(OLDAL_DELTA, rho_b, d0, d);
        let drucker_prager = drucker_prager::from_mohr_coulomb(
            b.friction_angle_deg,
            b.cohesion_pa,
            Match::PlaneStrain { dilation_deg: b.dilation_angle_deg },
        );
        let patch = b.patch_load_factor.map(|c_op| {
            // EN 1991-4 §5.2.1.2: patch reference depth z_p = min(z_o, 0.5 h_c); centric filling, e = 0.
            let z_p = z_o.min(0.5 * h_c);
            let p_hf =
                en1991::wall_filling(slenderness, a_over_u, gamma, k, mu, d_c, b.repose_angle(), z_p).p_hf;
            en1991::patch_loads(c_op, hc_over_dc, 0.0, d_c, p_hf, factors.c_h * p_hf)
        });
        let kinematic_b = kinematic::B_PER_GRAIN_DIAMETER * d;
        let (flow_channel, effective_transition) = flow_channel_of(scene, pattern, kinematic_b);
        let warnings = range_warnings(scene);
        AnalyticModel {
            flow_channel,
            effective_transition,
            kinematic_b,
            scene: scene.clone(),
            gamma,
            a_over_u,
            k,
            mu,
            hc_over_dc,
            slenderness,
            factors,
            z_o,
            p_ho,
            hopper,
            flow_pattern: pattern,
            critical_half_angle_deg: critical,
            beverloo_kg_s,
            rose_tanaka,
            oldal_kg_s,
            drucker_prager,
            patch,
            warnings,
        }
    }

    /// Analytic wall loads at height z above the outlet plane, m.
    pub fn at(&self, z: f64) -> WallPoint {
        let g = &self.scene.geometry;
        let b = &self.scene.bulk;
        let surface = g.surface_z();
        let transition = g.transition_z();
        let wall = self.scene.wall.as_ref();
        if z > surface {
            return WallPoint {
                z,
                region: Region::AboveSolid,
                janssen: None,
                janssen_discharge_p_hf: None,
                en_fill: 0.0,
                en_discharge: 0.0,
                en_fill_friction: 0.0,
                en_discharge_friction: 0.0,
                p_v: 0.0,
                wall_stress: wall.map(|_| MembraneStress { hoop: 0.0, axial: 0.0 }),
                kinematic_discharge: 0.0,
            };
        }
        if z >= transition || self.hopper.is_none() {
            let depth = surface - z;
            let j = janssen::janssen(self.a_over_u, self.gamma, self.k, self.mu, depth);
            let k_e = b.lateral_pressure_ratio_discharge.unwrap_or(self.k);
            let j_e = janssen::janssen(self.a_over_u, self.gamma, k_e, b.wall_friction_discharge, depth);
            let en = en1991::wall_filling(
                self.slenderness,
                self.a_over_u,
                self.gamma,
                self.k,
                self.mu,
                g.diameter(),
                b.repose_angle(),
                depth,
            );
            let p_he = self.factors.c_h * en.p_hf;
            // Vertical equilibrium of the solid above z: U n_z + A p_vf = γ A z  ⇒  n_z = (A/U)(γ z − p_vf).
            let n_z = self.a_over_u * (self.gamma * depth - en.p_vf);
            return WallPoint {
                z,
                region: Region::Cylinder,
                janssen: Some(j),
                janssen_discharge_p_hf: Some(j_e.p_hf),
                en_fill: en.p_hf,
                en_discharge: p_he,
                en_fill_friction: en.p_wf,
                en_discharge_friction: self.factors.c_w * en.p_wf,
                p_v: en.p_vf,
                wall_stress: wall
                    .map(|w| wall_stress::membrane(p_he, self.factors.c_w * n_z, g.radius_m, w.thickness_m)),
                kinematic_discharge: if self.flows_against_wall(z) { p_he } else { en.p_hf },
            };
        }
        let h = self.hopper.as_ref().expect("hopper present below the transition");
        let x = z + h.x_outlet;
        let fill = hopper::pressures(&h.filling, self.gamma, h.h_h, h.p_vft, x);
        let dis = hopper::pressures(&h.discharge, self.gamma, h.h_h, h.p_vft, x);
        let r = g.wall_radius_at(z);
        WallPoint {
            z,
            region: Region::Hopper,
            janssen: None,
            janssen_discharge_p_hf: None,
            en_fill: fill.p_n,
            en_discharge: dis.p_n,
            en_fill_friction: fill.p_t,
            en_discharge_friction: dis.p_t,
            p_v: fill.p_v,
            // Conical membrane: σ_θ = p_n r / (t cos β); the meridional stress is not computed here.
            wall_stress: wall.map(|w| MembraneStress {
                hoop: dis.p_n * r / (w.thickness_m * h.beta_deg.to_radians().cos()),
                axial: f64::NAN,
            }),
            kinematic_discharge: if self.flows_against_wall(z) { dis.p_n } else { fill.p_n },
        }
    }

    /// Whether the kinematic flow channel touches the wall at height z (above the effective
    /// transition).
    pub fn flows_against_wall(&self, z: f64) -> bool {
        self.effective_transition.is_some_and(|zt| z >= zt)
    }

    /// Kinematic-model flow channel boundary (r, z), m, bottom to top.
    pub fn flow_channel(&self) -> Vec<[f64; 2]> {
        self.flow_channel.clone()
    }

    /// Where the kinematic flow channel meets the wall, m.
    pub fn effective_transition_z(&self) -> Option<f64> {
        self.effective_transition
    }

    /// Evenly spaced heights from the outlet plane to the solid surface (n ≥ 2 points).
    pub fn grid_heights(&self, n: usize) -> Vec<f64> {
        let top = self.scene.geometry.surface_z();
        let n = n.max(2);
        (0..n).map(|i| top * i as f64 / (n - 1) as f64).collect()
    }
}

/// The kinematic flow channel of `scene` for its flow pattern, (r, z) points from the outlet up,
/// m, and the effective transition's height, m: the wall itself for mass flow, else the kinematic
/// model's channel (`kinematic_b`, m, its diffusion length), widened by an insert.
fn flow_channel_of(scene: &Scene, pattern: FlowPattern, kinematic_b: f64) -> (Vec<[f64; 2]>, Option<f64>) {
    let g = &scene.geometry;
    let d0 = g.outlet_diameter();
    if pattern == FlowPattern::Mass {
        // Mass flow: the whole hopper and cylinder flow; the channel is the wall itself.
        let top = g.surface_z();
        let line = (0..=40).map(|i| top * i as f64 / 40.0).map(|z| [g.wall_radius_at(z), z]).collect();
        (line, Some(0.0))
    } else {
        let insert = g.insert.as_ref().map(|i| (0.5 * i.diameter_m, i.height_m));
        kinematic::flow_channel(
            |z| g.wall_radius_at(z),
            0.5 * d0,
            g.surface_z(),
            kinematic_b,
            scene.numerics.rcv,
            insert,
            81,
        )
    }
}

/// The scene's departures from the closed forms' range: an outlet under six grains (Beverloo and
/// Oldal), a silo under 2.5 outlets wide (Beverloo's wall-free flow), an insert (EN 1991-4 has no
/// insert loads).
fn range_warnings(scene: &Scene) -> Vec<String> {
    let g = &scene.geometry;
    let (d_c, d0, d) = (g.diameter(), g.outlet_diameter(), scene.bulk.grain_diameter_m);
    let mut warnings = Vec::new();
    if d0 < 6.0 * d {
        warnings.push(format!(
            "outlet is {:.1} grain diameters (< 6): Beverloo/Oldal out of range, arching or jamming likely",
            d0 / d
        ));
    }
    if d_c < 2.5 * d0 {
        warnings.push("silo diameter < 2.5 outlet diameters: Beverloo's wall-free assumption fails".into());
    }
    if g.insert.is_some() {
        warnings.push(
            "EN 1991-4 has no insert loads: the insert moves only the kinematic flow-channel curve".into(),
        );
    }
    warnings
}
