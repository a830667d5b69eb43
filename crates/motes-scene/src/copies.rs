//! Copies: one `[[emitter]]` table standing for a grid of emitters (a street of chimneys, a
//! row of torches), each its own emitter with its own random stream, bounds and level of
//! detail, offset from the table's position; and one `[[prop]]` table for a grid of props
//! (the houses under the chimneys).
//!
//! ```toml
//! [[emitter]]
//! name = "chimney"
//! copies = { count = [20, 1, 10], spacing = [12, 0, 12] }
//! ```
//!
//! makes the emitters `chimney:0` … `chimney:199` (x fastest, then y, then z). A layer, force
//! or collider that names `chimney` acts on every copy (within a layer's 256 emitters); a key
//! that names one emitter (attach, frame, carrier, a sub-emitter) names one copy.

use crate::checker::{Checker, span_of};
use crate::spec::{EmitterSpec, PositionSpec, V3};
use serde::Deserialize;
use toml::Spanned;

/// Most emitters copies may make in one scene.
pub const MAX_COPIES: u64 = 10_000;

/// `copies = { count = [nx, ny, nz], spacing = [dx, dy, dz] }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct CopiesSpec {
    /// Copies along x, y and z (each at least 1).
    pub count: [u64; 3],
    /// Metres between neighbours along each axis.
    pub spacing: V3,
}

/// A table that may stand for copies: its `copies`, its position and its name.
pub(crate) trait Copied: Clone {
    fn copies(&mut self) -> Option<Spanned<CopiesSpec>>;
    fn position(&mut self) -> &mut Option<Spanned<PositionSpec>>;
    fn rename(&mut self, _k: u64) {}
}

impl Copied for EmitterSpec {
    fn copies(&mut self) -> Option<Spanned<CopiesSpec>> {
        self.copies.take()
    }
    fn position(&mut self) -> &mut Option<Spanned<PositionSpec>> {
        &mut self.position
    }
    fn rename(&mut self, k: u64) {
        self.name = self.name.as_ref().map(|n| Spanned::new(n.span(), format!("{}:{k}", n.get_ref())));
    }
}

impl Copied for Spanned<crate::spec::PropSpec> {
    fn copies(&mut self) -> Option<Spanned<CopiesSpec>> {
        self.get_mut().copies.take()
    }
    fn position(&mut self) -> &mut Option<Spanned<PositionSpec>> {
        &mut self.get_mut().position
    }
}

/// Replaces every table with copies by its copies, in place, in file order; `made` counts the
/// copies made so far in the scene.
pub(crate) fn expand<T: Copied>(tables: &mut Vec<T>, made: &mut u64, ck: &mut Checker) {
    let mut out = Vec::with_capacity(tables.len());
    for mut e in std::mem::take(tables) {
        let Some(c) = e.copies() else {
            out.push(e);
            continue;
        };
        let spec = c.get_ref();
        let total = spec.count.iter().try_fold(1u64, |a, &n| a.checked_mul(n));
        let spacing_ok = spec.spacing.iter().all(|s| s.is_finite());
        match total {
            _ if spec.count.contains(&0) => {
                ck.error(
                    "copies need a count of at least 1 along each axis",
                    span_of(&c),
                    Some("count = [nx, ny, nz], such as [20, 1, 10]"),
                );
                continue;
            }
            _ if !spacing_ok => {
                ck.error(
                    "the copies' spacing must be finite numbers",
                    span_of(&c),
                    Some("spacing is in metres, such as [12, 0, 12]"),
                );
                continue;
            }
            Some(n) if n.saturating_add(*made) <= MAX_COPIES => *made += n,
            _ => {
                ck.error(
                    format!("copies would make more than {MAX_COPIES} tables"),
                    span_of(&c),
                    Some("each copy is a whole emitter or prop; for many sources of one effect use one emitter with a shape"),
                );
                continue;
            }
        }
        let [nx, ny, nz] = spec.count;
        let mut k = 0;
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let offset = [x as f32 * spec.spacing[0], y as f32 * spec.spacing[1], z as f32 * spec.spacing[2]];
                    let mut copy = e.clone();
                    copy.rename(k);
                    let placed = match copy.position().take() {
                        None => Spanned::new(c.span(), PositionSpec::Fixed(offset)),
                        Some(p) => Spanned::new(p.span(), moved(p.get_ref(), offset)),
                    };
                    *copy.position() = Some(placed);
                    out.push(copy);
                    k += 1;
                }
            }
        }
    }
    *tables = out;
}

fn moved(p: &PositionSpec, by: V3) -> PositionSpec {
    let add = |v: V3| [v[0] + by[0], v[1] + by[1], v[2] + by[2]];
    match p {
        PositionSpec::Fixed(v) => PositionSpec::Fixed(add(*v)),
        PositionSpec::Keys(keys) => {
            let mut keys = keys.clone();
            for key in &mut keys {
                key.value = add(key.value);
            }
            PositionSpec::Keys(keys)
        }
    }
}
