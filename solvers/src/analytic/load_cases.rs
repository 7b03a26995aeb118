//! EN 1991-4's characteristic load cases for a scene that names a stored solid of Table E.1
//! (`bulk.solid`): the vertical wall's maximum normal pressure, maximum wall friction and maximum
//! vertical load, and the hopper's filling and discharge pressures, each with the upper or lower
//! K, μ and φ_i of EN 1991-4 Table 3.1, the unit weight γ_u, the discharge factors, the patch
//! load and the action assessment class — beside the mean-value curves the simulated rungs are
//! compared with (`AnalyticModel`). SI units: Pa, m, N/m³, kg.

use super::en1991::{self, DischargeFactors, PatchLoads, Slenderness};
use super::hopper::{self, HopperClass};
use super::janssen;
use crate::scene::stored_solids::{DEFAULT_WALL_TYPE, StoredSolid, WallType, stored_solid};
use crate::scene::{GRAVITY, Scene};

/// Which property takes its upper or its lower characteristic value (EN 1991-4 Table 3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extreme {
    /// The lower value, mean / a.
    Lower,
    /// The upper value, mean × a.
    Upper,
}

/// One load case of EN 1991-4 Table 3.1: what it maximises and the extremes it takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CaseSpec {
    /// What the case maximises, in words (also its key in `analytic --json`).
    pub name: &'static str,
    /// The extreme of the wall friction coefficient μ.
    pub mu: Extreme,
    /// The extreme of the lateral pressure ratio K.
    pub k: Extreme,
    /// The extreme of the angle of internal friction φ_i.
    pub phi: Extreme,
}

use Extreme::{Lower, Upper};

/// EN 1991-4 Table 3.1, the vertical walls' three cases.
pub const WALL_CASES: [CaseSpec; 3] = [
    CaseSpec { name: "max_normal_pressure", mu: Lower, k: Upper, phi: Lower },
    CaseSpec { name: "max_wall_friction", mu: Upper, k: Upper, phi: Lower },
    CaseSpec { name: "max_vertical_load", mu: Lower, k: Lower, phi: Upper },
];

/// EN 1991-4 Table 3.1, the hopper's two cases.
pub const HOPPER_CASES: [CaseSpec; 2] = [
    CaseSpec { name: "hopper_filling", mu: Lower, k: Lower, phi: Lower },
    CaseSpec { name: "hopper_discharge", mu: Lower, k: Lower, phi: Upper },
];

/// EN 1991-4 (6.3): the bottom load magnifier C_b for action assessment classes 2 and 3 and a
/// solid not prone to dynamic loads.
pub const C_B: f64 = 1.0;

/// The values one case takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseValues {
    /// Lateral pressure ratio K.
    pub k: f64,
    /// Wall friction coefficient μ (on the hopper wall too).
    pub mu: f64,
    /// Angle of internal friction φ_i, degrees.
    pub phi_deg: f64,
}

impl CaseValues {
    fn of(spec: &CaseSpec, solid: &StoredSolid, wall: WallType) -> CaseValues {
        let pick = |b: crate::scene::stored_solids::Bounds, e: Extreme| match e {
            Lower => b.lower,
            Upper => b.upper,
        };
        CaseValues {
            k: pick(solid.lateral_pressure_ratio(), spec.k),
            mu: pick(solid.wall_friction_bounds(wall), spec.mu),
            phi_deg: pick(solid.friction_angle(), spec.phi),
        }
    }
}

/// The vertical wall's loads of one case at one height above the outlet plane, Pa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallLoad {
    /// Height above the outlet plane, m.
    pub z_m: f64,
    /// Filling normal pressure p_hf.
    pub p_hf: f64,
    /// Filling wall friction p_wf.
    pub p_wf: f64,
    /// Filling mean vertical stress p_vf.
    pub p_vf: f64,
    /// Discharge normal pressure p_he = C_h p_hf.
    pub p_he: f64,
    /// Discharge wall friction p_we = C_w p_wf.
    pub p_we: f64,
}

/// One vertical-wall case: its values, its Janssen constants and its loads.
#[derive(Debug, Clone, PartialEq)]
pub struct WallCase {
    /// Which case.
    pub spec: CaseSpec,
    /// The K, μ and φ_i it takes.
    pub values: CaseValues,
    /// Janssen's characteristic depth z_o = A / (K μ U), m, EN 1991-4 (5.5).
    pub z_o_m: f64,
    /// Its loads at the bottom of the vertical wall (the transition, or the floor).
    pub at_bottom: WallLoad,
    /// Its loads at the requested heights in the cylinder, bottom to top.
    pub profile: Vec<WallLoad>,
}

