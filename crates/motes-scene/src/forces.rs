//! The kinds of force a `[[force]]` table may hold, each defined once.
//!
//! Every kind is one file under `forces/`: its table's serde type and an `impl ForceEntry`
//! holding everything the scene format knows of it — the title and doc line, the template the
//! editor's Add menu offers, each key's unit, slider range and help, the words its word keys
//! take, and how its table becomes a core [`ForceKind`] (with the checks that point at the line).
//! The `force_entries!` list below names each kind's key once; from it come the fields of
//! [`ForceSpec`], the loader, the schema's key descriptions and templates, the "a \[\[force\]\]
//! table needs one force" hint and the force section of `docs/scene-keys.md`.
//!
//! Adding a force to the scene format: its file here, a line in the list, its test.

mod acceleration;
mod anchor_spring;
mod attractor;
mod curl_noise;
mod flow;
mod formula;
mod gravity;
mod gust;
mod linear_drag;
mod lorentz;
mod quadratic_drag;
mod radial;
mod speed_limit;
mod spiral;
mod stokes_drag;
mod vortex;

use crate::checker::Checker;
use crate::schema::KeyInfo;
use motes::ForceKind;
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// What the scene format knows of one kind of force (see the module docs).
pub(crate) trait ForceEntry: serde::de::DeserializeOwned {
    /// A title for the editor's Add menu and the docs ("radial and tangential acceleration").
    const TITLE: &'static str;
    /// One line: what it does, with its formula.
    const DOC: &'static str;
    /// The value after `key = ` that a new one starts from (TOML).
    const TEMPLATE: &'static str;
    /// Its numeric keys, by their name inside its table (or its own key, for a kind that is a
    /// bare value such as `gravity = [0, -9.81, 0]`).
    const KEYS: &'static [(&'static str, KeyInfo)];
    /// Its keys that take one of a few words.
    const WORDS: &'static [(&'static str, &'static [&'static str])] = &[];
    /// The tables nested inside its own (a flow's `rotation`, a gust's `keys`).
    const TABLES: &'static [&'static str] = &[];

    /// The core force this table describes; problems go to `ck` (at the table `at` when a
    /// value has no span of its own). `None` after an error.
    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind>;
}

/// One kind's description, as the schema and the docs read it.
#[derive(Clone, Copy, Debug)]
pub struct ForceDescription {
    /// Its key in a `[[force]]` table.
    pub key: &'static str,
    /// A title for the editor's Add menu and the docs.
    pub title: &'static str,
    /// One line: what it does, with its formula.
    pub doc: &'static str,
    /// The value after `key = ` that a new one starts from (TOML).
    pub template: &'static str,
    /// Its numeric keys with unit, slider range and help, by name inside its table.
    pub keys: &'static [(&'static str, KeyInfo)],
    /// Its keys that take one of a few words, with the words.
    pub words: &'static [(&'static str, &'static [&'static str])],
    /// The tables nested inside its own.
    pub tables: &'static [&'static str],
    /// The keys its serde type accepts (empty for a bare value), for the completeness test.
    pub fields: fn() -> Vec<&'static str>,
}

impl ForceDescription {
    fn of<T: ForceEntry>(key: &'static str) -> ForceDescription {
        ForceDescription {
            key,
            title: T::TITLE,
            doc: T::DOC,
            template: T::TEMPLATE,
            keys: T::KEYS,
            words: T::WORDS,
            tables: T::TABLES,
            fields: fields_of::<T>,
        }
    }

    /// What the key `key` inside the table `parent` means, if this kind describes it: `parent`
    /// is the kind's own table or one nested in it, or `"force"` for a bare-valued kind.
    #[must_use]
    pub fn key_info(&self, parent: &str, key: &str) -> Option<KeyInfo> {
        let find = |name: &str| self.keys.iter().find(|(n, _)| *n == name).map(|(_, i)| *i);
        if parent == self.key || self.tables.contains(&parent) {
            find(&format!("{parent}.{key}")).or_else(|| find(key))
        } else if key == self.key {
            find(key)
        } else {
            None
        }
    }
}

/// The list of kinds: `key: its serde type`. Order is the docs' and the Add menu's.
macro_rules! force_entries {
    ($($key:ident: $ty:ty,)*) => {
        /// One `[[force]]` table: exactly one kind's key, plus the keys every force has.
        #[derive(Deserialize, Debug, Default)]
        #[serde(deny_unknown_fields)]
        pub struct ForceSpec {
            /// A name triggers switch it on and off by.
            pub name: Option<Spanned<String>>,
            /// The emitters whose particles it acts on (a layer); default all.
            pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
            /// Time it starts acting, seconds.
            pub start: Option<Spanned<f32>>,
            /// Time it stops acting, seconds.
            pub end: Option<Spanned<f32>>,
            /// Name of the emitter whose particles carry this force (attractor or vortex).
            pub carrier: Option<Spanned<String>>,
            /// Name of the emitter in whose moving frame the force's points and directions are.
            pub frame: Option<Spanned<String>>,
            /// Parameters on curves over time: name → keys.
            pub animate: Option<Spanned<crate::animation_config::AnimateSpec>>,
            $(
                #[allow(missing_docs)]
                pub $key: Option<$ty>,
            )*
        }

        impl ForceSpec {
            /// Every kind the table holds, built (`None` for one that had an error).
            pub(crate) fn kinds(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Vec<(&'static str, Option<ForceKind>)> {
                let mut kinds = Vec::new();
                $(
                    if let Some(entry) = &self.$key {
                        kinds.push((stringify!($key), entry.build(at.clone(), ck)));
                    }
                )*
                kinds
            }
        }

        /// Every kind's description, in the list's order.
        #[must_use]
        pub fn descriptions() -> &'static [ForceDescription] {
            static ALL: std::sync::LazyLock<Vec<ForceDescription>> =
                std::sync::LazyLock::new(|| vec![$(ForceDescription::of::<$ty>(stringify!($key)),)*]);
            &ALL
        }
    };
}

