//! The particle store: one column per attribute, all the same length.
//!
//! [`Particles`] alone adds and removes particles; removal is a swap-remove across every column
//! at once, so a particle's index can change from one step to the next. Use its [`ParticleId`]
//! wherever identity must last. Hot columns (position, velocity, force, mass) are walked every
//! step; the cold ones (birth, lifetime, colour, size, rotation, spin, tag, id) less often.
//! Optional columns exist only when something asks for them.

use glam::{Vec3, Vec4};
pub use parked::Parked;

pub(crate) mod parked;
mod precise;
mod snapshot_columns;
pub(crate) use snapshot_columns::SnapshotParts;

/// A particle's stable identity: unique within one system, never reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParticleId(pub u64);

/// Tag of particles that no emitter made (loaded or added by hand).
pub const NO_EMITTER: u32 = u32::MAX;

/// Everything a new particle starts with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewParticle {
    /// Position in metres.
    pub position: Vec3,
    /// Velocity in m/s.
    pub velocity: Vec3,
    /// Mass in kg. Must be positive. Default 1.
    pub mass: f32,
    /// Simulation time of birth, seconds.
    pub birth: f32,
    /// Lifetime in seconds; `f32::INFINITY` for immortal. Default infinite.
    pub lifetime: f32,
    /// Linear RGBA colour, straight alpha. Default opaque white.
    pub color: Vec4,
    /// Diameter in metres (sprite size, drag radius = size / 2). Default 0.05.
    pub size: f32,
    /// Rotation about the view axis in radians. Default 0.
    pub rotation: f32,
    /// Spin in radians per second. Default 0.
    pub spin: f32,
    /// Type or emitter tag: the emitter's index for emitted particles. Default [`NO_EMITTER`].
    pub tag: u32,
}

impl Default for NewParticle {
    fn default() -> Self {
        NewParticle {
            position: Vec3::ZERO,
            velocity: Vec3::ZERO,
            mass: 1.0,
            birth: 0.0,
            lifetime: f32::INFINITY,
            color: Vec4::ONE,
            size: 0.05,
            rotation: 0.0,
            spin: 0.0,
            tag: NO_EMITTER,
        }
    }
}

/// The last K positions of every particle, for trails and motion blur.
#[derive(Clone, Debug, PartialEq)]
struct History {
    /// Positions kept per particle.
    k: usize,
    /// Slot of the newest entry, shared by all particles (a ring per particle).
    head: usize,
    /// `k` entries per particle, particle-major.
    pos: Vec<Vec3>,
}

/// Birth values of the attributes that over-life modifiers rewrite.
#[derive(Clone, Debug, PartialEq)]
struct BaseColumns {
    color: Vec<Vec4>,
    size: Vec<f32>,
}

/// How many times a store was edited: bookkeeping, not state, so two stores with the same
/// particles compare equal whatever their counts.
#[derive(Clone, Copy, Debug, Default)]
struct EditCount(u64);

impl PartialEq for EditCount {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The birth colours and sizes, mutably.
pub(crate) type BaseMut<'a> = (&'a mut [Vec4], &'a mut [f32]);

/// The struct-of-arrays particle store, with a fixed capacity.
#[derive(Clone, Debug, PartialEq)]
pub struct Particles {
    capacity: usize,
    /// Places held by particles parked out of the store (simulate when visible).
    reserved: usize,
    next_id: u64,
    // Hot.
    pos: Vec<Vec3>,
    vel: Vec<Vec3>,
    force: Vec<Vec3>,
    mass: Vec<f32>,
    // Cold.
    birth: Vec<f32>,
    lifetime: Vec<f32>,
    color: Vec<Vec4>,
    size: Vec<f32>,
    rotation: Vec<f32>,
    spin: Vec<f32>,
    tag: Vec<u32>,
    id: Vec<u64>,
    /// True if some particle may have a non-zero spin (else the step skips rotations).
    spinning: bool,
    /// Columns were handed out mutably: `spinning` must be recomputed.
    spin_dirty: bool,
    /// A lower bound on the earliest `birth + lifetime` of the live particles, seconds:
    /// the age scan is skipped while the step ends before it.
    earliest_death: f32,
    /// Edits counted: bumped whenever particles are added, removed or reordered, or the
    /// columns are handed out mutably (not by the step's own integration). See
    /// [`Particles::version`].
    version: EditCount,
    // Optional.
    /// The id of the particle whose frame each particle follows (hierarchical systems);
    /// `u64::MAX` for none.
    parent: Option<Vec<u64>>,
    /// The f64 state of a double-precision system.
    precise: Option<precise::Precise>,
    base: Option<BaseColumns>,
    history: Option<History>,
}

/// Mutable views of every column at once, for code that edits state in place (initial
/// conditions, tests, the step itself). Lengths are fixed: only [`Particles`] adds and removes.
#[allow(missing_docs)]
pub struct ColumnsMut<'a> {
    pub pos: &'a mut [Vec3],
    pub vel: &'a mut [Vec3],
    pub force: &'a mut [Vec3],
    pub mass: &'a mut [f32],
    pub birth: &'a mut [f32],
    pub lifetime: &'a mut [f32],
    pub color: &'a mut [Vec4],
    pub size: &'a mut [f32],
    pub rotation: &'a mut [f32],
    pub spin: &'a mut [f32],
    pub tag: &'a [u32],
    pub id: &'a [u64],
}

