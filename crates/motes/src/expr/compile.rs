//! From text to instructions: a lexer, a precedence-climbing parser that type-checks and emits
//! scalar instructions as it goes (no tree is kept), and constant folding.

use super::{Arg, Bin, Context, FUNCTIONS, NAMES, Op, Program, Source, Tri, Type, Un, scalar};
use std::ops::Range;

/// A mistake in a formula: what is wrong, where (a byte range of the formula's text) and,
/// when there is one, a hint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// Byte range in the formula.
    pub span: Range<usize>,
    /// What is wrong.
    pub message: String,
    /// What to write instead, if known.
    pub help: Option<String>,
}

impl std::fmt::Display for ExprError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (at {}..{})", self.message, self.span.start, self.span.end)
    }
}

impl std::error::Error for ExprError {}

fn err<T>(span: Range<usize>, message: impl Into<String>, help: Option<String>) -> Result<T, ExprError> {
    Err(ExprError { span, message: message.into(), help })
}

/// Compiles `text` to a [`Program`] whose value must have type `want`, reading only what `ctx`
/// allows; `params` are named constants (the emitter's parameters), folded in.
///
/// # Errors
/// A syntax error, an unknown name or function, a type mismatch or an input `ctx` does not
/// have, with its place in `text`.
pub fn compile(text: &str, ctx: Context, params: &[(String, f32)], want: Type) -> Result<Program, ExprError> {
    compile_with(text, ctx, params, want, &[])
}

/// [`compile`], but the params named in `live` stay live inputs instead of folded constants:
/// each is read at every evaluation and may be changed between them
/// ([`Program::live_param_mut`]: an animated formula force's parameter); the others are folded
/// as [`compile`] folds them. At most 255 live.
///
/// # Errors
/// As [`compile`].
pub fn compile_live(
    text: &str,
    ctx: Context,
    params: &[(String, f32)],
    live: &[&str],
    want: Type,
) -> Result<Program, ExprError> {
    let mask: Vec<bool> = params.iter().map(|(n, _)| live.contains(&n.as_str())).collect();
    if mask.iter().filter(|&&m| m).count() > 255 {
        return err(0..text.len(), "a formula takes at most 255 live parameters", None);
    }
    compile_with(text, ctx, params, want, &mask)
}

fn compile_with(
    text: &str,
    ctx: Context,
    params: &[(String, f32)],
    want: Type,
    live: &[bool],
) -> Result<Program, ExprError> {
    let tokens = lex(text)?;
    let mut p = Parser { text, tokens, at: 0, ctx, params, live, ops: Vec::new(), registers: 0, depth: 0 };
    let v = p.ternary()?;
    if let Some(t) = p.tokens.get(p.at) {
        return err(
            t.span.clone(),
            format!("expected an operator or the end of the formula, found {}", t.what()),
            None,
        );
    }
    if v.ty != want {
        let help = match (v.ty, want) {
            (Type::Scalar, Type::Vec3) => Some("write vec3(x, y, z), or vec3(s) for the same number thrice".into()),
            (Type::Scalar, Type::Vec4) => Some("write vec4(r, g, b, a)".into()),
            (Type::Vec4, Type::Vec3) => Some("take .xyz (or .rgb) of it".into()),
            (Type::Vec3, Type::Vec4) => Some("write vec4(v, 1) to add a fourth component".into()),
            (_, Type::Scalar) => Some("take one component (.x), or length(v)".into()),
            _ => None,
        };
        return err(
            0..text.len(),
            format!("this formula is {}, but {} is wanted here", v.ty.name(), want.name()),
            help,
        );
    }
    let mut out = [Arg::K(0.0); 4];
    out[..v.ty.width()].copy_from_slice(&v.c[..v.ty.width()]);
    let live = params.iter().zip(live).filter(|(_, l)| **l).map(|(p, _)| p.clone()).collect();
    Ok(Program { source: text.to_string(), ty: v.ty, ops: p.ops, registers: p.registers, out, live })
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f32),
    Ident(String),
    Sym(&'static str),
}

#[derive(Clone, Debug)]
struct Token {
    tok: Tok,
    span: Range<usize>,
}

impl Token {
    fn what(&self) -> String {
        match &self.tok {
            Tok::Num(_) | Tok::Ident(_) => format!("`{}`", self.text_hint()),
            Tok::Sym(s) => format!("`{s}`"),
        }
    }

