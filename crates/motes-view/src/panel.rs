//! The editor panel, built from the scene document itself: every table of the file becomes a
//! section, every key a control chosen by its value's type (sliders and number fields for
//! numbers, with the unit and range `motes_scene::schema` documents; colour pickers for
//! colours; a gradient editor for colour stops; a curve editor for number stops; choices for
//! the keys that take a word). Nothing here is written out per field: a key the loader learns
//! shows up with its value. The panel only reads the document and returns [`Change`]s.

use crate::document::{Change, SceneDocument, Seg, path_text};
use eframe::egui::{self, Color32, Ui};
use motes_scene::schema::{self, KeyInfo};
use toml_edit::{Item, Table, Value};

/// Sections in the order the panel shows them, with their titles.
const SECTIONS: &[(&str, &str)] = &[
    ("simulation", "Simulation"),
    ("emitter", "Emitters"),
    ("force", "Forces"),
    ("collider", "Colliders"),
    ("kill", "Kill rules"),
    ("interaction", "Interactions"),
    ("fire", "Fires"),
    ("sub_emitter", "Sub-emitters"),
    ("prop", "Props"),
    ("render", "Render"),
    ("initial", "Initial state"),
];

struct Ctx<'a> {
    section: &'a str,
    changes: &'a mut Vec<Change>,
}

/// Draws the editor for `doc` and collects what the person changed.
pub fn editor(ui: &mut Ui, doc: &SceneDocument) -> Vec<Change> {
    let mut changes = Vec::new();
    let root = doc.root();
    for &(section, title) in SECTIONS {
        let mut ctx = Ctx { section, changes: &mut changes };
        match root.get(section) {
            Some(Item::ArrayOfTables(entries)) => {
                egui::CollapsingHeader::new(format!("{title} ({})", entries.len()))
                    .id_salt(section)
                    .default_open(matches!(section, "emitter" | "force"))
                    .show(ui, |ui| {
                        for (i, table) in entries.iter().enumerate() {
                            entry_ui(ui, &mut ctx, i, table);
                        }
                        add_menu(ui, &mut ctx);
                    });
            }
            Some(Item::Table(table)) => {
                egui::CollapsingHeader::new(title).id_salt(section).default_open(section == "simulation").show(
                    ui,
                    |ui| {
                        let path = vec![Seg::Key(section.to_string())];
                        table_ui(ui, &mut ctx, &path, section, table);
                        missing_keys_ui(ui, &mut ctx, section, &path, table);
                    },
                );
            }
            None if !schema::optional_keys(section).is_empty() && matches!(section, "simulation" | "render") => {
                // A table the file does not have: its keys can still be added.
                ui.horizontal(|ui| {
                    ui.label(egui::RichText::new(title).weak());
                    let path = vec![Seg::Key(section.to_string())];
                    missing_keys_ui(ui, &mut ctx, section, &path, &Table::new());
                });
            }
            _ if !schema::templates(section).is_empty() => {
                ui.horizontal(|ui| {
                    ui.label(egui::RichText::new(format!("{title} (0)")).weak());
                    add_menu(ui, &mut ctx);
                });
            }
            _ => {}
        }
    }
    changes
}

/// One `[[section]]` entry: its keys, the keys it could have, and a remove button.
fn entry_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, index: usize, table: &Table) {
    let section = ctx.section;
    let name = table.get("name").and_then(|v| v.as_str()).map(str::to_string);
    let kind = table.iter().map(|(k, _)| k).find(|k| !matches!(*k, "name" | "start" | "end" | "carrier"));
    let title = match (name, kind) {
        (Some(n), _) => format!("{section} {}: {n}", index + 1),
        (None, Some(k)) => format!("{section} {}: {k}", index + 1),
        (None, None) => format!("{section} {}", index + 1),
    };
    let path = vec![Seg::Key(section.to_string()), Seg::Index(index)];
    egui::CollapsingHeader::new(title).id_salt(path_text(&path)).default_open(section != "emitter" || index == 0).show(
        ui,
        |ui| {
            table_ui(ui, ctx, &path, section, table);
            ui.horizontal(|ui| {
                let section = ctx.section;
                missing_keys_ui(ui, ctx, section, &path, table);
                if ui.small_button("remove").on_hover_text(format!("remove this {section}")).clicked() {
                    ctx.changes.push(Change::Remove(path.clone()));
                }
            });
        },
    );
}

