//! A structure-aware fuzzer for what reads untrusted bytes: the scene loader (then a few steps of
//! what it loaded) and the core's checkpoint reader. Stable Rust, no new dependencies: inputs
//! are mutations of real scenes (the built-in ones and the bad-scene corpus) at the level of
//! TOML's lines, keys and values — numbers swapped for extremes, keys from the schema inserted,
//! lines dropped or doubled, bytes flipped — so most inputs get past the parser into the checks.
//!
//! The oracle: no panic, no abort and no input slower than a bound. A finding is the input text,
//! written by the harness (`src/main.rs`) beside its report, to become a case in
//! `tests/bad-scenes/`.

use motes::rng::Stream;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

/// Numbers a hostile or careless user writes.
const EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "1e-30",
    "-1e-30",
    "1e30",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e12",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "1e22",
    "3",
    "64",
    "65",
];

/// Values of other kinds, for a key that expects something else.
const VALUES: &[&str] = &[
    "\"\"",
    "\"x\"",
    "true",
    "[]",
    "[0, 0]",
    "[nan, 0, 0]",
    "[0, 0, 0]",
    "[1e30, 1e30, 1e30]",
    "{}",
    "{ mean = 1, range = 5 }",
    "{ mean = nan, deviation = inf }",
    "[[0, 1], [0, 2]]",
    "[[1, 1], [0, 2]]",
    "\"#zzzzzz\"",
    "\"builtin:nope\"",
    "\"/dev/zero\"",
    "[\"a\", \"a\"]",
];

/// Keys to insert: every key the schema describes, and the tables' own keys.
fn keys() -> Vec<String> {
    let mut k: Vec<String> = [
        "dt",
        "substeps",
        "duration",
        "steps",
        "fps",
        "seed",
        "capacity",
        "trail",
        "precision",
        "integrator",
        "rate",
        "lifetime",
        "mass",
        "size",
        "speed",
        "bursts",
        "attach",
        "name",
        "emitters",
        "start",
        "end",
        "carrier",
        "shape",
        "max_alive",
        "color",
        "style",
        "blend",
        "texture",
        "width",
        "height",
        "cutoff",
        "skin",
        "periodic",
        "charges",
        "max_memory_mb",
        "max_steps",
        "every",
        "file",
        "radius",
        "normal",
        "point",
        "min",
        "max",
        "friction",
        "resilience",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for d in motes_scene::forces::descriptions() {
        k.push(d.key.to_string());
        k.extend(d.keys.iter().map(|(n, _)| n.to_string()));
    }
    k.sort();
    k.dedup();
    k
}

/// Tables to insert.
const TABLES: &[&str] = &[
    "[simulation]",
    "[[emitter]]",
    "[[force]]",
    "[[collider]]",
    "[[kill]]",
    "[render]",
    "[[layer]]",
    "[[sub_emitter]]",
    "[[fire]]",
    "[[interaction]]",
    "[diagnostics]",
    "[[prop]]",
    "[limits]",
    "[initial]",
];

/// Makes inputs from a corpus.
pub struct Mutator {
    rng: Stream,
    corpus: Vec<String>,
    keys: Vec<String>,
}

impl Mutator {
    /// A mutator over the built-in scenes and `extra` texts, seeded.
    #[must_use]
    pub fn new(seed: u64, extra: Vec<String>) -> Self {
        let mut corpus: Vec<String> = motes_scene::BUILTIN.iter().map(|(_, _, t)| t.to_string()).collect();
        corpus.extend(extra);
        Mutator { rng: Stream::new(seed, 0xf022), corpus, keys: keys() }
    }

    fn below(&mut self, n: usize) -> usize {
        (self.rng.next_u32() as usize) % n.max(1)
    }

    fn pick<'a>(&mut self, from: &'a [&'a str]) -> &'a str {
        from[self.below(from.len())]
    }

    /// The next input: a corpus text with 1 to 4 mutations.
    pub fn next_input(&mut self) -> String {
        let base = self.below(self.corpus.len());
        let mut text = self.corpus[base].clone();
        for _ in 0..1 + self.below(4) {
            text = self.mutate(&text);
        }
        text
    }

    fn mutate(&mut self, text: &str) -> String {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        if lines.is_empty() {
            lines.push(String::new());
        }
        let at = self.below(lines.len());
        match self.below(9) {
            // A number replaced by an extreme.
            0..=2 => {
                let line = &lines[at];
                let spans = number_spans(line);
                if let Some(&(a, b)) = spans.get(self.below(spans.len().max(1))) {
                    let ext = self.pick(EXTREMES);
                    lines[at] = format!("{}{ext}{}", &line[..a], &line[b..]);
                }
            }
            // A value replaced by one of another kind.
            3 => {
                if let Some(eq) = lines[at].find(" = ") {
                    let v = self.pick(VALUES);
                    lines[at] = format!("{} = {v}", &lines[at][..eq]);
                }
            }
            // A key inserted with an extreme or odd value.
            4 => {
                let i = self.below(self.keys.len());
                let k = self.keys[i].clone();
                let v = if self.below(2) == 0 { self.pick(EXTREMES) } else { self.pick(VALUES) };
                lines.insert(at, format!("{k} = {v}"));
            }
            // A table header inserted, or a line doubled.
            5 => {
                if self.below(2) == 0 {
                    let t = self.pick(TABLES);
                    lines.insert(at, t.to_string());
                } else {
                    let l = lines[at].clone();
                    lines.insert(at, l);
                }
            }
            // A line dropped.
            6 => {
                lines.remove(at);
            }
            // Lines swapped.
            7 => {
                let other = self.below(lines.len());
                lines.swap(at, other);
            }
            // Bytes: a cut, or a character replaced (kept UTF-8).
            _ => {
                let joined = lines.join("\n");
                let cut = self.below(joined.len() + 1);
                let cut = (0..=cut).rev().find(|&c| joined.is_char_boundary(c)).unwrap_or(0);
                return if self.below(2) == 0 {
                    joined[..cut].to_string()
                } else {
                    let c = ['{', '}', '[', ']', '"', '=', '\n', '#', ',', '.', '-', 'é', '\u{0}'][self.below(13)];
                    let mut s = joined;
                    s.insert(cut, c);
                    s
                };
            }
        }
        lines.join("\n")
    }
}

/// Byte ranges of the numbers in a line (digits with sign, point and exponent).
fn number_spans(line: &str) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len()
                && (b[j].is_ascii_digit()
                    || b".eE_".contains(&b[j])
                    || (b"+-".contains(&b[j]) && b"eE".contains(&b[j - 1])))
            {
                j += 1;
            }
            out.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// What one input did.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Refused with findings (the common, right answer for a bad input).
    Refused,
    /// Loaded, and stepped (or stopped by a reported blow-up).
    Ran,
    /// Panicked: a finding, with the message.
    Panicked(String),
    /// Took longer than the bound: a finding.
    Slow(Duration),
}

/// Limits for fuzzed scenes: small, so a mutated capacity cannot take the machine.
#[must_use]
pub fn limits() -> motes_scene::Limits {
    motes_scene::Limits { max_memory: 256 << 20, max_steps: 10_000_000, hard_memory: true, hard_steps: true }
}

/// Loads `text` and, if it loads, takes `steps` steps, then checkpoints the system and
/// restores a damaged copy of the checkpoint (which must be refused or restore, never panic).
/// Within `bound`, without panicking.
pub fn check(text: &str, steps: usize, bound: Duration, rng: &mut Stream) -> Outcome {
    let t = Instant::now();
    let flip = rng.next_u32();
    let result = catch_unwind(AssertUnwindSafe(|| {
        let Ok(scene) = motes_scene::load_str_with_limits("fuzz.toml", text, None, &limits()) else {
            return Outcome::Refused;
        };
        let mut sys = scene.system;
        // The loader is checked at the scene's full capacity; the steps run with at most 3000
        // particles, since some legitimate runs cost n² a step (a burst of 10⁵ all within one
        // pair law's cutoff, 10⁴ carried vortices each acting on every particle): minutes, not
        // a bug, at full size.
        let cap = sys.settings.capacity.min(3000).max(sys.particles().len());
        sys.settings.capacity = cap;
        sys.particles_mut().set_capacity(cap);
        // Big loaded scenes (the LJ melt's 32,000 atoms) are stepped once: the loader is the
        // main target, and a step of them costs a hundred small inputs.
        if sys.particles().len() > 2000 {
            return Outcome::Ran;
        }
        for _ in 0..steps {
            if sys.step().is_err() {
                break;
            }
        }
        // One input in four also damages a checkpoint of what it loaded (the reader's share).
        if !flip.is_multiple_of(4) {
            return Outcome::Ran;
        }
        let mut snap = sys.snapshot();
        if !snap.is_empty() {
            let i = flip as usize % snap.len();
            snap[i] ^= 1 << ((flip >> 8) % 8);
            let _ = sys.restore(&snap);
            snap.truncate(i);
            let _ = sys.restore(&snap);
        }
        Outcome::Ran
    }));
    let took = t.elapsed();
    match result {
        Err(e) => {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "a panic".into());
            Outcome::Panicked(msg)
        }
        Ok(_) if took > bound => Outcome::Slow(took),
        Ok(o) => o,
    }
}

