//! Every worked example of docs/theory.md §1–§4, reproduced to 3 significant figures.
//!
//! The expected numbers were computed independently (plain Python) and are quoted to three
//! significant figures in docs/theory.md; `sf3` rounds our value to three significant figures and
//! compares it with the quoted one.

use siloscope_solvers::analytic::discharge_rate::{beverloo, brown_coefficient, oldal, rose_tanaka};
use siloscope_solvers::analytic::drucker_prager::{
    Match, classical_alpha_k, from_mohr_coulomb, mc_dilation_from_dp, to_mohr_coulomb_plane_strain,
};
use siloscope_solvers::analytic::en1991::{self, Slenderness};
use siloscope_solvers::analytic::flow_pattern::jenike_critical_half_angle;
use siloscope_solvers::analytic::hopper::{self, HopperClass};
use siloscope_solvers::analytic::janssen::{self, janssen, k_from_friction};

/// Asserts that `actual` rounded to 3 significant figures equals `quoted` (itself given to 3 s.f.).
#[track_caller]
fn sf3(actual: f64, quoted: f64) {
    let mag = 10f64.powf(quoted.abs().log10().floor() - 2.0);
    let rounded = (actual / mag).round() * mag;
    assert!(
        (rounded - quoted).abs() <= 1e-9 * quoted.abs().max(1e-12),
        "{actual} rounds to {rounded}, docs/theory.md quotes {quoted}"
    );
}

// ---------------------------------------------------------------- §1.6 vertical walls

/// J1: d_c = 4 m, γ = 9 kN/m³, K = 0.54, μ = 0.4, z = 10 m.
#[test]
fn j1_janssen_at_ten_metres() {
    let a_u = janssen::area_over_perimeter_circle(4.0);
    assert_eq!(a_u, 1.0);
    sf3(janssen::characteristic_depth(a_u, 0.54, 0.4), 4.63);
    sf3(janssen::asymptotic_pressure(9.0, a_u, 0.54, 0.4), 22.5);
    let j = janssen(a_u, 9.0, 0.54, 0.4, 10.0);
    sf3(j.p_hf / janssen::asymptotic_pressure(9.0, a_u, 0.54, 0.4), 0.885);
    sf3(j.p_hf, 19.9);
    sf3(j.p_wf, 7.96);
    sf3(j.p_vf, 36.9);
    sf3(j.n_zsk, 53.1);
}

/// J2: J1 in a slender silo discharged from the bottom: C_h = 1.15, C_w = 1.10.
#[test]
fn j2_slender_discharge_factors() {
    let j = janssen(1.0, 9.0, 0.54, 0.4, 10.0);
    let f = en1991::discharge_factors(3.0);
    sf3(f.c_h * j.p_hf, 22.9);
    sf3(f.c_w * j.p_wf, 8.76);
}

/// J3: J1 with C_op = 0.5, h_c/d_c = 3, e_f = 0.25 d_c.
#[test]
fn j3_patch_loads() {
    let j = janssen(1.0, 9.0, 0.54, 0.4, 10.0);
    let p_he = 1.15 * j.p_hf;
    let p = en1991::patch_loads(0.5, 3.0, 0.25, 4.0, j.p_hf, p_he);
    sf3(p.c_pf, 0.150);
    sf3(p.c_pe, 0.299);
    sf3(p.zone_height, 0.785);
    sf3(p.p_pf, 2.98);
    sf3(p.f_pf, 14.7);
    sf3(p.p_pe, 6.85);
}

/// K1: K = 1.1 (1 − sin φ) for φ = 30°, 35°, 23°, 30.17°.
#[test]
fn k1_lateral_pressure_ratio() {
    sf3(k_from_friction(30.0), 0.550);
    sf3(k_from_friction(35.0), 0.469);
    sf3(k_from_friction(23.0), 0.670);
    sf3(k_from_friction(30.17), 0.547);
}