/// "+ add" for a section: its templates.
fn add_menu(ui: &mut Ui, ctx: &mut Ctx<'_>) {
    let templates = schema::templates(ctx.section);
    if templates.is_empty() {
        return;
    }
    ui.menu_button(format!("+ add {}", ctx.section), |ui| {
        for (name, body) in templates {
            if ui.button(*name).clicked() {
                ctx.changes.push(Change::Append(ctx.section.to_string(), (*body).to_string()));
                ui.close();
            }
        }
    });
}

/// "+ key" for the documented keys (of `kind`, see `schema::optional_keys`) a table lacks.
fn missing_keys_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, kind: &str, path: &[Seg], table: &Table) {
    missing_keys_menu(ui, ctx, kind, path, &|k| table.contains_key(k));
}

fn missing_keys_menu(ui: &mut Ui, ctx: &mut Ctx<'_>, kind: &str, path: &[Seg], has: &dyn Fn(&str) -> bool) {
    let missing: Vec<_> = schema::optional_keys(kind).iter().filter(|(k, _)| !has(k)).collect();
    if missing.is_empty() {
        return;
    }
    ui.menu_button("+ key", |ui| {
        for (key, default) in missing {
            if ui.button(*key).clicked()
                && let Ok(v) = default.parse::<Value>()
            {
                let mut p = path.to_vec();
                p.push(Seg::Key((*key).to_string()));
                ctx.changes.push(Change::Set(p, v));
                ui.close();
            }
        }
    });
}

fn table_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, path: &[Seg], parent: &str, table: &Table) {
    for (key, item) in table.iter() {
        let mut p = path.to_vec();
        p.push(Seg::Key(key.to_string()));
        match item {
            Item::Value(v) => value_ui(ui, ctx, &p, parent, key, v),
            Item::Table(t) => {
                egui::CollapsingHeader::new(key).id_salt(path_text(&p)).default_open(true).show(ui, |ui| {
                    table_ui(ui, ctx, &p, key, t);
                });
            }
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    let mut q = p.clone();
                    q.push(Seg::Index(i));
                    egui::CollapsingHeader::new(format!("{key} {}", i + 1)).id_salt(path_text(&q)).show(ui, |ui| {
                        table_ui(ui, ctx, &q, key, t);
                    });
                }
            }
            Item::None => {}
        }
    }
}

/// The description of `key` under `parent`; distribution parts take their parent's.
fn info(section: &str, parent: &str, key: &str) -> Option<KeyInfo> {
    if matches!(key, "mean" | "range" | "deviation") {
        schema::key_info(section, "", parent).or_else(|| schema::key_info(section, parent, key))
    } else {
        schema::key_info(section, parent, key)
    }
}

fn label(ui: &mut Ui, key: &str, info: Option<KeyInfo>) -> egui::Response {
    let r = ui.label(key);
    match info {
        Some(i) if i.unit.is_empty() => r.on_hover_text(i.doc),
        Some(i) => r.on_hover_text(format!("{} ({})", i.doc, i.unit)),
        None => r,
    }
}