/// The bad-scene corpus of the repository, as texts (seeds for the mutator).
#[must_use]
pub fn bad_scene_corpus() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-scenes");
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        let mut paths: Vec<_> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths.iter().filter(|p| p.extension().is_some_and(|x| x == "toml")) {
            if let Ok(t) = std::fs::read_to_string(p) {
                out.push(t);
            }
        }
    }
    out
}

/// Runs the fuzzer for `n` inputs or until `time` has passed, whichever is first; returns the
/// inputs tried and the findings (input, outcome).
pub fn run(seed: u64, n: u64, time: Duration, bound: Duration) -> (u64, Vec<(String, Outcome)>) {
    run_with(seed, n, time, bound, |_| {})
}

/// [`run`], calling `before` with each input before it is tried (the harness writes it to a
/// file, so an input that aborts the process is not lost).
pub fn run_with(
    seed: u64,
    n: u64,
    time: Duration,
    bound: Duration,
    mut before: impl FnMut(&str),
) -> (u64, Vec<(String, Outcome)>) {
    let mut m = Mutator::new(seed, bad_scene_corpus());
    let mut rng = Stream::new(seed, 0xc4ec);
    let mut findings = Vec::new();
    let start = Instant::now();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut tried = 0;
    while tried < n && start.elapsed() < time {
        let input = m.next_input();
        before(&input);
        let out = check(&input, 2, bound, &mut rng);
        if matches!(out, Outcome::Panicked(_) | Outcome::Slow(_)) {
            findings.push((input, out));
        }
        tried += 1;
    }
    std::panic::set_hook(hook);
    (tried, findings)
}
