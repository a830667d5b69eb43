//! USD text: one `Points` prim whose attributes are time samples, one per frame.
//!
//! Positions, widths (sizes) and velocities are the standard attributes; every other column is
//! a `primvars:` attribute with vertex interpolation. Frames are collected with [`UsdaWriter`]
//! and the file is written once at the end.

use motes::Particles;
use std::fmt::Write;

/// Collects frames, then renders one `.usda` file.
#[derive(Default, Debug)]
pub struct UsdaWriter {
    frames: Vec<(f64, String)>,
    fps: f64,
}

fn list<T>(items: impl Iterator<Item = T>, f: impl Fn(&mut String, T)) -> String {
    let mut s = String::from("[");
    for (k, it) in items.enumerate() {
        if k > 0 {
            s.push_str(", ");
        }
        f(&mut s, it);
    }
    s.push(']');
    s
}

impl UsdaWriter {
    /// A writer whose time codes run at `fps` per second.
    #[must_use]
    pub fn new(fps: f64) -> Self {
        UsdaWriter { frames: Vec::new(), fps }
    }

    /// Adds the frame at simulation time `time` (seconds).
    pub fn add_frame(&mut self, time: f64, p: &Particles) {
        let v3 = |s: &mut String, v: &motes::Vec3| {
            let _ = write!(s, "({}, {}, {})", v.x, v.y, v.z);
        };
        let f = |s: &mut String, v: &f32| {
            let _ = write!(s, "{v}");
        };
        let mut body = String::new();
        let code = (time * self.fps).round();
        let _ = writeln!(body, "points:{code}:{}", list(p.positions().iter(), v3));
        let _ = writeln!(body, "velocities:{code}:{}", list(p.velocities().iter(), v3));
        let _ = writeln!(body, "widths:{code}:{}", list(p.sizes().iter(), f));
        let _ = writeln!(body, "mass:{code}:{}", list(p.masses().iter(), f));
        let _ = writeln!(body, "birth:{code}:{}", list(p.births().iter(), f));
        let _ = writeln!(
            body,
            "lifetime:{code}:{}",
            list(p.lifetimes().iter(), |s, v: &f32| {
                // USD text has no infinity literal for floats in arrays; use a large number.
                let _ = write!(s, "{}", if v.is_finite() { *v } else { f32::MAX });
            })
        );
        let _ = writeln!(
            body,
            "color:{code}:{}",
            list(p.colors().iter(), |s, c: &motes::Vec4| {
                let _ = write!(s, "({}, {}, {})", c.x, c.y, c.z);
            })
        );
        let _ = writeln!(
            body,
            "alpha:{code}:{}",
            list(p.colors().iter(), |s, c: &motes::Vec4| {
                let _ = write!(s, "{}", c.w);
            })
        );
        let _ = writeln!(
            body,
            "ids:{code}:{}",
            list(p.ids().iter(), |s, v: &u64| {
                let _ = write!(s, "{v}");
            })
        );
        let _ = writeln!(
            body,
            "tag:{code}:{}",
            list(p.tags().iter(), |s, v: &u32| {
                let _ = write!(s, "{v}");
            })
        );
        self.frames.push((code, body));
    }

    /// The file's text.
    #[must_use]
    pub fn finish(&self) -> String {
        let start = self.frames.first().map_or(0.0, |f| f.0);
        let end = self.frames.last().map_or(0.0, |f| f.0);
        let mut s = format!(
            "#usda 1.0\n(\n    defaultPrim = \"Particles\"\n    startTimeCode = {start}\n    endTimeCode = {end}\n    timeCodesPerSecond = {}\n    upAxis = \"Y\"\n    metersPerUnit = 1\n)\n\ndef Points \"Particles\"\n{{\n",
            self.fps
        );
        let attrs = [
            ("point3f[] points", "points"),
            ("vector3f[] velocities", "velocities"),
            ("float[] widths", "widths"),
            ("float[] primvars:mass", "mass"),
            ("float[] primvars:birth", "birth"),
            ("float[] primvars:lifetime", "lifetime"),
            ("color3f[] primvars:displayColor", "color"),
            ("float[] primvars:displayOpacity", "alpha"),
            ("int64[] ids", "ids"),
            ("uint[] primvars:tag", "tag"),
        ];
        for (decl, key) in attrs {
            if decl.contains("primvars") {
                let _ = writeln!(s, "    {decl} (\n        interpolation = \"vertex\"\n    )");
            }
            let _ = writeln!(s, "    {decl}.timeSamples = {{");
            for (code, body) in &self.frames {
                let prefix = format!("{key}:{code}:");
                if let Some(line) = body.lines().find(|l| l.starts_with(&prefix)) {
                    let _ = writeln!(s, "        {code}: {},", &line[prefix.len()..]);
                }
            }
            let _ = writeln!(s, "    }}");
        }
        s.push_str("}\n");
        s
    }
}