/// The columns over-life modifiers read and write.
#[allow(missing_docs)]
pub struct OverLifeColumns<'a> {
    pub birth: &'a [f32],
    pub lifetime: &'a [f32],
    pub tag: &'a [u32],
    pub color: &'a mut [Vec4],
    pub size: &'a mut [f32],
    pub base_color: &'a [Vec4],
    pub base_size: &'a [f32],
}

macro_rules! for_each_column {
    ($self:ident, $col:ident => $body:expr) => {{
        {
            let $col = &mut $self.pos;
            $body;
        }
        {
            let $col = &mut $self.vel;
            $body;
        }
        {
            let $col = &mut $self.force;
            $body;
        }
        {
            let $col = &mut $self.mass;
            $body;
        }
        {
            let $col = &mut $self.birth;
            $body;
        }
        {
            let $col = &mut $self.lifetime;
            $body;
        }
        {
            let $col = &mut $self.color;
            $body;
        }
        {
            let $col = &mut $self.size;
            $body;
        }
        {
            let $col = &mut $self.rotation;
            $body;
        }
        {
            let $col = &mut $self.spin;
            $body;
        }
        {
            let $col = &mut $self.tag;
            $body;
        }
        {
            let $col = &mut $self.id;
            $body;
        }
    }};
}

impl Particles {
    /// An empty store that will hold at most `capacity` particles. All columns are allocated
    /// up front, so adding particles never allocates.
    #[must_use]
    pub fn with_capacity(capacity: usize) -> Self {
        Particles {
            capacity,
            reserved: 0,
            next_id: 0,
            pos: Vec::with_capacity(capacity),
            vel: Vec::with_capacity(capacity),
            force: Vec::with_capacity(capacity),
            mass: Vec::with_capacity(capacity),
            birth: Vec::with_capacity(capacity),
            lifetime: Vec::with_capacity(capacity),
            color: Vec::with_capacity(capacity),
            size: Vec::with_capacity(capacity),
            rotation: Vec::with_capacity(capacity),
            spin: Vec::with_capacity(capacity),
            tag: Vec::with_capacity(capacity),
            id: Vec::with_capacity(capacity),
            spinning: false,
            spin_dirty: false,
            earliest_death: f32::INFINITY,
            version: EditCount(0),
            parent: None,
            precise: None,
            base: None,
            history: None,
        }
    }

    /// Bytes one particle costs in the store at full capacity, an estimate for budgets: its
    /// columns (88 bytes), the step's per-particle buffers (integrator stages, kept forces,
    /// newborns' steps: about 64 more), `history` trail positions of 12 bytes each, and for
    /// double precision the f64 state and its buffers (about 128 more). Interactions' own
    /// structures (neighbour lists, up to 4 KiB a particle at their cap; trees; springs) come on
    /// top and are not counted.
    #[must_use]
    pub const fn bytes_per_particle(history: u64, f64_state: bool) -> u64 {
        88 + 64 + 12 * history + if f64_state { 128 } else { 0 }
    }

    /// A count of the edits made to the store from outside the step's integration: it changes
    /// whenever particles are added, removed or reordered, or the columns are handed out
    /// through [`Particles::columns_mut`]. State derived from the particles (velocity
    /// Verlet's forces at the end of a step) is valid while it stays the same.
    #[must_use]
    pub fn version(&self) -> u64 {
        self.version.0
    }

