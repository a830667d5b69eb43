//! Messages about a scene file that a person can act on: where (file, line, column, the text
//! underlined), what was expected and found, and a hint.

use miette::{LabeledSpan, NamedSource, SourceSpan};
use std::fmt;
use std::ops::Range;
use std::sync::Arc;

/// How bad a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The scene cannot run.
    Error,
    /// The scene runs, but probably not as meant.
    Warning,
}

/// One finding about a scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// What is wrong, in a sentence.
    pub message: String,
    /// Byte range in the file of the offending text, when known.
    pub span: Option<Range<usize>>,
    /// What to do about it.
    pub help: Option<String>,
}

impl Finding {
    /// An error at `span`.
    pub fn error(message: impl Into<String>, span: Option<Range<usize>>) -> Self {
        Finding { severity: Severity::Error, message: message.into(), span, help: None }
    }

    /// A warning at `span`.
    pub fn warning(message: impl Into<String>, span: Option<Range<usize>>) -> Self {
        Finding { severity: Severity::Warning, message: message.into(), span, help: None }
    }

    /// The same finding with a hint.
    #[must_use]
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// A scene file that could not be loaded, with every finding (errors first).
#[derive(Clone, Debug)]
pub struct SceneError {
    /// The file's name as given (a path, or `builtin:NAME`).
    pub file: String,
    /// The file's text (empty when it could not be read).
    pub text: Arc<str>,
    /// What was found; at least one error.
    pub findings: Vec<Finding>,
}

/// 1-based line and column of byte `offset` in `text`.
#[must_use]
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |nl| offset - nl - 1) + 1;
    (line, col)
}

impl SceneError {
    /// The first error.
    #[must_use]
    pub fn first(&self) -> &Finding {
        self.findings.iter().find(|f| f.severity == Severity::Error).unwrap_or(&self.findings[0])
    }

    /// `file:line:column: severity: message` and the hint, one finding per paragraph, for logs
    /// and for people without a fancy terminal.
    #[must_use]
    pub fn plain(&self) -> String {
        let mut out = String::new();
        for f in &self.findings {
            out.push_str(&render_plain(&self.file, &self.text, f));
            out.push('\n');
        }
        out
    }
}

/// `s` cut to about 240 bytes, with `…` where it was cut.
fn shorten(s: &str) -> String {
    if s.len() <= 240 {
        return s.to_string();
    }
    let mut end = 200;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes)", &s[..end], s.len())
}

/// The part of a long source line worth echoing around byte column `col`: at most 160 bytes
/// (a 0.8 MB line is not printed whole), with `…` where it was cut; returns the text, the
/// caret's offset in it, and the bytes left after the caret.
fn window(line: &str, col: usize) -> (String, usize, usize) {
    const SHOWN: usize = 160;
    let col = col.min(line.len());
    if line.len() <= SHOWN {
        return (line.to_string(), col, line.len() - col);
    }
    let mut from = col.saturating_sub(60);
    while !line.is_char_boundary(from) {
        from -= 1;
    }
    let mut to = (from + SHOWN).min(line.len());
    while !line.is_char_boundary(to) {
        to -= 1;
    }
    let (pre, post) = (if from > 0 { "…" } else { "" }, if to < line.len() { "…" } else { "" });
    let at = line[from..col].chars().count() + pre.chars().count();
    (format!("{pre}{}{post}", &line[from..to]), at, to.saturating_sub(col))
}

/// One finding as plain text: location, message, the offending line with a caret, the hint.
#[must_use]
pub fn render_plain(file: &str, text: &str, f: &Finding) -> String {
    let kind = match f.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    // A message quoting a huge value is cut, like the line below it.
    let message = shorten(&f.message);
    let f = &Finding { message, ..f.clone() };
    let mut out = match &f.span {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            let src_line = text.lines().nth(line - 1).unwrap_or("");
            let (shown, at, room) = window(src_line, col - 1);
            let width = (span.end.saturating_sub(span.start)).clamp(1, room.max(1));
            format!(
                "{file}:{line}:{col}: {kind}: {}\n  {line:>4} | {shown}\n       | {}{}",
                f.message,
                " ".repeat(at),
                "^".repeat(width)
            )
        }
        None => format!("{file}: {kind}: {}", f.message),
    };
    if let Some(h) = &f.help {
        out.push_str(&format!("\n  help: {h}"));
    }
    out
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let first = self.first();
        match &first.span {
            Some(span) => {
                let (line, col) = line_col(&self.text, span.start);
                write!(f, "{}:{line}:{col}: {}", self.file, first.message)
            }
            None => write!(f, "{}: {}", self.file, first.message),
        }
    }
}

impl std::error::Error for SceneError {}

/// One finding as a miette diagnostic, for the fancy report.
#[derive(Debug)]
struct Related {
    finding: Finding,
    text: String,
}

impl fmt::Display for Related {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for Related {}

impl miette::Diagnostic for Related {
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.finding.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.finding.help.as_ref().map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.finding.span.clone()?;
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(Some("here".into()), SourceSpan::from(span)))))
    }
}

/// A report of every finding with the file's text, for `miette`'s graphical handler.
#[derive(Debug)]
pub struct Report {
    error: SceneError,
    source: NamedSource<String>,
    related: Vec<Related>,
}

impl SceneError {
    /// The error as a miette diagnostic: source underlined, hints, the other findings related.
    #[must_use]
    pub fn report(&self) -> Report {
        let first = self.first().clone();
        let related = self
            .findings
            .iter()
            .filter(|f| **f != first)
            .map(|f| Related { finding: f.clone(), text: f.message.clone() })
            .collect();
        Report { error: self.clone(), source: NamedSource::new(self.file.clone(), self.text.to_string()), related }
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.error.first().message)
    }
}

impl std::error::Error for Report {}

impl miette::Diagnostic for Report {
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.error.first().help.as_ref().map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.error.first().span.clone()?;
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(Some("here".into()), SourceSpan::from(span)))))
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        if self.related.is_empty() {
            return None;
        }
        Some(Box::new(self.related.iter().map(|r| r as &dyn miette::Diagnostic)))
    }
}

/// The known word nearest to `word`, if it is close enough to be a likely misspelling.
#[must_use]
pub fn did_you_mean<'a>(word: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known
        .into_iter()
        .map(|k| (strsim::damerau_levenshtein(word, k), k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}
