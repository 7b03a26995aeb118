//! `run --vtk-every S`: a run's field written for ParaView as a time series, `OUT/vtk/run.pvd`
//! over `frame_NNNNN.vtu` files (VTK XML unstructured grids written by the `vtkio` crate), and the
//! silo's walls and insert as lines in the (r, z) half-plane, `walls.vtu`. The `.pvd` collection
//! itself is a four-line XML index that `vtkio` has no type for, so it is written here.

use std::path::{Path, PathBuf};

use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::{FieldArray, FieldCells, FieldFrame};
use siloscope_solvers::solver::Solver;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

/// The folder under the run's output folder.
pub const VTK_DIR: &str = "vtk";

/// The frames of one run, written as the run passes each multiple of the interval.
pub struct VtkSeries {
    dir: PathBuf,
    every_s: f64,
    next_s: f64,
    /// (simulated time s, file name) of every frame written.
    frames: Vec<(f64, String)>,
}

fn array(a: &FieldArray) -> Attribute {
    let elem =
        if a.components == 3 { ElementType::Vectors } else { ElementType::Generic(a.components as u32) };
    Attribute::DataArray(DataArray { name: a.name.to_string(), elem, data: IOBuffer::F64(a.values.clone()) })
}

/// A frame as a VTK XML unstructured grid.
pub fn frame_vtk(f: &FieldFrame) -> Vtk {
    let (connectivity, offsets, types): (Vec<u64>, Vec<u64>, Vec<CellType>) = match &f.cells {
        FieldCells::Points => {
            let n = f.points.len() as u64;
            ((0..n).collect(), (1..=n).collect(), vec![CellType::Vertex; n as usize])
        }
        FieldCells::Quads(q) => (
            q.iter().flat_map(|c| c.iter().map(|&i| i as u64)).collect(),
            (1..=q.len() as u64).map(|k| 4 * k).collect(),
            vec![CellType::Quad; q.len()],
        ),
    };
    Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: String::from("siloscope"),
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(f.points.iter().flatten().copied().collect()),
            cells: Cells { cell_verts: VertexNumbers::XML { connectivity, offsets }, types },
            data: Attributes {
                point: f.point_data.iter().map(array).collect(),
                cell: f.cell_data.iter().map(array).collect(),
            },
        }),
    }
}

/// The silo's outline in the (r, z) half-plane as line cells: the wall from the outlet to the top
/// (hopper or floor, then cylinder) and the insert's outline.
fn walls_vtk(scene: &Scene) -> Vtk {
    let g = &scene.geometry;
    let r_out = 0.5 * g.outlet_diameter();
    let mut lines: Vec<Vec<[f64; 2]>> = vec![match g.hopper_half_angle() {
        Some(_) => vec![[r_out, 0.0], [g.radius_m, g.transition_z()], [g.radius_m, g.top_z()]],
        None => vec![[r_out, 0.0], [g.radius_m, 0.0], [g.radius_m, g.top_z()]],
    }];
    if let Some(ins) = &g.insert {
        lines.push(ins.outline());
    }
    let mut points = Vec::new();
    let (mut connectivity, mut offsets, mut types) = (Vec::new(), Vec::new(), Vec::new());
    for l in &lines {
        for w in l.windows(2) {
            for p in w {
                connectivity.push((points.len() / 3) as u64);
                points.extend([p[0], 0.0, p[1]]);
            }
            offsets.push(connectivity.len() as u64);
            types.push(CellType::Line);
        }
    }
    Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: String::from("siloscope walls"),
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(points),
            cells: Cells { cell_verts: VertexNumbers::XML { connectivity, offsets }, types },
            data: Attributes::new(),
        }),
    }
}

impl VtkSeries {
    /// A series into `out/vtk/` (emptied of an earlier series' frames), one frame every `every_s`
    /// of simulated time from t = 0, with the scene's walls written at once.
    pub fn new(out: &Path, every_s: f64, scene: &Scene) -> Result<VtkSeries, String> {
        let dir = out.join(VTK_DIR);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        walls_vtk(scene)
            .export(dir.join("walls.vtu"))
            .map_err(|e| format!("{}: walls.vtu: {e}", dir.display()))?;
        Ok(VtkSeries { dir, every_s, next_s: 0.0, frames: Vec::new() })
    }

    /// Writes a frame if the solver has passed the next multiple of the interval (one frame per
    /// call, however many multiples it passed).
    pub fn offer(&mut self, time_s: f64, solver: &dyn Solver) -> Result<(), String> {
        if time_s + 1e-12 < self.next_s {
            return Ok(());
        }
        let Some(frame) = solver.field() else { return Ok(()) };
        let name = format!("frame_{:05}.vtu", self.frames.len());
        frame_vtk(&frame)
            .export(self.dir.join(&name))
            .map_err(|e| format!("{}: {name}: {e}", self.dir.display()))?;
        self.frames.push((frame.time_s, name));
        self.next_s = (frame.time_s / self.every_s).floor() * self.every_s + self.every_s;
        Ok(())
    }

    /// Writes the last frame and `run.pvd`, the time series ParaView opens.
    pub fn finish(mut self, solver: &dyn Solver) -> Result<usize, String> {
        self.next_s = 0.0;
        if let Some(f) = solver.field().filter(|f| self.frames.last().is_none_or(|l| l.0 < f.time_s)) {
            let name = format!("frame_{:05}.vtu", self.frames.len());
            frame_vtk(&f)
                .export(self.dir.join(&name))
                .map_err(|e| format!("{}: {name}: {e}", self.dir.display()))?;
            self.frames.push((f.time_s, name));
        }
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, name) in &self.frames {
            pvd.push_str(&format!("    <DataSet timestep=\"{t:.6}\" part=\"0\" file=\"{name}\"/>\n"));
        }
        pvd.push_str(
            "    <DataSet timestep=\"0\" part=\"1\" file=\"walls.vtu\"/>\n  </Collection>\n</VTKFile>\n",
        );
        std::fs::write(self.dir.join("run.pvd"), pvd)
            .map_err(|e| format!("{}: run.pvd: {e}", self.dir.display()))?;
        Ok(self.frames.len())
    }
}