    /// Positions and velocities for the step's own stages (integration, pins, wraps), which do
    /// not count as edits; with the ids, which they must not change.
    pub(crate) fn state_mut(&mut self) -> (&mut [Vec3], &mut [Vec3], &[u64]) {
        (&mut self.pos, &mut self.vel, &self.id)
    }

    /// Number of live particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when no particle is alive.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// The most particles the store holds; births beyond it are dropped.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Adds a particle; `None` when the store is full.
    pub fn push(&mut self, p: NewParticle) -> Option<ParticleId> {
        if self.len() + self.reserved >= self.capacity {
            return None;
        }
        let id = self.next_id;
        self.next_id += 1;
        self.version.0 += 1;
        self.pos.push(p.position);
        self.vel.push(p.velocity);
        self.force.push(Vec3::ZERO);
        self.mass.push(p.mass);
        self.birth.push(p.birth);
        self.lifetime.push(p.lifetime);
        self.color.push(p.color);
        self.size.push(p.size);
        self.rotation.push(p.rotation);
        self.spin.push(p.spin);
        self.spinning |= p.spin != 0.0;
        self.earliest_death = self.earliest_death.min(p.birth + p.lifetime);
        self.tag.push(p.tag);
        self.id.push(id);
        if let Some(b) = &mut self.base {
            b.color.push(p.color);
            b.size.push(p.size);
        }
        if let Some(h) = &mut self.history {
            h.pos.extend(std::iter::repeat_n(p.position, h.k));
        }
        if let Some(par) = &mut self.parent {
            par.push(u64::MAX);
        }
        if let Some(q) = &mut self.precise {
            q.pos.push(p.position.as_dvec3());
            q.vel.push(p.velocity.as_dvec3());
            q.mass.push(p.mass as f64);
        }
        Some(ParticleId(id))
    }

    /// Adds a particle with the id `id` (an initial state read from a file keeps its ids);
    /// later particles get ids above every id so far. `None` when the store is full. The
    /// caller keeps ids unique (the store does not look for `id` among its particles).
    pub fn push_with_id(&mut self, p: NewParticle, id: u64) -> Option<ParticleId> {
        let next = self.next_id;
        self.push(p)?;
        *self.id.last_mut().expect("just pushed") = id;
        self.next_id = next.max(id.saturating_add(1));
        Some(ParticleId(id))
    }

    /// Removes the particle at `index` by moving the last one into its place, in every column.
    ///
    /// # Panics
    /// If `index` is out of bounds.
    pub fn swap_remove(&mut self, index: usize) {
        self.version.0 += 1;
        for_each_column!(self, c => { c.swap_remove(index); });
        if let Some(par) = &mut self.parent {
            par.swap_remove(index);
        }
        if let Some(q) = &mut self.precise {
            q.swap_remove(index);
        }
        if let Some(b) = &mut self.base {
            b.color.swap_remove(index);
            b.size.swap_remove(index);
        }
        if let Some(h) = &mut self.history {
            let last = h.pos.len() / h.k - 1;
            if index != last {
                h.pos.copy_within(last * h.k..(last + 1) * h.k, index * h.k);
            }
            h.pos.truncate(last * h.k);
        }
    }

    /// Removes the particles at `descending` indices (strictly decreasing), each by a
    /// swap-remove, with exactly the result of calling [`Particles::swap_remove`] on each in
    /// turn, but one column at a time, which keeps the memory traffic of many removals local.
    pub fn swap_remove_many<I: Iterator<Item = usize> + Clone>(&mut self, descending: I) {
        if descending.clone().next().is_none() {
            return;
        }
        self.version.0 += 1;
        for_each_column!(self, c => {
            for i in descending.clone() {
                c.swap_remove(i);
            }
        });
        if let Some(par) = &mut self.parent {
            descending.clone().for_each(|i| {
                par.swap_remove(i);
            });
        }
        if let Some(q) = &mut self.precise {
            descending.clone().for_each(|i| q.swap_remove(i));
        }
        if let Some(b) = &mut self.base {
            descending.clone().for_each(|i| {
                b.color.swap_remove(i);
            });
            descending.clone().for_each(|i| {
                b.size.swap_remove(i);
            });
        }
        if let Some(h) = &mut self.history {
            for i in descending {
                let last = h.pos.len() / h.k - 1;
                if i != last {
                    h.pos.copy_within(last * h.k..(last + 1) * h.k, i * h.k);
                }
                h.pos.truncate(last * h.k);
            }
        }
    }

