//! Particles taken out of the store while their emitter is paused (simulate when visible),
//! kept with what is needed to put them back as they were: their birth values, parent and
//! double-precision state, and the time each was parked (ages stop while they wait). They keep
//! their places: the store counts them against its capacity ([`Particles::room`]), so putting
//! them back always fits, and a checkpoint holds them as they are.

use super::{NewParticle, Particles};
use glam::{DVec3, Vec4};

/// One emitter's parked particles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parked {
    rows: Vec<Row>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Row {
    pub(crate) p: NewParticle,
    pub(crate) id: u64,
    pub(crate) base: Option<(Vec4, f32)>,
    pub(crate) parent: u64,
    pub(crate) precise: Option<(DVec3, DVec3, f64)>,
    /// Simulation time (s) it was parked at.
    pub(crate) since: f32,
}

impl Parked {
    /// How many wait.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True if none wait.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The box their balls occupy (position, half the size).
    pub(crate) fn bounds(&self) -> crate::bounds::Aabb {
        let mut b = crate::bounds::Aabb::EMPTY;
        for r in &self.rows {
            b.grow(r.p.position, 0.5 * r.p.size);
        }
        b
    }

    /// The rows, for checkpoints.
    pub(crate) fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// Parked particles from saved rows.
    pub(crate) fn from_rows(rows: Vec<Row>) -> Parked {
        Parked { rows }
    }
}

impl Particles {
    /// Places left for new particles: the capacity less the living and the parked.
    #[must_use]
    pub fn room(&self) -> usize {
        self.capacity.saturating_sub(self.len() + self.reserved)
    }

    /// Places held by parked particles.
    pub(crate) fn set_reserved(&mut self, n: usize) {
        self.reserved = n;
    }

    /// Moves every particle tagged `tag` into `into` at simulation time `now`, in their order
    /// in the store (removed from the highest index down, each by a swap-remove, so the order
    /// left is fixed); they keep their places. Returns how many.
    pub(crate) fn park(&mut self, tag: u32, now: f32, into: &mut Parked) -> usize {
        let before = into.rows.len();
        for i in (0..self.len()).rev() {
            if self.tag[i] != tag {
                continue;
            }
            into.rows.push(Row {
                p: NewParticle {
                    position: self.pos[i],
                    velocity: self.vel[i],
                    mass: self.mass[i],
                    birth: self.birth[i],
                    lifetime: self.lifetime[i],
                    color: self.color[i],
                    size: self.size[i],
                    rotation: self.rotation[i],
                    spin: self.spin[i],
                    tag,
                },
                id: self.id[i],
                base: self.base.as_ref().map(|b| (b.color[i], b.size[i])),
                parent: self.parent.as_ref().map_or(u64::MAX, |p| p[i]),
                precise: self.precise.as_ref().map(|q| (q.pos[i], q.vel[i], q.mass[i])),
                since: now,
            });
            self.swap_remove(i);
        }
        // In store order, not the removal's.
        into.rows[before..].reverse();
        let n = into.rows.len() - before;
        self.reserved += n;
        n
    }

    /// Puts `from`'s particles back at simulation time `now`, in the order they were parked,
    /// each birth moved on by the time it waited so its age is as it was; `place` moves each
    /// position and velocity first (a local-space emitter's frame moved meanwhile), given the
    /// time it was parked. Returns how many came back.
    pub(crate) fn unpark(
        &mut self,
        from: &mut Parked,
        now: f32,
        place: impl Fn(f32, glam::Vec3, glam::Vec3) -> (glam::Vec3, glam::Vec3),
    ) -> usize {
        let n = from.rows.len();
        self.reserved = self.reserved.saturating_sub(n);
        for r in from.rows.drain(..) {
            let (position, velocity) = place(r.since, r.p.position, r.p.velocity);
            let p = NewParticle { position, velocity, birth: r.p.birth + (now - r.since), ..r.p };
            let moved = position != r.p.position || velocity != r.p.velocity;
            let added = match r.precise {
                Some((x, v, m)) if !moved => self.push_f64(p, x, v, m, Some(r.id)),
                _ => self.push_with_id(p, r.id),
            };
            if added.is_none() {
                continue;
            }
            let last = self.len() - 1;
            if let (Some((c, s)), Some(b)) = (r.base, &mut self.base) {
                b.color[last] = c;
                b.size[last] = s;
            }
            if r.parent != u64::MAX {
                self.set_parent(last, r.parent);
            }
        }
        n
    }
}