force_entries! {
    gravity: gravity::Gravity,
    acceleration: acceleration::Acceleration,
    linear_drag: linear_drag::LinearDragSpec,
    stokes_drag: stokes_drag::StokesSpec,
    quadratic_drag: quadratic_drag::QuadraticSpec,
    lorentz: lorentz::LorentzSpec,
    attractor: attractor::AttractorSpec,
    anchor_spring: anchor_spring::AnchorSpec,
    curl_noise: curl_noise::CurlSpec,
    vortex: vortex::VortexSpec,
    flow: flow::FlowSpec,
    spiral: spiral::SpiralSpec,
    radial: radial::RadialSpec,
    speed_limit: speed_limit::SpeedLimitSpec,
    gust: gust::GustSpec,
    formula: formula::FormulaSpec,
}

/// What the key `key` inside the table `parent` of a `[[force]]` means, from the kinds'
/// descriptions.
#[must_use]
pub fn key_info(parent: &str, key: &str) -> Option<KeyInfo> {
    descriptions().iter().find_map(|d| d.key_info(parent, key))
}

/// The words the key `key` of a force takes, if it takes one of a few.
#[must_use]
pub fn choices(key: &str) -> Option<&'static [&'static str]> {
    descriptions().iter().flat_map(|d| d.words).find(|(k, _)| *k == key).map(|(_, w)| *w)
}

/// The keys of every kind, for the "needs one force" hint.
#[must_use]
pub fn kind_keys() -> Vec<&'static str> {
    descriptions().iter().map(|d| d.key).collect()
}

/// The field names a serde type accepts at its top level (empty for a bare value or a
/// `Spanned` one): its derived `Deserialize` tells a deserializer that asks.
pub(crate) fn fields_of<T: serde::de::DeserializeOwned>() -> Vec<&'static str> {
    use serde::de::{self, Visitor};
    struct Ask<'a>(&'a mut Vec<&'static str>);
    #[derive(Debug)]
    struct Stop;
    impl std::fmt::Display for Stop {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("asked")
        }
    }
    impl std::error::Error for Stop {}
    impl de::Error for Stop {
        fn custom<M: std::fmt::Display>(_: M) -> Self {
            Stop
        }
    }
    impl<'de> de::Deserializer<'de> for Ask<'_> {
        type Error = Stop;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
            Err(Stop)
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            name: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Stop> {
            // `Spanned<T>` asks for a private struct: a leaf, not a table.
            if !name.starts_with('$') {
                self.0.extend_from_slice(fields);
            }
            Err(Stop)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
            unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
        }
    }
    let mut fields = Vec::new();
    let _ = T::deserialize(Ask(&mut fields));
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind loads from its template, has a description for every key its table accepts,
    /// and appears in the generated docs (issue 14).
    #[test]
    fn issue_14_every_force_kind_loads_from_its_template_and_describes_every_key() {
        let docs = crate::schema::reference_markdown();
        for d in descriptions() {
            let text = format!("[[force]]\n{} = {}\n", d.key, d.template);
            let scene = crate::load_str(d.key, &text, None).unwrap_or_else(|e| panic!("{}: {}", d.key, e.plain()));
            assert_eq!(scene.system.forces.len(), 1, "{}", d.key);
            let fields = (d.fields)();
            if fields.is_empty() {
                assert!(d.key_info("force", d.key).is_some(), "{} has no description of its value", d.key);
            }
            for f in fields {
                let described =
                    d.key_info(d.key, f).is_some() || d.words.iter().any(|(w, _)| *w == f) || d.tables.contains(&f);
                assert!(described, "{}.{f} has no description", d.key);
            }
            for (k, info) in d.keys {
                assert!(info.min < info.max && !info.doc.is_empty(), "{}.{k}", d.key);
            }
            assert!(docs.contains(&format!("`{}`", d.key)), "{} is not in the docs", d.key);
            assert!(!d.doc.is_empty() && !d.title.is_empty(), "{}", d.key);
        }
        // The core and the scene format know the same number of kinds.
        assert_eq!(descriptions().len(), ForceKind::NAMES.len());
    }

    /// Every parameter a kind lets animate (issue 19) is a key of its scene table (or, for a
    /// bare-valued kind, its own key), and an `animate` curve for it loads.
    #[test]
    fn issue_19_every_animatable_parameter_is_a_scene_key_and_loads() {
        use motes::animate::ParamKind;
        for d in descriptions() {
            let text = format!("[[force]]\n{} = {}\n", d.key, d.template);
            let scene = crate::load_str(d.key, &text, None).unwrap();
            let kind = &scene.system.forces[0].kind;
            let bare = (d.fields)().is_empty();
            for p in kind.params() {
                let key = if bare { d.key } else { p.name };
                assert!(bare && kind.params().len() == 1 || d.key_info(d.key, key).is_some(), "{}.{key}", d.key);
                let value = match p.kind {
                    ParamKind::Number(_) => "0.5",
                    ParamKind::Vector | ParamKind::Direction => "[0, 1, 0]",
                };
                let text = format!("{text}animate.{key} = [[0, {value}], [1, {value}]]\n");
                let scene =
                    crate::load_str(d.key, &text, None).unwrap_or_else(|e| panic!("{}.{key}: {}", d.key, e.plain()));
                assert_eq!(scene.system.forces[0].animate[0].param, p.name);
            }
        }
    }
}
