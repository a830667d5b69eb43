//! USD text (`.usda`): one `Points` prim whose attributes are time samples, one per frame, with
//! the layer metadata DCC tools read (`framesPerSecond`, `timeCodesPerSecond`, `upAxis`,
//! `metersPerUnit`) and an `extent` per sample.
//!
//! Positions, widths (sizes), velocities and ids are the schema's attributes; colour and
//! opacity are `displayColor` and `displayOpacity`; every other column is a `primvars:`
//! attribute with vertex interpolation. Floats are written as USD reads them fast: the shortest
//! text that reads back exactly, in exponent form when large or small (`3.4028235e38`, never a
//! 39-digit integer literal), and `inf`, `-inf` or `nan` for the values that are not finite.
//!
//! The file groups samples by attribute, so frames are streamed: each attribute's samples go to
//! a spool file beside the target as frames arrive, and [`UsdaWriter::finish`] joins them into
//! the file (written to a temporary name and renamed). Memory stays one frame's worth however
//! long the run.

use crate::columns::{Column, ExportOptions, Role, TagNames, Values, columns};
use motes::Particles;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// One attribute's spooled samples.
struct Spool {
    /// The declaration (`point3f[] points`).
    decl: String,
    /// Whether it is a primvar (vertex interpolation).
    primvar: bool,
    path: PathBuf,
    file: Option<BufWriter<File>>,
}

/// Streams frames into one `.usda` file.
pub struct UsdaWriter {
    path: PathBuf,
    tmp: PathBuf,
    fps: f64,
    opts: ExportOptions,
    tags: TagNames,
    spools: Vec<Spool>,
    codes: Vec<f64>,
}

impl std::fmt::Debug for UsdaWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UsdaWriter").field("path", &self.path).field("frames", &self.codes.len()).finish()
    }
}

/// `v` as USD text reads it back exactly and fast.
fn num(s: &mut String, v: f64, f32_value: Option<f32>) {
    let _ = if v.is_nan() {
        write!(s, "nan")
    } else if v.is_infinite() {
        write!(s, "{}", if v > 0.0 { "inf" } else { "-inf" })
    } else if v == 0.0 || (1e-5..1e7).contains(&v.abs()) {
        match f32_value {
            Some(x) => write!(s, "{x}"),
            None => write!(s, "{v}"),
        }
    } else {
        match f32_value {
            Some(x) => write!(s, "{x:e}"),
            None => write!(s, "{v:e}"),
        }
    };
}

fn value(s: &mut String, values: &Values, j: usize) {
    match values {
        Values::F32(v) => num(s, f64::from(v[j]), Some(v[j])),
        Values::F64(v) => num(s, v[j], None),
        Values::U32(v) => {
            let _ = write!(s, "{}", v[j]);
        }
        Values::U64(v) => {
            let _ = write!(s, "{}", v[j]);
        }
    }
}

/// Components `range` of every particle of `c` as a USD array: scalars `[a, b]`, tuples
/// `[(a, b, c), …]`.
fn usd_array(s: &mut String, c: &Column, comps: std::ops::Range<usize>, n: usize) {
    let w = c.width();
    s.push('[');
    for i in 0..n {
        if i > 0 {
            s.push_str(", ");
        }
        if comps.len() > 1 {
            s.push('(');
        }
        for (m, k) in comps.clone().enumerate() {
            if m > 0 {
                s.push_str(", ");
            }
            value(s, &c.values, i * w + k);
        }
        if comps.len() > 1 {
            s.push(')');
        }
    }
    s.push(']');
}

/// The USD type of a column's values (`float`, `double`, `uint`, `int64`) and tuple size.
fn scalar_type(v: &Values) -> &'static str {
    match v {
        Values::F32(_) => "float",
        Values::F64(_) => "double",
        Values::U32(_) => "uint",
        Values::U64(_) => "int64",
    }
}