fn value_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, path: &[Seg], parent: &str, key: &str, v: &Value) {
    let info = info(ctx.section, parent, key);
    match v {
        Value::Float(_) | Value::Integer(_) => {
            ui.horizontal(|ui| {
                let l = label(ui, key, info);
                if let Some(x) = number_widget(ui, v, info, l.id) {
                    ctx.changes.push(Change::Set(path.to_vec(), x));
                }
            });
        }
        Value::Boolean(b) => {
            let mut x = *b.value();
            if ui.checkbox(&mut x, key).changed() {
                ctx.changes.push(Change::Set(path.to_vec(), Value::from(x)));
            }
        }
        Value::String(s) => {
            let s = s.value();
            ui.horizontal(|ui| {
                let l = label(ui, key, info);
                if let Some(c) = parse_hex(s) {
                    let mut rgba = c;
                    if srgba_button(ui, &mut rgba).labelled_by(l.id).changed() {
                        ctx.changes.push(Change::Set(path.to_vec(), Value::from(hex(rgba))));
                    }
                } else if let Some(choices) = schema::choices(ctx.section, key) {
                    let mut chosen = s.to_string();
                    egui::ComboBox::from_id_salt(path_text(path)).selected_text(&chosen).show_ui(ui, |ui| {
                        for c in choices {
                            ui.selectable_value(&mut chosen, (*c).to_string(), *c);
                        }
                    });
                    if chosen != *s {
                        ctx.changes.push(Change::Set(path.to_vec(), Value::from(chosen)));
                    }
                } else {
                    let mut text = s.to_string();
                    if ui.add(egui::TextEdit::singleline(&mut text).desired_width(140.0)).labelled_by(l.id).changed() {
                        ctx.changes.push(Change::Set(path.to_vec(), Value::from(text)));
                    }
                }
            });
        }
        Value::Array(a) => array_ui(ui, ctx, path, parent, key, a, info),
        Value::InlineTable(t) => {
            egui::CollapsingHeader::new(key).id_salt(path_text(path)).default_open(true).show(ui, |ui| {
                for (k, x) in t.iter() {
                    let mut p = path.to_vec();
                    p.push(Seg::Key(k.to_string()));
                    value_ui(ui, ctx, &p, key, k, x);
                }
                let kind = format!("{}.{key}", ctx.section);
                missing_keys_menu(ui, ctx, &kind, path, &|k| t.contains_key(k));
            });
        }
        Value::Datetime(d) => {
            ui.label(format!("{key} = {d}"));
        }
    }
}

/// A slider over the documented range (values outside it are kept), or a number field when the
/// key has none; infinity gets a switch. Returns the new value when changed.
fn number_widget(ui: &mut Ui, v: &Value, info: Option<KeyInfo>, labelled_by: egui::Id) -> Option<Value> {
    // Whole numbers where the format wants them; elsewhere a number written `400` may become 400.5.
    let integer = info.map_or(matches!(v, Value::Integer(_)), |i| i.integer);
    let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap_or(0.0);
    if x.is_infinite() {
        ui.label("∞");
        return ui.small_button("make finite").clicked().then(|| Value::from(info.map_or(1.0, |i| i.max)));
    }
    let mut y = x;
    let changed = match info {
        Some(i) => {
            let mut s = egui::Slider::new(&mut y, i.min..=i.max)
                .logarithmic(i.log)
                .clamping(egui::SliderClamping::Never)
                .smart_aim(true);
            if !i.unit.is_empty() {
                s = s.suffix(format!(" {}", i.unit));
            }
            if integer {
                s = s.integer();
            }
            ui.add(s).labelled_by(labelled_by).changed()
        }
        None => {
            let speed = (x.abs() * 0.01).max(0.001);
            ui.add(egui::DragValue::new(&mut y).speed(speed)).labelled_by(labelled_by).changed()
        }
    };
    if !changed || y == x {
        return None;
    }
    Some(if integer { Value::from(y.round() as i64) } else { Value::from(round_significant(y, 5)) })
}

/// Rounds to `digits` significant digits, so saved files stay readable.
fn round_significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

fn is_colour(v: &Value) -> bool {
    match v {
        Value::String(s) => parse_hex(s.value()).is_some(),
        Value::Array(a) => a.len() == 4 && a.iter().all(|x| x.as_float().is_some() || x.as_integer().is_some()),
        _ => false,
    }
}

