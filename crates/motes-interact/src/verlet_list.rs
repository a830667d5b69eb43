//! Verlet neighbour lists: every pair closer than cutoff + skin, found with a cell list and kept
//! until some particle has moved more than half the skin since the list was built (then no pair
//! can have come within the cutoff unseen).

use crate::cells::{CellList, Domain};
use glam::DVec3;

/// A half neighbour list (each pair once, `j > i`), in compressed rows.
#[derive(Clone, Debug, Default)]
pub struct VerletList {
    /// Interaction cutoff.
    pub cutoff: f64,
    /// Extra radius kept in the list.
    pub skin: f64,
    start: Vec<u32>,
    neighbors: Vec<u32>,
    reference: Vec<DVec3>,
    cells: CellList,
    /// Per chunk of particles: their neighbours, and each one's count.
    chunks: Vec<(Vec<u32>, Vec<u32>)>,
    /// How many times the list has been built.
    pub builds: usize,
    /// Whether the last build found the particles in cell order and took the fast path.
    pub sorted_build: bool,
    /// LAMMPS's `neigh_modify every N check no`: rebuild on every N-th update without looking
    /// at how far particles moved. Pairs that come within the cutoff between rebuilds are
    /// missed; offered only to reproduce benchmarks run with those settings. Default `None`:
    /// rebuild exactly when some particle has moved more than skin/2.
    pub every: Option<u32>,
    /// Updates since the last build that did not rebuild.
    since_build: u32,
    /// Built since the last update (a caller built it just before this step's update): with
    /// `every`, that update then counts as the build's.
    fresh: bool,
    /// Scratch: wrapped positions for the fast path, as columns.
    wrapped: [Vec<f64>; 3],
    /// The caller holds the list for this update (with `every`: an evaluation that is not a
    /// step's first, which neither counts nor rebuilds).
    pub hold: bool,
    /// Only pairs of particles both marked here are kept (a law scoped to some emitters'
    /// particles: the others neither feel nor exert it). Empty: every pair. Indexed like the
    /// positions the list is built from; the caller keeps it in their order.
    pub keep: Vec<bool>,
    /// The build count at which `keep` was last applied.
    kept_at: usize,
    /// Scratch for [`VerletList::set_keep`].
    scratch_keep: Vec<bool>,
    /// The last build stopped at [`MAX_PAIRS_PER_PARTICLE`] pairs a particle on average (nearly
    /// every particle within one reach of the others: a dense burst, or a step that collapsed
    /// them): the pair sum then goes over all pairs instead (`pair_sum::pair_forces`), rather
    /// than keep a list of n²/2 pairs that would exhaust memory.
    pub overfull: bool,
}

/// More later neighbours than this a particle on average, within one chunk of particles, and
/// the list is not worth keeping (a dense liquid has ~40 within 2.8σ).
pub const MAX_PAIRS_PER_PARTICLE: usize = 1024;