/// S1: squat silo by the modified Reimbert form, d_c = 10 m, φ_r = 34°, z = 6 m.
#[test]
fn s1_squat_reimbert() {
    let a_u = 2.5;
    sf3(janssen::characteristic_depth(a_u, 0.54, 0.4), 11.6);
    let h_o = en1991::reimbert_h_o(10.0, 34.0);
    sf3(h_o, 1.12);
    let r = en1991::reimbert(a_u, 9.0, 0.54, 0.4, h_o, 34.0, 6.0);
    sf3(r.n, -1.51);
    sf3(r.y_r, 0.440);
    sf3(r.p_hf, 24.7);
    sf3(r.z_v, 4.76);
    sf3(r.p_vf, 42.8);
    // Janssen at the same depth, for contrast
    sf3(janssen(a_u, 9.0, 0.54, 0.4, 6.0).p_hf, 22.8);
}

/// S2: intermediate slenderness h_c/d_c = 1.5: C_h = 1.075, C_w = 1.05.
#[test]
fn s2_intermediate_discharge_factors() {
    assert_eq!(Slenderness::of(1.5), Slenderness::Intermediate);
    let f = en1991::discharge_factors(1.5);
    assert!((f.c_h - 1.075).abs() < 1e-12);
    assert!((f.c_w - 1.05).abs() < 1e-12);
}

/// E1: the Wang silo (D 0.7 m, γ 14.2 kN/m³, K 0.46), z = 4 m, μ = 0.6: the weight of the solid equals
/// wall friction plus floor load (U n_zSk + A p_vf = γ A z, an exact identity of Janssen).
#[test]
fn e1_equilibrium_of_the_wang_silo() {
    let d = 0.7;
    let area = std::f64::consts::PI * d * d / 4.0;
    let perim = std::f64::consts::PI * d;
    let j = janssen(area / perim, 14.2, 0.46, 0.6, 4.0);
    let weight = 14.2 * area * 4.0;
    sf3(weight, 21.9);
    sf3(perim * j.n_zsk, 18.4);
    sf3(area * j.p_vf, 3.46);
    assert!((perim * j.n_zsk + area * j.p_vf - weight).abs() < 1e-12 * weight);
}

// ---------------------------------------------------------------- §2.3 hoppers

/// H1 setup: d_c = 4 m, h_c = 12 m, cone β = 25°, γ = 9, K = 0.54, μ = μ_h = 0.4, φ_i = 30°.
fn h1_p_vft() -> f64 {
    janssen(1.0, 9.0, 0.54, 0.4, 12.0).p_vf
}

#[test]
fn h1_steep_hopper_filling_and_discharge() {
    let p_vft = h1_p_vft();
    // docs/theory.md §2.3 (H1): (5.3) gives 41.667 × (1 − e^(−12/4.6296)) = 38.55 kPa, 38.6 to three
    // figures, and only 38.55 reproduces p_ne = 36.2 (0.940 × 38.6 would be 36.3): we hold 38.55, and
    // stay within 0.15 % of 38.6.
    assert!((p_vft - 38.547).abs() < 1e-3, "{p_vft}");
    assert!((p_vft / 38.6 - 1.0).abs() < 1.5e-3);
    let h_h = 2.0 / 25f64.to_radians().tan();
    sf3(h_h, 4.29);
    assert_eq!(HopperClass::of(25.0, 0.54, 0.4), HopperClass::Steep);
    sf3(25f64.to_radians().tan(), 0.466);
    sf3((1.0 - 0.54) / (2.0 * 0.4), 0.575);
    let f = hopper::filling(25.0, 0.54, 0.4);
    sf3(f.f, 0.908);
    sf3(f.n, 1.37);
    let at_top = hopper::pressures(&f, 9.0, h_h, p_vft, h_h);
    sf3(at_top.p_n, 35.0);
    sf3(at_top.p_t, 14.0);
    let e = hopper::discharge(25.0, 0.54, 0.4, 30.0);
    sf3(e.epsilon_deg, 69.8);
    sf3(e.f, 0.940);
    sf3(e.n, 1.49);
    sf3(hopper::pressures(&e, 9.0, h_h, p_vft, h_h).p_n, 36.2);
}

/// H2: H1 half-way down the hopper, x = h_h / 2.
#[test]
fn h2_half_way_down_the_hopper() {
    let p_vft = h1_p_vft();
    let h_h = 2.0 / 25f64.to_radians().tan();
    let f = hopper::filling(25.0, 0.54, 0.4);
    let e = hopper::discharge(25.0, 0.54, 0.4, 30.0);
    let pf = hopper::pressures(&f, 9.0, h_h, p_vft, 0.5 * h_h);
    let pe = hopper::pressures(&e, 9.0, h_h, p_vft, 0.5 * h_h);
    sf3(pf.p_v, 26.7);
    sf3(pf.p_n, 24.2);
    sf3(pe.p_v, 25.0);
    sf3(pe.p_n, 23.5);
}

