//! Formulas in scene files: an emitter's `params`, `[emitter.spawn]` and `[emitter.update]`
//! tables, and the place of a formula's mistake in the file (inside the string, at the column
//! of the mistake).
//!
//! ```toml
//! [[emitter]]
//! params = { wobble = 0.3 }
//! [emitter.spawn]
//! size = "0.1 + 0.05 * rand"
//! [emitter.update]
//! size = "base_size * (1 + wobble * sin(6.28 * age))"
//! color.a = "1 - age / lifetime"
//! ```

use crate::checker::{Checker, span_of};
use motes::expr::NAMES;
use motes::{Attribute, ExprError, Formula, Formulas};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// Named numbers the formulas of an emitter (or a formula force) use: `params = { k = 2 }`.
pub type ParamsSpec = Spanned<BTreeMap<String, Spanned<f32>>>;

/// `[emitter.spawn]` or `[emitter.update]`: one formula per attribute.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct FormulasSpec {
    pub position: Option<Spanned<String>>,
    pub velocity: Option<Spanned<String>>,
    pub size: Option<Spanned<String>>,
    pub lifetime: Option<Spanned<String>>,
    pub mass: Option<Spanned<String>>,
    pub rotation: Option<Spanned<String>>,
    pub spin: Option<Spanned<String>>,
    pub color: Option<Spanned<ColorFormulaSpec>>,
    pub alpha: Option<Spanned<String>>,
}

/// `color = "vec4 or vec3 formula"`, or its parts: `color = { rgb = "...", a = "..." }` (so
/// `color.a = "..."` works as a dotted key).
#[derive(Debug, Clone)]
pub enum ColorFormulaSpec {
    Whole(String),
    Parts { rgb: Option<Spanned<String>>, a: Option<Spanned<String>> },
}

impl<'de> Deserialize<'de> for ColorFormulaSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = ColorFormulaSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a colour formula (a string), or a table of `rgb` and `a` formulas")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(ColorFormulaSpec::Whole(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let (mut rgb, mut a) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "rgb" => rgb = Some(map.next_value()?),
                        "a" | "alpha" => a = Some(map.next_value()?),
                        other => return Err(serde::de::Error::unknown_field(other, &["rgb", "a"])),
                    }
                }
                Ok(ColorFormulaSpec::Parts { rgb, a })
            }
        }
        d.deserialize_any(V)
    }
}

/// The file range of the part `inner` of the formula `formula`, written as the string
/// literal at `literal`: inside the quotes when the literal holds the formula as it is (no
/// escapes), else the whole literal.
pub(crate) fn place(source: &str, literal: Range<usize>, formula: &str, inner: Range<usize>) -> Range<usize> {
    let raw = source.get(literal.clone()).unwrap_or("");
    let mut body = literal.start
        + if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
            3
        } else if raw.starts_with('"') || raw.starts_with('\'') {
            1
        } else {
            return literal;
        };
    // A multi-line string's first newline is not part of it.
    if raw.len() > 3 && (raw.starts_with("\"\"\"") || raw.starts_with("'''")) {
        if source[body..].starts_with("\r\n") {
            body += 2;
        } else if source[body..].starts_with('\n') {
            body += 1;
        }
    }
    if !source.get(body..).is_some_and(|s| s.starts_with(formula)) {
        return literal;
    }
    let (s, e) = (body + inner.start, body + inner.end.max(inner.start));
    // An empty range (the formula ends too soon) points at the closing quote.
    if s == e { s..(s + 1).min(literal.end) } else { s..e }
}

impl Checker {
    /// Reports a formula's mistake at its place in the file.
    pub(crate) fn formula_error(&mut self, text: &Spanned<String>, e: ExprError) {
        let span = place(&self.source, text.span(), text.get_ref(), e.span.clone());
        self.error(e.message, Some(span), e.help.as_deref());
    }
}

