//! The stages of the rung's set-up (`FemSolver::with_options`): the mesh sizes the run asks for,
//! the mesh with its size caps, the material with its stiffness scale, the subcycling levels and
//! the tied columns over a refined flat outlet.

use super::MAX_ELEMENTS;
use super::options::FemOptions;
use super::tied_columns::{NOT_TIED, TiedColumns};
use crate::fem::material::DruckerPragerMaterial;
use crate::fem::mesh::Mesh;
use crate::fem::mesh::MeshSizes;
use crate::scene::{Bottom, Scene};
use crate::solver::{RunOptions, SetupError};

/// The element sizes of the run's resolution with the options' and the discharge's refinements:
/// the elements across the outlet (a flat outlet's at least `discharge_outlet_elements` for a
/// discharge), a hopper's first row and the columns' fan for a discharge, the row aspect.
pub(super) fn mesh_sizes(scene: &Scene, run: &RunOptions, opts: &FemOptions) -> MeshSizes {
    let g = &scene.geometry;
    let res = run.resolution.unwrap_or(scene.numerics.resolution);
    let mut sizes = MeshSizes::of(res);
    if let Some(n) = opts.outlet_elements {
        sizes.outlet_elements = n.max(1);
    } else if run.until_fraction > 0.0 && matches!(g.bottom, Bottom::Flat { .. }) {
        sizes.outlet_elements = sizes.outlet_elements.max(opts.discharge_outlet_elements);
    }
    if run.until_fraction > 0.0 && matches!(g.bottom, Bottom::Hopper { .. }) {
        sizes.hopper_first_row_m = Some(opts.discharge_hopper_first_row * 0.5 * g.outlet_diameter());
    }
    if run.until_fraction > 0.0 {
        sizes.fan_out = opts.fan_out;
    }
    if let Some(a) = opts.row_aspect {
        sizes.dz_over_dr = a;
    }
    sizes
}

/// The scene's mesh at `sizes` in `layers` filling layers, refused where it would have more than
/// `MAX_ELEMENTS` rows (checked before it is built) or elements.
pub(super) fn build_mesh(scene: &Scene, sizes: MeshSizes, layers: usize) -> Result<Mesh, SetupError> {
    let g = &scene.geometry;
    // no row is taller than dz_over_dr column widths, and no column wider than the radius: a
    // lower bound on the rows, checked before the mesh is built
    let rows_at_least = g.surface_z() / (sizes.dz_over_dr * g.radius_m);
    // (a NaN count is refused too)
    if rows_at_least.is_nan() || rows_at_least > MAX_ELEMENTS as f64 {
        return Err(SetupError::MeshRows {
            scene: scene.name.clone(),
            rows: rows_at_least,
            cap: MAX_ELEMENTS,
        });
    }
    let mesh = Mesh::build_with(g, sizes, layers);
    // refused before the elements' state is allocated: a very slender or very tall silo
    // meshed at the resolution's element size would be a run of days
    if mesh.n_elements() > MAX_ELEMENTS {
        return Err(SetupError::MeshElements {
            scene: scene.name.clone(),
            elements: mesh.n_elements(),
            cap: MAX_ELEMENTS,
        });
    }
    Ok(mesh)
}

/// The bulk's Drucker–Prager material with the options' dilation cutoff and the scene's
/// stiffness scale on its bulk and shear moduli (with a warning where the scale is not 1).
pub(super) fn material(
    scene: &Scene,
    opts: &FemOptions,
    warnings: &mut Vec<String>,
) -> DruckerPragerMaterial {
    let mut mat = DruckerPragerMaterial::from_bulk(&scene.bulk);
    mat.dilation_cutoff_strain = opts.dilation_cutoff_strain;
    let stiffness = scene.numerics.fem_stiffness();
    if stiffness != 1.0 {
        mat.bulk *= stiffness;
        mat.shear *= stiffness;
        warnings.push(format!(
            "reduced stiffness: the bulk's E × {stiffness} ({:.3} MPa; the stable step × {:.2})",
            scene.bulk.youngs_modulus_pa * stiffness * 1e-6,
            1.0 / stiffness.sqrt()
        ));
    }
    mat
}

/// The highest subcycling level: none under a requested time step (one step for all elements),
/// at most 2 over a hopper, whose outlet elements are compressed in bursts that outrun a long
/// cycle (corn-hopper coarse diverged after 10 s of discharge at three levels, ran 40 s at two),
/// at most 6 over a flat floor.
pub(super) fn subcycle_levels(scene: &Scene, opts: &FemOptions) -> u8 {
    match scene.geometry.bottom {
        _ if scene.numerics.time_step_s.is_some() => 0,
        Bottom::Hopper { .. } => opts.subcycle_levels.min(2),
        Bottom::Flat { .. } => opts.subcycle_levels.min(6),
    }
}

/// The narrow columns over a refined flat outlet tied above its converging flow
/// (`FemOptions::tie_columns_above`) of `mesh`, built at `sizes` for up to `subcycle_levels`
/// levels, sized to its nodes and elements (empty where nothing is tied: no discharge, no
/// subcycling, an insert, a fan, one element across the outlet), with a warning where any are.
pub(super) fn tie_columns(
    scene: &Scene,
    run: &RunOptions,
    opts: &FemOptions,
    mesh: &Mesh,
    sizes: MeshSizes,
    subcycle_levels: u8,
    warnings: &mut Vec<String>,
) -> TiedColumns {
    let g = &scene.geometry;
    let r_out = 0.5 * g.outlet_diameter();
    let mut tied = match (opts.tie_columns_above, &g.bottom) {
        (Some(h), Bottom::Flat { .. })
            if run.until_fraction > 0.0
                && subcycle_levels > 0
                && mesh.cut.is_none()
                && mesh.fan_z[1] <= mesh.fan_z[0]
                && sizes.outlet_elements >= 2 =>
        {
            let d0 = r_out / sizes.outlet_elements as f64;
            let first_row = mesh.z_ref.iter().position(|&z| z >= h * r_out - 1e-9).unwrap_or(mesh.nz);
            TiedColumns::build(mesh, g.radius_m, opts.tie_width * d0, first_row)
        }
        _ => TiedColumns::default(),
    };
    tied.tie_of.resize(mesh.n_nodes(), NOT_TIED);
    tied.in_block.resize(mesh.n_elements(), false);
    tied.block_dt.resize(mesh.n_elements(), 0.0);
    if !tied.is_empty() {
        warnings.push(format!(
            "tied columns: above {:.2} m the narrow columns over the outlet move as {} blocks per row (multi-point constraint)",
            mesh.z_ref[tied.first_row],
            tied.blocks.len() / (mesh.nz - tied.first_row).max(1)
        ));
    }
    tied
}
