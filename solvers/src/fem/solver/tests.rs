//! Regression tests of the rung's stages and ALE map (private API).

use super::ale_map::limit_surface_slope;
use super::options::FemOptions;
use super::stages::cohesive_arch_span;
use super::{FemSolver, Phase};
use crate::fem::ale;
use crate::fem::element::Kinematics;
use crate::scene::{Resolution, resolve_preset};
use crate::solver::RunOptions;
use crate::solver::Solver;
use std::f64::consts::PI;
use std::time::Duration;

fn edinburgh_discharging() -> FemSolver {
    edinburgh_discharging_with(FemOptions::default())
}

fn edinburgh_discharging_with(opts: FemOptions) -> FemSolver {
    let scene = resolve_preset("edinburgh-flat").unwrap();
    let run =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
    let mut s = FemSolver::with_options(&scene, &run, opts).unwrap();
    s.open_outlet();
    s
}

/// A discharging flat-floored run refines the outlet to four elements across its radius, and
/// the free-fall zone is the elements under Oldal's arch: all over the outlet, the outlet row
/// among them, none above the arch's apex.
#[test]
fn the_free_fall_zone_is_the_elements_under_the_oldal_arch() {
    let s = edinburgh_discharging();
    let r_out = 0.5 * s.scene.geometry.outlet_diameter();
    assert!((s.mesh.xi[4] * s.scene.geometry.radius_m - r_out).abs() < 1e-12);
    let apex = s.walls.outlet().delta * s.walls.outlet().effective_diameter;
    let marked: Vec<usize> = (0..s.quads.len()).filter(|&e| s.elements.free_fall[e]).collect();
    assert!(marked.len() >= 4, "{marked:?}");
    for i in 0..4 {
        assert!(s.elements.free_fall[s.mesh.element(i, 0)]);
    }
    for &e in &marked {
        let (r, z) = s.coords(e);
        assert!(r.iter().all(|&r| r <= r_out + 1e-12) && z.iter().copied().fold(0.0, f64::max) < 2.0 * apex);
    }
    assert!(s.warnings.texts().iter().any(|w| w.contains("free-fall zone")));
    assert!(s.warnings.texts().iter().any(|w| w.contains("disconnected")));
}

