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
    line: String,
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

impl UsdaWriter {
    /// A writer of `path` whose time codes run at `fps` per second; the spool files and the
    /// temporary file go beside `path`.
    pub fn create(path: &Path, fps: f64, tags: TagNames, opts: ExportOptions) -> std::io::Result<Self> {
        let tmp = crate::temp_path(path)?;
        Ok(UsdaWriter {
            path: path.to_path_buf(),
            tmp,
            fps,
            opts,
            tags,
            spools: Vec::new(),
            codes: Vec::new(),
            line: String::new(),
        })
    }

    /// Adds the frame at simulation time `time` (seconds).
    pub fn add_frame(&mut self, time: f64, p: &Particles) -> std::io::Result<()> {
        let cols = columns(p, time, &self.opts);
        let layout = layout(&cols);
        if self.spools.is_empty() {
            for (k, (decl, primvar, ..)) in layout.iter().enumerate() {
                let path = self.tmp.with_extension(format!("spool{k}"));
                crate::note_pending(&path);
                let file = Some(BufWriter::new(File::create(&path)?));
                self.spools.push(Spool { decl: decl.clone(), primvar: *primvar, path, file });
            }
            self.spools.push({
                let path = self.tmp.with_extension("spool-extent");
                crate::note_pending(&path);
                let file = Some(BufWriter::new(File::create(&path)?));
                Spool { decl: "float3[] extent".into(), primvar: false, path, file }
            });
        }
        let code = (time * self.fps).round();
        let n = p.len();
        for (spool, (_, _, k, comps)) in self.spools.iter_mut().zip(&layout) {
            self.line.clear();
            let _ = write!(self.line, "        {code}: ");
            let c = &cols[*k];
            if matches!(c.role, Role::Size) && comps.len() == 1 && spool.decl == "float[] widths" {
                // Widths are diameters.
                let d = Column { values: Values::F32(p.sizes().to_vec()), ..c.clone() };
                usd_array(&mut self.line, &d, 0..1, n);
            } else {
                usd_array(&mut self.line, c, comps.clone(), n);
            }
            self.line.push_str(",\n");
            spool.file.as_mut().expect("open until finish").write_all(self.line.as_bytes())?;
        }
        // The bounds of the points padded by their radii, as UsdGeomPoints computes them.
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
        self.line.clear();
        let _ = write!(self.line, "        {code}: [(");
        for (m, v) in lo.to_array().into_iter().chain(hi.to_array()).enumerate() {
            if m == 3 {
                self.line.push_str("), (");
            } else if m > 0 {
                self.line.push_str(", ");
            }
            num(&mut self.line, f64::from(v), Some(v));
        }
        self.line.push_str(")],\n");
        let extent = self.spools.last_mut().expect("made above");
        extent.file.as_mut().expect("open until finish").write_all(self.line.as_bytes())?;
        self.codes.push(code);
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
        let mut head = format!(
            "#usda 1.0\n(\n    defaultPrim = \"Particles\"\n    startTimeCode = {start}\n    endTimeCode = {end}\n    timeCodesPerSecond = {fps}\n    framesPerSecond = {fps}\n    upAxis = \"Y\"\n    metersPerUnit = 1\n",
            fps = self.fps
        );
        if !self.tags.0.is_empty() {
            head.push_str("    customLayerData = {\n        string[] motesTagNames = [");
            for (k, (t, name)) in self.tags.0.iter().enumerate() {
                if k > 0 {
                    head.push_str(", ");
                }
                let _ = write!(head, "\"{t} = {}\"", name.replace(['\\', '"'], "_"));
            }
            head.push_str("]\n    }\n");
        }
        head.push_str(")\n\ndef Points \"Particles\"\n{\n");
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
