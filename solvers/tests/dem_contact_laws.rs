//! Closed-form checks of the particle rung's contact laws, integrator and clump mass properties
//! run through the real `ParticleSystem` time step.

use siloscope_solvers::dem::clump::BodyTemplate;
use siloscope_solvers::dem::contact::{ContactLaw, hertz_normal_force};
use siloscope_solvers::dem::math::{Quat, V3, V3Ext};
use siloscope_solvers::dem::system::{ParticleSystem, SystemParams};
use siloscope_solvers::dem::walls::{WallKind, WallSegment};
use siloscope_solvers::scene::{ContactPair, RollingModel};

const G: f64 = 9.81;

fn law(e_mod: f64, nu: f64, e: f64, mu: f64, mu_r: f64) -> ContactLaw {
    ContactLaw::new(
        e_mod,
        nu,
        e_mod,
        nu,
        &ContactPair { restitution: e, sliding_friction: mu, rolling_friction: mu_r },
    )
}

fn params(template: BodyTemplate, pp: ContactLaw, pw: ContactLaw, dt: f64, gravity: V3) -> SystemParams {
    SystemParams {
        template,
        particle_particle: pp,
        particle_wall: pw,
        dt,
        gravity,
        skin: 0.001,
        wedge: None,
        grid_lo: V3::new(-1.0, -1.0, -1.0),
        grid_hi: V3::new(1.0, 1.0, 1.0),
        catch_z: -10.0,
    }
}

/// A floor: the disc z = 0, r ≤ 1 m.
fn floor() -> Vec<WallSegment> {
    vec![WallSegment::new(WallKind::Floor, [0.0, 0.0], [1.0, 0.0])]
}

#[test]
fn hertz_normal_force_matches_the_closed_form_within_half_a_percent() {
    let (r, e_mod, nu) = (0.004, 1.0e7, 0.3);
    let l = law(e_mod, nu, 0.5, 0.3, 0.0);
    let e_star = 1.0 / (2.0 * (1.0 - nu * nu) / e_mod);
    for ratio in [0.001, 0.005, 0.01, 0.05] {
        let delta = ratio * r;
        // sphere on the floor (R* = r) and two equal spheres (R* = r/2), both at rest
        let mut wall =
            ParticleSystem::new(params(BodyTemplate::sphere(r, 2500.0), l, l, 1e-6, V3::ZERO), floor());
        wall.add_body(V3::new(0.5, 0.0, r - delta), Quat::IDENTITY, V3::ZERO, V3::ZERO);
        wall.compute_forces();
        let expect = 4.0 / 3.0 * e_star * (r * delta).sqrt() * delta;
        let got = wall.forces()[0].z;
        eprintln!("Hertz wall δ/r = {ratio}: F = {got:.6e} N, closed form {expect:.6e} N");
        assert!((got / expect - 1.0).abs() < 0.005, "wall δ/r={ratio}: {got} vs {expect}");
        assert!((hertz_normal_force(e_star, r, delta) / expect - 1.0).abs() < 1e-12);
        let mut pair =
            ParticleSystem::new(params(BodyTemplate::sphere(r, 2500.0), l, l, 1e-6, V3::ZERO), vec![]);
        pair.add_body(V3::ZERO, Quat::IDENTITY, V3::ZERO, V3::ZERO);
        pair.add_body(V3::new(2.0 * r - delta, 0.0, 0.0), Quat::IDENTITY, V3::ZERO, V3::ZERO);
        pair.compute_forces();
        let expect = 4.0 / 3.0 * e_star * (0.5 * r * delta).sqrt() * delta;
        let f = pair.forces();
        assert!((-f[0].x / expect - 1.0).abs() < 0.005, "pair δ/r={ratio}: {} vs {expect}", -f[0].x);
        assert_eq!(f[0].x, -f[1].x, "equal and opposite");
    }
}

