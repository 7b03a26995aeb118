//! Rotational periodicity of the wedge: a collision across the cut plane is the same collision.

use siloscope_solvers::dem::clump::BodyTemplate;
use siloscope_solvers::dem::contact::ContactLaw;
use siloscope_solvers::dem::math::{Quat, V3, V3Ext};
use siloscope_solvers::dem::system::{ParticleSystem, SystemParams, Wedge};
use siloscope_solvers::scene::ContactPair;

#[test]
fn a_head_on_collision_across_the_cut_plane_of_a_90_degree_wedge_keeps_its_restitution() {
    let (r, v, e) = (0.003, 0.5, 0.5);
    let l = ContactLaw::new(
        5.0e6,
        0.4,
        5.0e6,
        0.4,
        &ContactPair { restitution: e, sliding_friction: 0.3, rolling_friction: 0.0 },
    );
    let params = SystemParams {
        template: BodyTemplate::sphere(r, 1430.0),
        particle_particle: l,
        particle_wall: l,
        dt: 4e-6,
        gravity: V3::ZERO,
        skin: 0.0005,
        wedge: Wedge::from_degrees(90.0),
        grid_lo: V3::new(-0.1, -0.1, -0.1),
        grid_hi: V3::new(0.1, 0.1, 0.1),
        catch_z: -1.0,
    };
    let mut sys = ParticleSystem::new(params, vec![]);
    // A just above the cut at azimuth 0, moving towards it; B just below the cut at 90°, whose
    // image rotated by −90° sits just below azimuth 0 and moves towards A.
    let gap = r + 2e-4;
    sys.add_body(V3::new(0.05, gap, 0.0), Quat::IDENTITY, V3::new(0.0, -v, 0.0), V3::ZERO);
    sys.add_body(V3::new(gap, 0.05, 0.0), Quat::IDENTITY, V3::new(-v, 0.0, 0.0), V3::ZERO);
    let mut touched = false;
    let mut sep = 0.0;
    for _ in 0..100_000 {
        sys.step();
        let (a, b) = (sys.index_of(0).unwrap(), sys.index_of(1).unwrap());
        // distance between A and the image of B nearest to it
        let img = |p: V3| [p, p.rot_z(0.0, -1.0), p.rot_z(0.0, 1.0), p.rot_z(-1.0, 0.0)];
        let d =
            img(sys.position(b)).iter().map(|q| (*q - sys.position(a)).norm()).fold(f64::INFINITY, f64::min)
                - 2.0 * r;
        touched |= d < 0.0;
        if touched && d > 1e-4 {
            // separation speed from A's and B's speeds (both move away from the cut)
            sep = sys.velocity(a).norm() + sys.velocity(b).norm();
            break;
        }
    }
    assert!(touched, "the bodies met through the periodic boundary");
    let measured = sep / (2.0 * v);
    assert!((measured / e - 1.0).abs() < 0.02, "restitution across the cut {measured}, expected {e}");
}

/// A body near the axis of a 90° wedge overlaps its own periodic images (the 90°, 180° and 270°
/// copies). Each pair is computed once by its owner and the half-turn image is its own partner,
/// so a bookkeeping slip (a reaction gathered twice, or lost) shows as a wrong push. The
/// reference is the full circle with the four copies placed explicitly.
#[test]
fn a_body_overlapping_its_own_images_near_the_axis_moves_as_its_four_copies_do() {
    let r = 0.003;
    let l = ContactLaw::new(
        5.0e6,
        0.4,
        5.0e6,
        0.4,
        &ContactPair { restitution: 0.5, sliding_friction: 0.3, rolling_friction: 0.0 },
    );
    let params = |wedge| SystemParams {
        template: BodyTemplate::sphere(r, 1430.0),
        particle_particle: l,
        particle_wall: l,
        dt: 2e-6,
        gravity: V3::ZERO,
        skin: 0.0005,
        wedge,
        grid_lo: V3::new(-0.05, -0.05, -0.05),
        grid_hi: V3::new(0.05, 0.05, 0.05),
        catch_z: -1.0,
    };
    // 2 mm from the axis at azimuth 30°: the 90° copies overlap by 0.17 r, the half-turn copy by 0.67 r.
    let (rho, phi) = (0.002, 30f64.to_radians());
    let start = V3::new(rho * phi.cos(), rho * phi.sin(), 0.0);
    let spin = V3::new(0.0, 0.0, 3.0);
    let mut wedge = ParticleSystem::new(params(Wedge::from_degrees(90.0)), vec![]);
    wedge.add_body(start, Quat::IDENTITY, V3::ZERO, spin);
    let mut full = ParticleSystem::new(params(None), vec![]);
    for k in 0..4 {
        let (c, s) = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][k];
        full.add_body(start.rot_z(c, s), Quat::IDENTITY, V3::ZERO, spin);
    }
    for _ in 0..400 {
        wedge.step();
        full.step();
    }
    let first = full.index_of(0).unwrap();
    let (vw, vf) = (wedge.velocity(0), full.velocity(first));
    assert!(vf.norm() > 0.05, "the copies push each other apart: {vf:?}");
    let rel = (vw - vf).norm() / vf.norm();
    assert!(rel < 1e-6, "wedge {vw:?} against the full circle {vf:?}: {rel:.2e}");
}