/// Regression: the step collapse near 10 % discharged of edinburgh-flat coarse. The refined
/// outlet makes the axis column 5 mm wide up to the free surface; the centre line drains
/// fastest, so the Lagrangian surface node on the axis sank into a one-element pit that the ALE
/// targets kept (free-surface heights were taken as they were), the top elements of the axis
/// column sheared, their characteristic length fell and the stable step shrank (6.9e-5 s to
/// 2.8e-5 s, then "collapsed"). The targets now even out any surface slope steeper than the
/// angle of repose, keeping the volume under the surface. (Without the fan and without tied
/// columns, so that the narrow columns run up to the surface; tied, the axis column is a block
/// seven outlet elements wide there.)
#[test]
fn a_pit_at_the_axis_of_the_free_surface_does_not_shear_the_axis_column() {
    let mut s = edinburgh_discharging_with(FemOptions {
        fan_out: None,
        tie_columns_above: None,
        ..FemOptions::default()
    });
    let (nr, nz) = (s.mesh.nr, s.mesh.nz);
    let top_axis = s.mesh.node(0, nz);
    s.nodes.x[top_axis][1] -= 0.05;
    let t = s.ale_targets();
    let tan = s.scene.bulk.repose_angle().to_radians().tan();
    let surf: Vec<[f64; 2]> = (0..=nr).map(|i| t[s.mesh.node(i, nz)]).collect();
    for w in surf.windows(2) {
        assert!((w[1][1] - w[0][1]).abs() <= tan * (w[1][0] - w[0][0]) * (1.0 + 1e-6) + 1e-9, "{w:?}");
    }
    // the pit's volume went to its neighbours: the mean surface height is the Lagrangian one
    let vol = |p: &[[f64; 2]]| -> f64 {
        p.windows(2).map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0].powi(2) - w[0][0].powi(2))).sum()
    };
    let lagr: Vec<[f64; 2]> = (0..=nr).map(|i| s.nodes.x[s.mesh.node(i, nz)]).collect();
    assert!((vol(&surf) / vol(&lagr) - 1.0).abs() < 2e-3, "{} vs {}", vol(&surf), vol(&lagr));
    // the top element of the axis column keeps (nearly) its width as characteristic length
    let q = s.quads[s.mesh.element(0, nz - 1)];
    let (r, z) = (q.map(|n| t[n][0]), q.map(|n| t[n][1]));
    let width = t[s.mesh.node(1, nz)][0];
    let le = Kinematics::of(&r, &z).characteristic_length(&r, &z);
    assert!(le > 0.9 * width, "L = {le} for a column {width} wide");
    assert!(s.snapshot().warnings.iter().any(|w| w.contains("angle of repose")));
    // the remap onto those targets moves the pit's neighbours' mass into it: mass conserved,
    // and the raised axis element keeps the bulk density instead of loosening
    let rho = s.scene.bulk.density();
    for e in 0..s.quads.len() {
        s.elements.active[e] = true;
        s.elements.emass[e] = rho * ale::element_volume(&s.mesh, &s.nodes.x, e);
    }
    let m0 = s.mass_in_mesh();
    s.ale_step();
    let m1 = s.mass_in_mesh() + s.discharge.mass_out();
    assert!((m1 / m0 - 1.0).abs() < 1e-12, "{m1} vs {m0}, out {}", s.discharge.mass_out());
    let d = s.density_row(nz - 1);
    assert!((d[0] / rho - 1.0).abs() < 0.05, "axis top density {} of {rho}", d[0]);
    assert!(d.iter().all(|&x| x > 0.9 * rho && x < 1.1 * rho), "{d:?}");
}

/// The slope limiter keeps the ring-area-weighted surface height and leaves a gentle
/// surface alone.
#[test]
fn the_surface_slope_limiter_conserves_volume_and_leaves_gentle_slopes() {
    let r = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1];
    let mut z = [3.0, 3.5, 3.5, 3.5, 3.52, 3.54];
    // ∫ z(r) r dr of the piecewise-linear profile
    let vol = |z: &[f64]| -> f64 {
        (0..r.len() - 1)
            .map(|i| {
                (r[i + 1] - r[i]) * (z[i] * (2.0 * r[i] + r[i + 1]) + z[i + 1] * (r[i] + 2.0 * r[i + 1]))
                    / 6.0
            })
            .sum()
    };
    let v0 = vol(&z);
    assert!(limit_surface_slope(&r, &mut z, 35.0) > 0);
    let v1 = vol(&z);
    assert!((v1 / v0 - 1.0).abs() < 1e-12);
    let tan = 35f64.to_radians().tan();
    assert!(z.windows(2).zip(r.windows(2)).all(|(z, r)| (z[1] - z[0]).abs() <= tan * (r[1] - r[0]) + 1e-9));
    let mut gentle = [3.5, 3.501, 3.502, 3.5, 3.49, 3.48];
    let before = gentle;
    assert_eq!(limit_surface_slope(&r, &mut gentle, 35.0), 0);
    assert_eq!(gentle, before);
}

/// Jenike's cohesive arching criterion: the León wheat's 2 kPa cohesion bridges its 0.35 m
/// outlet (the FEM run jams), the Edinburgh sand's 1 Pa does not bridge 40 mm.
#[test]
fn the_cohesive_arch_criterion_flags_the_leon_cohesion_only() {
    let leon = resolve_preset("leon-wheat").unwrap();
    let (bc, sc) = cohesive_arch_span(&leon).unwrap();
    // σ_c = 2 · 2000 · cos 30.17° / (1 − sin 30.17°) = 6.95 kPa; B = (2 + 34.1/60) σ_c / γ
    assert!((sc - 6950.0).abs() < 20.0, "{sc}");
    assert!((bc - 2.568 * sc / 8397.0).abs() < 1e-2 && bc > 0.35, "{bc}");
    let ed = resolve_preset("edinburgh-flat").unwrap();
    assert!(cohesive_arch_span(&ed).unwrap().0 < 0.04);
}

