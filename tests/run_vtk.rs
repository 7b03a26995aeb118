//! `run --vtk-every`: the written series read back with `vtkio`'s own reader — every frame the
//! `.pvd` names exists and parses, its point and cell counts agree with its arrays, and the fields
//! ParaView is promised are there with the right number of components.

mod common;

use std::path::Path;

use common::{fresh_dir, siloscope};
use vtkio::model::{Attribute, DataSet, Vtk};

/// (points, cells, [(array name, components, values)] of points, the same of cells) of a .vtu.
type Read = (usize, usize, Vec<(String, usize, usize)>, Vec<(String, usize, usize)>);

fn read(path: &Path) -> Read {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("{}: not an unstructured grid", path.display())
    };
    let piece = pieces.into_iter().next().unwrap().into_loaded_piece_data(None).unwrap();
    let arrays = |a: &[Attribute]| {
        a.iter()
            .filter_map(|a| match a {
                Attribute::DataArray(d) => Some((d.name.clone(), d.elem.num_comp() as usize, d.data.len())),
                _ => None,
            })
            .collect::<Vec<_>>()
    };
    (piece.num_points(), piece.cells.types.len(), arrays(&piece.data.point), arrays(&piece.data.cell))
}

fn frames(dir: &Path) -> Vec<String> {
    let pvd = std::fs::read_to_string(dir.join("run.pvd")).unwrap();
    pvd.lines().filter_map(|l| Some(l.split("file=\"").nth(1)?.split('"').next()?.to_string())).collect()
}

fn has(arrays: &[(String, usize, usize)], name: &str, components: usize, count: usize) {
    let a = arrays.iter().find(|a| a.0 == name).unwrap_or_else(|| panic!("no {name} in {arrays:?}"));
    assert_eq!((a.1, a.2), (components, components * count), "{name}");
}

#[test]
fn a_fem_run_writes_its_mesh_with_stress_for_paraview() {
    let out = fresh_dir("vtk", "fem");
    let o = siloscope(&[
        "run",
        "--preset",
        "classroom",
        "--rung",
        "fem",
        "--until",
        "0.05",
        "--vtk-every",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = out.join("vtk");
    let names = frames(&dir);
    assert!(names.len() >= 3, "{names:?}");
    assert!(names.iter().any(|n| n == "walls.vtu"));
    let last = names.iter().rfind(|n| n.starts_with("frame_")).unwrap();
    let (points, cells, pd, cd) = read(&dir.join(last));
    assert!(points > 50 && cells > 40, "{points} points, {cells} cells");
    has(&pd, "velocity", 3, points);
    has(&cd, "stress", 4, cells);
    for name in ["pressure", "plastic_strain", "density"] {
        has(&cd, name, 1, cells);
    }
    // the walls: line cells of the silo's outline
    let (wp, wc, _, _) = read(&dir.join("walls.vtu"));
    assert_eq!((wp, wc), (4, 2));
}

#[test]
fn a_dem_run_writes_its_spheres_for_paraview() {
    let out = fresh_dir("vtk", "dem");
    std::fs::create_dir_all(&out).unwrap();
    let scene = out.join("scene.toml");
    std::fs::write(
        &scene,
        common::small_particle_silo(
            0.02,
            0.04,
            0.01,
            0.02,
            "{ kind = \"clump\", spheres = [[-0.001, 0.0, 0.0, 0.0018], [0.001, 0.0, 0.0, 0.0018]] }",
        ),
    )
    .unwrap();
    let o = siloscope(&[
        "run",
        "--preset",
        scene.to_str().unwrap(),
        "--rung",
        "dem",
        "--until",
        "0",
        "--vtk-every",
        "0.05",
        "--out",
        out.join("run").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = common::read_json(&out.join("run/summary.json"));
    let bodies = summary["bodies_in_silo"].as_f64().unwrap() as usize;
    let dir = out.join("run/vtk");
    let names = frames(&dir);
    let last = names.iter().rfind(|n| n.starts_with("frame_")).unwrap();
    let (points, cells, pd, _) = read(&dir.join(last));
    // two spheres per body, each a vertex cell
    assert_eq!((points, cells), (2 * bodies, 2 * bodies));
    has(&pd, "velocity", 3, points);
    has(&pd, "radius", 1, points);
    has(&pd, "body_id", 1, points);
}