/// The hopper's loads of one case at one height, Pa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopperLoad {
    /// Height above the outlet plane, m.
    pub z_m: f64,
    /// Mean vertical stress p_v.
    pub p_v: f64,
    /// Wall normal pressure p_n.
    pub p_n: f64,
    /// Wall friction p_t.
    pub p_t: f64,
}

/// One hopper case.
#[derive(Debug, Clone, PartialEq)]
pub struct HopperCase {
    /// Which case.
    pub spec: CaseSpec,
    /// The K, μ and φ_i it takes.
    pub values: CaseValues,
    /// Steep or shallow by EN 1991-4 (6.1) with this case's K and μ.
    pub class: HopperClass,
    /// The pressure ratio F (F_f or F_e).
    pub f: f64,
    /// The vertical stress at the transition it starts from, p_vft = C_b p_vf(h_c) of the
    /// maximum vertical load case, Pa (EN 1991-4 (6.2)).
    pub p_vft: f64,
    /// Its loads at the requested heights in the hopper, bottom to top.
    pub profile: Vec<HopperLoad>,
    /// The largest normal pressure of the profile, Pa.
    pub max_p_n: f64,
}

/// EN 1991-4 Table 2.1's action assessment class from the stored mass (a centric silo: the
/// eccentricity criteria do not apply).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssessmentClass {
    /// Below 100 t.
    Aac1,
    /// From 100 to 10 000 t.
    Aac2,
    /// Above 10 000 t.
    Aac3,
}

impl AssessmentClass {
    /// The class of a silo that holds `tonnes`.
    pub fn of(tonnes: f64) -> AssessmentClass {
        if tonnes < 100.0 {
            AssessmentClass::Aac1
        } else if tonnes > 10_000.0 {
            AssessmentClass::Aac3
        } else {
            AssessmentClass::Aac2
        }
    }

    /// 1, 2 or 3.
    pub fn number(self) -> u8 {
        match self {
            AssessmentClass::Aac1 => 1,
            AssessmentClass::Aac2 => 2,
            AssessmentClass::Aac3 => 3,
        }
    }
}

/// A scene's EN 1991-4 load cases.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCases {
    /// The Table E.1 row they come from.
    pub solid: &'static StoredSolid,
    /// The wall type of the wall friction.
    pub wall_type: WallType,
    /// The unit weight every case takes, γ_u, N/m³.
    pub gamma_upper_n_m3: f64,
    /// The stored mass at γ_u, t.
    pub stored_mass_t: f64,
    /// Its action assessment class.
    pub class: AssessmentClass,
    /// The slenderness class by h_c / d_c.
    pub slenderness: Slenderness,
    /// The discharge factors C_h and C_w.
    pub factors: DischargeFactors,
    /// The three vertical-wall cases, in [`WALL_CASES`]' order.
    pub wall: Vec<WallCase>,
    /// The two hopper cases, for a hopper silo.
    pub hopper: Vec<HopperCase>,
    /// The patch loads on the maximum normal pressure case (centric filling and discharge,
    /// E = 0), for classes 2 and 3.
    pub patch: Option<PatchLoads>,
    /// What the cases leave out, in words.
    pub notes: Vec<String>,
}

impl LoadCases {
    /// The envelope of the normal pressures over every case, filling and discharge, at the
    /// requested heights: (z m, p Pa), bottom to top — on the vertical wall the largest p_he or
    /// p_hf of the three cases, in the hopper the larger p_n of its two.
    pub fn normal_pressure_envelope(&self) -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = Vec::new();
        if let Some(first) = self.hopper.first() {
            for (i, l) in first.profile.iter().enumerate() {
                let p =
                    self.hopper.iter().filter_map(|c| c.profile.get(i)).map(|x| x.p_n).fold(0.0, f64::max);
                v.push((l.z_m, p));
            }
        }
        if let Some(first) = self.wall.first() {
            for (i, l) in first.profile.iter().enumerate() {
                let p = self
                    .wall
                    .iter()
                    .filter_map(|c| c.profile.get(i))
                    .map(|x| x.p_he.max(x.p_hf))
                    .fold(0.0, f64::max);
                v.push((l.z_m, p));
            }
        }
        v
    }

    /// The case of the given name ("max_normal_pressure", …, "hopper_discharge").
    pub fn wall_case(&self, name: &str) -> Option<&WallCase> {
        self.wall.iter().find(|c| c.spec.name == name)
    }
}