/// H3: H1 with β = 40°: a shallow hopper, discharge = filling.
#[test]
fn h3_shallow_hopper() {
    assert_eq!(HopperClass::of(40.0, 0.54, 0.4), HopperClass::Shallow);
    let f = hopper::filling(40.0, 0.54, 0.4);
    sf3(f.mu, 0.274);
    sf3(f.f, 0.951);
    sf3(f.n, 0.523);
    let h_h = 2.0 / 40f64.to_radians().tan();
    let p_vft = h1_p_vft();
    let e = hopper::discharge(40.0, 0.54, 0.4, 30.0);
    // docs/theory.md §2.3 (H3): with p_vft = 38.55 (see H1) F_f p_vft = 36.65, 36.7 to three figures.
    let p_nf = hopper::pressures(&f, 9.0, h_h, p_vft, h_h).p_n;
    assert!((p_nf - 0.9508 * 38.547).abs() < 0.01, "{p_nf}");
    assert!((p_nf / 36.7 - 1.0).abs() < 1.5e-3);
    assert_eq!(hopper::pressures(&e, 9.0, h_h, p_vft, h_h).p_n, p_nf);
}

/// The n → 1 limit of p_v(x) is continuous with the general formula.
#[test]
fn hopper_vertical_stress_is_continuous_through_n_equals_one() {
    let (g, h, p, x) = (9.0, 4.0, 30.0, 1.7);
    let at_one = hopper::vertical_stress(g, h, 1.0, p, x);
    let near = hopper::vertical_stress(g, h, 1.0 + 1e-4, p, x);
    assert!((at_one - near).abs() < 1e-3 * at_one, "{at_one} vs {near}");
}

/// F1/F2: Jenike conical mass-flow boundary.
#[test]
fn f1_f2_jenike_boundary() {
    sf3(jenike_critical_half_angle(40.0, 20.0), 27.0);
    sf3(jenike_critical_half_angle(40.0, 10.0), 40.2);
    sf3(jenike_critical_half_angle(50.0, 20.0), 26.1);
    sf3(jenike_critical_half_angle(30.0, 15.0), 36.9);
    // at φ_w = 0: 60°, 53.1°, 49.4°, 47.2° for δ = 30, 40, 50, 60° (docs/theory.md §2.2)
    sf3(jenike_critical_half_angle(30.0, 0.0), 60.0);
    sf3(jenike_critical_half_angle(40.0, 0.0), 53.1);
    sf3(jenike_critical_half_angle(50.0, 0.0), 49.4);
    sf3(jenike_critical_half_angle(60.0, 0.0), 47.2);
}

// ---------------------------------------------------------------- §3.4 discharge rate

/// B1: Beverloo, ρ_b = 1600, D_0 = 0.10 m, d = 2 mm, C = 0.58, k = 1.5.
#[test]
fn b1_beverloo() {
    sf3(beverloo(0.58, 1600.0, 0.10, 1.5, 0.002), 8.52);
}

/// B2: B1 through a 30° cone with φ_d = 45°; a 60° cone gets no factor.
#[test]
fn b2_rose_tanaka() {
    sf3(rose_tanaka(30.0, 45.0), 1.21);
    sf3(beverloo(0.58, 1600.0, 0.10, 1.5, 0.002) * rose_tanaka(30.0, 45.0), 10.3);
    assert_eq!(rose_tanaka(60.0, 45.0), 1.0);
}

/// B3: Brown's cone coefficient.
#[test]
fn b3_brown_coefficient() {
    sf3(brown_coefficient(30.0), 0.692);
    sf3(brown_coefficient(45.0), 0.595);
    sf3(brown_coefficient(60.0), 0.554);
    sf3(brown_coefficient(90.0), 0.555);
}

/// B4: Oldal, ρ_b = 800, d = 0.06, d_p = 0.004, δ = 0.5 (equivalent Beverloo C = 0.524 with k = 1).
#[test]
fn b4_oldal() {
    let w = oldal(0.5, 800.0, 0.06, 0.004);
    sf3(w, 0.974);
    sf3(w / beverloo(1.0, 800.0, 0.06, 1.0, 0.004), 0.524);
}

