//! Rotational periodicity of the wedge: a collision across the cut plane is the same collision.

use siloscope_solvers::dem::clump::BodyTemplate;
use siloscope_solvers::dem::contact::ContactLaw;
use siloscope_solvers::dem::math::{Quat, V3};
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
        let (a, b) =
            (sys.id.iter().position(|&i| i == 0).unwrap(), sys.id.iter().position(|&i| i == 1).unwrap());
        // distance between A and the image of B nearest to it
        let img = |p: V3| [p, p.rot_z(0.0, -1.0), p.rot_z(0.0, 1.0), p.rot_z(-1.0, 0.0)];
        let d =
            img(sys.pos[b]).iter().map(|q| (*q - sys.pos[a]).norm()).fold(f64::INFINITY, f64::min) - 2.0 * r;
        touched |= d < 0.0;
        if touched && d > 1e-4 {
            // separation speed from A's and B's speeds (both move away from the cut)
            sep = sys.vel[a].norm() + sys.vel[b].norm();
            break;
        }
    }
    assert!(touched, "the bodies met through the periodic boundary");
    let measured = sep / (2.0 * v);
    assert!((measured / e - 1.0).abs() < 0.02, "restitution across the cut {measured}, expected {e}");
}