/// Regression: corn-hopper jammed at once when the outlet opened. Its first row over the
/// 25 mm outlet was 34 mm tall (a quarter of the largest row), the free-fall zone emptied it,
/// and the 1.8 mm × 46 mm elements of the next row held as a plate over the outlet. A
/// discharging hopper run now grades its rows from 0.2 outlet radii; a filling-only run keeps
/// the coarse rows.
#[test]
fn a_discharging_hopper_mesh_starts_with_a_row_a_fraction_of_the_outlet_radius() {
    let scene = resolve_preset("corn-hopper").unwrap();
    let r_out = 0.5 * scene.geometry.outlet_diameter();
    let discharging =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
    let s = FemSolver::with_options(&scene, &discharging, FemOptions::default()).unwrap();
    // the grading's first step is the start height times the growth factor (1.35)
    assert!(s.mesh.z_ref[1] <= 0.3 * r_out, "{} m", s.mesh.z_ref[1]);
    let filling =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.0, discharge_time_s: None };
    let f = FemSolver::with_options(&scene, &filling, FemOptions::default()).unwrap();
    assert!(f.mesh.z_ref[1] > r_out);
}

/// An element loosened below the disconnection density carries no stress during discharge;
/// a dense one keeps its stress.
#[test]
fn a_loosened_element_carries_no_stress() {
    let mut s = edinburgh_discharging();
    for e in 0..s.quads.len() {
        s.elements.active[e] = true;
        let (r, z) = s.coords(e);
        s.elements.emass[e] = s.scene.bulk.density() * Kinematics::of(&r, &z).volume();
        s.elements.stress[e] = [-1000.0, -2000.0, -1000.0, 0.0];
    }
    let (loose, dense) = (s.mesh.element(6, 5), s.mesh.element(7, 5));
    s.elements.emass[loose] *= 0.5;
    s.recompute_nodal_mass();
    s.step();
    assert_eq!(s.elements.stress[loose], [0.0; 4]);
    assert!(s.elements.stress[dense][1] < -1000.0);
    assert!(s.disconnected_now >= 1);
}

/// The subcycling levels of the discharging Edinburgh mesh: every element stepped less often
/// than the fine step (level L > 0) keeps 2^L Δt within the safety factor of its own stable step
/// (level 0 is the fine step, which the stress-carrying elements set as without subcycling;
/// a stress-free element there may reconnect denser), an element runs at the level of its finest
/// node, and the levels are used: the elements away from the outlet's columns step two to eight
/// times less often, a cycle costs well under the updates of stepping every element.
#[test]
fn subcycling_levels_keep_every_element_within_its_stable_step() {
    let mut s = edinburgh_discharging();
    assert_eq!(s.sub.max_level, 3);
    // the whole silo filled (layers placed at once: the levels depend on the mesh, not the load)
    for k in 1..s.elements.layer_ramp.len() {
        s.activate_layer(k);
    }
    for _ in 0..3 {
        s.step();
    }
    s.assign_levels();
    let mut at_level = [0usize; 4];
    for e in (0..s.quads.len()).filter(|&e| s.elements.active[e]) {
        let l = s.sub.level[e];
        let step = f64::from(1u32 << l) * s.dt;
        // (a tied block's elements: the block's stable step)
        let own = if s.tied.in_block[e] { s.tied.block_dt[e] } else { s.sub.dt_stable[e] };
        assert!(l == 0 || step <= s.safety * own * (1.0 + 1e-9), "element {e} level {l}");
        let finest = s.quads[e].iter().map(|&n| s.sub.node_level[n]).min().unwrap();
        assert_eq!(l, finest);
        at_level[l as usize] += 1;
    }
    // element updates per cycle of 8 fine steps, against 8 for every element without
    // subcycling: 31 % on this mesh with its tied columns ([83, 29, 336, 242] elements at levels
    // 0…3; untied, 62 %: [322, 123, 94, 151])
    let n: usize = at_level.iter().sum();
    let work: usize = (0..4).map(|l| at_level[l] << (3 - l)).sum();
    let share = work as f64 / (8 * n) as f64;
    assert!(at_level[0] > 0 && share < 0.4, "{at_level:?}: {share:.2}");
}