/// The emitter's (or force's) named numbers, checked: identifiers that hide no built-in name,
/// finite.
pub(crate) fn params(spec: &Option<ParamsSpec>, ck: &mut Checker) -> Vec<(String, f32)> {
    let Some(p) = spec else { return Vec::new() };
    let mut out = Vec::new();
    for (name, v) in p.get_ref() {
        let ident = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        let builtin = NAMES.iter().any(|(n, _)| n == name)
            || ["x", "y", "z", "vx", "vy", "vz", "alpha", "time"].contains(&name.as_str());
        if !ident {
            ck.error(
                format!("the parameter name `{name}` cannot be written in a formula"),
                span_of(p),
                Some("use letters, digits and _, starting with a letter"),
            );
        } else if builtin {
            ck.error(
                format!("a parameter named `{name}` would hide the particle's `{name}`"),
                span_of(p),
                Some("give it another name"),
            );
        }
        out.push((name.clone(), ck.finite(*v.get_ref(), &format!("the parameter {name}"), span_of(v))));
    }
    out
}

/// One table of formulas, compiled; `update` says which table, for the attributes it may set.
fn table(spec: &Spanned<FormulasSpec>, update: bool, params: &[(String, f32)], ck: &mut Checker) -> Vec<Formula> {
    let s = spec.get_ref();
    let mut out = Vec::new();
    let mut one = |attribute: Attribute, text: &Option<Spanned<String>>, ck: &mut Checker| {
        let Some(text) = text else { return };
        if update && !attribute.updatable() {
            ck.error(
                format!("`{}` can only be set at birth", attribute.key()),
                span_of(text),
                Some(match attribute {
                    Attribute::Position => "move particles by their velocity (an update `velocity` formula), or set `position` in [emitter.spawn]",
                    _ => "set it in [emitter.spawn]",
                }),
            );
            return;
        }
        match Formula::new(attribute, text.get_ref(), params) {
            Ok(f) => out.push(f),
            Err(e) => ck.formula_error(text, e),
        }
    };
    one(Attribute::Position, &s.position, ck);
    one(Attribute::Velocity, &s.velocity, ck);
    one(Attribute::Lifetime, &s.lifetime, ck);
    one(Attribute::Mass, &s.mass, ck);
    one(Attribute::Size, &s.size, ck);
    one(Attribute::Rotation, &s.rotation, ck);
    one(Attribute::Spin, &s.spin, ck);
    if let Some(c) = &s.color {
        match c.get_ref() {
            ColorFormulaSpec::Whole(text) => {
                let text = Spanned::new(c.span(), text.clone());
                one(Attribute::Color, &Some(text), ck);
            }
            ColorFormulaSpec::Parts { rgb, a } => {
                one(Attribute::Rgb, rgb, ck);
                if a.is_some() && s.alpha.is_some() {
                    ck.error("the alpha is set twice, by color.a and by alpha", span_of(c), Some("keep one"));
                }
                one(Attribute::Alpha, a, ck);
            }
        }
    }
    one(Attribute::Alpha, &s.alpha, ck);
    out
}

/// An emitter's formulas from its `params`, `spawn` and `update`.
pub(crate) fn formulas(
    params_spec: &Option<ParamsSpec>,
    spawn: &Option<Spanned<FormulasSpec>>,
    update: &Option<Spanned<FormulasSpec>>,
    ck: &mut Checker,
) -> Formulas {
    let params = params(params_spec, ck);
    Formulas {
        spawn: spawn.as_ref().map_or_else(Vec::new, |s| table(s, false, &params, ck)),
        update: update.as_ref().map_or_else(Vec::new, |s| table(s, true, &params, ck)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_place_inside_a_formula_maps_into_its_string() {
        let src = "size = \"1 + agee\"\n";
        let lit = 7..17;
        assert_eq!(&src[place(src, lit.clone(), "1 + agee", 4..8)], "agee");
        // Literal strings, multi-line strings and escapes.
        let src = "size = '1 + agee'";
        assert_eq!(&src[place(src, 7..17, "1 + agee", 4..8)], "agee");
        let src = "size = \"\"\"\n1 + agee\"\"\"";
        assert_eq!(&src[place(src, 7..22, "1 + agee", 4..8)], "agee");
        let src = "size = \"1 + \\u0061gee\"";
        assert_eq!(place(src, 7..src.len(), "1 + agee", 4..8), 7..src.len(), "escaped: the whole string");
        // The formula ends too soon: the closing quote.
        let src = "size = \"1 +\"";
        assert_eq!(&src[place(src, 7..12, "1 +", 3..3)], "\"");
    }
}
