//! The store's columns as the snapshot writer reads them and as a restored snapshot rebuilds
//! them (kept apart from the store's everyday code; a child module sees its private fields).

use super::{BaseColumns, History, Particles};
use glam::{Vec3, Vec4};

/// The columns of a snapshot, as read back.
#[derive(Default)]
pub(crate) struct SnapshotParts {
    pub header: Vec<u64>,
    pub pos: Vec<Vec3>,
    pub vel: Vec<Vec3>,
    pub force: Vec<Vec3>,
    pub mass: Vec<f32>,
    pub birth: Vec<f32>,
    pub lifetime: Vec<f32>,
    pub color: Vec<Vec4>,
    pub size: Vec<f32>,
    pub rotation: Vec<f32>,
    pub spin: Vec<f32>,
    pub tag: Vec<u32>,
    pub id: Vec<u64>,
    pub base_color: Option<Vec<Vec4>>,
    pub base_size: Option<Vec<f32>>,
    pub history_header: Vec<u64>,
    pub history: Option<Vec<Vec3>>,
    pub parent: Option<Vec<u64>>,
    pub precise: Option<(Vec<glam::DVec3>, Vec<glam::DVec3>, Vec<f64>)>,
}

impl Particles {
    /// Every mandatory column, for the snapshot writer.
    #[allow(clippy::type_complexity)]
    pub(crate) fn all_columns(
        &self,
    ) -> (&[Vec3], &[Vec3], &[Vec3], &[f32], &[f32], &[f32], &[Vec4], &[f32], &[f32], &[f32], &[u32], &[u64]) {
        (
            &self.pos,
            &self.vel,
            &self.force,
            &self.mass,
            &self.birth,
            &self.lifetime,
            &self.color,
            &self.size,
            &self.rotation,
            &self.spin,
            &self.tag,
            &self.id,
        )
    }

    pub(crate) fn next_id(&self) -> u64 {
        self.next_id
    }

    pub(crate) fn earliest_death_bits(&self) -> u64 {
        self.earliest_death.to_bits() as u64
    }

    pub(crate) fn parent_column(&self) -> Option<&[u64]> {
        self.parent.as_deref()
    }

    pub(crate) fn precise_parts(&self) -> Option<(&[glam::DVec3], &[glam::DVec3], &[f64])> {
        self.precise.as_ref().map(|p| (&p.pos[..], &p.vel[..], &p.mass[..]))
    }

    pub(crate) fn history_parts(&self) -> Option<(usize, usize, &[Vec3])> {
        self.history.as_ref().map(|h| (h.k, h.head, &h.pos[..]))
    }

    /// Rebuilds the store from a snapshot's columns, checking that they fit together.
    pub(crate) fn restore_parts(&mut self, s: SnapshotParts) -> Result<(), String> {
        let n = s.pos.len();
        let lens = [
            s.vel.len(),
            s.force.len(),
            s.mass.len(),
            s.birth.len(),
            s.lifetime.len(),
            s.color.len(),
            s.size.len(),
            s.rotation.len(),
            s.spin.len(),
            s.tag.len(),
            s.id.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err("its columns have different lengths".into());
        }
        let [capacity, next_id, earliest] = s.header[..] else { return Err("its header is malformed".into()) };
        if capacity as usize != self.capacity {
            return Err(format!("it was taken with capacity {capacity}, the scene has {}", self.capacity));
        }
        if n > self.capacity {
            return Err(format!("it holds {n} particles, more than the capacity {}", self.capacity));
        }
        let reserve = |mut v: Vec<f32>, c: usize| {
            v.reserve(c.saturating_sub(v.len()));
            v
        };
        let cap = self.capacity;
        self.pos = s.pos;
        self.pos.reserve(cap - n);
        self.vel = s.vel;
        self.vel.reserve(cap - n);
        self.force = s.force;
        self.force.reserve(cap - n);
        self.color = s.color;
        self.color.reserve(cap - n);
        self.mass = reserve(s.mass, cap);
        self.birth = reserve(s.birth, cap);
        self.lifetime = reserve(s.lifetime, cap);
        self.size = reserve(s.size, cap);
        self.rotation = reserve(s.rotation, cap);
        self.spin = reserve(s.spin, cap);
        self.tag = s.tag;
        self.tag.reserve(cap - n);
        self.id = s.id;
        self.id.reserve(cap - n);
        self.next_id = next_id;
        self.earliest_death = f32::from_bits(earliest as u32);
        self.spin_dirty = true;
        self.base = match (s.base_color, s.base_size) {
            (Some(color), Some(size)) if color.len() == n && size.len() == n => Some(BaseColumns { color, size }),
            (None, None) => None,
            _ => return Err("its birth-value columns are malformed".into()),
        };
        self.parent = match s.parent {
            Some(p) if p.len() == n => {
                let mut v = p;
                v.reserve(cap - n);
                Some(v)
            }
            None => None,
            Some(_) => return Err("its parent column is malformed".into()),
        };
        self.history = match (s.history_header.as_slice(), s.history) {
            ([k, head], Some(pos)) if *k > 0 && pos.len() == n * *k as usize && *head < *k => {
                Some(History { k: *k as usize, head: *head as usize, pos })
            }
            ([], None) => None,
            _ => return Err("its trail history is malformed".into()),
        };
        self.precise = match s.precise {
            Some((pos, vel, mass)) if pos.len() == n && vel.len() == n && mass.len() == n => {
                let mut p = super::precise::Precise { pos, vel, mass };
                p.pos.reserve(cap - n);
                p.vel.reserve(cap - n);
                p.mass.reserve(cap - n);
                Some(p)
            }
            None => None,
            Some(_) => return Err("its f64 columns are malformed".into()),
        };
        Ok(())
    }
}