/// Two equal spheres meet head-on at 2 v and separate at 2 v e.
fn head_on_restitution(e: f64, v: f64) -> f64 {
    let r = 0.003;
    let l = law(5.0e6, 0.4, e, 0.3, 0.01);
    let mut sys = ParticleSystem::new(params(BodyTemplate::sphere(r, 1430.0), l, l, 4e-6, V3::ZERO), vec![]);
    sys.add_body(V3::new(-r - 1e-5, 0.0, 0.0), Quat::IDENTITY, V3::new(v, 0.0, 0.0), V3::ZERO);
    sys.add_body(V3::new(r + 1e-5, 0.0, 0.0), Quat::IDENTITY, V3::new(-v, 0.0, 0.0), V3::ZERO);
    let mut touched = false;
    for _ in 0..200_000 {
        sys.step();
        let gap = (sys.position(1) - sys.position(0)).norm() - 2.0 * r;
        touched |= gap < 0.0;
        if touched && gap > 0.0 {
            break;
        }
    }
    assert!(touched);
    let i0 = sys.index_of(0).unwrap();
    let i1 = 1 - i0;
    (sys.velocity(i1).x - sys.velocity(i0).x) / (2.0 * v)
}

#[test]
fn head_on_restitution_is_within_two_percent_for_e_03_05_09() {
    for e in [0.3, 0.5, 0.9] {
        for v in [0.1, 1.0] {
            let got = head_on_restitution(e, v);
            eprintln!("restitution e = {e}, v = {v} m/s: measured {got:.4}");
            assert!((got / e - 1.0).abs() < 0.02, "e = {e}, v = {v} m/s: measured {got}");
        }
    }
}

