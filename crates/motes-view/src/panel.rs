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
                egui::CollapsingHeader::new(pretty(key)).id_salt(path_text(&p)).default_open(true).show(ui, |ui| {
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

/// A key as a person reads it: words for the underscores, the unit suffix dropped (the slider
/// shows the unit), `colour` spelt as the docs spell it: `color_over_life` → "colour over life",
/// `spread_deg` → "spread".
#[must_use]
pub fn pretty(key: &str) -> String {
    let base = key.strip_suffix("_deg").or_else(|| key.strip_suffix("_mb")).unwrap_or(key);
    let words: Vec<&str> = base.split('_').filter(|w| !w.is_empty()).collect();
    let text = words.iter().map(|w| if *w == "color" { "colour" } else { w }).collect::<Vec<_>>().join(" ");
    match text.as_str() {
        "fov" => "field of view".into(),
        "dt" => "time step".into(),
        _ => text,
    }
}

/// What a key's tooltip says: its documentation, unit and the name to write in the file.
fn tooltip(key: &str, info: Option<KeyInfo>) -> String {
    match info {
        Some(i) if i.unit.is_empty() => format!("{}\nin the file: {key}", i.doc),
        Some(i) => format!("{} ({})\nin the file: {key}", i.doc, i.unit),
        None => format!("in the file: {key}"),
    }
}

fn label(ui: &mut Ui, key: &str, info: Option<KeyInfo>) -> egui::Response {
    ui.label(pretty(key)).on_hover_text(tooltip(key, info))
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
            if ui.checkbox(&mut x, pretty(key)).on_hover_text(tooltip(key, info)).changed() {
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
                } else if key == "texture" {
                    // The texture chooser: the built-in sheets, or a PNG file typed in.
                    let mut chosen = s.to_string();
                    egui::ComboBox::from_id_salt(path_text(path)).selected_text(&chosen).show_ui(ui, |ui| {
                        for t in motes_scene::BUILTIN_TEXTURES {
                            let name = format!("builtin:{t}");
                            ui.selectable_value(&mut chosen, name.clone(), name);
                        }
                    });
                    let mut typed = chosen.clone();
                    let field = ui.add(egui::TextEdit::singleline(&mut typed).desired_width(120.0)).labelled_by(l.id);
                    if field.lost_focus() && typed != chosen {
                        chosen = typed;
                    }
                    if chosen != *s {
                        ctx.changes.push(Change::Set(path.to_vec(), Value::from(chosen)));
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
            egui::CollapsingHeader::new(pretty(key)).id_salt(path_text(path)).default_open(true).show(ui, |ui| {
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
    // Colour stops, even or at ages: the gradient editor.
    // Only the over-life ramps take stops at ages (`[[t, value]]`); the others (a flame's
    // colour and radius along its spine) are spread evenly.
    let movable = key.ends_with("_over_life");
    if colour_key && let Some(stops) = timed_stops(a, is_colour).filter(|s| s.len() >= 2) {
        gradient_ui(ui, ctx, path, key, &stops, info, movable);
        return;
    }
    // Number stops at ages `[[t, v], ...]` over a life: the curve editor.
    if key.ends_with("_over_life")
        && numbers.is_none()
        && let Some(stops) = timed_stops(a, |v| number(v).is_some())
    {
        let points: Vec<(f32, f64)> = stops.iter().map(|(t, v)| (*t, number(v).unwrap_or(0.0))).collect();
        curve_ui(ui, ctx, path, key, &points, info, true);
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
                for (x, axis) in m.iter_mut().zip(["x ", "y ", "z ", "w "]) {
                    let field = egui::DragValue::new(x).speed(speed).max_decimals(4).prefix(axis);
                    changed |= ui.add(field).labelled_by(l.id).changed();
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
        Some(n) => {
            let even = even_ages(n.len());
            let points: Vec<(f32, f64)> = even.into_iter().zip(n).collect();
            curve_ui(ui, ctx, path, key, &points, info, movable);
        }
        // Anything else: element by element.
        None => {
            egui::CollapsingHeader::new(pretty(key)).id_salt(path_text(path)).default_open(true).show(ui, |ui| {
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

/// Ages 0 to 1 spread evenly over `n` stops.
fn even_ages(n: usize) -> Vec<f32> {
    (0..n).map(|i| if n > 1 { i as f32 / (n - 1) as f32 } else { 0.0 }).collect()
}

/// A ramp's stops with their ages: plain values spread evenly, or `[t, value]` pairs; `None`
/// when the array is neither (or mixes the two).
fn timed_stops(a: &toml_edit::Array, is_value: impl Fn(&Value) -> bool) -> Option<Vec<(f32, Value)>> {
    if a.iter().all(&is_value) {
        return Some(even_ages(a.len()).into_iter().zip(a.iter().cloned()).collect());
    }
    a.iter()
        .map(|x| match x {
            Value::Array(pair) if pair.len() == 2 => {
                let t = number(pair.get(0)?)? as f32;
                let v = pair.get(1)?;
                is_value(v).then(|| (t, v.clone()))
            }
            _ => None,
        })
        .collect()
}

/// `[[t, v], ...]`, ages to 3 decimals.
fn timed_value(stops: impl Iterator<Item = (f32, Value)>) -> Value {
    let mut arr = toml_edit::Array::new();
    for (t, v) in stops {
        let mut pair = toml_edit::Array::new();
        pair.push(round_significant(f64::from(t), 3));
        let mut v = v;
        v.decor_mut().clear();
        pair.push(v);
        arr.push(Value::Array(pair));
    }
    Value::Array(arr)
}

/// Moves stop `i`'s age by a drag of `dx` pixels over a bar `width` wide, kept between its
/// neighbours (the first stays at 0 and the last at 1 unless dragged).
fn drag_age(ages: &mut [f32], i: usize, dx: f32, width: f32) {
    let lo = if i == 0 { 0.0 } else { ages[i - 1] + 1e-3 };
    let hi = if i + 1 == ages.len() { 1.0 } else { ages[i + 1] - 1e-3 };
    ages[i] = (ages[i] + dx / width.max(1.0)).clamp(lo, hi.max(lo));
}

/// Number stops at ages: the curve drawn with a handle per stop (drag it: left and right moves
/// the stop in age, up and down changes its value), a field per stop, add and remove. Stops
/// written evenly stay so until one is moved in age.
fn curve_ui(
    ui: &mut Ui,
    ctx: &mut Ctx<'_>,
    path: &[Seg],
    key: &str,
    points: &[(f32, f64)],
    info: Option<KeyInfo>,
    movable: bool,
) {
    let even = points.iter().map(|p| p.0).eq(even_ages(points.len()));
    let (lo, hi) = info.map_or((0.0, 1.0), |i| (i.min, i.max));
    let top = points.iter().map(|p| p.1).fold(hi, f64::max);
    let mut ages: Vec<f32> = points.iter().map(|p| p.0).collect();
    let mut values: Vec<f64> = points.iter().map(|p| p.1).collect();
    let mut changed = false;
    let mut moved_in_age = false;
    ui.horizontal(|ui| {
        label(ui, key, info);
        let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 40.0), egui::Sense::hover());
        let at = |t: f32, y: f64| {
            let f = ((y - lo) / (top - lo).max(1e-9)) as f32;
            egui::pos2(rect.left() + t * rect.width(), rect.bottom() - f.clamp(0.0, 1.0) * rect.height())
        };
        let pts: Vec<egui::Pos2> = ages.iter().zip(&values).map(|(&t, &y)| at(t, y)).collect();
        ui.painter().rect_stroke(rect, 2.0, (1.0, Color32::DARK_GRAY), egui::StrokeKind::Inside);
        ui.painter().add(egui::Shape::line(pts.clone(), (1.5, Color32::LIGHT_BLUE)));
        for (i, p) in pts.iter().enumerate() {
            let id = ui.scope_id().with((path_text(path), "stop", i));
            let handle = ui.interact(egui::Rect::from_center_size(*p, egui::vec2(10.0, 10.0)), id, egui::Sense::drag());
            let hot = handle.hovered() || handle.dragged();
            ui.painter().circle_filled(*p, if hot { 4.5 } else { 3.0 }, Color32::WHITE);
            if handle.dragged() {
                let d = handle.drag_delta();
                if d.x != 0.0 && movable {
                    drag_age(&mut ages, i, d.x, rect.width());
                    moved_in_age = true;
                }
                values[i] = (values[i] - f64::from(d.y) / f64::from(rect.height()) * (top - lo)).max(lo.min(0.0));
                changed = true;
            }
            handle.on_hover_text(format!("age {:.2}: {:.3} — drag to move", ages[i], values[i]));
        }
    });
    ui.horizontal_wrapped(|ui| {
        let speed = info.map_or(0.01, |i| ((i.max - i.min) / 400.0).max(1e-4));
        for x in &mut values {
            changed |= ui.add(egui::DragValue::new(x).speed(speed).max_decimals(3)).changed();
        }
        if ui.small_button("+").on_hover_text("add a stop").clicked() {
            if even || ages.len() < 2 {
                ages.push(1.0);
                values.push(*values.last().unwrap_or(&1.0));
            } else {
                // In the widest gap, on the curve.
                let k = (0..ages.len() - 1)
                    .max_by(|&a, &b| (ages[a + 1] - ages[a]).total_cmp(&(ages[b + 1] - ages[b])))
                    .unwrap_or(0);
                ages.insert(k + 1, 0.5 * (ages[k] + ages[k + 1]));
                values.insert(k + 1, 0.5 * (values[k] + values[k + 1]));
            }
            changed = true;
        }
        if values.len() > 1 && ui.small_button("−").on_hover_text("remove the last stop").clicked() {
            ages.pop();
            values.pop();
            changed = true;
        }
    });
    if changed {
        // Even stops stay a plain list (added and removed ones re-spread) until one moves in age.
        let value = if even && !moved_in_age {
            numbers_value(values.iter().map(|&x| round_significant(x, 4)))
        } else {
            timed_value(ages.iter().zip(&values).map(|(&t, &v)| (t, Value::from(round_significant(v, 4)))))
        };
        ctx.changes.push(Change::Set(path.to_vec(), value));
    }
}

/// The colour of a gradient at age `t`, from stops at ages (sRGB bytes, mixed linearly).
fn gradient_at(stops: &[(f32, [u8; 4])], t: f32) -> [u8; 4] {
    let j = stops.iter().position(|s| s.0 >= t).unwrap_or(stops.len() - 1);
    if j == 0 {
        return stops[0].1;
    }
    let (a, b) = (stops[j - 1], stops[j]);
    let f = ((t - a.0) / (b.0 - a.0).max(1e-6)).clamp(0.0, 1.0);
    std::array::from_fn(|k| (f32::from(a.1[k]) * (1.0 - f) + f32::from(b.1[k]) * f).round() as u8)
}

/// Colour stops at ages: the gradient drawn with a handle under each stop (drag it to move the
/// stop in age), a picker per stop (its alpha is the stop's opacity), add (in the widest gap)
/// and remove. Stops written evenly stay so until one is moved.
fn gradient_ui(
    ui: &mut Ui,
    ctx: &mut Ctx<'_>,
    path: &[Seg],
    key: &str,
    stops: &[(f32, Value)],
    info: Option<KeyInfo>,
    movable: bool,
) {
    let even = stops.iter().map(|p| p.0).eq(even_ages(stops.len()));
    let mut m: Vec<(f32, [u8; 4])> = stops.iter().map(|(t, v)| (*t, colour_of(v))).collect();
    let mut changed = false;
    let mut moved = false;
    ui.label(pretty(key)).on_hover_text(tooltip(key, info));
    let width = ui.available_width().min(220.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 26.0), egui::Sense::hover());
    let bar = egui::Rect::from_min_size(rect.min, egui::vec2(rect.width(), 16.0));
    let columns = 64;
    for c in 0..columns {
        let t = c as f32 / (columns - 1) as f32;
        let [r, g, b, a] = gradient_at(&m, t);
        let w = bar.width() / columns as f32;
        let cell = egui::Rect::from_min_size(
            egui::pos2(bar.left() + c as f32 * w, bar.top()),
            egui::vec2(w + 0.5, bar.height()),
        );
        ui.painter().rect_filled(cell, 0.0, Color32::from_rgba_unmultiplied(r, g, b, a.max(40)));
    }
    let mut ages: Vec<f32> = m.iter().map(|s| s.0).collect();
    for i in 0..m.len() {
        let x = bar.left() + ages[i] * bar.width();
        let tip = egui::pos2(x, bar.bottom());
        let id = ui.scope_id().with((path_text(path), "stop", i));
        let sense = if movable { egui::Sense::drag() } else { egui::Sense::hover() };
        let handle = ui.interact(
            egui::Rect::from_center_size(egui::pos2(x, bar.bottom() + 5.0), egui::vec2(10.0, 10.0)),
            id,
            sense,
        );
        let hot = handle.hovered() || handle.dragged();
        let [r, g, b, _] = m[i].1;
        ui.painter().add(egui::Shape::convex_polygon(
            vec![tip, egui::pos2(x - 5.0, tip.y + 9.0), egui::pos2(x + 5.0, tip.y + 9.0)],
            Color32::from_rgb(r, g, b),
            (if hot { 2.0 } else { 1.0 }, Color32::WHITE),
        ));
        if handle.dragged() && handle.drag_delta().x != 0.0 {
            drag_age(&mut ages, i, handle.drag_delta().x, bar.width());
            changed = true;
            moved = true;
        }
        handle.on_hover_text(if movable {
            format!("age {:.2} — drag to move", ages[i])
        } else {
            format!("at {:.2}", ages[i])
        });
    }
    for (s, t) in m.iter_mut().zip(&ages) {
        s.0 = *t;
    }
    ui.horizontal_wrapped(|ui| {
        for s in &mut m {
            changed |= srgba_button(ui, &mut s.1).changed();
        }
        if ui.small_button("+").on_hover_text("add a stop in the widest gap").clicked() {
            let (k, _) = m
                .windows(2)
                .enumerate()
                .fold((0, -1.0f32), |best, (k, w)| if w[1].0 - w[0].0 > best.1 { (k, w[1].0 - w[0].0) } else { best });
            let t = 0.5 * (m[k].0 + m[k + 1].0);
            m.insert(k + 1, (t, gradient_at(&m, t)));
            changed = true;
            moved |= !even;
        }
        if m.len() > 2 && ui.small_button("−").on_hover_text("remove the last stop").clicked() {
            m.pop();
            changed = true;
        }
    });
    if changed {
        let value = if even && !moved {
            let mut arr = toml_edit::Array::new();
            // Still even: added or removed stops re-spread.
            m.iter().for_each(|c| arr.push(hex(c.1)));
            Value::Array(arr)
        } else {
            timed_value(m.iter().map(|(t, c)| (*t, Value::from(hex(*c)))))
        };
        ctx.changes.push(Change::Set(path.to_vec(), value));
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_read_as_words() {
        assert_eq!(pretty("color_over_life"), "colour over life");
        assert_eq!(pretty("spread_deg"), "spread");
        assert_eq!(pretty("fov_deg"), "field of view");
        assert_eq!(pretty("max_memory_mb"), "max memory");
    }

    #[test]
    fn stops_are_even_or_at_their_ages() {
        let even: toml_edit::Array =
            "[\"#ffffff\", \"#ff8800\", \"#330000\"]".parse::<Value>().unwrap().as_array().unwrap().clone();
        let ages: Vec<f32> = timed_stops(&even, is_colour).unwrap().iter().map(|s| s.0).collect();
        assert_eq!(ages, [0.0, 0.5, 1.0]);
        let keyed: toml_edit::Array = "[[0, \"#ffffff\"], [0.2, \"#ff8800\"], [1, \"#330000\"]]"
            .parse::<Value>()
            .unwrap()
            .as_array()
            .unwrap()
            .clone();
        let ages: Vec<f32> = timed_stops(&keyed, is_colour).unwrap().iter().map(|s| s.0).collect();
        assert_eq!(ages, [0.0, 0.2, 1.0]);
        let mixed: toml_edit::Array =
            "[\"#ffffff\", [0.2, \"#ff8800\"]]".parse::<Value>().unwrap().as_array().unwrap().clone();
        assert!(timed_stops(&mixed, is_colour).is_none());
        // Written back as pairs that the loader reads.
        let v = timed_value([(0.0, Value::from("#ffffff")), (0.333_33, Value::from("#000000"))].into_iter());
        assert_eq!(v.to_string().replace(' ', ""), "[[0.0,\"#ffffff\"],[0.333,\"#000000\"]]");
    }

    #[test]
    fn a_dragged_stop_stays_between_its_neighbours() {
        let mut ages = vec![0.0, 0.5, 1.0];
        drag_age(&mut ages, 1, 1000.0, 100.0);
        assert!(ages[1] < 1.0 && ages[1] > 0.99);
        drag_age(&mut ages, 1, -1000.0, 100.0);
        assert!(ages[1] > 0.0 && ages[1] < 0.01);
        drag_age(&mut ages, 0, 50.0, 100.0);
        assert!(ages[0] < ages[1]);
        let g = gradient_at(&[(0.0, [0, 0, 0, 255]), (0.5, [200, 100, 0, 255]), (1.0, [200, 100, 0, 0])], 0.25);
        assert_eq!(g, [100, 50, 0, 255]);
    }
}