fn number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn array_ui(
    ui: &mut Ui,
    ctx: &mut Ctx<'_>,
    path: &[Seg],
    parent: &str,
    key: &str,
    a: &toml_edit::Array,
    info: Option<KeyInfo>,
) {
    let numbers: Option<Vec<f64>> = a.iter().map(number).collect();
    let colour_key = key.contains("color") || key == "background";
    // A linear colour [r, g, b, a].
    if let (Some(n), true) = (&numbers, colour_key)
        && n.len() == 4
        && key != "range"
    {
        ui.horizontal(|ui| {
            let l = label(ui, key, info);
            let mut c = [n[0] as f32, n[1] as f32, n[2] as f32, n[3] as f32];
            let mut rgba = egui::Rgba::from_rgba_unmultiplied(c[0], c[1], c[2], c[3]);
            if egui::color_picker::color_edit_button_rgba(ui, &mut rgba, egui::color_picker::Alpha::OnlyBlend)
                .labelled_by(l.id)
                .changed()
            {
                c = rgba.to_rgba_unmultiplied();
                ctx.changes
                    .push(Change::Set(path.to_vec(), numbers_value(c.iter().map(|&x| round_significant(x as f64, 4)))));
            }
        });
        return;
    }
    // Colour stops: the gradient editor.
    if colour_key && a.len() >= 2 && a.iter().all(is_colour) {
        gradient_ui(ui, ctx, path, key, a);
        return;
    }
    match numbers {
        // A vector: one field per component.
        Some(n) if n.len() <= 4 && !key.ends_with("_over_life") && key != "radius" => {
            ui.horizontal(|ui| {
                let l = label(ui, key, info);
                let speed = info.map_or(0.01, |i| ((i.max - i.min) / 400.0).max(1e-4));
                let mut m = n.clone();
                let mut changed = false;
                for x in &mut m {
                    changed |= ui.add(egui::DragValue::new(x).speed(speed).max_decimals(4)).labelled_by(l.id).changed();
                }
                if changed {
                    let all_int = a.iter().all(|x| x.as_integer().is_some()) && m.iter().all(|x| x.fract() == 0.0);
                    let v = if all_int {
                        let mut arr = toml_edit::Array::new();
                        m.iter().for_each(|x| arr.push(*x as i64));
                        Value::Array(arr)
                    } else {
                        numbers_value(m.iter().map(|&x| round_significant(x, 5)))
                    };
                    ctx.changes.push(Change::Set(path.to_vec(), v));
                }
            });
        }
        // Number stops over a life or a spine: the curve editor.
        Some(n) => curve_ui(ui, ctx, path, key, &n, info),
        // Anything else: element by element.
        None => {
            egui::CollapsingHeader::new(key).id_salt(path_text(path)).default_open(true).show(ui, |ui| {
                for (i, x) in a.iter().enumerate() {
                    let mut p = path.to_vec();
                    p.push(Seg::Index(i));
                    ui.horizontal(|ui| {
                        ui.vertical(|ui| value_ui(ui, ctx, &p, parent, key, x));
                        if ui.small_button("−").on_hover_text("remove this element").clicked() {
                            ctx.changes.push(Change::Remove(p.clone()));
                        }
                    });
                }
                if let Some(last) = a.iter().last()
                    && ui.small_button("+").on_hover_text("add an element like the last").clicked()
                {
                    let mut p = path.to_vec();
                    p.push(Seg::Index(a.len()));
                    let mut v = last.clone();
                    v.decor_mut().clear();
                    ctx.changes.push(Change::Set(p, v));
                }
            });
        }
    }
}

fn numbers_value(xs: impl Iterator<Item = f64>) -> Value {
    let mut arr = toml_edit::Array::new();
    xs.for_each(|x| arr.push(x));
    Value::Array(arr)
}

/// Evenly spread number stops: a drawn curve, a field per stop, add and remove.
fn curve_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, path: &[Seg], key: &str, n: &[f64], info: Option<KeyInfo>) {
    ui.horizontal(|ui| {
        label(ui, key, info);
        let (rect, _) = ui.allocate_exact_size(egui::vec2(90.0, 24.0), egui::Sense::hover());
        let (lo, hi) = info.map_or((0.0, 1.0), |i| (i.min, i.max));
        let top = n.iter().copied().fold(hi, f64::max);
        let pts: Vec<egui::Pos2> = n
            .iter()
            .enumerate()
            .map(|(i, &y)| {
                let t = if n.len() > 1 { i as f32 / (n.len() - 1) as f32 } else { 0.5 };
                let f = ((y - lo) / (top - lo).max(1e-9)) as f32;
                egui::pos2(rect.left() + t * rect.width(), rect.bottom() - f.clamp(0.0, 1.0) * rect.height())
            })
            .collect();
        ui.painter().rect_stroke(rect, 2.0, (1.0, Color32::DARK_GRAY), egui::StrokeKind::Inside);
        ui.painter().add(egui::Shape::line(pts, (1.5, Color32::LIGHT_BLUE)));
    });
    ui.horizontal_wrapped(|ui| {
        let mut m = n.to_vec();
        let mut changed = false;
        let speed = info.map_or(0.01, |i| ((i.max - i.min) / 400.0).max(1e-4));
        for x in &mut m {
            changed |= ui.add(egui::DragValue::new(x).speed(speed).max_decimals(3)).changed();
        }
        if ui.small_button("+").on_hover_text("add a stop").clicked() {
            m.push(*m.last().unwrap_or(&1.0));
            changed = true;
        }
        if m.len() > 1 && ui.small_button("−").on_hover_text("remove the last stop").clicked() {
            m.pop();
            changed = true;
        }
        if changed {
            ctx.changes.push(Change::Set(path.to_vec(), numbers_value(m.iter().map(|&x| round_significant(x, 4)))));
        }
    });
}

