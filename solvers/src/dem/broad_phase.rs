//! Neighbour search: a uniform cell list (cell edge ≥ the interaction range plus the Verlet skin),
//! rebuilt only when some body has moved more than half the skin since the last build, and a full
//! (both-ways) Verlet neighbour list per body so the force loop gathers without writes to others.

use rayon::prelude::*;

use super::math::{V3, V3Ext};

/// One neighbour of a body: the other body's index and which periodic image of it (0: itself,
/// k: rotated by k × the sector angle about the axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Neighbour {
    /// Index of the other body.
    pub index: u32,
    /// Which periodic image of it (0: itself, k: rotated by k × the sector angle).
    pub image: u8,
}

/// A uniform grid of cubic cells over a box.
#[derive(Debug, Clone)]
pub struct CellGrid {
    /// The box's lower corner, m.
    pub lo: V3,
    /// Cell edge, m (at least the edge asked for; the cells tile the box exactly).
    pub cell: f64,
    /// Cells along x, y and z (1 to 4096 each).
    pub dims: [usize; 3],
}

impl CellGrid {
    /// Cells of edge at least `cell` over the box `lo`..`hi` (m).
    pub fn new(lo: V3, hi: V3, cell: f64) -> Self {
        let ext = hi - lo;
        let dims = [ext.x, ext.y, ext.z].map(|e| ((e / cell).floor() as usize).clamp(1, 4096));
        // Enlarge cells so they tile the box exactly and are never smaller than asked.
        let cell = [ext.x / dims[0] as f64, ext.y / dims[1] as f64, ext.z / dims[2] as f64]
            .into_iter()
            .fold(cell, f64::max);
        CellGrid { lo, cell, dims }
    }

    /// Cell coordinates of a point (points outside the box go to the border cells, which keeps
    /// the search complete: two points within one cell edge still land in adjacent cells).
    #[inline]
    pub fn coords(&self, p: V3) -> [usize; 3] {
        let f = |x: f64, lo: f64, n: usize| (((x - lo) / self.cell).floor().max(0.0) as usize).min(n - 1);
        [f(p.x, self.lo.x, self.dims[0]), f(p.y, self.lo.y, self.dims[1]), f(p.z, self.lo.z, self.dims[2])]
    }

    /// Flat index of the cell at coordinates `c`, x fastest, then y, then z.
    #[inline]
    pub fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid has no cells (never, as built: at least one cell per axis).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Entries of the grid: (position, body index, image), bucketed by cell (counting sort).
pub struct CellList {
    /// Offsets into `entries` per cell (CSR): cell c holds `entries[start[c]..start[c + 1]]`;
    /// one more than the cells.
    pub start: Vec<u32>,
    /// The entries (position m, body and image), cell by cell.
    pub entries: Vec<(V3, Neighbour)>,
}

impl CellList {
    /// Buckets `items` (position m, body and image) into the cells of `grid`, keeping their order
    /// within a cell.
    pub fn build(grid: &CellGrid, items: &[(V3, Neighbour)]) -> Self {
        let mut count = vec![0u32; grid.len() + 1];
        let cells: Vec<usize> = items.iter().map(|(p, _)| grid.index(grid.coords(*p))).collect();
        for &c in &cells {
            count[c + 1] += 1;
        }
        for i in 0..grid.len() {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut entries = vec![(V3::ZERO, Neighbour { index: 0, image: 0 }); items.len()];
        for (item, &c) in items.iter().zip(&cells) {
            entries[fill[c] as usize] = *item;
            fill[c] += 1;
        }
        CellList { start: count, entries }
    }

    /// Neighbour lists (CSR) of the active bodies at `points`: every entry within `range` (m)
    /// of point i for which `keep(i, entry)` holds, except the point itself (image 0 of the same
    /// index). Order is by cell then entry, the same for any thread count.
    pub fn neighbours(
        &self,
        grid: &CellGrid,
        points: &[V3],
        active: &[bool],
        range: f64,
        keep: impl Fn(usize, Neighbour) -> bool + Sync,
    ) -> (Vec<u32>, Vec<Neighbour>) {
        let mut cap = 32;
        loop {
            let mut flat = vec![Neighbour { index: 0, image: 0 }; points.len() * cap];
            let mut counts = vec![0usize; points.len()];
            flat.par_chunks_mut(cap).zip(counts.par_iter_mut()).enumerate().for_each(|(i, (out, count))| {
                if active[i] {
                    *count = self.scan(grid, points[i], i, range * range, out, &keep);
                }
            });
            let most = counts.iter().copied().max().unwrap_or(0);
            if most > cap {
                cap = most;
                continue;
            }
            let mut start = Vec::with_capacity(points.len() + 1);
            start.push(0u32);
            let mut list = Vec::with_capacity(counts.iter().sum());
            for (i, c) in counts.iter().enumerate() {
                list.extend_from_slice(&flat[i * cap..i * cap + c]);
                start.push(list.len() as u32);
            }
            return (start, list);
        }
    }

    /// Writes the neighbours of point `p` (body `i`) into `out`; returns how many there are
    /// (possibly more than `out` holds).
    fn scan(
        &self,
        grid: &CellGrid,
        p: V3,
        i: usize,
        r2: f64,
        out: &mut [Neighbour],
        keep: &impl Fn(usize, Neighbour) -> bool,
    ) -> usize {
        let c = grid.coords(p);
        let mut n = 0;
        for dz in -1i64..=1 {
            let z = c[2] as i64 + dz;
            if z < 0 || z >= grid.dims[2] as i64 {
                continue;
            }
            for dy in -1i64..=1 {
                let y = c[1] as i64 + dy;
                if y < 0 || y >= grid.dims[1] as i64 {
                    continue;
                }
                // the three cells along x are contiguous in the cell list
                let x0 = (c[0] as i64 - 1).max(0) as usize;
                let x1 = (c[0] + 1).min(grid.dims[0] - 1);
                let first = grid.index([x0, y as usize, z as usize]);
                let last = grid.index([x1, y as usize, z as usize]);
                for (q, nb) in &self.entries[self.start[first] as usize..self.start[last + 1] as usize] {
                    if nb.index as usize == i && nb.image == 0 {
                        continue;
                    }
                    if (*q - p).norm2() < r2 && keep(i, *nb) {
                        if n < out.len() {
                            out[n] = *nb;
                        }
                        n += 1;
                    }
                }
            }
        }
        n
    }
}
