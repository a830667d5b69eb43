//! Layers: the particles a force, collider or kill rule acts on, named by emitter.
//!
//! A particle's tag is the index of the emitter (or interaction) that made it, so a layer is a
//! set of tags. Scoping costs nothing where a rule acts on everything (the default, and the
//! step's fast paths); a scoped rule is applied over the whole tile and its effect kept, by a
//! select per particle, only where the tag is in the set: a mask, not a branch per particle.

/// The particles a rule acts on: every one (the default), or those whose tag is in a set of
/// tags below 64 (a bit mask).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scope {
    /// Every particle.
    #[default]
    All,
    /// The particles whose tag t has bit t set.
    Tags(u64),
}

/// Tags a [`Scope`] can name: 0 to 63.
pub const SCOPE_TAGS: u32 = 64;

impl Scope {
    /// The particles of these tags (emitter indices); `None` if one is 64 or more.
    #[must_use]
    pub fn of(tags: impl IntoIterator<Item = u32>) -> Option<Scope> {
        let mut mask = 0u64;
        for t in tags {
            if t >= SCOPE_TAGS {
                return None;
            }
            mask |= 1 << t;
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
            Scope::Tags(mask) => tag < SCOPE_TAGS && (mask >> tag) & 1 == 1,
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
        let s = Scope::of([0, 2, 63]).unwrap();
        assert!(s.contains(0) && s.contains(2) && s.contains(63));
        assert!(!s.contains(1) && !s.contains(64) && !s.contains(u32::MAX));
        assert!(Scope::of([64]).is_none());
        assert!(Scope::All.contains(1000) && Scope::All.is_all() && !s.is_all());
        let tags = [0, 1, 2, 3, 70];
        let before = [0.0f32; 5];
        let mut now = [1.0f32; 5];
        s.keep_inside(&tags, &before, &mut now);
        assert_eq!(now, [1.0, 0.0, 1.0, 0.0, 0.0]);
    }
}