/// The load cases of `scene` at `heights` (m above the outlet plane; each case keeps those in its
/// part of the silo), or `None` when its `[bulk]` names no stored solid (the a-factors are the
/// table's).
pub fn load_cases(scene: &Scene, heights: &[f64]) -> Option<LoadCases> {
    let b = &scene.bulk;
    let solid = stored_solid(b.solid.as_deref()?)?;
    let wall_type = b.wall_type.unwrap_or(DEFAULT_WALL_TYPE);
    let g = &scene.geometry;
    let gamma = 1e3 * solid.gamma_upper_kn_m3;
    let d_c = g.diameter();
    let a_over_u = janssen::area_over_perimeter_circle(d_c);
    let h_c = g.fill_height();
    let hc_over_dc = h_c / d_c;
    let slenderness = Slenderness::of(hc_over_dc);
    let factors = en1991::discharge_factors(hc_over_dc);
    let surface = g.surface_z();
    let transition = g.transition_z();
    let stored_mass_t = g.solid_volume() * gamma / GRAVITY * 1e-3;
    let class = AssessmentClass::of(stored_mass_t);
    let repose = solid.repose_angle_deg;
    let wall_load = |v: &CaseValues, z: f64| {
        let en = en1991::wall_filling(slenderness, a_over_u, gamma, v.k, v.mu, d_c, repose, surface - z);
        WallLoad {
            z_m: z,
            p_hf: en.p_hf,
            p_wf: en.p_wf,
            p_vf: en.p_vf,
            p_he: factors.c_h * en.p_hf,
            p_we: factors.c_w * en.p_wf,
        }
    };
    let in_cylinder: Vec<f64> =
        heights.iter().copied().filter(|&z| z >= transition && z <= surface).collect();
    let wall: Vec<WallCase> = WALL_CASES
        .iter()
        .map(|spec| {
            let values = CaseValues::of(spec, solid, wall_type);
            WallCase {
                spec: *spec,
                values,
                z_o_m: janssen::characteristic_depth(a_over_u, values.k, values.mu),
                at_bottom: wall_load(&values, transition),
                profile: in_cylinder.iter().map(|&z| wall_load(&values, z)).collect(),
            }
        })
        .collect();
    let p_vft = C_B * wall[2].at_bottom.p_vf;
    let hopper = match g.hopper_half_angle() {
        None => Vec::new(),
        Some(beta) => {
            let tb = beta.to_radians().tan();
            let h_h = g.radius_m / tb;
            let x_outlet = 0.5 * g.outlet_diameter() / tb;
            let in_hopper: Vec<f64> =
                heights.iter().copied().filter(|&z| z >= 0.0 && z < transition).collect();
            HOPPER_CASES
                .iter()
                .map(|spec| {
                    let values = CaseValues::of(spec, solid, wall_type);
                    let state = if spec.name == "hopper_filling" {
                        hopper::filling(beta, values.k, values.mu)
                    } else {
                        hopper::discharge(beta, values.k, values.mu, values.phi_deg)
                    };
                    let profile: Vec<HopperLoad> = in_hopper
                        .iter()
                        .map(|&z| {
                            let p = hopper::pressures(&state, gamma, h_h, p_vft, z + x_outlet);
                            HopperLoad { z_m: z, p_v: p.p_v, p_n: p.p_n, p_t: p.p_t }
                        })
                        .collect();
                    let max_p_n = profile.iter().map(|p| p.p_n).fold(0.0, f64::max);
                    HopperCase {
                        spec: *spec,
                        values,
                        class: HopperClass::of(beta, values.k, values.mu),
                        f: state.f,
                        p_vft,
                        profile,
                        max_p_n,
                    }
                })
                .collect()
        }
    };
    let mut notes = vec![
        "C_b = 1.0 (EN 1991-4 (6.3)): the larger bottom load magnifier of a solid prone to dynamic loads is not applied"
            .to_string(),
        "centric filling and discharge: the patch loads take E = 0".to_string(),
    ];
    let patch = match class {
        AssessmentClass::Aac1 => {
            notes.push(
                "action assessment class 1: EN 1991-4 §5.2.1.4 replaces the patch load by a uniform increase of the \
                 discharge factors, which is not computed here (the expression is not among the project's sources)"
                    .into(),
            );
            None
        }
        _ => {
            let mx = &wall[0];
            // EN 1991-4 §5.2.1.2: patch reference depth z_p = min(z_o, 0.5 h_c)
            let z_p = mx.z_o_m.min(0.5 * h_c);
            let at = wall_load(&mx.values, surface - z_p);
            Some(en1991::patch_loads(solid.c_op, hc_over_dc, 0.0, d_c, at.p_hf, at.p_he))
        }
    };
    Some(LoadCases {
        solid,
        wall_type,
        gamma_upper_n_m3: gamma,
        stored_mass_t,
        class,
        slenderness,
        factors,
        wall,
        hopper,
        patch,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;

    /// A maize silo, D 4 m (A/U 1 m), 12 m of cylinder full over a 30° hopper with a 0.4 m outlet,
    /// smooth steel (D2); every figure worked by hand from EN 1991-4's formulas with Table E.1's
    /// maize (γ_u 8 kN/m³, K_m 0.53 a_K 1.14, μ_m 0.36 a_μ 1.24, φ_im 31° a_φ 1.14, C_op 0.9):
    /// - max normal pressure, K_u 0.6042, μ_l 0.2903: z_o = 1/(K μ) = 5.70083 m, at 12 m
    ///   p_hf = γ A/(μ U)(1 − e^(−12/z_o)) = 24 197.88 Pa, p_he = 1.15 p_hf = 27 827.56 Pa;
    /// - max wall friction, K_u, μ_u 0.4464: z_o 3.70762 m, p_wf = γ A/U (1 − e^(−12/z_o)) =
    ///   7 685.62 Pa, p_we = 1.10 p_wf = 8 454.18 Pa;
    /// - max vertical load, K_l 0.4649, μ_l: z_o 7.40881 m, p_vf = γ z_o (1 − e^(−12/z_o)) =
    ///   47 537.31 Pa;
    /// - the hopper steep ((6.1): tan 30° < (1 − K_l)/(2 μ_l)), filling F_f = 1 − 0.2/(1 + tan β/μ_l)
    ///   = 0.933080, at the transition p_n = F_f p_vft = 44 356.12 Pa; discharge with φ_u 35.34°:
    ///   ε = 45.006°, F_e = 1.225433, p_n = 58 253.81 Pa;
    /// - patch: C_pf = 0.21 C_op (1 − e^(−3)) = 0.179590, C_pe = 0.359180, at z_p = z_o = 5.70083 m
    ///   p_pf = 3 128.18 Pa, p_pe = 7 194.82 Pa;
    /// - stored mass at γ_u 134.8 t: action assessment class 2.
    #[test]
    fn a_slender_maize_silo_s_load_cases_match_the_hand_worked_example() {
        let text = "name = \"maize-4x12\"\ndescription = \"d\"\n[geometry]\nradius_m = 2.0\ncylinder_height_m = 12.0\n\
                    bottom = { kind = \"hopper\", half_angle_deg = 30.0, outlet_diameter_m = 0.4 }\n\
                    [bulk]\nsolid = \"maize\"\nwall_type = \"D2\"\n";
        let scene = parse_scene(text, "t").unwrap();
        let zt = scene.geometry.transition_z();
        let lc = load_cases(&scene, &[0.5 * zt, zt, zt + 6.0]).expect("a stored solid");
        let close = |got: f64, want: f64, what: &str| {
            assert!((got / want - 1.0).abs() < 2e-6, "{what}: {got} against {want}");
        };
        let n = lc.wall_case("max_normal_pressure").unwrap();
        close(n.z_o_m, 5.70083, "z_o");
        close(n.at_bottom.p_hf, 24197.88, "p_hf");
        close(n.at_bottom.p_he, 27827.56, "p_he");
        let w = lc.wall_case("max_wall_friction").unwrap();
        close(w.at_bottom.p_wf, 7685.62, "p_wf");
        close(w.at_bottom.p_we, 8454.18, "p_we");
        close(lc.wall_case("max_vertical_load").unwrap().at_bottom.p_vf, 47537.31, "p_vf");
        let (fill, dis) = (&lc.hopper[0], &lc.hopper[1]);
        assert_eq!((fill.class, dis.class), (HopperClass::Steep, HopperClass::Steep));
        close(fill.f, 0.933080, "F_f");
        close(fill.f * fill.p_vft, 44356.12, "p_nf at the transition");
        close(dis.f, 1.225433, "F_e");
        close(dis.f * dis.p_vft, 58253.81, "p_ne at the transition");
        let p = lc.patch.expect("class 2 has patch loads");
        close(p.c_pf, 0.179590, "C_pf");
        close(p.c_pe, 0.359180, "C_pe");
        close(p.p_pf, 3128.18, "p_pf");
        close(p.p_pe, 7194.82, "p_pe");
        assert!((lc.stored_mass_t - 134.795).abs() < 0.01, "{}", lc.stored_mass_t);
        assert_eq!(lc.class, AssessmentClass::Aac2);
        assert_eq!(n.profile.len(), 2, "the two heights in the cylinder");
        assert_eq!(fill.profile.len(), 1, "the one in the hopper");
    }

    /// A scene that names no stored solid has no load cases (its a-factors would be guesses);
    /// a small one is class 1 and carries no patch load but a note saying why.
    #[test]
    fn load_cases_need_a_stored_solid_and_class_1_has_no_patch() {
        let classroom = crate::scene::resolve_preset("classroom").unwrap();
        assert!(load_cases(&classroom, &[0.1]).is_none());
        let mut s = classroom.clone();
        s.bulk.solid = Some("wheat".into());
        let lc = load_cases(&s, &[0.1]).unwrap();
        assert_eq!(lc.class, AssessmentClass::Aac1);
        assert!(lc.patch.is_none() && lc.notes.iter().any(|n| n.contains("class 1")));
    }
}