/// A two-sphere clump lying along the fall line of an incline (gravity tilted by θ, floor z = 0)
/// cannot roll; it slides with a = g (sin θ − μ cos θ) when tan θ > μ and sticks below.
fn incline_displacement(theta_deg: f64, mu: f64, t_end: f64) -> (f64, f64) {
    let r = 0.003;
    let clump = BodyTemplate::clump(&[[-r, 0.0, 0.0, r], [r, 0.0, 0.0, r]], 1430.0, 96);
    let th = theta_deg.to_radians();
    let gravity = V3::new(G * th.sin(), 0.0, -G * th.cos());
    let l = law(5.0e6, 0.4, 0.3, mu, 0.0);
    let dt = 1e-5;
    let mut sys = ParticleSystem::new(params(clump.clone(), l, l, dt, gravity), floor());
    // The body's long (lowest-inertia) axis is its first principal axis: lay it along x.
    let axis = clump.centres[1] - clump.centres[0];
    let q = if axis.x.abs() > 0.9 * axis.norm() {
        Quat::IDENTITY
    } else {
        let c = axis / axis.norm();
        let rot_axis = c.cross(V3::new(1.0, 0.0, 0.0));
        Quat::from_axis_angle(rot_axis / rot_axis.norm(), c.x.clamp(-1.0, 1.0).acos())
    };
    // settle on the floor first with gravity straight down, then tilt
    let e_star = 1.0 / (2.0 * (1.0 - 0.16) / 5.0e6);
    let delta = (3.0 * 0.5 * clump.mass * G / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    sys.add_body(V3::new(0.5, 0.0, r - delta), q, V3::ZERO, V3::ZERO);
    let x0 = sys.position(0).x;
    let steps = (t_end / dt) as usize;
    for _ in 0..steps {
        sys.step();
    }
    (sys.position(0).x - x0, sys.velocity(0).x)
}

#[test]
fn a_clump_on_an_incline_slides_above_tan_theta_equal_mu_and_sticks_below() {
    let mu: f64 = 0.3;
    let crit = mu.atan().to_degrees();
    let t = 0.2;
    let (x_stick, v_stick) = incline_displacement(crit - 3.0, mu, t);
    assert!(x_stick.abs() < 1e-5 && v_stick.abs() < 1e-3, "sticks below: x {x_stick} m, v {v_stick} m/s");
    let th = (crit + 5.0).to_radians();
    let a = G * (th.sin() - mu * th.cos());
    let (x_slide, v_slide) = incline_displacement(crit + 5.0, mu, t);
    eprintln!("incline: stick x {x_stick:.2e} m; slide v {v_slide:.5} m/s vs {:.5}", a * t);
    assert!((v_slide / (a * t) - 1.0).abs() < 0.03, "slides above: v {v_slide} vs {}", a * t);
    assert!(
        (x_slide / (0.5 * a * t * t) - 1.0).abs() < 0.05,
        "slides above: x {x_slide} vs {}",
        0.5 * a * t * t
    );
}

#[test]
fn a_rolling_sphere_stops_within_five_percent_of_the_rolling_friction_distance() {
    // Constant directional torque μ_r F_n R on a rolling sphere: a = −(5/7) μ_r g, s = 7 v₀² / (10 μ_r g).
    let (r, mu_r, v0) = (0.004, 0.05, 0.1);
    let l = law(5.0e6, 0.3, 0.3, 0.5, mu_r);
    let dt = 1e-5;
    let mut sys = ParticleSystem::new(
        params(BodyTemplate::sphere(r, 2500.0), l, l, dt, V3::new(0.0, 0.0, -G)),
        floor(),
    );
    let m = BodyTemplate::sphere(r, 2500.0).mass;
    let e_star = 1.0 / (2.0 * (1.0 - 0.09) / 5.0e6);
    let delta = (3.0 * m * G / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    sys.add_body(
        V3::new(0.3, 0.0, r - delta),
        Quat::IDENTITY,
        V3::new(v0, 0.0, 0.0),
        V3::new(0.0, v0 / r, 0.0),
    );
    let expect = 7.0 * v0 * v0 / (10.0 * mu_r * G);
    let t_stop = v0 / (5.0 / 7.0 * mu_r * G);
    let mut x_max: f64 = 0.0;
    for _ in 0..((1.5 * t_stop / dt) as usize) {
        sys.step();
        x_max = x_max.max(sys.position(0).x - 0.3);
    }
    eprintln!("rolling: stopped after {x_max:.5} m, expected {expect:.5} m");
    assert!((x_max / expect - 1.0).abs() < 0.05, "stopped after {x_max} m, expected {expect} m");
    assert!(sys.velocity(0).norm() < 0.01 * v0, "still moving at {} m/s", sys.velocity(0).norm());
}

#[test]
fn two_sphere_clump_mass_and_inertia_match_the_hand_calculation() {
    let (r, rho) = (0.002, 1000.0);
    let pi = std::f64::consts::PI;
    // Touching spheres: M = 2 ρ 4/3 π r³; I_axis = 2/5 M r²; I_perp = 2 (2/5 (M/2) r² + (M/2) r²) = 7/5 M r².
    let t = BodyTemplate::clump(&[[0.0, 0.0, 0.0, r], [2.0 * r, 0.0, 0.0, r]], rho, 128);
    let m = 2.0 * rho * 4.0 / 3.0 * pi * r.powi(3);
    assert!((t.mass / m - 1.0).abs() < 0.005, "mass {} vs {m}", t.mass);
    let mut i = [t.inertia.x, t.inertia.y, t.inertia.z];
    i.sort_by(f64::total_cmp);
    eprintln!(
        "clump: m {:.5e} vs {m:.5e}; I {:.5e} / {:.5e} vs {:.5e} / {:.5e}",
        t.mass,
        i[0],
        i[1],
        0.4 * m * r * r,
        1.4 * m * r * r
    );
    assert!((i[0] / (0.4 * m * r * r) - 1.0).abs() < 0.01, "I_axis {} vs {}", i[0], 0.4 * m * r * r);
    assert!((i[1] / (1.4 * m * r * r) - 1.0).abs() < 0.01, "I_perp {} vs {}", i[1], 1.4 * m * r * r);
    assert!((i[2] / i[1] - 1.0).abs() < 1e-3);
    // The centre of mass is at the middle: the body-frame sphere centres are ±r along one axis.
    assert!((t.centres[0] + t.centres[1]).norm() < 1e-3 * r);
    assert!(((t.centres[0] - t.centres[1]).norm() / (2.0 * r) - 1.0).abs() < 1e-9);
    // Overlapping spheres (centres d = r apart): the lens π (4r + d)(2r − d)² / 12 is counted once.
    let d = r;
    let lens = pi * (4.0 * r + d) * (2.0 * r - d).powi(2) / 12.0;
    let v_union = 2.0 * 4.0 / 3.0 * pi * r.powi(3) - lens;
    let o = BodyTemplate::clump(&[[0.0, 0.0, 0.0, r], [d, 0.0, 0.0, r]], rho, 128);
    assert!((o.volume / v_union - 1.0).abs() < 0.005, "union volume {} vs {v_union}", o.volume);
    assert!((o.volume_equivalent_diameter() - (6.0 * v_union / pi).cbrt()).abs() < 0.002 * r);
}

/// A sphere on an incline (gravity tilted by θ) with enough sliding friction to roll. The EPSD
/// rolling spring caps at μ_r R Fₙ, so the sphere holds below tan θ = μ_r and rolls above it with
/// a = g (sin θ − μ_r cos θ) / (1 + I/(m R²)) = (5/7) g (sin θ − μ_r cos θ) (Ai et al. 2011, model C
/// at full mobilisation, its dashpot off). Returns x at `t_end`/2, and x, v_x at `t_end`.
fn epsd_incline(theta_deg: f64, mu_r: f64, t_end: f64) -> (f64, f64, f64) {
    let r = 0.004;
    let th = theta_deg.to_radians();
    let gravity = V3::new(G * th.sin(), 0.0, -G * th.cos());
    let l = law(5.0e6, 0.3, 0.3, 0.8, mu_r).with_rolling(RollingModel::Epsd);
    let dt = 1e-5;
    let template = BodyTemplate::sphere(r, 2500.0);
    let m = template.mass;
    let mut sys = ParticleSystem::new(params(template, l, l, dt, gravity), floor());
    let e_star = 1.0 / (2.0 * (1.0 - 0.09) / 5.0e6);
    let delta = (3.0 * m * G * th.cos() / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    sys.add_body(V3::new(0.3, 0.0, r - delta), Quat::IDENTITY, V3::ZERO, V3::ZERO);
    let steps = (t_end / dt) as usize;
    let mut x_half = 0.0;
    for k in 0..steps {
        sys.step();
        if k + 1 == steps / 2 {
            x_half = sys.position(0).x - 0.3;
        }
    }
    (x_half, sys.position(0).x - 0.3, sys.velocity(0).x)
}

#[test]
fn an_epsd_sphere_on_an_incline_holds_below_tan_theta_equal_mu_r_and_rolls_above() {
    let (mu_r, t): (f64, f64) = (0.1, 0.2);
    let crit = mu_r.atan().to_degrees();
    // Below: the springs take up the load (a few µm of elastic roll, rung down by the dashpot
    // within 0.3 s) and then nothing creeps.
    let (x_half, x_hold, v_hold) = epsd_incline(crit - 1.5, mu_r, 3.0 * t);
    assert!(
        (x_hold - x_half).abs() < 1e-8 && v_hold.abs() < 1e-5,
        "holds below: x {x_half:.3e} → {x_hold:.3e} m, v {v_hold:.2e} m/s"
    );
    let th = (crit + 3.0).to_radians();
    let a = 5.0 / 7.0 * G * (th.sin() - mu_r * th.cos());
    let (_, _, v_roll) = epsd_incline(crit + 3.0, mu_r, t);
    eprintln!("epsd incline: hold x {x_hold:.2e} m; roll v {v_roll:.5} m/s vs {:.5}", a * t);
    assert!((v_roll / (a * t) - 1.0).abs() < 0.03, "rolls above: v {v_roll} vs {}", a * t);
}