    fn text_hint(&self) -> String {
        match &self.tok {
            Tok::Num(n) => n.to_string(),
            Tok::Ident(s) => s.clone(),
            Tok::Sym(s) => (*s).to_string(),
        }
    }
}

const SYMBOLS: [&str; 21] =
    ["<=", ">=", "==", "!=", "&&", "||", "+", "-", "*", "/", "%", "^", "<", ">", "!", "?", ":", "(", ")", ",", "."];

fn lex(text: &str) -> Result<Vec<Token>, ExprError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        let digit_after_dot = c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit);
        if c.is_ascii_digit() || digit_after_dot {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let s = &text[start..i];
            let Ok(v) = s.parse::<f32>() else {
                return err(start..i, format!("`{s}` is not a number"), Some("write numbers as 1, 0.5 or 2e-3".into()));
            };
            if !v.is_finite() {
                return err(start..i, format!("`{s}` is too large for an f32"), None);
            }
            out.push(Token { tok: Tok::Num(v), span: start..i });
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Token { tok: Tok::Ident(text[start..i].to_string()), span: start..i });
            continue;
        }
        if let Some(s) = SYMBOLS.iter().find(|s| text[i..].starts_with(**s)) {
            i += s.len();
            out.push(Token { tok: Tok::Sym(s), span: start..i });
            continue;
        }
        let ch = text[i..].chars().next().unwrap_or('?');
        let help = match ch {
            '=' => Some("compare with ==".to_string()),
            '&' | '|' => Some("write && or ||".to_string()),
            '[' | ']' | '{' | '}' => Some("group with ( ), and build vectors with vec3(x, y, z)".to_string()),
            _ => None,
        };
        return err(start..start + ch.len_utf8(), format!("unexpected character `{ch}`"), help);
    }
    Ok(out)
}

/// A value during compilation: its type, its components (registers or constants) and where
/// it came from.
#[derive(Clone, Debug)]
struct Val {
    ty: Type,
    c: [Arg; 4],
    span: Range<usize>,
}

impl Val {
    fn scalar(a: Arg, span: Range<usize>) -> Val {
        Val { ty: Type::Scalar, c: [a, Arg::K(0.0), Arg::K(0.0), Arg::K(0.0)], span }
    }

    fn width(&self) -> usize {
        self.ty.width()
    }
}

fn ty_of_width(w: usize) -> Type {
    match w {
        1 => Type::Scalar,
        3 => Type::Vec3,
        _ => Type::Vec4,
    }
}

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    at: usize,
    ctx: Context,
    params: &'a [(String, f32)],
    /// Which parameters are loaded at evaluation, not folded (none if shorter).
    live: &'a [bool],
    ops: Vec<Op>,
    registers: usize,
    /// Brackets and calls open now (bounded, so a hostile formula cannot overflow the stack).
    depth: usize,
}

/// Most nested brackets, calls and signs (each bracket counts two).
const MAX_DEPTH: usize = 64;

/// Most registers a formula may use (the evaluator keeps `LANES` floats per register).
const MAX_REGISTERS: usize = 4096;