/// When an element's stable step falls below the fine step during a cycle (a compression burst
/// at the outlet; here forced by taking one cycle at three times the fine step), the next 64 steps
/// are single steps that follow the step every step, then cycles resume; the history reset between
/// keeps the first cycle's strain increments those of one step.
#[test]
fn an_overshooting_cycle_falls_back_to_single_steps() {
    let mut s = edinburgh_discharging();
    for k in 1..s.elements.layer_ramp.len() {
        s.activate_layer(k);
    }
    s.step();
    assert_eq!(s.sub.overshoots, 0);
    s.dt *= 3.0;
    let before = s.steps;
    s.step();
    assert_eq!(s.steps - before, 8, "a cycle of 2^3 fine steps");
    assert_eq!((s.sub.overshoots, s.sub.single_steps_left), (1, 64));
    let mut last_dt = 0.0;
    for _ in 0..64 {
        let n = s.steps;
        last_dt = s.dt;
        s.step();
        assert_eq!(s.steps - n, 1, "single steps");
    }
    assert_eq!(s.sub.single_steps_left, 0);
    // resynchronised: every element's last update one (the last) step back
    assert!(s.sub.t_last.iter().all(|&t| (s.t - t - last_dt).abs() < 1e-9 * last_dt));
    let n = s.steps;
    s.step();
    assert_eq!(s.steps - n, 8, "cycles again");
    assert!(s.nodes.x.iter().all(|p| p[0].is_finite() && p[1].is_finite()));
}

/// The ALE step of the mesh's lower part (`ale_step_lower`, seven remaps in eight during
/// discharge) must move only the nodes of the rows that sit at their reference heights: a node
/// above them, and an element above them, keeps its position and fields bit for bit (they are
/// remapped at the next whole-mesh step), the nodes below go to the whole-mesh targets, and the
/// mass is conserved with the outflow counted.
#[test]
fn the_lower_remap_moves_only_the_eulerian_rows_and_keeps_the_mass() {
    let mut s = edinburgh_discharging();
    let (nr, nz) = (s.mesh.nr, s.mesh.nz);
    let rho = s.scene.bulk.density();
    for e in 0..s.quads.len() {
        s.elements.active[e] = true;
        s.elements.emass[e] = rho * ale::element_volume(&s.mesh, &s.nodes.x, e);
        s.elements.stress[e] = [-1e3, -2e3 - e as f64, -1e3, 10.0];
    }
    // the Lagrangian motion since the last remap: every interior node sank a little, the outlet's
    // more
    for j in 0..nz {
        for i in 0..nr {
            let n = s.mesh.node(i, j);
            s.nodes.x[n][1] -= if j == 0 { 1e-3 } else { 2e-4 * (1 + (i + j) % 3) as f64 };
        }
    }
    let rows = s.ale_targets_with(false).eulerian_node_rows;
    assert!(rows > 4 && rows < nz, "{rows} of {nz} rows");
    let targets = s.ale_targets();
    let (x0, stress0) = (s.nodes.x.clone(), s.elements.stress.clone());
    let m0 = s.mass_in_mesh();
    s.ale_step_lower();
    assert!(s.discharge.mass_out() > 0.0);
    let m1 = s.mass_in_mesh() + s.discharge.mass_out();
    assert!((m1 / m0 - 1.0).abs() < 1e-12, "{m1} vs {m0}, out {}", s.discharge.mass_out());
    for n in 0..s.nodes.x.len() {
        if n >= rows * (nr + 1) {
            assert_eq!(s.nodes.x[n], x0[n], "node {n} above the Eulerian rows moved");
        } else {
            assert_eq!(s.nodes.x[n], targets[n], "node {n} is not on its target");
        }
    }
    for e in (rows * nr)..s.quads.len() {
        assert_eq!(s.elements.stress[e], stress0[e], "element {e} above the Eulerian rows remapped");
    }
    assert!((0..rows * nr).any(|e| s.elements.stress[e] != stress0[e]));
}

