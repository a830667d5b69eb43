//! The scene being edited: its TOML document (comments and layout kept), addressed by paths,
//! with undo and redo, atomic saves, and a watch on the file it came from.

use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime};
use toml_edit::{DocumentMut, Item, Table, Value};

/// One step of a path into the document: a key of a table or an index into an array.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Seg {
    /// A key of a table or inline table.
    Key(String),
    /// An index into an array or an array of tables.
    Index(usize),
}

/// A path from the document's root to one value, e.g. `emitter[0].speed.mean`.
pub type KeyPath = Vec<Seg>;

/// The path written as a person reads it: `emitter[0].speed.mean`.
#[must_use]
pub fn path_text(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A change the panel asks for.
#[derive(Clone, Debug)]
pub enum Change {
    /// Set the value at a path (the key is created when its table exists but it does not).
    Set(KeyPath, Value),
    /// Remove the key or array element at a path.
    Remove(KeyPath),
    /// Append a table parsed from TOML text to the array of tables `section`.
    Append(String, String),
}

impl Change {
    /// What it touches, for coalescing undo steps (a slider drag is one step).
    fn target(&self) -> String {
        match self {
            Change::Set(p, _) | Change::Remove(p) => path_text(p),
            Change::Append(s, _) => s.clone(),
        }
    }
}

/// The scene document with its history.
pub struct SceneDocument {
    /// Name used in messages (the file's path, or `builtin:NAME`).
    pub name: String,
    /// The file it came from and is saved to, if any.
    pub path: Option<PathBuf>,
    doc: DocumentMut,
    undo: Vec<String>,
    redo: Vec<String>,
    last: Option<(String, Instant)>,
    disk_mtime: Option<SystemTime>,
    /// Edited since loaded or saved.
    pub dirty: bool,
}

impl SceneDocument {
    /// A document from scene text.
    pub fn parse(name: &str, text: &str, path: Option<PathBuf>) -> Result<Self, String> {
        let doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| format!("{name}: {e}"))?;
        let disk_mtime = path.as_deref().and_then(mtime);
        Ok(SceneDocument {
            name: name.to_string(),
            path,
            doc,
            undo: Vec::new(),
            redo: Vec::new(),
            last: None,
            disk_mtime,
            dirty: false,
        })
    }

    /// The document as TOML text.
    #[must_use]
    pub fn text(&self) -> String {
        self.doc.to_string()
    }

    /// The document's root table.
    #[must_use]
    pub fn root(&self) -> &Table {
        self.doc.as_table()
    }

    /// The value at `path`, if there is one.
    #[must_use]
    pub fn get(&self, path: &[Seg]) -> Option<&Value> {
        get_in_table(self.doc.as_table(), path)
    }

    /// Applies one change (see [`SceneDocument::apply_all`]).
    pub fn apply(&mut self, change: Change) -> Result<(), String> {
        self.apply_all(vec![change])
    }

    /// Applies changes together as one undo step, all or none. A lone `Set` of the same value
    /// as the step before, within a second, joins that step (a slider drag undoes at once).
    pub fn apply_all(&mut self, changes: Vec<Change>) -> Result<(), String> {
        if changes.is_empty() {
            return Ok(());
        }
        let before = self.text();
        let target = match changes.as_slice() {
            [c @ Change::Set(..)] => Some(c.target()),
            _ => None,
        };
        let coalesce = target.is_some()
            && self.last.as_ref().is_some_and(|(t, at)| Some(t) == target.as_ref() && at.elapsed().as_secs_f32() < 1.0);
        let mut doc = self.doc.clone();
        for c in &changes {
            apply_to(&mut doc, c)?;
        }
        self.doc = doc;
        if !coalesce {
            self.undo.push(before);
        }
        self.redo.clear();
        self.last = target.map(|t| (t, Instant::now()));
        self.dirty = true;
        Ok(())
    }

    /// Undoes the last change; false when there is none.
    pub fn undo(&mut self) -> bool {
        self.step_history(false)
    }

    /// Redoes the last undone change; false when there is none.
    pub fn redo(&mut self) -> bool {
        self.step_history(true)
    }

    /// Moves one text from the undo stack to the redo stack (or back, `forward`), swapping it in.
    fn step_history(&mut self, forward: bool) -> bool {
        let current = self.text();
        let (from, to) = if forward { (&mut self.redo, &mut self.undo) } else { (&mut self.undo, &mut self.redo) };
        let Some(text) = from.pop() else { return false };
        to.push(current);
        self.doc = text.parse().expect("history holds documents");
        self.last = None;
        self.dirty = true;
        true
    }

    /// Undo steps available.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Redo steps available.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Replaces the whole text (a reload from disk), as one undoable step.
    pub fn replace_text(&mut self, text: &str) -> Result<(), String> {
        let doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| format!("{}: {e}", self.name))?;
        self.undo.push(self.text());
        self.redo.clear();
        self.doc = doc;
        self.last = None;
        Ok(())
    }

    /// Writes the document to `path` atomically (a temporary file renamed over it) and makes it
    /// the document's file.
    pub fn save_as(&mut self, path: &Path) -> std::io::Result<()> {
        motes_io::write_atomic(path, self.text().as_bytes())?;
        self.path = Some(path.to_path_buf());
        self.name = path.display().to_string();
        self.disk_mtime = mtime(path);
        self.dirty = false;
        Ok(())
    }

    /// The file's text when it changed on disk since it was loaded, saved or last checked.
    pub fn changed_on_disk(&mut self) -> Option<String> {
        let path = self.path.as_deref()?;
        let now = mtime(path)?;
        if self.disk_mtime == Some(now) {
            return None;
        }
        self.disk_mtime = Some(now);
        std::fs::read_to_string(path).ok()
    }
}

