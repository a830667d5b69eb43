//! Points (by index) in a uniform grid over a fixed box, with nearest-point queries: the
//! venation's walkers and the paths they are drawn to.

use glam::DVec3;

/// Points (by index) in a uniform grid over a fixed box, with nearest-point queries that widen
/// ring by ring, or scan every point when there are few.
#[derive(Clone, Debug)]
pub(crate) struct PointGrid {
    min: DVec3,
    cell: f64,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
    /// Every point's index, in insertion order.
    pub(crate) items: Vec<u32>,
    /// The cells that hold points (to clear only those).
    used: Vec<u32>,
}

/// At most this many cells in a grid.
const MAX_CELLS: usize = 1 << 18;

impl PointGrid {
    pub(crate) fn new(min: DVec3, max: DVec3, cell: f64) -> Self {
        let extent = (max - min).max(DVec3::ZERO);
        let mut cell = cell;
        let dims = loop {
            let d = [extent.x, extent.y, extent.z].map(|e| ((e / cell).ceil() as usize).clamp(1, 1 << 20));
            if d[0] * d[1] * d[2] <= MAX_CELLS {
                break d;
            }
            cell *= 1.25;
        };
        PointGrid {
            min,
            cell,
            dims,
            cells: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
            items: Vec::new(),
            used: Vec::new(),
        }
    }

    fn coords(&self, x: DVec3) -> [usize; 3] {
        let c = (x - self.min) / self.cell;
        let f = |v: f64, d: usize| if v.is_nan() { 0 } else { (v.max(0.0) as usize).min(d - 1) };
        [f(c.x, self.dims[0]), f(c.y, self.dims[1]), f(c.z, self.dims[2])]
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    pub(crate) fn insert(&mut self, item: u32, x: DVec3) {
        let c = self.index(self.coords(x));
        if self.cells[c].is_empty() {
            self.used.push(c as u32);
        }
        self.cells[c].push(item);
        self.items.push(item);
    }

    pub(crate) fn clear(&mut self) {
        for &c in &self.used {
            self.cells[c as usize].clear();
        }
        self.used.clear();
        self.items.clear();
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The nearest point to `x` closer than `within` (index, distance) among those `skip`
    /// does not skip; ties go to the lower index.
    pub(crate) fn nearest(
        &self,
        x: DVec3,
        within: f64,
        pos: impl Fn(u32) -> DVec3,
        skip: impl Fn(u32) -> bool,
    ) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        let consider = |best: &mut Option<(u32, f64)>, i: u32| {
            if skip(i) {
                return;
            }
            let d = pos(i).distance(x);
            if d < within && best.is_none_or(|(b, bd)| d < bd || (d == bd && i < b)) {
                *best = Some((i, d));
            }
        };
        let c = self.coords(x);
        let max_ring = self.dims.iter().copied().max().unwrap_or(1);
        for r in 0..=max_ring {
            // Ring r's points are at least (r − 1) cells away.
            let bound = (r as f64 - 1.0) * self.cell;
            if best.is_some_and(|(_, d)| bound > d) || bound >= within {
                break;
            }
            // A ring's cells cost more than the points: scan them all instead.
            let side = (2 * r + 1).min(self.dims[0]) * (2 * r + 1).min(self.dims[1]) * (2 * r + 1).min(self.dims[2]);
            if side > 4 * self.items.len() + 8 {
                for &i in &self.items {
                    consider(&mut best, i);
                }
                return best;
            }
            let lo = c.map(|v| v.saturating_sub(r));
            let hi = [0, 1, 2].map(|a| (c[a] + r).min(self.dims[a] - 1));
            for k in lo[2]..=hi[2] {
                for j in lo[1]..=hi[1] {
                    for i in lo[0]..=hi[0] {
                        let ring = (i.abs_diff(c[0])).max(j.abs_diff(c[1])).max(k.abs_diff(c[2]));
                        if ring != r {
                            continue;
                        }
                        for &item in &self.cells[self.index([i, j, k])] {
                            consider(&mut best, item);
                        }
                    }
                }
            }
        }
        best
    }
}