/// Regression: corn-hopper coarse diverged after 21 s of discharge on a rounding change (a
/// node ran away in a cycle that overshot its elements' stable step; the remap after that step
/// spread it, and 10³⁰⁰ kg "discharged" was reported as a result; the speed check ran only
/// every hundred steps). A node faster than 20 times the free fall over the silo's height now
/// stops the run at the step it happens, before any remap: the mass balance holds, the run says
/// why it stopped, and the discharge results are dropped.
#[test]
fn a_diverging_node_stops_the_run_before_a_remap_spreads_it() {
    let mut s = classroom_discharging();
    let n = s.mesh.node(2, 3);
    s.nodes.v[n] = [0.0, -10.0 * s.speed_cap()];
    let steps = s.steps;
    s.advance(Duration::from_secs(10));
    assert!(s.finished() && s.steps - steps <= 8, "{} steps after the kick", s.steps - steps);
    let balance = s.discharge.balance_error(s.mass_in_mesh()).unwrap();
    assert!(balance.abs() < 1e-12, "mass balance {balance}");
    let w = s.snapshot().warnings;
    assert!(w.iter().any(|w| w.contains("diverged, run stopped")), "{w:?}");
    assert!(w.iter().any(|w| w.contains("discharge results dropped")), "{w:?}");
}

fn classroom_discharging() -> FemSolver {
    let mut s = classroom_discharging_with(FemOptions::default());
    s.advance(Duration::ZERO);
    s
}

/// The coarse classroom hopper, filled and stored, at the outlet's opening.
fn classroom_discharging_with(opts: FemOptions) -> FemSolver {
    let scene = resolve_preset("classroom").unwrap();
    let run =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
    let mut s = FemSolver::with_options(&scene, &run, opts).unwrap();
    while !matches!(s.phase, Phase::Discharging { .. }) {
        s.advance(Duration::ZERO);
    }
    s
}

/// A node that turns NaN is caught at the step it does, like a fast one: the largest speed of
/// a step used to be taken with `f64::max`, which drops a NaN (the medium low-cone run went from
/// 1.07 m/s to NaN within one 64-step slice, and the remap spread it).
#[test]
fn a_nan_node_stops_the_run_at_once() {
    let mut s = classroom_discharging();
    let n = s.mesh.node(2, 3);
    s.nodes.v[n] = [f64::NAN, 0.0];
    let steps = s.steps;
    s.advance(Duration::from_secs(10));
    assert!(s.finished() && s.steps - steps <= 8, "{} steps after the NaN", s.steps - steps);
    let w = s.snapshot().warnings;
    assert!(w.iter().any(|w| w.contains("NaN")), "{w:?}");
    assert!(w.iter().any(|w| w.contains("discharge results dropped")), "{w:?}");
}