// ---------------------------------------------------------------- §4.3 Drucker–Prager

fn tan_beta(phi: f64, c: f64, m: Match) -> f64 {
    from_mohr_coulomb(phi, c, m).tan_beta()
}

/// D1: φ = 30°, c = 10 kPa, every match.
#[test]
fn d1_matches_for_thirty_degrees() {
    let comp = from_mohr_coulomb(30.0, 10.0, Match::Compression);
    sf3(comp.tan_beta(), 1.20);
    sf3(comp.beta_deg, 50.2);
    sf3(comp.d, 20.8);
    let (alpha, k) = classical_alpha_k(comp);
    sf3(alpha, 0.231);
    sf3(k, 12.0);
    let ext = from_mohr_coulomb(30.0, 10.0, Match::Extension);
    sf3(ext.tan_beta(), 0.857);
    sf3(ext.beta_deg, 40.6);
    sf3(ext.d, 14.8);
    let ins = from_mohr_coulomb(30.0, 10.0, Match::Inscribed);
    sf3(ins.tan_beta(), 0.832);
    sf3(ins.beta_deg, 39.8);
    sf3(ins.d, 14.4);
    let (alpha, k) = classical_alpha_k(ins);
    sf3(alpha, 0.160);
    sf3(k, 8.32);
    // plane strain with ψ = β (associated) equals the inscribed cone
    let assoc = from_mohr_coulomb(30.0, 10.0, Match::PlaneStrain { dilation_deg: ins.beta_deg });
    assert!((assoc.tan_beta() - ins.tan_beta()).abs() < 1e-9);
    let ps0 = from_mohr_coulomb(30.0, 10.0, Match::PlaneStrain { dilation_deg: 0.0 });
    sf3(ps0.tan_beta(), 0.866);
    sf3(ps0.beta_deg, 40.9);
    sf3(ps0.d, 15.0);
    let ps10 = from_mohr_coulomb(30.0, 10.0, Match::PlaneStrain { dilation_deg: 10.0 });
    sf3(ps10.tan_beta(), 0.853);
    sf3(ps10.beta_deg, 40.5);
    sf3(ps10.d, 14.8);
}

/// D2: φ = 35° (Wang et al.), and the inverse β = 44°, ψ = 3° → φ = 34.1°.
#[test]
fn d2_wang_sand() {
    let beta = |m| from_mohr_coulomb(35.0, 1.0, m).beta_deg;
    sf3(beta(Match::Compression), 54.8);
    sf3(beta(Match::Extension), 43.9);
    sf3(beta(Match::Inscribed), 43.3);
    sf3(beta(Match::PlaneStrain { dilation_deg: 3.0 }), 44.7);
    sf3(from_mohr_coulomb(35.0, 1.0, Match::PlaneStrain { dilation_deg: 3.0 }).d, 1.41);
    sf3(beta(Match::PlaneStrain { dilation_deg: 0.0 }), 44.8);
    let dp = siloscope_solvers::analytic::drucker_prager::DruckerPrager { beta_deg: 44.0, d: 1.0 };
    sf3(to_mohr_coulomb_plane_strain(dp, 3.0).0, 34.1);
}

/// D3: corn, φ = 23°, ψ_DP = 30°: β = 33.4° as in the corn-silo paper (docs/theory.md §5(b));
/// ψ_MC = 19.9°.
#[test]
fn d3_corn_plane_strain() {
    let dp = from_mohr_coulomb(23.0, 1.0, Match::PlaneStrain { dilation_deg: 30.0 });
    sf3(dp.tan_beta(), 0.660);
    sf3(dp.beta_deg, 33.4);
    sf3(dp.d, 1.56);
    sf3(mc_dilation_from_dp(30.0), 19.9);
    // the inverse recovers φ and c exactly
    let (phi, c) = to_mohr_coulomb_plane_strain(dp, 30.0);
    assert!((phi - 23.0).abs() < 1e-9 && (c - 1.0).abs() < 1e-9);
}

/// D4: ψ_DP = 3° ⇔ ψ_MC = 1.73°.
#[test]
fn d4_dilation_conversion() {
    sf3(mc_dilation_from_dp(3.0), 1.73);
    let _ = tan_beta(30.0, 0.0, Match::Compression);
}