impl VerletList {
    /// What rebuilds the list exactly as it is, for checkpoints: the positions of its last
    /// build, whether that build took the sorted path, and its counters (builds, updates since
    /// the build, built-since-the-last-update), as bytes.
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(24 + 24 * self.reference.len());
        out.push(self.sorted_build as u8);
        out.push(self.fresh as u8);
        out.extend_from_slice(&(self.builds as u64).to_le_bytes());
        out.extend_from_slice(&self.since_build.to_le_bytes());
        out.extend_from_slice(&(self.reference.len() as u64).to_le_bytes());
        for x in &self.reference {
            for c in x.to_array() {
                out.extend_from_slice(&c.to_bits().to_le_bytes());
            }
        }
        out
    }

    /// Rebuilds the list that [`VerletList::save`] described (the same rows: a build is a
    /// function of the positions and the path alone).
    pub fn restore(&mut self, bytes: &[u8], domain: &Domain) -> Result<(), String> {
        let bad = || "a malformed neighbour list".to_string();
        let (head, rest) = bytes.split_at_checked(22).ok_or_else(bad)?;
        let u64_at = |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"));
        let (sorted, fresh) = (head[0] != 0, head[1] != 0);
        let builds = u64_at(head, 2) as usize;
        let since_build = u32::from_le_bytes(head[10..14].try_into().expect("4 bytes"));
        let n = u64_at(head, 14) as usize;
        if n.checked_mul(24) != Some(rest.len()) {
            return Err(bad());
        }
        let f = |k: usize| f64::from_bits(u64_at(rest, 8 * k));
        let reference: Vec<DVec3> = (0..n).map(|i| DVec3::new(f(3 * i), f(3 * i + 1), f(3 * i + 2))).collect();
        // Built whole: the caller's mask, in the restored order, is applied at its next use.
        self.keep.clear();
        if builds > 0 {
            self.build_with(&reference, domain, sorted);
        } else {
            *self = VerletList { cutoff: self.cutoff, skin: self.skin, every: self.every, ..Default::default() };
        }
        self.builds = builds;
        self.since_build = since_build;
        self.fresh = fresh;
        self.kept_at = usize::MAX;
        Ok(())
    }

    /// An empty list for `cutoff` with `skin`.
    #[must_use]
    pub fn new(cutoff: f64, skin: f64) -> Self {
        VerletList { cutoff, skin, ..Default::default() }
    }

    /// True when the list must be rebuilt: never built, the particle count changed, or some
    /// particle moved more than skin/2 since the last build.
    #[must_use]
    pub fn stale(&self, pos: &[DVec3], domain: &Domain) -> bool {
        if self.reference.len() != pos.len() || self.builds == 0 {
            return true;
        }
        if let Some(n) = self.every {
            return self.since_build + 1 >= n.max(1);
        }
        moved_beyond(pos, &self.reference, None::<&fn(usize) -> DVec3>, 0.5 * self.skin, domain)
    }

    /// True when the list is stale now or will be after a step of `h` seconds: some particle
    /// carried on by `ahead(i)` (m: its velocity and acceleration's h·v + h²·a/2) has moved more
    /// than 0.49 skin since the build (a fiftieth of the half skin to spare for what the
    /// integrator does otherwise). For rebuilding just before the list would go stale, at a
    /// moment of the caller's choosing; a prediction that misses only means the list rebuilds
    /// at the forces instead.
    #[must_use]
    pub fn stale_after(&self, pos: &[DVec3], ahead: impl Fn(usize) -> DVec3 + Sync, domain: &Domain) -> bool {
        if self.reference.len() != pos.len() || self.builds == 0 || self.every.is_some() {
            return self.stale(pos, domain);
        }
        moved_beyond(pos, &self.reference, Some(&ahead), 0.49 * self.skin, domain)
    }

    /// Rebuilds if [`VerletList::stale`]; returns whether it did.
    pub fn update(&mut self, pos: &[DVec3], domain: &Domain) -> bool {
        if self.hold && self.every.is_some() && self.builds > 0 && self.reference.len() == pos.len() {
            return false;
        }
        // Counting updates (`every`): a build made just before this update is this update's.
        if std::mem::take(&mut self.fresh) && self.every.is_some() && self.reference.len() == pos.len() {
            return false;
        }
        if !self.stale(pos, domain) {
            self.since_build = self.since_build.saturating_add(1);
            return false;
        }
        self.build(pos, domain);
        self.fresh = false;
        true
    }

    /// Builds the list now: chunks of particles in parallel, joined in order (the same list on
    /// any number of threads).
    pub fn build(&mut self, pos: &[DVec3], domain: &Domain) {
        self.build_with(pos, domain, false);
    }

    /// [`VerletList::build`] for particles sorted by the order of a [`CellList`] built over
    /// them with cells one reach (cutoff + skin) wide, as the pair law ([`crate::in_system::PairInteraction`]) has the store sorted: then a
    /// particle's later neighbours are whole cells of higher index, scanned as contiguous
    /// ranges with fixed image shifts (half the candidates, no minimum image per candidate,
    /// rows ascending without sorting). Falls back to the general build when they are not.
    pub fn build_sorted(&mut self, pos: &[DVec3], domain: &Domain) {
        self.build_with(pos, domain, true);
    }

    fn build_with(&mut self, pos: &[DVec3], domain: &Domain, try_sorted: bool) {
        use rayon::prelude::*;
        let reach = self.cutoff + self.skin;
        self.sorted_build = false;
        if try_sorted {
            self.cells.build_fine(pos, reach, 1, domain);
            self.sorted_build = self.cells.has_fixed_shifts() && self.cells.in_cell_order();
        }
        if !self.sorted_build {
            // Cells half a reach wide: their 5³ stencil holds fewer candidates than 3³ whole ones.
            self.cells.build_fine(pos, reach, 2, domain);
        }
        let r2 = reach * reach;
        let per = 2048;
        let max_pairs = per * MAX_PAIRS_PER_PARTICLE;
        let overfull = std::sync::atomic::AtomicBool::new(false);
        self.chunks.resize_with(pos.len().div_ceil(per), Default::default);
        let cells = &self.cells;
        if self.sorted_build {
            // Particles in cell order: a particle's later neighbours are the rest of its cell
            // and the cells of higher index, whole ranges at once, each with its fixed image
            // shift. Half the candidates of the full stencil, no minimum image per candidate,
            // and the rows come out ascending.
            let w = Columns::of(pos.iter().map(|x| domain.wrap(*x)), &mut self.wrapped);
            let l = domain.size();
            self.chunks.par_iter_mut().enumerate().for_each(|(c, (neighbors, counts))| {
                neighbors.clear();
                counts.clear();
                let mut stencil: Vec<(u32, DVec3)> = Vec::with_capacity(64);
                let mut stencil_of = usize::MAX;
                for i in c * per..((c + 1) * per).min(pos.len()) {
                    let cell = cells.cell_of(i);
                    if cell != stencil_of {
                        cells.upper_stencil(cell, l, &mut stencil);
                        stencil_of = cell;
                    }
                    let x = w.at(i);
                    let first = neighbors.len();
                    if first > max_pairs {
                        overfull.store(true, std::sync::atomic::Ordering::Relaxed);
                        counts.push(0);
                        continue;
                    }
                    for &(other, shift) in &stencil {
                        let mut range = cells.cell_range(other as usize);
                        if other as usize == cell {
                            range.start = i + 1;
                        }
                        w.append_near(x - shift, r2, range, neighbors);
                    }
                    counts.push((neighbors.len() - first) as u32);
                }
            });
            self.overfull = overfull.into_inner();
            self.join_chunks(pos);
            return;
        }
        self.chunks.par_iter_mut().enumerate().for_each(|(c, (neighbors, counts))| {
            neighbors.clear();
            counts.clear();
            for i in c * per..((c + 1) * per).min(pos.len()) {
                let x = pos[i];
                let first = neighbors.len();
                if first > max_pairs {
                    overfull.store(true, std::sync::atomic::Ordering::Relaxed);
                    counts.push(0);
                    continue;
                }
                cells.for_each_candidate(x, domain, |j| {
                    if j as usize > i && domain.delta(x, pos[j as usize]).length_squared() <= r2 {
                        neighbors.push(j);
                    }
                });
                neighbors[first..].sort_unstable();
                counts.push((neighbors.len() - first) as u32);
            }
        });
        self.overfull = overfull.into_inner();
        self.join_chunks(pos);
    }

    /// Joins the chunks' rows in order and keeps the positions of the build.
    fn join_chunks(&mut self, pos: &[DVec3]) {
        self.start.clear();
        self.neighbors.clear();
        self.start.push(0);
        for (neighbors, counts) in &self.chunks {
            self.neighbors.extend_from_slice(neighbors);
            for &k in counts {
                let last = *self.start.last().expect("starts with 0");
                self.start.push(last + k);
            }
        }
        self.reference.clear();
        self.reference.extend_from_slice(pos);
        self.builds += 1;
        self.since_build = 0;
        self.fresh = true;
        self.apply_keep();
    }

    /// Sets the mask of the particles kept; a mask that differs from the one in force (a
    /// particle's slot now holds one of another emitter, with nothing moved far enough to
    /// rebuild) forces a rebuild at the next update, since filtered pairs cannot come back.
    pub fn set_keep(&mut self, keep: impl Iterator<Item = bool>) {
        self.scratch_keep.clear();
        self.scratch_keep.extend(keep);
        if self.scratch_keep != self.keep {
            std::mem::swap(&mut self.keep, &mut self.scratch_keep);
            if self.kept_at == self.builds && self.builds > 0 {
                // Built and filtered with another mask: stale.
                self.reference.clear();
            }
        }
    }

    /// Drops the pairs `keep` excludes, once per build (a no-op without a mask, or when it no
    /// longer fits the particles, which the caller's next mask fixes). Returns whether the list
    /// is filtered for this build.
    pub fn apply_keep(&mut self) -> bool {
        if self.keep.is_empty() || self.kept_at == self.builds {
            return self.kept_at == self.builds;
        }
        if self.keep.len() != self.len() {
            return false;
        }
        let mut w = 0;
        let mut from = 0;
        for i in 0..self.len() {
            let end = self.start[i + 1] as usize;
            if self.keep[i] {
                for k in from..end {
                    let j = self.neighbors[k];
                    if self.keep[j as usize] {
                        self.neighbors[w] = j;
                        w += 1;
                    }
                }
            }
            from = end;
            self.start[i + 1] = w as u32;
        }
        self.neighbors.truncate(w);
        self.kept_at = self.builds;
        true
    }

    /// The neighbours `j > i` of particle `i`, ascending.
    #[must_use]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neighbors[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Pairs in the list.
    #[must_use]
    pub fn pairs(&self) -> usize {
        self.neighbors.len()
    }

    /// Particles the list was built for.
    #[must_use]
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// True when built for no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell list of the last build (its [`CellList::order`] sorts particles by cell).
    #[must_use]
    pub fn cells(&self) -> &CellList {
        &self.cells
    }
}