    /// Puts the particles in the order `order` — new index k holds the particle that was at
    /// `order[k]` — in every column at once (hot, cold and optional ones, trail history
    /// included), so that a particle keeps all its attributes and its id. For memory locality
    /// (particles sorted by cell); the columns keep their capacity (this allocates one new
    /// buffer per column, so it is for every few steps, not every step).
    ///
    /// # Panics
    /// If `order` is not a permutation of `0..len`.
    pub fn permute(&mut self, order: &[u32]) {
        let n = self.len();
        assert_eq!(order.len(), n, "one entry per particle");
        self.version.0 += 1;
        let mut seen = vec![false; n];
        for &k in order {
            assert!((k as usize) < n && !std::mem::replace(&mut seen[k as usize], true), "not a permutation");
        }
        fn gather<T: Copy>(c: &mut Vec<T>, order: &[u32]) {
            let mut out = Vec::with_capacity(c.capacity());
            out.extend(order.iter().map(|&k| c[k as usize]));
            *c = out;
        }
        for_each_column!(self, c => gather(c, order));
        if let Some(par) = &mut self.parent {
            gather(par, order);
        }
        if let Some(q) = &mut self.precise {
            q.permute(order);
        }
        if let Some(b) = &mut self.base {
            gather(&mut b.color, order);
            gather(&mut b.size, order);
        }
        if let Some(h) = &mut self.history {
            let mut out = Vec::with_capacity(h.pos.capacity());
            for &k in order {
                out.extend_from_slice(&h.pos[k as usize * h.k..(k as usize + 1) * h.k]);
            }
            h.pos = out;
        }
    }

    /// Removes every particle (ids keep counting up).
    pub fn clear(&mut self) {
        self.version.0 += 1;
        for_each_column!(self, c => c.clear());
        if let Some(par) = &mut self.parent {
            par.clear();
        }
        if let Some(q) = &mut self.precise {
            q.clear();
        }
        if let Some(b) = &mut self.base {
            b.color.clear();
            b.size.clear();
        }
        if let Some(h) = &mut self.history {
            h.pos.clear();
        }
    }

    /// Keeps the last `k` positions of every particle from now on (`k ≥ 1`). Calling it again
    /// with the same `k` does nothing; another `k` restarts the history at current positions.
    pub fn enable_history(&mut self, k: usize) {
        let k = k.max(1);
        if self.history.as_ref().is_some_and(|h| h.k == k) {
            return;
        }
        let mut pos = Vec::with_capacity(self.capacity * k);
        for &p in &self.pos {
            pos.extend(std::iter::repeat_n(p, k));
        }
        self.history = Some(History { k, head: 0, pos });
    }

    /// Keeps the birth colour and size apart from the current ones, for over-life modifiers.
    pub fn enable_base_columns(&mut self) {
        if self.base.is_none() {
            let mut color = Vec::with_capacity(self.capacity);
            color.extend_from_slice(&self.color);
            let mut size = Vec::with_capacity(self.capacity);
            size.extend_from_slice(&self.size);
            self.base = Some(BaseColumns { color, size });
        }
    }

    /// Keeps a parent id per particle from now on (for hierarchical systems).
    pub fn enable_parents(&mut self) {
        if self.parent.is_none() {
            let mut v = Vec::with_capacity(self.capacity);
            v.resize(self.len(), u64::MAX);
            self.parent = Some(v);
        }
    }

    /// True when the parent column is kept (see [`Particles::enable_parents`]).
    #[must_use]
    pub fn has_parents(&self) -> bool {
        self.parent.is_some()
    }

    /// The tags, to renumber them (live editing).
    pub(crate) fn tags_mut(&mut self) -> &mut [u32] {
        &mut self.tag
    }

    /// Changes the most particles alive at once (births beyond it are dropped); live particles
    /// above it are kept. The columns' allocation is not changed.
    pub fn set_capacity(&mut self, capacity: usize) {
        self.capacity = capacity;
    }

    /// The id of the particle whose frame particle `index` follows, if any.
    #[must_use]
    pub fn parent_of(&self, index: usize) -> Option<ParticleId> {
        self.parent.as_ref().and_then(|p| (p[index] != u64::MAX).then_some(ParticleId(p[index])))
    }

    pub(crate) fn set_parent(&mut self, index: usize, parent: u64) {
        self.enable_parents();
        if let Some(p) = &mut self.parent {
            p[index] = parent;
        }
    }