/// The medium low cone over Edinburgh's outlet (an inverted cone D/4 wide, its flat underside 1.5
/// outlet diameters up: `siloscope validate --preset edinburgh-flat --rung fem --resolution
/// medium --until 0.05 --set 'geometry.insert={ kind = "inverted-cone", diameter_m = 0.175,
/// height_m = 0.06, top_angle_deg = 45.0 }' --out DIR`) turned NaN after 32 s of discharge. The remap had drained the cavity under
/// the cone's flat underside, and a node on it was left with a subnormal mass, 4.9·10⁻³¹³ kg/rad.
/// The step's Δt / m overflowed to infinity (below about 5·10⁻³¹³ it does), so the velocity
/// became infinite. Such a node now stays put like a massless one.
#[test]
fn a_node_of_drained_cells_with_a_subnormal_mass_keeps_the_run_finite() {
    let mut s = classroom_discharging();
    let n = s.mesh.node(1, 2);
    for e in 0..s.quads.len() {
        if s.quads[e].contains(&n) {
            // the mass taken out of the mesh leaves the balance (full ring)
            s.discharge.record_filled_mass(s.discharge.mass_total() - 2.0 * PI * s.elements.emass[e]);
            s.elements.emass[e] = 1e-320;
        }
    }
    s.recompute_nodal_mass();
    assert!(s.nodes.mass[n] > 0.0 && s.nodes.mass[n] < f64::MIN_POSITIVE, "mass {:e}", s.nodes.mass[n]);
    s.advance(Duration::ZERO);
    assert!(!s.finished(), "{:?}", s.snapshot().warnings);
    assert!(s.nodes.x.iter().chain(&s.nodes.v).flatten().all(|c| c.is_finite()));
}

/// With two elements across Edinburgh's outlet radius the coarse mesh jammed at 0.00 %
/// discharged (0.1 kg in 20 s): over the emptied outlet cells, the element above (0.99 of the
/// bulk density, p = 5.3 kPa, at yield, at rest) stood as a dome one element thick. A
/// cohesionless solid holds no cavity ceiling, so such an element now carries no stress and the
/// solid above falls into the cavity (`FemOptions::ceiling_fraction`; the same mesh then flows
/// at 0.56 kg/s to 1 %). Checked directly: the element over an emptied cell keeps no stress
/// through a cycle with the rule, and keeps its stress without it.
#[test]
fn an_element_over_an_emptied_cell_carries_no_stress() {
    for (fraction, falls) in [(0.3, true), (0.0, false)] {
        let mut s =
            classroom_discharging_with(FemOptions { ceiling_fraction: fraction, ..FemOptions::default() });
        let (below, above) = (s.mesh.element(1, 1), s.mesh.element(1, 2));
        assert!(above < s.ale.eulerian_rows() * s.mesh.nr && s.ceilings_fall == falls);
        assert!(s.elements.stress[above].iter().any(|&c| c < -1.0), "{:?}", s.elements.stress[above]);
        s.discharge.record_filled_mass(s.discharge.mass_total() - 2.0 * PI * s.elements.emass[below]);
        s.elements.emass[below] = 0.0;
        s.elements.cell_density[below] = 0.0;
        s.recompute_nodal_mass();
        s.step();
        let stressed = s.elements.stress[above].iter().any(|&c| c != 0.0);
        assert_eq!(stressed, !falls, "ceiling fraction {fraction}: {:?}", s.elements.stress[above]);
    }
}

/// Leon's wheat has 2 kPa cohesion: by Jenike's criterion it can arch over its outlet, so its
/// cavity ceilings may stand (and the outlet may jam, with the warning).
#[test]
fn a_cohesion_that_arches_over_the_outlet_keeps_its_cavity_ceilings() {
    let scene = resolve_preset("leon-wheat").unwrap();
    let run =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
    let opts = FemOptions { ceiling_fraction: 0.3, ..FemOptions::default() };
    let mut s = FemSolver::with_options(&scene, &run, opts).unwrap();
    s.open_outlet();
    assert!(!s.ceilings_fall);
    assert!(s.snapshot().warnings.iter().any(|w| w.contains("can hold an arch")));
}
