//! A uniform grid of cells (a cell list), rebuilt by counting sort, with radius queries; and the
//! domain it lives in, open or periodic (minimum image).

use glam::DVec3;

/// Where particles live: an open box (positions anywhere; the box only sizes the grid) or a
/// periodic box `[min, max)` on every axis, whose distances follow the minimum image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// Lower corner, metres (or reduced units).
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
    /// Periodic on all three axes.
    pub periodic: bool,
}

impl Domain {
    /// An open domain: distances are plain differences.
    #[must_use]
    pub fn open() -> Self {
        Domain { min: DVec3::ZERO, max: DVec3::ZERO, periodic: false }
    }

    /// A periodic cube of side `l` from the origin.
    #[must_use]
    pub fn periodic_cube(l: f64) -> Self {
        Domain { min: DVec3::ZERO, max: DVec3::splat(l), periodic: true }
    }

    /// Side lengths.
    #[must_use]
    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }

    /// `b − a`, by the minimum image when periodic (for points inside the box, or less than
    /// half a box outside it).
    #[inline]
    #[must_use]
    pub fn delta(&self, a: DVec3, b: DVec3) -> DVec3 {
        let d = b - a;
        if self.periodic {
            let l = self.size();
            let image = |d: f64, l: f64| {
                if d > 0.5 * l {
                    d - l
                } else if d < -0.5 * l {
                    d + l
                } else {
                    d
                }
            };
            DVec3::new(image(d.x, l.x), image(d.y, l.y), image(d.z, l.z))
        } else {
            d
        }
    }

    /// `x` wrapped into the box when periodic; unchanged otherwise.
    #[inline]
    #[must_use]
    pub fn wrap(&self, x: DVec3) -> DVec3 {
        if self.periodic {
            let l = self.size();
            let y = x - self.min;
            self.min + (y - l * (y / l).floor())
        } else {
            x
        }
    }

    /// `x` itself when it is in the box (or the domain is open), else [`Domain::wrap`]`(x)`: a
    /// point already inside keeps its bits.
    #[inline]
    #[must_use]
    pub fn contain(&self, x: DVec3) -> DVec3 {
        if self.periodic && (x.cmplt(self.min).any() || x.cmpge(self.max).any()) { self.wrap(x) } else { x }
    }
}