/// Positions as three columns, for the sorted build's scan of contiguous ranges.
struct Columns<'a> {
    x: &'a [f64],
    y: &'a [f64],
    z: &'a [f64],
}

impl<'a> Columns<'a> {
    /// The columns of `pos`, kept in `store`.
    fn of(pos: impl Iterator<Item = DVec3>, store: &'a mut [Vec<f64>; 3]) -> Self {
        let [x, y, z] = store;
        x.clear();
        y.clear();
        z.clear();
        for p in pos {
            x.push(p.x);
            y.push(p.y);
            z.push(p.z);
        }
        Columns { x, y, z }
    }

    /// Position `i`.
    fn at(&self, i: usize) -> DVec3 {
        DVec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Appends to `out` every `j` in `range` with |x_j − origin|² ≤ r2, ascending. With AVX2
    /// (checked at run time) four candidates at a time, kept by a shuffle from the comparison's
    /// mask rather than by a branch the predictor would miss on three candidates in four; the
    /// same comparisons (the same arithmetic, no FMA) either way, so the same list.
    fn append_near(&self, origin: DVec3, r2: f64, range: std::ops::Range<usize>, out: &mut Vec<u32>) {
        let mut j = range.start;
        #[cfg(target_arch = "x86_64")]
        if range.len() >= 4 && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 is present; the range lies inside the columns.
            j = unsafe { self.append_near_avx2(origin, r2, range.clone(), out) };
        }
        for j in j..range.end {
            let d = self.at(j) - origin;
            if d.length_squared() <= r2 {
                out.push(j as u32);
            }
        }
    }