impl Parser<'_> {
    fn peek_sym(&self, s: &str) -> bool {
        matches!(self.tokens.get(self.at), Some(Token { tok: Tok::Sym(t), .. }) if *t == s)
    }

    fn eat_sym(&mut self, s: &str) -> Option<Range<usize>> {
        if self.peek_sym(s) {
            self.at += 1;
            Some(self.tokens[self.at - 1].span.clone())
        } else {
            None
        }
    }

    fn end_span(&self) -> Range<usize> {
        self.text.len()..self.text.len()
    }

    fn expect_sym(&mut self, s: &str, after: &str) -> Result<Range<usize>, ExprError> {
        if let Some(sp) = self.eat_sym(s) {
            return Ok(sp);
        }
        match self.tokens.get(self.at) {
            Some(t) => err(t.span.clone(), format!("expected `{s}` {after}, found {}", t.what()), None),
            None => err(self.end_span(), format!("expected `{s}` {after}, but the formula ends"), None),
        }
    }

    fn reg(&mut self, span: &Range<usize>) -> Result<u16, ExprError> {
        if self.registers >= MAX_REGISTERS {
            return err(span.clone(), "this formula is too long", Some("split it, or simplify it".into()));
        }
        self.registers += 1;
        Ok((self.registers - 1) as u16)
    }

    /// The register an input is already loaded in.
    fn loaded(&self, src: Source) -> Option<u16> {
        self.ops.iter().find_map(|op| match *op {
            Op::Load { dst, src: s } if s == src => Some(dst),
            Op::LoadVec { dst, src: s, width } => {
                (0..width).find(|&c| s.component(c) == Some(src)).map(|c| dst + u16::from(c))
            }
            _ => None,
        })
    }

    fn load(&mut self, src: Source, span: &Range<usize>) -> Result<Arg, ExprError> {
        // One load per input: a name used twice reads the register of its first use.
        if let Some(dst) = self.loaded(src) {
            return Ok(Arg::R(dst));
        }
        let dst = self.reg(span)?;
        self.ops.push(Op::Load { dst, src });
        Ok(Arg::R(dst))
    }

    /// A vector column's `width` components, in one pass when none is loaded yet.
    fn load_vec(&mut self, src: Source, width: u8, span: &Range<usize>) -> Result<[Arg; 4], ExprError> {
        let comps: Vec<Source> = (0..width).filter_map(|c| src.component(c)).collect();
        let mut c = [Arg::K(0.0); 4];
        if comps.iter().all(|s| self.loaded(*s).is_none()) {
            let dst = self.reg(span)?;
            for _ in 1..width {
                self.reg(span)?;
            }
            self.ops.push(Op::LoadVec { dst, src, width });
            for (k, slot) in c.iter_mut().enumerate().take(width as usize) {
                *slot = Arg::R(dst + k as u16);
            }
            return Ok(c);
        }
        for (k, s) in comps.iter().enumerate() {
            c[k] = self.load(*s, span)?;
        }
        Ok(c)
    }

    fn un(&mut self, f: Un, a: Arg, span: &Range<usize>) -> Result<Arg, ExprError> {
        match a {
            Arg::K(x) => Ok(Arg::K(scalar::un(f, x))),
            Arg::R(a) => {
                let dst = self.reg(span)?;
                self.ops.push(Op::Un { dst, f, a });
                Ok(Arg::R(dst))
            }
        }
    }

    fn bin(&mut self, f: Bin, a: Arg, b: Arg, span: &Range<usize>) -> Result<Arg, ExprError> {
        if let (Arg::K(x), Arg::K(y)) = (a, b) {
            return Ok(Arg::K(scalar::bin(f, x, y)));
        }
        let dst = self.reg(span)?;
        self.ops.push(Op::Bin { dst, f, a, b });
        Ok(Arg::R(dst))
    }

    fn tri(&mut self, f: Tri, a: Arg, b: Arg, c: Arg, span: &Range<usize>) -> Result<Arg, ExprError> {
        if let (Arg::K(x), Arg::K(y), Arg::K(z)) = (a, b, c) {
            return Ok(Arg::K(scalar::tri(f, x, y, z)));
        }
        if f == Tri::Select
            && let Arg::K(x) = a
        {
            return Ok(if x != 0.0 { b } else { c });
        }
        let dst = self.reg(span)?;
        self.ops.push(Op::Tri { dst, f, a, b, c });
        Ok(Arg::R(dst))
    }

    /// Component `i` of `v`, a scalar repeated across a vector's components.
    fn comp(v: &Val, i: usize) -> Arg {
        if v.ty == Type::Scalar { v.c[0] } else { v.c[i] }
    }

    /// The width two operands combine to: equal widths, or a scalar with anything.
    fn combined(&self, a: &Val, b: &Val, what: &str, span: &Range<usize>) -> Result<usize, ExprError> {
        match (a.width(), b.width()) {
            (x, y) if x == y => Ok(x),
            (1, y) => Ok(y),
            (x, 1) => Ok(x),
            _ => err(
                span.clone(),
                format!("cannot {what} {} and {}", a.ty.name(), b.ty.name()),
                Some("both sides must be the same type, or one a number".into()),
            ),
        }
    }

    fn map_bin(&mut self, f: Bin, a: &Val, b: &Val, what: &str, span: Range<usize>) -> Result<Val, ExprError> {
        let w = self.combined(a, b, what, &span)?;
        let mut c = [Arg::K(0.0); 4];
        for (i, slot) in c.iter_mut().enumerate().take(w) {
            *slot = self.bin(f, Self::comp(a, i), Self::comp(b, i), &span)?;
        }
        Ok(Val { ty: ty_of_width(w), c, span })
    }

    fn map_un(&mut self, f: Un, a: &Val, span: Range<usize>) -> Result<Val, ExprError> {
        let mut c = [Arg::K(0.0); 4];
        for (i, slot) in c.iter_mut().enumerate().take(a.width()) {
            *slot = self.un(f, a.c[i], &span)?;
        }
        Ok(Val { ty: a.ty, c, span })
    }

    fn need_scalar(v: &Val, what: &str) -> Result<Arg, ExprError> {
        if v.ty != Type::Scalar {
            return err(
                v.span.clone(),
                format!("{what} needs a number, not {}", v.ty.name()),
                Some("take one component (.x) or length(v)".into()),
            );
        }
        Ok(v.c[0])
    }

    fn join(a: &Range<usize>, b: &Range<usize>) -> Range<usize> {
        a.start.min(b.start)..a.end.max(b.end)
    }

    /// Runs `f` one level deeper, refusing past [`MAX_DEPTH`].
    fn nested(&mut self, f: impl FnOnce(&mut Self) -> Result<Val, ExprError>) -> Result<Val, ExprError> {
        if self.depth >= MAX_DEPTH {
            let sp = self.tokens.get(self.at).map_or(self.end_span(), |t| t.span.clone());
            return err(sp, format!("brackets, calls and signs nest more than {MAX_DEPTH} deep here"), None);
        }
        self.depth += 1;
        let v = f(self);
        self.depth -= 1;
        v
    }

    fn ternary(&mut self) -> Result<Val, ExprError> {
        self.nested(Self::ternary_inner)
    }

    fn unary(&mut self) -> Result<Val, ExprError> {
        self.nested(Self::unary_inner)
    }

    fn ternary_inner(&mut self) -> Result<Val, ExprError> {
        let cond = self.binary(0)?;
        if self.eat_sym("?").is_none() {
            return Ok(cond);
        }
        let c = Self::need_scalar(&cond, "the condition of `? :`")?;
        let a = self.ternary()?;
        self.expect_sym(":", "after the `?` branch")?;
        let b = self.ternary()?;
        let span = Self::join(&cond.span, &b.span);
        if a.ty != b.ty {
            return err(
                span,
                format!("the branches of `? :` are {} and {}", a.ty.name(), b.ty.name()),
                Some("both branches must have the same type".into()),
            );
        }
        let mut out = [Arg::K(0.0); 4];
        for (i, slot) in out.iter_mut().enumerate().take(a.width()) {
            *slot = self.tri(Tri::Select, c, a.c[i], b.c[i], &span)?;
        }
        Ok(Val { ty: a.ty, c: out, span })
    }

    /// Binary operators by precedence climbing, from level `min` up.
    fn binary(&mut self, min: u8) -> Result<Val, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(Token { tok: Tok::Sym(s), span: op_span }) = self.tokens.get(self.at).cloned() {
            let Some((level, f, what)) = binary_op(s) else { break };
            if level < min {
                break;
            }
            self.at += 1;
            // Comparisons do not chain; everything else is left-associative.
            let rhs = self.binary(level + 1)?;
            let span = Self::join(&lhs.span, &rhs.span);
            if level <= 2 {
                if lhs.ty != Type::Scalar || rhs.ty != Type::Scalar {
                    let bad = if lhs.ty != Type::Scalar { &lhs } else { &rhs };
                    return err(
                        bad.span.clone(),
                        format!("`{s}` compares numbers, not {}", bad.ty.name()),
                        Some("compare one component (.x) or length(v)".into()),
                    );
                }
                if level == 2
                    && matches!(self.tokens.get(self.at), Some(Token { tok: Tok::Sym(t), .. }) if binary_op(t).is_some_and(|(l, _, _)| l == 2))
                {
                    return err(op_span, "comparisons do not chain", Some("write a < b && b < c".into()));
                }
            }
            lhs = self.map_bin(f, &lhs, &rhs, what, span)?;
        }
        Ok(lhs)
    }

    fn unary_inner(&mut self) -> Result<Val, ExprError> {
        if let Some(sp) = self.eat_sym("-") {
            let v = self.unary()?;
            let span = Self::join(&sp, &v.span);
            return self.map_un(Un::Neg, &v, span);
        }
        if let Some(sp) = self.eat_sym("+") {
            let mut v = self.unary()?;
            v.span = Self::join(&sp, &v.span);
            return Ok(v);
        }
        if let Some(sp) = self.eat_sym("!") {
            let v = self.unary()?;
            let a = Self::need_scalar(&v, "`!`")?;
            let span = Self::join(&sp, &v.span);
            let r = self.un(Un::Not, a, &span)?;
            return Ok(Val::scalar(r, span));
        }
        self.power()
    }

    fn power(&mut self) -> Result<Val, ExprError> {
        let base = self.postfix()?;
        if self.eat_sym("^").is_none() {
            return Ok(base);
        }
        // Right-associative, and tighter than a unary minus on its left: -x^2 = -(x^2).
        let exp = self.unary()?;
        let span = Self::join(&base.span, &exp.span);
        self.map_bin(Bin::Pow, &base, &exp, "raise", span)
    }

    fn postfix(&mut self) -> Result<Val, ExprError> {
        let mut v = self.primary()?;
        while let Some(dot) = self.eat_sym(".") {
            let Some(Token { tok: Tok::Ident(name), span }) = self.tokens.get(self.at).cloned() else {
                let sp = self.tokens.get(self.at).map_or(self.end_span(), |t| t.span.clone());
                return err(
                    sp,
                    "expected a component after `.`",
                    Some("write .x, .y, .z, .w or .r, .g, .b, .a".into()),
                );
            };
            self.at += 1;
            let whole = Self::join(&v.span, &span);
            if v.ty == Type::Scalar {
                return err(dot.start..span.end, "a number has no components", None);
            }
            let index = |ch: char| -> Option<usize> {
                match ch {
                    'x' | 'r' => Some(0),
                    'y' | 'g' => Some(1),
                    'z' | 'b' => Some(2),
                    'w' | 'a' => Some(3),
                    _ => None,
                }
            };
            let picks: Option<Vec<usize>> = name.chars().map(index).collect();
            let Some(picks) = picks else {
                return err(
                    span,
                    format!("`{name}` is not a component"),
                    Some("write .x, .y, .z, .w or .r, .g, .b, .a, or three or four of them (.xyz)".into()),
                );
            };
            if picks.len() == 2 || picks.len() > 4 {
                return err(
                    span,
                    format!("`.{name}` would make a vector of {} components", picks.len()),
                    Some("values are numbers, vec3 or vec4".into()),
                );
            }
            if let Some(&bad) = picks.iter().find(|&&i| i >= v.width()) {
                return err(
                    span,
                    format!(
                        "{} has no component `{}`",
                        v.ty.name(),
                        name.chars().nth(picks.iter().position(|&i| i == bad).unwrap_or(0)).unwrap_or('?')
                    ),
                    None,
                );
            }
            let mut c = [Arg::K(0.0); 4];
            for (k, &i) in picks.iter().enumerate() {
                c[k] = v.c[i];
            }
            v = Val { ty: ty_of_width(picks.len()), c, span: whole };
        }
        Ok(v)
    }

    fn primary(&mut self) -> Result<Val, ExprError> {
        let Some(tok) = self.tokens.get(self.at).cloned() else {
            return err(self.end_span(), "expected a value, but the formula ends", None);
        };
        self.at += 1;
        match tok.tok {
            Tok::Num(v) => Ok(Val::scalar(Arg::K(v), tok.span)),
            Tok::Sym("(") => {
                let v = self.ternary()?;
                let close = self.expect_sym(")", "to close the `(`")?;
                Ok(Val { span: tok.span.start..close.end, ..v })
            }
            Tok::Sym(s) => err(tok.span, format!("expected a value, found `{s}`"), None),
            Tok::Ident(name) => {
                if self.peek_sym("(") {
                    self.call(&name, tok.span)
                } else {
                    self.name(&name, tok.span)
                }
            }
        }
    }

    fn name(&mut self, name: &str, span: Range<usize>) -> Result<Val, ExprError> {
        if let Some(k) = self.params.iter().position(|(n, _)| n == name) {
            if !self.live.get(k).copied().unwrap_or(false) {
                return Ok(Val::scalar(Arg::K(self.params[k].1), span));
            }
            // Its place among the live ones.
            let slot = self.live[..k].iter().filter(|&&l| l).count() as u8;
            let c = [self.load(Source::Param(slot), &span)?, Arg::K(0.0), Arg::K(0.0), Arg::K(0.0)];
            return Ok(Val { ty: Type::Scalar, c, span });
        }
        let vector = |src: fn(u8) -> Source, w: u8| -> Vec<Source> { (0..w).map(src).collect() };
        let sources: Vec<Source> = match name {
            "pi" => return Ok(Val::scalar(Arg::K(std::f32::consts::PI), span)),
            "tau" => return Ok(Val::scalar(Arg::K(std::f32::consts::TAU), span)),
            "e" => return Ok(Val::scalar(Arg::K(std::f32::consts::E), span)),
            "pos" => vector(Source::Pos, 3),
            "vel" => vector(Source::Vel, 3),
            "color" => vector(Source::Color, 4),
            "base_color" => vector(Source::BaseColor, 4),
            "x" => vec![Source::Pos(0)],
            "y" => vec![Source::Pos(1)],
            "z" => vec![Source::Pos(2)],
            "vx" => vec![Source::Vel(0)],
            "vy" => vec![Source::Vel(1)],
            "vz" => vec![Source::Vel(2)],
            "alpha" => vec![Source::Color(3)],
            "mass" => vec![Source::Mass],
            "size" => vec![Source::Size],
            "base_size" => vec![Source::BaseSize],
            "lifetime" => vec![Source::Lifetime],
            "age" => vec![Source::Age],
            "life" => vec![Source::Life],
            "rotation" => vec![Source::Rotation],
            "spin" => vec![Source::Spin],
            "t" | "time" => vec![Source::Time],
            "dt" => vec![Source::Dt],
            "rand" => vec![Source::Rand(0)],
            "speed" => {
                let v = self.name("vel", span.clone())?;
                return self.length(&v, span);
            }
            _ => return self.unknown_name(name, span),
        };
        if sources.iter().any(|s| !s.available_in(self.ctx)) {
            return err(span, format!("`{name}` is not known here"), Some(self.ctx.sees().into()));
        }
        let c = if sources.len() > 1 {
            self.load_vec(sources[0], sources.len() as u8, &span)?
        } else {
            [self.load(sources[0], &span)?, Arg::K(0.0), Arg::K(0.0), Arg::K(0.0)]
        };
        Ok(Val { ty: ty_of_width(sources.len()), c, span })
    }

    fn unknown_name(&self, name: &str, span: Range<usize>) -> Result<Val, ExprError> {
        let mut known: Vec<&str> = NAMES.iter().map(|(n, _)| *n).collect();
        known.extend(["x", "y", "z", "vx", "vy", "vz", "alpha", "time"]);
        known.extend(self.params.iter().map(|(n, _)| n.as_str()));
        let near = known.iter().copied().filter(|k| edit_distance(k, name) <= 2).min_by_key(|k| edit_distance(k, name));
        let help = match near {
            Some(n) => format!("did you mean `{n}`?"),
            None if self.params.is_empty() => "the names are pos, vel, speed, mass, size, base_size, color, base_color, age, lifetime, life, rotation, spin, rand, t, dt, pi, tau, e".into(),
            None => format!(
                "the names are the particle's (pos, vel, size, color, age, life, …) and the emitter's parameters ({})",
                self.params.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ),
        };
        err(span, format!("unknown name `{name}`"), Some(help))
    }

    fn length(&mut self, v: &Val, span: Range<usize>) -> Result<Val, ExprError> {
        let d = self.dot(v, v, &span)?;
        let r = self.un(Un::Sqrt, d, &span)?;
        Ok(Val::scalar(r, span))
    }

    /// x·x' + y·y' + z·z' (+ w·w'), summed left to right as glam does.
    fn dot(&mut self, a: &Val, b: &Val, span: &Range<usize>) -> Result<Arg, ExprError> {
        let mut sum = self.bin(Bin::Mul, a.c[0], b.c[0], span)?;
        for i in 1..a.width() {
            let p = self.bin(Bin::Mul, a.c[i], b.c[i], span)?;
            sum = self.bin(Bin::Add, sum, p, span)?;
        }
        Ok(sum)
    }

    fn args(&mut self) -> Result<(Vec<Val>, Range<usize>), ExprError> {
        let open = self.expect_sym("(", "")?;
        let mut args = Vec::new();
        if let Some(close) = self.eat_sym(")") {
            return Ok((args, open.start..close.end));
        }
        loop {
            args.push(self.ternary()?);
            if let Some(close) = self.eat_sym(")") {
                return Ok((args, open.start..close.end));
            }
            self.expect_sym(",", "or `)` between arguments")?;
        }
    }

    fn call(&mut self, name: &str, name_span: Range<usize>) -> Result<Val, ExprError> {
        let (args, args_span) = self.args()?;
        let span = name_span.start..args_span.end;
        let arity = |n: usize| -> Result<(), ExprError> {
            if args.len() == n {
                Ok(())
            } else {
                err(
                    args_span.clone(),
                    format!("`{name}` takes {n} argument{}, not {}", if n == 1 { "" } else { "s" }, args.len()),
                    None,
                )
            }
        };
        let un = match name {
            "sin" => Some(Un::Sin),
            "cos" => Some(Un::Cos),
            "tan" => Some(Un::Tan),
            "asin" => Some(Un::Asin),
            "acos" => Some(Un::Acos),
            "atan" => Some(Un::Atan),
            "sqrt" => Some(Un::Sqrt),
            "abs" => Some(Un::Abs),
            "floor" => Some(Un::Floor),
            "ceil" => Some(Un::Ceil),
            "fract" => Some(Un::Fract),
            "round" => Some(Un::Round),
            "sign" => Some(Un::Sign),
            "exp" => Some(Un::Exp),
            "log" | "ln" => Some(Un::Ln),
            "exp2" => Some(Un::Exp2),
            "log2" => Some(Un::Log2),
            _ => None,
        };
        if let Some(f) = un {
            arity(1)?;
            return self.map_un(f, &args[0], span);
        }
        let bin = match name {
            "pow" => Some(Bin::Pow),
            "min" => Some(Bin::Min),
            "max" => Some(Bin::Max),
            "mod" => Some(Bin::Mod),
            "step" => Some(Bin::Step),
            "atan2" => Some(Bin::Atan2),
            _ => None,
        };
        if let Some(f) = bin {
            arity(2)?;
            return self.map_bin(f, &args[0], &args[1], &format!("apply {name} to"), span);
        }
        match name {
            "clamp" | "smoothstep" => {
                arity(3)?;
                let f = if name == "clamp" { Tri::Clamp } else { Tri::Smoothstep };
                let w = self.combined(&args[0], &args[1], &format!("apply {name} to"), &span)?;
                let w = w.max(self.combined(&args[1], &args[2], &format!("apply {name} to"), &span)?);
                let w = w.max(self.combined(&args[0], &args[2], &format!("apply {name} to"), &span)?);
                let mut c = [Arg::K(0.0); 4];
                for (i, slot) in c.iter_mut().enumerate().take(w) {
                    *slot =
                        self.tri(f, Self::comp(&args[0], i), Self::comp(&args[1], i), Self::comp(&args[2], i), &span)?;
                }
                Ok(Val { ty: ty_of_width(w), c, span })
            }
            "mix" => {
                arity(3)?;
                // a + (b − a)·t, as the curves interpolate.
                let d = self.map_bin(Bin::Sub, &args[1], &args[0], "mix", span.clone())?;
                let s = self.map_bin(Bin::Mul, &d, &args[2], "mix", span.clone())?;
                self.map_bin(Bin::Add, &args[0], &s, "mix", span)
            }
            "length" => {
                arity(1)?;
                self.length(&args[0], span)
            }
            "distance" => {
                arity(2)?;
                let d = self.map_bin(Bin::Sub, &args[0], &args[1], "take the distance between", span.clone())?;
                self.length(&d, span)
            }
            "dot" => {
                arity(2)?;
                if args[0].ty != args[1].ty || args[0].ty == Type::Scalar {
                    return err(
                        span,
                        format!(
                            "dot needs two vectors of one type, not {} and {}",
                            args[0].ty.name(),
                            args[1].ty.name()
                        ),
                        None,
                    );
                }
                let r = self.dot(&args[0], &args[1], &span)?;
                Ok(Val::scalar(r, span))
            }
            "normalize" => {
                arity(1)?;
                let v = &args[0];
                if v.ty == Type::Scalar {
                    return err(v.span.clone(), "normalize needs a vector", None);
                }
                let len = self.length(v, span.clone())?;
                let inv = self.bin(Bin::Div, Arg::K(1.0), len.c[0], &span)?;
                let mut c = [Arg::K(0.0); 4];
                for (i, slot) in c.iter_mut().enumerate().take(v.width()) {
                    *slot = self.bin(Bin::Mul, v.c[i], inv, &span)?;
                }
                Ok(Val { ty: v.ty, c, span })
            }
            "cross" => {
                arity(2)?;
                let (a, b) = (&args[0], &args[1]);
                if a.ty != Type::Vec3 || b.ty != Type::Vec3 {
                    return err(span, format!("cross needs two vec3, not {} and {}", a.ty.name(), b.ty.name()), None);
                }
                let mut c = [Arg::K(0.0); 4];
                for (i, slot) in c.iter_mut().enumerate().take(3) {
                    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                    let p = self.bin(Bin::Mul, a.c[j], b.c[k], &span)?;
                    let q = self.bin(Bin::Mul, b.c[j], a.c[k], &span)?;
                    *slot = self.bin(Bin::Sub, p, q, &span)?;
                }
                Ok(Val { ty: Type::Vec3, c, span })
            }
            "vec3" | "vec4" => {
                let want = if name == "vec3" { 3 } else { 4 };
                if args.len() == 1 && args[0].ty == Type::Scalar {
                    let c = [args[0].c[0]; 4];
                    return Ok(Val { ty: ty_of_width(want), c, span });
                }
                let mut c = Vec::new();
                for a in &args {
                    c.extend_from_slice(&a.c[..a.width()]);
                }
                if c.len() != want {
                    return err(
                        args_span,
                        format!("{name} needs {want} numbers, these make {}", c.len()),
                        Some(if want == 3 {
                            "vec3(x, y, z) or vec3(s)".into()
                        } else {
                            "vec4(x, y, z, w), vec4(v, w) or vec4(s)".into()
                        }),
                    );
                }
                let mut out = [Arg::K(0.0); 4];
                out[..want].copy_from_slice(&c);
                Ok(Val { ty: ty_of_width(want), c: out, span })
            }
            "rand" => {
                arity(1)?;
                let k = match args[0].c[0] {
                    Arg::K(k) if args[0].ty == Type::Scalar && k >= 0.0 && k.fract() == 0.0 && k < 1e6 => k as u32,
                    _ => {
                        return err(
                            args[0].span.clone(),
                            "rand(k) needs a whole number k written in the formula",
                            Some("rand(1), rand(2), … are the particle's independent random numbers".into()),
                        );
                    }
                };
                if !Source::Rand(k).available_in(self.ctx) {
                    return err(span, "rand is not known here", Some(self.ctx.sees().into()));
                }
                let r = self.load(Source::Rand(k), &span)?;
                Ok(Val::scalar(r, span))
            }
            _ => {
                let all: Vec<&str> = FUNCTIONS.iter().flat_map(|(n, _)| n.split(' ')).collect();
                let near =
                    all.iter().copied().filter(|k| edit_distance(k, name) <= 2).min_by_key(|k| edit_distance(k, name));
                err(
                    name_span,
                    format!("unknown function `{name}`"),
                    Some(match near {
                        Some(n) => format!("did you mean `{n}`?"),
                        None => format!("the functions are {}", all.join(", ")),
                    }),
                )
            }
        }
    }
}

/// Precedence level, instruction and verb of a binary operator.
fn binary_op(s: &str) -> Option<(u8, Bin, &'static str)> {
    Some(match s {
        "||" => (0, Bin::Or, "combine"),
        "&&" => (1, Bin::And, "combine"),
        "<" => (2, Bin::Lt, "compare"),
        "<=" => (2, Bin::Le, "compare"),
        ">" => (2, Bin::Gt, "compare"),
        ">=" => (2, Bin::Ge, "compare"),
        "==" => (2, Bin::Eq, "compare"),
        "!=" => (2, Bin::Ne, "compare"),
        "+" => (3, Bin::Add, "add"),
        "-" => (3, Bin::Sub, "subtract"),
        "*" => (4, Bin::Mul, "multiply"),
        "/" => (4, Bin::Div, "divide"),
        "%" => (4, Bin::Mod, "take the mod of"),
        _ => return None,
    })
}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}