/// What one frame writes: per attribute, its declaration, whether it is a primvar, and the
/// column and components it comes from.
fn layout(cols: &[Column]) -> Vec<(String, bool, usize, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    for (k, c) in cols.iter().enumerate() {
        let t = scalar_type(&c.values);
        match c.role {
            Role::Position => out.push(("point3f[] points".to_string(), false, k, 0..3)),
            Role::Velocity => out.push(("vector3f[] velocities".to_string(), false, k, 0..3)),
            Role::Id => out.push(("int64[] ids".to_string(), false, k, 0..1)),
            Role::Color => {
                out.push(("color3f[] primvars:displayColor".to_string(), true, k, 0..3));
                if c.width() == 4 {
                    out.push(("float[] primvars:displayOpacity".to_string(), true, k, 3..4));
                }
            }
            Role::Alpha => out.push(("float[] primvars:displayOpacity".to_string(), true, k, 0..1)),
            // Widths are diameters: the size itself, or twice Houdini's pscale (written as a
            // primvar too, as Houdini's importer maps it back).
            Role::Size => {
                out.push(("float[] widths".to_string(), false, k, 0..1));
                if c.name != "size" {
                    out.push((format!("{t}[] primvars:{}", c.name), true, k, 0..1));
                }
            }
            Role::Other => {
                let ty = if c.width() == 3 { format!("{t}3") } else { t.to_string() };
                out.push((format!("{ty}[] primvars:{}", c.name), true, k, 0..c.width()));
            }
        }
    }
    out
}

/// One attribute's sample of one frame: its declaration, whether it is a primvar, and the
/// `        CODE: [...],` line.
struct Sample {
    decl: String,
    primvar: bool,
    sample: String,
}

/// One frame as USD time samples at its time code.
struct FrameSamples {
    code: f64,
    attributes: Vec<Sample>,
}

/// The time samples of the frame at simulation time `time`, at time code `code` (the frame's
/// number: frames are 1/fps apart, and a frame's last whole step may end short of k/fps, so
/// rounding time × fps could give two frames one code): every attribute of [`layout`], then
/// the extent (the points' bounds padded by their radii, as UsdGeomPoints computes them).
fn samples(time: f64, code: f64, p: &Particles, opts: &ExportOptions) -> FrameSamples {
    let cols = columns(p, time, opts);
    let n = p.len();
    let mut attributes: Vec<Sample> = layout(&cols)
        .into_iter()
        .map(|(decl, primvar, k, comps)| {
            let mut line = format!("        {code}: ");
            let c = &cols[k];
            if decl == "float[] widths" && c.name != "size" {
                // Widths are diameters: the sizes, not Houdini's pscale (a radius).
                let d = Column {
                    name: "size",
                    components: &["size"],
                    role: Role::Size,
                    values: Values::F32(p.sizes().to_vec()),
                };
                usd_array(&mut line, &d, 0..1, n);
            } else {
                usd_array(&mut line, c, comps, n);
            }
            line.push_str(",\n");
            Sample { decl, primvar, sample: line }
        })
        .collect();
    let (mut lo, mut hi) = (motes::Vec3::splat(f32::INFINITY), motes::Vec3::splat(f32::NEG_INFINITY));
    for (x, s) in p.positions().iter().zip(p.sizes()) {
        let r = motes::Vec3::splat(0.5 * s.max(0.0));
        if x.is_finite() {
            lo = lo.min(*x - r);
            hi = hi.max(*x + r);
        }
    }
    if lo.x > hi.x {
        (lo, hi) = (motes::Vec3::ZERO, motes::Vec3::ZERO);
    }
    let mut line = format!("        {code}: [(");
    for (m, v) in lo.to_array().into_iter().chain(hi.to_array()).enumerate() {
        if m == 3 {
            line.push_str("), (");
        } else if m > 0 {
            line.push_str(", ");
        }
        num(&mut line, f64::from(v), Some(v));
    }
    line.push_str(")],\n");
    attributes.push(Sample { decl: "float3[] extent".into(), primvar: false, sample: line });
    FrameSamples { code, attributes }
}