    /// The whole batches of four of [`Columns::append_near`]; returns where the rest starts.
    ///
    /// # Safety
    /// AVX2 must be available and `range` must lie inside the columns.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn append_near_avx2(
        &self,
        origin: DVec3,
        r2: f64,
        range: std::ops::Range<usize>,
        out: &mut Vec<u32>,
    ) -> usize {
        use std::arch::x86_64::*;
        /// For each 4-bit mask of kept lanes, the byte shuffle that packs their indices first.
        const PACK: [[u8; 16]; 16] = {
            let mut table = [[0x80u8; 16]; 16];
            let mut mask = 0;
            while mask < 16 {
                let (mut at, mut lane) = (0, 0);
                while lane < 4 {
                    if mask & (1 << lane) != 0 {
                        let mut b = 0;
                        while b < 4 {
                            table[mask][4 * at + b] = (4 * lane + b) as u8;
                            b += 1;
                        }
                        at += 1;
                    }
                    lane += 1;
                }
                mask += 1;
            }
            table
        };
        assert!(range.end <= self.x.len() && self.y.len() == self.x.len() && self.z.len() == self.x.len());
        let full = range.start + range.len() / 4 * 4;
        out.reserve(range.len() + 4);
        let (ox, oy, oz, limit) =
            (_mm256_set1_pd(origin.x), _mm256_set1_pd(origin.y), _mm256_set1_pd(origin.z), _mm256_set1_pd(r2));
        let mut k = out.len();
        let base = out.as_mut_ptr();
        let mut j = range.start;
        while j < full {
            // SAFETY: j + 4 ≤ range.end ≤ the columns' length; `out` has room for k + 4 (each
            // batch keeps at most four, reserved above).
            unsafe {
                let dx = _mm256_sub_pd(_mm256_loadu_pd(self.x.as_ptr().add(j)), ox);
                let dy = _mm256_sub_pd(_mm256_loadu_pd(self.y.as_ptr().add(j)), oy);
                let dz = _mm256_sub_pd(_mm256_loadu_pd(self.z.as_ptr().add(j)), oz);
                let d2 =
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
                let mask = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(d2, limit)) as usize;
                let ids = _mm_add_epi32(_mm_set1_epi32(j as i32), _mm_set_epi32(3, 2, 1, 0));
                let packed = _mm_shuffle_epi8(ids, _mm_loadu_si128(PACK[mask].as_ptr().cast()));
                _mm_storeu_si128(base.add(k).cast(), packed);
                k += mask.count_ones() as usize;
                out.set_len(k);
            }
            j += 4;
        }
        full
    }
}

