//! Layers: the particles a force, collider or kill rule acts on, named by emitter.
//!
//! A particle's tag is the index of the emitter (or interaction) that made it, so a layer is a
//! set of tags. Scoping costs nothing where a rule acts on everything (the default, and the
//! step's fast paths); a scoped rule is applied over the whole tile and its effect kept, by a
//! select per particle, only where the tag is in the set: a mask, not a branch per particle.

/// The particles a rule acts on: every one (the default), or those whose tag is in a set of
/// tags below 256 (a bit mask of four words).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scope {
    /// Every particle.
    #[default]
    All,
    /// The particles whose tag t has bit t set (bit t % 64 of word t / 64).
    Tags([u64; 4]),
}

/// Tags a [`Scope`] can name: 0 to 255.
pub const SCOPE_TAGS: u32 = 256;

impl Scope {
    /// The particles of these tags (emitter indices); `None` if one is [`SCOPE_TAGS`] or more.
    #[must_use]
    pub fn of(tags: impl IntoIterator<Item = u32>) -> Option<Scope> {
        let mut mask = [0u64; 4];
        for t in tags {
            if t >= SCOPE_TAGS {
                return None;
            }
            mask[(t / 64) as usize] |= 1 << (t % 64);
        }
        Some(Scope::Tags(mask))
    }

    /// True for [`Scope::All`].
    #[must_use]
    pub fn is_all(self) -> bool {
        self == Scope::All
    }

    /// Whether a particle of tag `tag` is in scope.
    #[inline]
    #[must_use]
    pub fn contains(self, tag: u32) -> bool {
        match self {
            Scope::All => true,
            Scope::Tags(mask) => tag < SCOPE_TAGS && (mask[(tag / 64) as usize] >> (tag % 64)) & 1 == 1,
        }
    }

    /// Keeps `now[i]` where particle i (tag `tags[i]`) is in scope and puts back `before[i]`
    /// elsewhere: what a rule applied to a whole tile leaves once scoped.
    pub(crate) fn keep_inside<T: Copy>(self, tags: &[u32], before: &[T], now: &mut [T]) {
        if !self.is_all() {
            for ((n, b), &t) in now.iter_mut().zip(before).zip(tags) {
                *n = if self.contains(t) { *n } else { *b };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scopes_hold_their_tags_and_keep_only_their_particles() {
        let s = Scope::of([0, 2, 63, 200]).unwrap();
        assert!(s.contains(0) && s.contains(2) && s.contains(63) && s.contains(200));
        assert!(!s.contains(1) && !s.contains(64) && !s.contains(255) && !s.contains(u32::MAX));
        assert!(Scope::of([256]).is_none());
        assert!(Scope::All.contains(1000) && Scope::All.is_all() && !s.is_all());
        let tags = [0, 1, 2, 3, 270];
        let before = [0.0f32; 5];
        let mut now = [1.0f32; 5];
        s.keep_inside(&tags, &before, &mut now);
        assert_eq!(now, [1.0, 0.0, 1.0, 0.0, 0.0]);
    }
}