fn mtime(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

fn get_in_table<'a>(t: &'a Table, path: &[Seg]) -> Option<&'a Value> {
    let (first, rest) = path.split_first()?;
    let Seg::Key(k) = first else { return None };
    match t.get(k)? {
        Item::Value(v) => get_in_value(v, rest),
        Item::Table(t) => get_in_table(t, rest),
        Item::ArrayOfTables(a) => {
            let (Seg::Index(i), rest) = rest.split_first()? else { return None };
            get_in_table(a.get(*i)?, rest)
        }
        Item::None => None,
    }
}

fn get_in_value<'a>(v: &'a Value, path: &[Seg]) -> Option<&'a Value> {
    let Some((first, rest)) = path.split_first() else { return Some(v) };
    match (v, first) {
        (Value::InlineTable(t), Seg::Key(k)) => get_in_value(t.get(k)?, rest),
        (Value::Array(a), Seg::Index(i)) => get_in_value(a.get(*i)?, rest),
        _ => None,
    }
}

/// The place a path leads to, mutably.
enum Slot<'a> {
    Table(&'a mut Table),
    Inline(&'a mut toml_edit::InlineTable),
    Array(&'a mut toml_edit::Array),
    Aot(&'a mut toml_edit::ArrayOfTables),
}

fn descend<'a>(slot: Slot<'a>, seg: &Seg) -> Option<Slot<'a>> {
    match (slot, seg) {
        (Slot::Table(t), Seg::Key(k)) => match t.get_mut(k)? {
            Item::Table(t) => Some(Slot::Table(t)),
            Item::ArrayOfTables(a) => Some(Slot::Aot(a)),
            Item::Value(v) => value_slot(v),
            Item::None => None,
        },
        (Slot::Inline(t), Seg::Key(k)) => value_slot(t.get_mut(k)?),
        (Slot::Array(a), Seg::Index(i)) => value_slot(a.get_mut(*i)?),
        (Slot::Aot(a), Seg::Index(i)) => Some(Slot::Table(a.get_mut(*i)?)),
        _ => None,
    }
}

fn value_slot(v: &mut Value) -> Option<Slot<'_>> {
    match v {
        Value::InlineTable(t) => Some(Slot::Inline(t)),
        Value::Array(a) => Some(Slot::Array(a)),
        _ => None,
    }
}

fn apply_to(doc: &mut DocumentMut, change: &Change) -> Result<(), String> {
    match change {
        Change::Set(path, value) => {
            let (last, parents) = path.split_last().ok_or("empty path")?;
            // A key of a table the file does not have yet (`[simulation]`, `[render]`): make it.
            if let [Seg::Key(section)] = parents
                && !doc.as_table().contains_key(section)
            {
                doc.as_table_mut().insert(section, Item::Table(Table::new()));
            }
            let mut slot = Slot::Table(doc.as_table_mut());
            for seg in parents {
                slot = descend(slot, seg).ok_or_else(|| format!("no {}", path_text(path)))?;
            }
            set_in(slot, last, value.clone()).ok_or_else(|| format!("cannot set {}", path_text(path)))
        }
        Change::Remove(path) => {
            let (last, parents) = path.split_last().ok_or("empty path")?;
            let mut slot = Slot::Table(doc.as_table_mut());
            for seg in parents {
                slot = descend(slot, seg).ok_or_else(|| format!("no {}", path_text(path)))?;
            }
            let ok = match (slot, last) {
                (Slot::Table(t), Seg::Key(k)) => t.remove(k).is_some(),
                (Slot::Inline(t), Seg::Key(k)) => t.remove(k).is_some(),
                (Slot::Array(a), Seg::Index(i)) if *i < a.len() => {
                    a.remove(*i);
                    true
                }
                (Slot::Aot(a), Seg::Index(i)) if *i < a.len() => {
                    a.remove(*i);
                    true
                }
                _ => false,
            };
            ok.then_some(()).ok_or_else(|| format!("no {}", path_text(path)))
        }
        Change::Append(section, body) => {
            let parsed: DocumentMut = body.parse().map_err(|e: toml_edit::TomlError| e.to_string())?;
            let table = parsed.as_table().clone();
            let root = doc.as_table_mut();
            match root.get_mut(section) {
                Some(Item::ArrayOfTables(a)) => a.push(table),
                Some(_) => return Err(format!("`{section}` is not an array of tables")),
                None => {
                    let mut a = toml_edit::ArrayOfTables::new();
                    a.push(table);
                    root.insert(section, Item::ArrayOfTables(a));
                }
            }
            Ok(())
        }
    }
}

fn set_in(slot: Slot<'_>, last: &Seg, mut value: Value) -> Option<()> {
    let keep = |old: &Value, new: &mut Value| {
        let d = old.decor().clone();
        *new.decor_mut() = d;
    };
    match (slot, last) {
        (Slot::Table(t), Seg::Key(k)) => {
            match t.get_mut(k) {
                Some(Item::Value(old)) => {
                    keep(old, &mut value);
                    *old = value;
                }
                _ => {
                    t.insert(k, Item::Value(value));
                }
            }
            Some(())
        }
        (Slot::Inline(t), Seg::Key(k)) => {
            match t.get_mut(k) {
                Some(old) => {
                    keep(old, &mut value);
                    *old = value;
                }
                None => {
                    t.insert(k, value);
                }
            }
            Some(())
        }
        (Slot::Array(a), Seg::Index(i)) => {
            if *i == a.len() {
                a.push_formatted(value);
                a.fmt();
            } else {
                let old = a.get_mut(*i)?;
                keep(old, &mut value);
                *old = value;
            }
            Some(())
        }
        _ => None,
    }
}