    pub(crate) fn parents_and_motion_mut(&mut self) -> Option<(&[u64], &mut [Vec3], &mut [Vec3])> {
        self.version.0 += 1;
        let p = self.parent.as_deref()?;
        Some((p, &mut self.pos, &mut self.vel))
    }

    /// Positions kept per particle by the history, if enabled.
    #[must_use]
    pub fn history_len(&self) -> Option<usize> {
        self.history.as_ref().map(|h| h.k)
    }

    /// The kept positions of particle `index`, newest first.
    pub fn history(&self, index: usize) -> impl Iterator<Item = Vec3> + '_ {
        let (k, head, block) = match &self.history {
            Some(h) => (h.k, h.head, &h.pos[index * h.k..(index + 1) * h.k]),
            None => (0, 0, &[][..]),
        };
        (0..k).map(move |j| block[(head + k - j) % k])
    }

    /// Records the current positions as the newest history entry.
    pub(crate) fn record_history(&mut self) {
        if let Some(h) = &mut self.history {
            h.head = (h.head + 1) % h.k;
            for (i, &p) in self.pos.iter().enumerate() {
                h.pos[i * h.k + h.head] = p;
            }
        }
    }

    /// Positions in metres.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.pos
    }
    /// Velocities in m/s.
    #[must_use]
    pub fn velocities(&self) -> &[Vec3] {
        &self.vel
    }
    /// Force accumulators in newtons, as left by the last derivative evaluation.
    #[must_use]
    pub fn forces(&self) -> &[Vec3] {
        &self.force
    }
    /// Masses in kg.
    #[must_use]
    pub fn masses(&self) -> &[f32] {
        &self.mass
    }
    /// Birth times in simulation seconds.
    #[must_use]
    pub fn births(&self) -> &[f32] {
        &self.birth
    }
    /// Lifetimes in seconds.
    #[must_use]
    pub fn lifetimes(&self) -> &[f32] {
        &self.lifetime
    }
    /// Current linear RGBA colours (after over-life modifiers).
    #[must_use]
    pub fn colors(&self) -> &[Vec4] {
        &self.color
    }
    /// Current diameters in metres (after over-life modifiers).
    #[must_use]
    pub fn sizes(&self) -> &[f32] {
        &self.size
    }
    /// Rotations in radians.
    #[must_use]
    pub fn rotations(&self) -> &[f32] {
        &self.rotation
    }
    /// Spins in rad/s.
    #[must_use]
    pub fn spins(&self) -> &[f32] {
        &self.spin
    }
    /// Emitter or type tags.
    #[must_use]
    pub fn tags(&self) -> &[u32] {
        &self.tag
    }
    /// Stable ids (see [`ParticleId`]).
    #[must_use]
    pub fn ids(&self) -> &[u64] {
        &self.id
    }
    /// Birth colours, when over-life modifiers keep them.
    #[must_use]
    pub fn base_colors(&self) -> Option<&[Vec4]> {
        self.base.as_ref().map(|b| &b.color[..])
    }
    /// Birth sizes, when over-life modifiers keep them.
    #[must_use]
    pub fn base_sizes(&self) -> Option<&[f32]> {
        self.base.as_ref().map(|b| &b.size[..])
    }

    /// Age in seconds of particle `index` at simulation time `now`.
    #[must_use]
    pub fn age(&self, index: usize, now: f32) -> f32 {
        now - self.birth[index]
    }

    /// Index of the particle with id `id`, by linear search (for tests and tools, not hot loops).
    #[must_use]
    pub fn index_of(&self, id: ParticleId) -> Option<usize> {
        self.id.iter().position(|&x| x == id.0)
    }

    /// A lower bound on the earliest time a live particle's age passes its lifetime.
    pub(crate) fn earliest_death(&self) -> f32 {
        self.earliest_death
    }

    pub(crate) fn set_earliest_death(&mut self, t: f32) {
        self.earliest_death = t;
    }

    /// Mutable views of every column.
    pub fn columns_mut(&mut self) -> ColumnsMut<'_> {
        self.spin_dirty = true;
        self.earliest_death = f32::NEG_INFINITY;
        self.version.0 += 1;
        self.columns_and_base().0
    }

    /// Every column mutably, and the birth colour and size when they are kept; no bookkeeping.
    fn columns_and_base(&mut self) -> (ColumnsMut<'_>, Option<BaseMut<'_>>) {
        let base = self.base.as_mut().map(|b| (&mut b.color[..], &mut b.size[..]));
        let cols = ColumnsMut {
            pos: &mut self.pos,
            vel: &mut self.vel,
            force: &mut self.force,
            mass: &mut self.mass,
            birth: &mut self.birth,
            lifetime: &mut self.lifetime,
            color: &mut self.color,
            size: &mut self.size,
            rotation: &mut self.rotation,
            spin: &mut self.spin,
            tag: &self.tag,
            id: &self.id,
        };
        (cols, base)
    }

    /// The columns the attribute formulas read, as one block-sliceable view (see
    /// [`crate::expr::Inputs`]); time, step and seed are the caller's.
    pub(crate) fn formula_inputs(&self) -> crate::expr::Inputs<'_> {
        crate::expr::Inputs {
            pos: &self.pos,
            vel: &self.vel,
            mass: &self.mass,
            size: &self.size,
            base_size: self.base.as_ref().map_or(&[][..], |b| &b.size),
            color: &self.color,
            base_color: self.base.as_ref().map_or(&[][..], |b| &b.color),
            birth: &self.birth,
            lifetime: &self.lifetime,
            rotation: &self.rotation,
            spin: &self.spin,
            id: &self.id,
            ..Default::default()
        }
    }

    /// Every column mutably, with the birth colour and size when they are kept, for the step's
    /// own in-place edits (attribute formulas, local-space frames), which neither add, remove
    /// nor reorder particles, so the edit count stays. Bookkeeping follows what they may have changed: spins,
    /// and lifetimes when `lifetimes`. An f64 store must then adopt the f32 edits.
    pub(crate) fn formula_outputs(&mut self, lifetimes: bool) -> (ColumnsMut<'_>, Option<BaseMut<'_>>) {
        self.spin_dirty = true;
        if lifetimes {
            self.earliest_death = f32::NEG_INFINITY;
        }
        self.columns_and_base()
    }

    /// The over-life view: ages in, colour and size out, birth values alongside.
    pub(crate) fn over_life_view(&mut self) -> Option<OverLifeColumns<'_>> {
        let b = self.base.as_ref()?;
        Some(OverLifeColumns {
            birth: &self.birth,
            lifetime: &self.lifetime,
            tag: &self.tag,
            color: &mut self.color,
            size: &mut self.size,
            base_color: &b.color,
            base_size: &b.size,
        })
    }

    /// Bits of every column, in a fixed order: for golden hashes and bit-exact comparisons.
    pub fn hash_bits(&self, h: &mut impl std::hash::Hasher) {
        let v3 = |h: &mut dyn std::hash::Hasher, c: &[Vec3]| {
            for v in c {
                for x in v.to_array() {
                    h.write_u32(x.to_bits());
                }
            }
        };
        let f = |h: &mut dyn std::hash::Hasher, c: &[f32]| c.iter().for_each(|x| h.write_u32(x.to_bits()));
        h.write_usize(self.len());
        v3(h, &self.pos);
        v3(h, &self.vel);
        v3(h, &self.force);
        f(h, &self.mass);
        f(h, &self.birth);
        f(h, &self.lifetime);
        for c in &self.color {
            f(h, &c.to_array());
        }
        f(h, &self.size);
        f(h, &self.rotation);
        f(h, &self.spin);
        self.tag.iter().for_each(|&t| h.write_u32(t));
        self.id.iter().for_each(|&i| h.write_u64(i));
        if let Some(b) = &self.base {
            for c in &b.color {
                f(h, &c.to_array());
            }
            f(h, &b.size);
        }
        if let Some(hist) = &self.history {
            h.write_usize(hist.head);
            v3(h, &hist.pos);
        }
        if let Some(par) = &self.parent {
            par.iter().for_each(|&x| h.write_u64(x));
        }
    }

    /// Checks the store's invariants; returns what is wrong, if anything.
    pub fn check_invariants(&self) -> Result<(), String> {
        let n = self.len();
        let lens = [
            self.vel.len(),
            self.force.len(),
            self.mass.len(),
            self.birth.len(),
            self.lifetime.len(),
            self.color.len(),
            self.size.len(),
            self.rotation.len(),
            self.spin.len(),
            self.tag.len(),
            self.id.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(format!("column lengths differ: position has {n}, others {lens:?}"));
        }
        if n > self.capacity {
            return Err(format!("{n} particles exceed the capacity {}", self.capacity));
        }
        if let Some(b) = &self.base
            && (b.color.len() != n || b.size.len() != n)
        {
            return Err("base columns out of step with the store".into());
        }
        if self.parent.as_ref().is_some_and(|p| p.len() != n) {
            return Err("parent column out of step with the store".into());
        }
        if let Some(h) = &self.history
            && h.pos.len() != n * h.k
        {
            return Err("history out of step with the store".into());
        }
        if let Some(i) = self.pos.iter().position(|p| !p.is_finite()) {
            return Err(format!("particle {} has a non-finite position {:?}", self.id[i], self.pos[i]));
        }
        if let Some(i) = self.vel.iter().position(|v| !v.is_finite()) {
            return Err(format!("particle {} has a non-finite velocity {:?}", self.id[i], self.vel[i]));
        }
        if let Some(i) = self.mass.iter().position(|&m| !(m > 0.0 && m.is_finite())) {
            return Err(format!("particle {} has a non-positive mass {}", self.id[i], self.mass[i]));
        }
        Ok(())
    }

    /// The columns the per-particle stages work on, as one tile spanning every particle.
    /// Rotation and spin are left empty when no particle spins.
    pub(crate) fn tile_mut(&mut self) -> crate::tile::Tile<'_> {
        if self.spin_dirty {
            self.spinning = self.spin.iter().any(|&w| w != 0.0);
            self.spin_dirty = false;
        }
        let (rotation, spin) =
            if self.spinning { (&mut self.rotation[..], &self.spin[..]) } else { (&mut [][..], &[][..]) };
        crate::tile::Tile {
            first: 0,
            pos: &mut self.pos,
            vel: &mut self.vel,
            force: &mut self.force,
            rotation,
            mass: &self.mass,
            size: &self.size,
            spin,
            id: &self.id,
            tag: &self.tag,
            dt: &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f32) -> NewParticle {
        NewParticle { position: Vec3::splat(x), ..Default::default() }
    }

    /// Issue 5: parents (set only from inside the crate) and the records of the recorded
    /// history move with their particles too.
    #[test]
    fn issue_5_permute_moves_parents_and_recorded_history() {
        let mut p = Particles::with_capacity(8);
        p.enable_history(2);
        for i in 0..4 {
            p.push(at(i as f32));
            p.set_parent(i, 100 + i as u64);
        }
        for x in &mut p.pos {
            *x *= 10.0;
        }
        p.record_history();
        p.permute(&[2, 0, 3, 1]);
        assert_eq!(p.ids(), &[2, 0, 3, 1]);
        for (k, &old) in [2u64, 0, 3, 1].iter().enumerate() {
            assert_eq!(p.parent_of(k), Some(ParticleId(100 + old)));
            let mut h: Vec<Vec3> = p.history(k).collect();
            h.sort_by(|a, b| a.x.total_cmp(&b.x));
            assert_eq!(h, vec![Vec3::splat(old as f32), Vec3::splat(10.0 * old as f32)]);
        }
        p.check_invariants().unwrap();
    }

    #[test]
    fn swap_remove_moves_the_last_particle_in_every_column() {
        let mut p = Particles::with_capacity(8);
        p.enable_history(3);
        for i in 0..4 {
            p.push(at(i as f32));
        }
        p.swap_remove(1);
        assert_eq!(p.len(), 3);
        assert_eq!(p.ids(), &[0, 3, 2]);
        assert_eq!(p.positions()[1], Vec3::splat(3.0));
        assert!(p.history(1).all(|h| h == Vec3::splat(3.0)));
        p.check_invariants().unwrap();
    }

    #[test]
    fn capacity_is_a_hard_limit() {
        let mut p = Particles::with_capacity(2);
        assert!(p.push(at(0.0)).is_some());
        assert!(p.push(at(0.0)).is_some());
        assert!(p.push(at(0.0)).is_none());
    }

    #[test]
    fn history_is_newest_first() {
        let mut p = Particles::with_capacity(2);
        p.enable_history(3);
        p.push(at(0.0));
        for x in 1..=4 {
            p.columns_mut().pos[0] = Vec3::splat(x as f32);
            p.record_history();
        }
        let h: Vec<f32> = p.history(0).map(|v| v.x).collect();
        assert_eq!(h, vec![4.0, 3.0, 2.0]);
    }
}
