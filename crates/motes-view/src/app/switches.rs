//! particles.c's menu as switches on the scene document: gravity, restitution and repulsion
//! off and back on (what they hid is remembered), more or fewer particles.

use super::ViewerApp;
use crate::document::{Change, Seg};

/// Switches of particles.c's menu that hide part of the scene and bring it back.
#[derive(Default)]
pub(super) struct Stash {
    gravity: Vec<(usize, toml_edit::Value)>,
    resilience: Vec<(Vec<Seg>, Option<toml_edit::Value>)>,
    repulsion: Option<String>,
}

impl ViewerApp {
    fn entries(&self, section: &str) -> usize {
        match self.doc.root().get(section) {
            Some(toml_edit::Item::ArrayOfTables(a)) => a.len(),
            _ => 0,
        }
    }

    /// particles.c's gravity switch: zero every gravity force (kept to bring back), or bring
    /// them back, or add Earth's when the scene has none.
    pub fn toggle_gravity(&mut self) {
        let mut changes = Vec::new();
        if self.stash.gravity.is_empty() {
            for i in 0..self.entries("force") {
                let path = vec![Seg::Key("force".into()), Seg::Index(i), Seg::Key("gravity".into())];
                if let Some(v) = self.doc.get(&path).cloned() {
                    self.stash.gravity.push((i, v));
                    changes.push(Change::Set(path, "[0, 0, 0]".parse().expect("a vector")));
                }
            }
            if changes.is_empty() {
                changes.push(Change::Append("force".into(), "gravity = [0, -9.81, 0]\n".into()));
                self.message = "gravity added".into();
            } else {
                self.message = "gravity off (G)".into();
            }
        } else {
            for (i, v) in std::mem::take(&mut self.stash.gravity) {
                changes.push(Change::Set(vec![Seg::Key("force".into()), Seg::Index(i), Seg::Key("gravity".into())], v));
            }
            self.message = "gravity on (G)".into();
        }
        self.apply_changes(changes, false);
    }

    /// particles.c's restitution switch: every collider's resilience to 0 and back.
    pub fn toggle_restitution(&mut self) {
        let mut changes = Vec::new();
        if self.stash.resilience.is_empty() {
            for i in 0..self.entries("collider") {
                for kind in motes_scene::schema::collider_kinds() {
                    let base = vec![Seg::Key("collider".into()), Seg::Index(i), Seg::Key(kind.into())];
                    if self.doc.get(&base).is_none() {
                        continue;
                    }
                    let mut path = base;
                    path.push(Seg::Key("resilience".into()));
                    self.stash.resilience.push((path.clone(), self.doc.get(&path).cloned()));
                    changes.push(Change::Set(path, toml_edit::Value::from(0.0)));
                }
            }
            self.message = "restitution off (E)".into();
        } else {
            for (path, old) in std::mem::take(&mut self.stash.resilience) {
                changes.push(match old {
                    Some(v) => Change::Set(path, v),
                    None => Change::Remove(path),
                });
            }
            self.message = "restitution on (E)".into();
        }
        self.apply_changes(changes, false);
    }

    /// particles.c's repulsion switch: remove the pairwise interactions (kept to bring back),
    /// or add them back, or add particles.c's repulsion.
    pub fn toggle_repulsion(&mut self) {
        let mut changes = Vec::new();
        let pairs: Vec<usize> = (0..self.entries("interaction"))
            .filter(|&i| {
                self.doc.get(&[Seg::Key("interaction".into()), Seg::Index(i), Seg::Key("pair".into())]).is_some()
            })
            .collect();
        if let Some(&i) = pairs.last() {
            let pair = self.doc.get(&[Seg::Key("interaction".into()), Seg::Index(i), Seg::Key("pair".into())]);
            self.stash.repulsion = pair.map(|v| format!("pair = {v}\n"));
            changes.push(Change::Remove(vec![Seg::Key("interaction".into()), Seg::Index(i)]));
            self.message = "repulsion off (P)".into();
        } else {
            let body = self
                .stash
                .repulsion
                .take()
                .unwrap_or_else(|| motes_scene::schema::templates("interaction")[0].1.to_string());
            changes.push(Change::Append("interaction".into(), body));
            self.message = "repulsion on (P)".into();
        }
        self.apply_changes(changes, false);
    }

    /// particles.c's more/fewer particles: every emitter's rate and bursts scaled (and the
    /// capacity with them), then a restart so bursts at time 0 take effect.
    pub fn scale_particles(&mut self, factor: f64) {
        let mut changes = Vec::new();
        for i in 0..self.entries("emitter") {
            let base = vec![Seg::Key("emitter".into()), Seg::Index(i)];
            let mut rate = base.clone();
            rate.push(Seg::Key("rate".into()));
            if let Some(r) = self.doc.get(&rate).and_then(|v| v.as_float().or(v.as_integer().map(|x| x as f64))) {
                changes.push(Change::Set(rate, toml_edit::Value::from(r * factor)));
            }
            let mut bursts = base.clone();
            bursts.push(Seg::Key("bursts".into()));
            let n = self.doc.get(&bursts).and_then(|v| v.as_array()).map_or(0, toml_edit::Array::len);
            for b in 0..n {
                let mut count = bursts.clone();
                count.extend([Seg::Index(b), Seg::Key("count".into())]);
                if let Some(c) = self.doc.get(&count).and_then(toml_edit::Value::as_integer) {
                    changes
                        .push(Change::Set(count, toml_edit::Value::from(((c as f64 * factor).round() as i64).max(1))));
                }
            }
        }
        let cap = vec![Seg::Key("simulation".into()), Seg::Key("capacity".into())];
        if factor > 1.0
            && let Some(c) = self.doc.get(&cap).and_then(toml_edit::Value::as_integer)
        {
            changes.push(Change::Set(cap, toml_edit::Value::from(((c as f64 * factor) as i64).min(20_000_000))));
        }
        if let Err(e) = self.doc.apply_all(changes) {
            self.message = format!("edit refused: {e}");
        }
        self.rebuild(true);
        self.message = format!("particles ×{factor} (restarted)");
    }
}