/// The layer metadata every motes USD layer opens with (after `#usda 1.0`).
fn layer_metadata(start: f64, end: f64, fps: f64, tags: &TagNames) -> String {
    // The rate as the scene wrote it (an f32: 29.97, not 29.969999313354492).
    let fps = fps as f32;
    let mut head = format!(
        "(\n    defaultPrim = \"Particles\"\n    startTimeCode = {start}\n    endTimeCode = {end}\n    timeCodesPerSecond = {fps}\n    framesPerSecond = {fps}\n    upAxis = \"Y\"\n    metersPerUnit = 1\n"
    );
    if !tags.0.is_empty() {
        head.push_str("    customLayerData = {\n        string[] motesTagNames = [");
        for (k, (t, name)) in tags.0.iter().enumerate() {
            if k > 0 {
                head.push_str(", ");
            }
            let _ = write!(head, "\"{t} = {}\"", name.replace(['\\', '"'], "_"));
        }
        head.push_str("]\n    }\n");
    }
    head.push_str(")\n");
    head
}

/// The attributes' declarations (no values), primvars with vertex interpolation.
fn declarations(attrs: &[(String, bool)]) -> String {
    let mut s = String::new();
    for (decl, primvar) in attrs {
        if *primvar {
            let _ = writeln!(s, "    {decl} (\n        interpolation = \"vertex\"\n    )");
        } else {
            let _ = writeln!(s, "    {decl}");
        }
    }
    s
}

impl UsdaWriter {
    /// A writer of `path` whose time codes run at `fps` per second; the spool files and the
    /// temporary file go beside `path`.
    pub fn create(path: &Path, fps: f64, tags: TagNames, opts: ExportOptions) -> std::io::Result<Self> {
        let tmp = crate::temp_path(path)?;
        Ok(UsdaWriter { path: path.to_path_buf(), tmp, fps, opts, tags, spools: Vec::new(), codes: Vec::new() })
    }

    /// Adds the frame at simulation time `time` (seconds).
    pub fn add_frame(&mut self, time: f64, p: &Particles) -> std::io::Result<()> {
        let frame = samples(time, self.codes.len() as f64, p, &self.opts);
        if self.spools.is_empty() {
            for (k, a) in frame.attributes.iter().enumerate() {
                // Beside the temporary file, with its process id: `.NAME.tmp-PID.spoolK`.
                let path = PathBuf::from(format!("{}.spool{k}", self.tmp.display()));
                crate::note_pending(&path);
                let file = Some(BufWriter::new(File::create(&path)?));
                self.spools.push(Spool { decl: a.decl.clone(), primvar: a.primvar, path, file });
            }
        }
        for (spool, a) in self.spools.iter_mut().zip(&frame.attributes) {
            spool.file.as_mut().expect("open until finish").write_all(a.sample.as_bytes())?;
        }
        self.codes.push(frame.code);
        Ok(())
    }

    /// Frames added so far.
    #[must_use]
    pub fn frames(&self) -> usize {
        self.codes.len()
    }

