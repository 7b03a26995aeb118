//! Properties the analytic formulas must hold for any admissible input, not just the worked examples.

use proptest::prelude::*;
use siloscope_solvers::analytic::drucker_prager::{Match, from_mohr_coulomb, to_mohr_coulomb_plane_strain};
use siloscope_solvers::analytic::en1991;
use siloscope_solvers::analytic::hopper;
use siloscope_solvers::analytic::janssen::janssen;

proptest! {
    /// Vertical equilibrium of the solid above depth z: U n_zSk + A p_vf = γ A z (exact for Janssen).
    #[test]
    fn janssen_balances_the_weight(d in 0.1f64..20.0, gamma in 1e3f64..3e4, k in 0.2f64..1.0, mu in 0.05f64..1.0, z in 0.0f64..50.0) {
        let a_u = d / 4.0;
        let j = janssen(a_u, gamma, k, mu, z);
        let lhs = j.n_zsk + a_u * j.p_vf;
        prop_assert!((lhs - a_u * gamma * z).abs() <= 1e-9 * (a_u * gamma * z).max(1.0));
    }

    /// Janssen pressure rises with depth and never exceeds its asymptote γ A/(μ U).
    #[test]
    fn janssen_rises_to_its_asymptote(k in 0.2f64..1.0, mu in 0.05f64..1.0, z in 0.0f64..30.0, dz in 0.0f64..5.0) {
        let a = janssen(1.0, 1e4, k, mu, z);
        let b = janssen(1.0, 1e4, k, mu, z + dz);
        prop_assert!(b.p_hf >= a.p_hf);
        prop_assert!(b.p_hf <= 1e4 / mu * (1.0 + 1e-12));
    }

    /// The modified Reimbert form gives less vertical stress than the weight of the solid above.
    #[test]
    fn reimbert_vertical_stress_is_below_the_overburden(z in 1.5f64..20.0, mu in 0.2f64..0.8, phi_r in 20.0f64..40.0) {
        let h_o = en1991::reimbert_h_o(10.0, phi_r);
        let r = en1991::reimbert(2.5, 9.0, 0.54, mu, h_o, phi_r, z);
        prop_assert!(r.p_vf > 0.0 && r.p_vf <= 9.0 * z * (1.0 + 1e-9), "{:?}", r);
        prop_assert!(r.p_hf >= 0.0);
    }

    /// The hopper vertical stress meets the transition value p_vft at x = h_h and stays compressive
    /// all the way down to the apex.
    #[test]
    fn hopper_vertical_stress_meets_the_transition(beta in 5.0f64..60.0, mu in 0.1f64..0.6, p_vft in 1.0f64..100.0, xi in 1e-6f64..1.0) {
        let state = hopper::filling(beta, 0.5, mu);
        let h_h = 2.0 / beta.to_radians().tan();
        prop_assert!((hopper::vertical_stress(9.0, h_h, state.n, p_vft, h_h) - p_vft).abs() < 1e-9 * p_vft);
        prop_assert!(hopper::vertical_stress(9.0, h_h, state.n, p_vft, xi * h_h) > 0.0);
    }

    /// The Abaqus plane-strain match inverts exactly.
    #[test]
    fn plane_strain_match_round_trips(phi in 5.0f64..55.0, psi in 0.0f64..30.0, c in 0.0f64..1e4) {
        let dp = from_mohr_coulomb(phi, c, Match::PlaneStrain { dilation_deg: psi });
        let (phi2, c2) = to_mohr_coulomb_plane_strain(dp, psi);
        prop_assert!((phi2 - phi).abs() < 1e-9);
        prop_assert!((c2 - c).abs() < 1e-9 * c.max(1.0));
    }
}