/// Whether some particle is farther than `reach` from its reference position (minimum image in
/// a periodic box, for displacements under 1.5 box lengths), its position first carried on by
/// `ahead(i)` when given. Branch-free over blocks (a select per coordinate for the image);
/// stops at the first block with a particle beyond.
fn moved_beyond<A: Fn(usize) -> DVec3 + Sync>(
    pos: &[DVec3],
    reference: &[DVec3],
    ahead: Option<&A>,
    reach: f64,
    domain: &Domain,
) -> bool {
    const BLOCK: usize = 256;
    let limit = reach * reach;
    let (l, periodic) = (domain.size(), domain.periodic);
    let image = |d: f64, l: f64| {
        if periodic {
            let over = if d > 0.5 * l { l } else { 0.0 };
            let under = if d < -0.5 * l { l } else { 0.0 };
            d - over + under
        } else {
            d
        }
    };
    let farthest = |k: usize| {
        let (lo, hi) = (k * BLOCK, ((k + 1) * BLOCK).min(pos.len()));
        let mut m = 0.0f64;
        for i in lo..hi {
            let mut d = pos[i] - reference[i];
            if let Some(ahead) = ahead {
                d += ahead(i);
            }
            let (x, y, z) = (image(d.x, l.x), image(d.y, l.y), image(d.z, l.z));
            m = m.max(x * x + y * y + z * z);
        }
        m
    };
    let blocks = pos.len().div_ceil(BLOCK);
    if blocks > 64 {
        // Large stores on the thread pool (the answer is the same: whether any block is beyond).
        use rayon::prelude::*;
        return (0..blocks).into_par_iter().with_min_len(16).any(|k| farthest(k) > limit);
    }
    (0..blocks).any(|k| farthest(k) > limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<DVec3> {
        (0..n).map(|i| DVec3::new(i as f64 * 0.125, 0.0, 0.0)).collect()
    }

    /// A mask drops the pairs with an unmarked particle; a different mask on the same,
    /// unmoved particles forces a rebuild (filtered pairs cannot come back otherwise).
    #[test]
    fn a_changed_mask_rebuilds_the_list() {
        let (pos, domain) = (line(10), Domain::open());
        let mut list = VerletList::new(0.25, 0.05);
        list.set_keep((0..10).map(|i| i % 2 == 0));
        assert!(list.update(&pos, &domain));
        let kept: usize = (0..10).map(|i| list.of(i).len()).sum();
        // Even particles 0.25 apart, within the reach 0.3: 0-2, 2-4, 4-6, 6-8.
        assert_eq!(kept, 4);
        assert!(!list.update(&pos, &domain), "nothing moved, same mask: no rebuild");
        list.set_keep((0..10).map(|_| true));
        assert!(list.update(&pos, &domain), "a new mask rebuilds");
        let all: usize = (0..10).map(|i| list.of(i).len()).sum();
        // Every particle with its next two (0.125 and 0.25 away): 9 + 8.
        assert_eq!(all, 17);
    }

    /// Everything within one reach of everything: the build stops at its cap and says so.
    #[test]
    fn a_collapsed_cloud_stops_the_build_at_its_cap() {
        let pos = vec![DVec3::ZERO; 3000];
        let mut list = VerletList::new(1.0, 0.1);
        list.build(&pos, &Domain::open());
        assert!(list.overfull);
        assert!(list.pairs() <= 3000 * MAX_PAIRS_PER_PARTICLE + 2048 * 3000);
    }
}