    /// Joins the spools into the file and renames it into place.
    pub fn finish(mut self) -> std::io::Result<()> {
        let start = self.codes.first().copied().unwrap_or(0.0);
        let end = self.codes.last().copied().unwrap_or(0.0);
        crate::note_pending(&self.tmp);
        let mut out = BufWriter::new(File::create(&self.tmp)?);
        let mut head = format!("#usda 1.0\n{}", layer_metadata(start, end, self.fps, &self.tags));
        head.push_str("\ndef Points \"Particles\"\n{\n");
        out.write_all(head.as_bytes())?;
        for spool in &mut self.spools {
            let mut f = spool.file.take().expect("open until finish");
            f.flush()?;
            drop(f);
            if spool.primvar {
                writeln!(out, "    {} (\n        interpolation = \"vertex\"\n    )", spool.decl)?;
            }
            writeln!(out, "    {}.timeSamples = {{", spool.decl)?;
            std::io::copy(&mut File::open(&spool.path)?, &mut out)?;
            writeln!(out, "    }}")?;
        }
        out.write_all(b"}\n")?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Drop for UsdaWriter {
    fn drop(&mut self) {
        // The spools always go; the temporary file too unless it was renamed (then this finds
        // nothing).
        for s in &mut self.spools {
            s.file = None;
            let _ = std::fs::remove_file(&s.path);
            crate::forget_pending(&s.path);
        }
        let _ = std::fs::remove_file(&self.tmp);
        crate::forget_pending(&self.tmp);
    }
}

/// Streams frames as USD value clips: one small layer per frame (`STEM.clips/STEM.NNNNN.usda`,
/// each written whole and renamed into place), a manifest naming the clip-valued attributes
/// (`STEM.manifest.usda`), and the root layer `STEM.usda` whose `clips` metadata lists the
/// frames. USD opens only the root and manifest, then reads a frame's layer when that time is
/// asked for, so a long cache opens at once; the root is rewritten after every frame, so an
/// interrupted export opens with the frames written so far, and an export can be resumed.
#[derive(Debug)]
pub struct UsdClipWriter {
    dir: PathBuf,
    stem: String,
    fps: f64,
    opts: ExportOptions,
    tags: TagNames,
    /// The attributes (declaration, primvar), from the first frame.
    attrs: Vec<(String, bool)>,
    /// The time code of every frame so far.
    codes: Vec<f64>,
}

impl UsdClipWriter {
    /// A writer of `STEM.usda` and its clips in `dir`, time codes at `fps` per second.
    pub fn create(dir: &Path, stem: &str, fps: f64, tags: TagNames, opts: ExportOptions) -> std::io::Result<Self> {
        std::fs::create_dir_all(dir.join(format!("{stem}.clips")))?;
        Ok(UsdClipWriter {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            fps,
            opts,
            tags,
            attrs: Vec::new(),
            codes: Vec::new(),
        })
    }

    /// Continues an export whose first `frames` frames were written: the layout comes from `p`
    /// (any frame of the same scene).
    pub fn resume(&mut self, frames: usize, p: &Particles) {
        let frame = samples(0.0, 0.0, p, &self.opts);
        self.attrs = frame.attributes.into_iter().map(|a| (a.decl, a.primvar)).collect();
        self.codes = (0..frames).map(|k| k as f64).collect();
    }

    fn clip_name(&self, k: usize) -> String {
        format!("{}.clips/{}.{k:05}.usda", self.stem, self.stem)
    }

    /// Writes the layer of the frame at simulation time `time` (seconds), then the root.
    pub fn add_frame(&mut self, time: f64, p: &Particles) -> std::io::Result<()> {
        let frame = samples(time, self.codes.len() as f64, p, &self.opts);
        let mut layer =
            String::from("#usda 1.0\n(\n    defaultPrim = \"Particles\"\n)\n\ndef Points \"Particles\"\n{\n");
        for a in &frame.attributes {
            let _ = write!(layer, "    {}.timeSamples = {{\n{}    }}\n", a.decl, a.sample);
        }
        layer.push_str("}\n");
        crate::write_atomic(&self.dir.join(self.clip_name(self.codes.len())), layer.as_bytes())?;
        if self.attrs.is_empty() {
            self.attrs = frame.attributes.iter().map(|a| (a.decl.clone(), a.primvar)).collect();
            let manifest = format!("#usda 1.0\n\nover \"Particles\"\n{{\n{}}}\n", declarations(&self.attrs));
            crate::write_atomic(&self.dir.join(format!("{}.manifest.usda", self.stem)), manifest.as_bytes())?;
        }
        self.codes.push(frame.code);
        self.write_root()
    }

    /// Frames written so far.
    #[must_use]
    pub fn frames(&self) -> usize {
        self.codes.len()
    }

    /// The root layer over the frames so far: template clip metadata (frame k is the layer
    /// numbered k, active from time code k), so the root stays a few hundred bytes however long
    /// the run.
    fn write_root(&self) -> std::io::Result<()> {
        let end = self.codes.len().saturating_sub(1);
        let mut s = format!("#usda 1.0\n{}", layer_metadata(0.0, end as f64, self.fps, &self.tags));
        let _ = write!(
            s,
            "\ndef Points \"Particles\" (\n    clips = {{\n        dictionary default = {{\n            asset manifestAssetPath = @./{stem}.manifest.usda@\n            string primPath = \"/Particles\"\n            string templateAssetPath = \"./{stem}.clips/{stem}.#####.usda\"\n            double templateEndTime = {end}\n            double templateStartTime = 0\n            double templateStride = 1\n        }}\n    }}\n)\n{{\n{}}}\n",
            declarations(&self.attrs),
            stem = self.stem,
        );
        crate::write_atomic(&self.dir.join(format!("{}.usda", self.stem)), s.as_bytes())
    }
}