/// A cell list: cells at least `radius` wide; particles sorted by cell with a counting sort.
#[derive(Clone, Debug, Default)]
pub struct CellList {
    origin: DVec3,
    cell: DVec3,
    dims: [usize; 3],
    periodic: bool,
    /// Cells per radius: the stencil reaches this many cells each way.
    reach: usize,
    /// Per cell, where its particles start in `items` (one more entry than cells).
    start: Vec<u32>,
    /// Particle indices, cell by cell, in index order within a cell.
    items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl CellList {
    /// Rebuilds the grid for `pos` with cells at least `radius` wide. An open domain is sized to
    /// the particles' bounding box. Allocation-free once the buffers have grown.
    pub fn build(&mut self, pos: &[DVec3], radius: f64, domain: &Domain) {
        self.build_fine(pos, radius, 1, domain);
    }

    /// [`CellList::build`] with cells `radius / per_radius` wide, searched `per_radius` cells
    /// each way: finer cells visit fewer candidates outside the radius (27 r³ of volume at 1
    /// per radius, 15.6 r³ at 2).
    pub fn build_fine(&mut self, pos: &[DVec3], radius: f64, per_radius: usize, domain: &Domain) {
        assert!(radius > 0.0, "cell radius must be positive");
        let per_radius = per_radius.max(1);
        let radius = radius / per_radius as f64;
        let (lo, hi) = if domain.periodic {
            (domain.min, domain.max)
        } else {
            let lo = pos.iter().copied().fold(DVec3::splat(f64::INFINITY), DVec3::min);
            let hi = pos.iter().copied().fold(DVec3::splat(f64::NEG_INFINITY), DVec3::max);
            if pos.is_empty() { (DVec3::ZERO, DVec3::ONE) } else { (lo, hi) }
        };
        let span = (hi - lo).max(DVec3::splat(1e-12));
        let cap = |n: f64| (n.floor() as usize).clamp(1, 1 << 10);
        let mut dims = [cap(span.x / radius), cap(span.y / radius), cap(span.z / radius)];
        // Too many cells for the particles wastes the sweep: at most ~2 cells per particle.
        while dims[0] * dims[1] * dims[2] > 2 * pos.len().max(64) {
            for d in &mut dims {
                *d = (*d / 2).max(1);
            }
        }
        if domain.periodic {
            // A stencil wider than the grid would visit a cell twice: one cell on that axis
            // instead, and the minimum image does the rest.
            for d in &mut dims {
                if *d < 2 * per_radius + 1 {
                    *d = 1;
                }
            }
        }
        // Coarsened cells may be wider than a radius: the stencil still covers it.
        self.reach = per_radius;
        self.origin = lo;
        self.cell = span / DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64);
        self.dims = dims;
        self.periodic = domain.periodic;
        let ncells = dims[0] * dims[1] * dims[2];
        self.start.clear();
        self.start.resize(ncells + 1, 0);
        self.cell_of.clear();
        for &x in pos {
            let c = self.cell_index(self.coords(domain.wrap(x)));
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..ncells {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(pos.len(), 0);
        // Scatter with a running cursor per cell, kept in the upper part of `start` shifted.
        let mut cursor = std::mem::take(&mut self.start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut cursor[c as usize];
            self.items[*slot as usize] = i as u32;
            *slot += 1;
        }
        // `cursor[c]` now holds the end of cell c = the start of c + 1; shift back.
        for c in (1..=ncells).rev() {
            cursor[c] = cursor[c - 1];
        }
        cursor[0] = 0;
        self.start = cursor;
    }

    fn coords(&self, x: DVec3) -> [usize; 3] {
        let q = (x - self.origin) / self.cell;
        let c = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        [c(q.x, self.dims[0]), c(q.y, self.dims[1]), c(q.z, self.dims[2])]
    }

    fn cell_index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Grid size in cells.
    #[must_use]
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Particle indices sorted by cell: a permutation that puts neighbours close in memory.
    #[must_use]
    pub fn order(&self) -> &[u32] {
        &self.items
    }

    /// Calls `f(j)` for every particle j in the cells around `x` that can lie within the cell
    /// size of it (a superset of the neighbours within `radius` ≤ the build radius).
    pub fn for_each_candidate(&self, x: DVec3, domain: &Domain, mut f: impl FnMut(u32)) {
        let c = self.coords(domain.wrap(x));
        let reach = self.reach.max(1);
        let range = |k: usize| -> std::ops::RangeInclusive<isize> {
            if self.dims[k] == 1 {
                0..=0
            } else if self.periodic {
                -(reach as isize)..=(reach as isize)
            } else {
                -(c[k].min(reach) as isize)..=((self.dims[k] - 1 - c[k]).min(reach) as isize)
            }
        };
        // Neighbour coordinates wrap by at most one grid length: no division per cell.
        let wrapped = |v: usize, d: isize, n: usize| {
            let w = v as isize + d;
            (if w < 0 {
                w + n as isize
            } else if w >= n as isize {
                w - n as isize
            } else {
                w
            }) as usize
        };
        let (nx, ny) = (self.dims[0], self.dims[1]);
        for dz in range(2) {
            let z = wrapped(c[2], dz, self.dims[2]);
            for dy in range(1) {
                let row = (z * ny + wrapped(c[1], dy, ny)) * nx;
                for dx in range(0) {
                    let cell = row + wrapped(c[0], dx, nx);
                    let (a, b) = (self.start[cell] as usize, self.start[cell + 1] as usize);
                    for &j in &self.items[a..b] {
                        f(j);
                    }
                }
            }
        }
    }

    /// True when particle `k` is the `k`-th in cell order for every `k` (the particles were
    /// sorted by this grid's cells): then a particle's later neighbours are exactly those in
    /// its own cell after it and in cells of higher index.
    #[must_use]
    pub fn in_cell_order(&self) -> bool {
        self.items.iter().enumerate().all(|(k, &i)| k == i as usize)
    }

    /// The cell particle `i` was binned in.
    #[must_use]
    pub fn cell_of(&self, i: usize) -> usize {
        self.cell_of[i] as usize
    }

    /// The particles of cell `c`, as a range of positions in cell order.
    #[must_use]
    pub fn cell_range(&self, c: usize) -> std::ops::Range<usize> {
        self.start[c] as usize..self.start[c + 1] as usize
    }

    /// True when every neighbour cell is one fixed image of itself (false when a periodic axis is
    /// one cell across, where the minimum image must decide).
    #[must_use]
    pub fn has_fixed_shifts(&self) -> bool {
        !(self.periodic && self.dims.contains(&1))
    }

    /// The cells of `c`'s stencil with an index of at least `c`, ascending, each with the shift
    /// that brings its particles next to `c` (a box length across a periodic face, else zero),
    /// into `out`. False, with `out` empty, when the grid is too coarse on some periodic axis
    /// for shifts to be unique (one cell across): use the minimum image instead.
    pub fn upper_stencil(&self, c: usize, l: DVec3, out: &mut Vec<(u32, DVec3)>) -> bool {
        out.clear();
        if !self.has_fixed_shifts() {
            return false;
        }
        let (nx, ny) = (self.dims[0], self.dims[1]);
        let coords = [c % nx, (c / nx) % ny, c / (nx * ny)];
        let reach = self.reach.max(1) as isize;
        // One axis: the neighbour coordinate and the shift, or none off an open grid.
        let step = |k: usize, d: isize| -> Option<(usize, f64)> {
            let n = self.dims[k] as isize;
            let w = coords[k] as isize + d;
            if (0..n).contains(&w) {
                Some((w as usize, 0.0))
            } else if !self.periodic {
                None
            } else if w < 0 {
                Some(((w + n) as usize, -[l.x, l.y, l.z][k]))
            } else {
                Some(((w - n) as usize, [l.x, l.y, l.z][k]))
            }
        };
        for dz in -reach..=reach {
            let Some((z, sz)) = step(2, dz) else { continue };
            for dy in -reach..=reach {
                let Some((y, sy)) = step(1, dy) else { continue };
                for dx in -reach..=reach {
                    let Some((x, sx)) = step(0, dx) else { continue };
                    let cell = (z * ny + y) * nx + x;
                    if cell >= c {
                        out.push((cell as u32, DVec3::new(sx, sy, sz)));
                    }
                }
            }
        }
        out.sort_unstable_by_key(|e| e.0);
        true
    }

    /// Every particle within `radius` (≤ the build radius) of `x`, by the domain's distance, into
    /// `out` in ascending index order.
    pub fn query(&self, pos: &[DVec3], x: DVec3, radius: f64, domain: &Domain, out: &mut Vec<u32>) {
        out.clear();
        let r2 = radius * radius;
        self.for_each_candidate(x, domain, |j| {
            if domain.delta(x, pos[j as usize]).length_squared() <= r2 {
                out.push(j);
            }
        });
        out.sort_unstable();
    }
}
