//! Particles taken out of the store while their emitter is paused (simulate when visible),
//! kept with what is needed to put them back as they were: their birth values, parent and
//! double-precision state; ages stop while they wait.

use super::{NewParticle, Particles};
use glam::{DVec3, Vec4};

/// One emitter's parked particles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parked {
    rows: Vec<Row>,
    /// Simulation time (s) they were parked at.
    pub(crate) since: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    p: NewParticle,
    id: u64,
    base: Option<(Vec4, f32)>,
    parent: u64,
    precise: Option<(DVec3, DVec3, f64)>,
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
}

impl Particles {
    /// Moves every particle tagged `tag` into `into` (from the highest index down, each by a
    /// swap-remove, so the order left is fixed), at simulation time `now`. Returns how many.
    pub(crate) fn park(&mut self, tag: u32, now: f32, into: &mut Parked) -> usize {
        if into.rows.is_empty() {
            into.since = now;
        }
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
            });
            self.swap_remove(i);
        }
        into.rows.len() - before
    }

    /// Puts `from`'s particles back (in the order they were parked), their births moved on by
    /// `shift` seconds so their ages are as they were; `place` moves each position and
    /// velocity first (a local-space emitter's frame moved meanwhile). Those the full store
    /// cannot take stay parked. Returns how many came back.
    pub(crate) fn unpark(
        &mut self,
        from: &mut Parked,
        shift: f32,
        place: impl Fn(glam::Vec3, glam::Vec3) -> (glam::Vec3, glam::Vec3),
    ) -> usize {
        let room = self.capacity().saturating_sub(self.len()).min(from.rows.len());
        let back: Vec<Row> = from.rows.drain(..room).collect();
        for r in &back {
            let (position, velocity) = place(r.p.position, r.p.velocity);
            let p = NewParticle { position, velocity, birth: r.p.birth + shift, ..r.p };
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
        back.len()
    }
}
