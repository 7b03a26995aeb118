//! A solver's state as a field for a viewer such as ParaView: points, cells and the quantities on
//! them, SI units, tension-positive stresses. The front ends draw `Snapshot`s; this is the fuller
//! state a `run --vtk` writes at intervals.

/// The cells of a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldCells {
    /// Each point on its own (particles).
    Points,
    /// Quadrilaterals of four point indices, counter-clockwise in the (r, z) plane (the FEM mesh).
    Quads(Vec<[u32; 4]>),
}

/// One named quantity per point or per cell, `components` values each, flattened.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldArray {
    /// The array's name in the viewer (`velocity`, `radius`, ...).
    pub name: &'static str,
    /// Values per point or cell: 1 for a scalar, 3 for a vector.
    pub components: usize,
    /// The values, SI, `components` per point or cell in their order.
    pub values: Vec<f64>,
}

/// One frame of a solver's field.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldFrame {
    /// Simulated time, s.
    pub time_s: f64,
    /// Point coordinates (x, y, z), m: the DEM's sphere centres in its modelled sector; the FEM's
    /// nodes in the (r, z) half-plane as (r, 0, z).
    pub points: Vec<[f64; 3]>,
    /// The cells over the points.
    pub cells: FieldCells,
    /// Quantities per point, each one value set per entry of `points`.
    pub point_data: Vec<FieldArray>,
    /// Quantities per cell, each one value set per cell of `cells`.
    pub cell_data: Vec<FieldArray>,
}

impl FieldFrame {
    /// Checks that every array holds `components` values per point or cell (a writer relies on it).
    pub fn is_consistent(&self) -> bool {
        let cells = match &self.cells {
            FieldCells::Points => self.points.len(),
            FieldCells::Quads(q) => q.len(),
        };
        self.point_data.iter().all(|a| a.values.len() == a.components * self.points.len())
            && self.cell_data.iter().all(|a| a.values.len() == a.components * cells)
    }
}