/// Evenly spread colour stops: the gradient drawn, a picker per stop, add and remove.
fn gradient_ui(ui: &mut Ui, ctx: &mut Ctx<'_>, path: &[Seg], key: &str, a: &toml_edit::Array) {
    let stops: Vec<[u8; 4]> = a.iter().map(colour_of).collect();
    ui.label(key);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width().min(220.0), 16.0), egui::Sense::hover());
    let columns = 64;
    for c in 0..columns {
        let t = c as f32 / (columns - 1) as f32;
        let x = t * (stops.len() - 1) as f32;
        let (i, f) = (x.floor() as usize, x.fract());
        let j = (i + 1).min(stops.len() - 1);
        let mix = |k: usize| (stops[i][k] as f32 * (1.0 - f) + stops[j][k] as f32 * f) as u8;
        let colour = Color32::from_rgba_unmultiplied(mix(0), mix(1), mix(2), mix(3).max(40));
        let w = rect.width() / columns as f32;
        let r = egui::Rect::from_min_size(
            egui::pos2(rect.left() + c as f32 * w, rect.top()),
            egui::vec2(w + 0.5, rect.height()),
        );
        ui.painter().rect_filled(r, 0.0, colour);
    }
    ui.horizontal_wrapped(|ui| {
        let mut m = stops.clone();
        let mut changed = false;
        for c in &mut m {
            changed |= srgba_button(ui, c).changed();
        }
        if ui.small_button("+").on_hover_text("add a stop").clicked() {
            m.push(*m.last().expect("two stops or more"));
            changed = true;
        }
        if m.len() > 2 && ui.small_button("−").on_hover_text("remove the last stop").clicked() {
            m.pop();
            changed = true;
        }
        if changed {
            let mut arr = toml_edit::Array::new();
            m.iter().for_each(|c| arr.push(hex(*c)));
            ctx.changes.push(Change::Set(path.to_vec(), Value::Array(arr)));
        }
    });
}

/// A stop as sRGB bytes: "#rrggbb[aa]" as written, [r, g, b, a] (linear) converted.
fn colour_of(v: &Value) -> [u8; 4] {
    match v {
        Value::String(s) => parse_hex(s.value()).unwrap_or([255; 4]),
        Value::Array(a) => {
            let n: Vec<f32> = a.iter().filter_map(number).map(|x| x as f32).collect();
            let srgb = |x: f32| (x.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8;
            [srgb(n[0]), srgb(n[1]), srgb(n[2]), (n[3].clamp(0.0, 1.0) * 255.0).round() as u8]
        }
        _ => [255; 4],
    }
}

/// A colour button over unmultiplied sRGB bytes.
fn srgba_button(ui: &mut Ui, c: &mut [u8; 4]) -> egui::Response {
    let mut colour = Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3]);
    let r = egui::color_picker::color_edit_button_srgba(ui, &mut colour, egui::color_picker::Alpha::OnlyBlend);
    if r.changed() {
        *c = colour.to_srgba_unmultiplied();
    }
    r
}

/// "#rrggbb" or "#rrggbbaa" → sRGB bytes.
#[must_use]
pub fn parse_hex(s: &str) -> Option<[u8; 4]> {
    motes::color::parse_hex(s)
}

/// sRGB bytes → "#rrggbb" (or "#rrggbbaa" when not opaque).
#[must_use]
pub fn hex(c: [u8; 4]) -> String {
    motes::color::to_hex(c)
}
