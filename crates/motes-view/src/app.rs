//! The viewer's window: transport bar, editor panel, the scene, the plots and a status bar,
//! and particles.c's menu as keys.

use crate::camera::ViewCamera;
use crate::document::{Change, SceneDocument};
use crate::gizmos::{self, Lines};
use crate::gl_view::{DrawList, GlView, push_sprites};
use crate::plots::Plots;
use crate::worker::{Command, Worker};
use eframe::egui::{self, Key, Ui};
use eframe::egui_glow;
use glam::Vec3;
use motes::ParticleSystem;
use motes_scene::{RenderBlend, RenderConfig};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

mod script;
mod switches;

pub use script::Script;
use switches::Stash;

/// What the scene looks like, from its last good load (the worker owns the running system).
struct SceneLook {
    /// The configuration at time 0, for gizmos.
    config: ParticleSystem,
    render: RenderConfig,
    /// The props' shaded triangles at time 0.
    props: Vec<f32>,
    /// The props themselves when some move (posed again at each frame's time), else empty.
    moving_props: Vec<motes_scene::PropConfig>,
    /// How the grown networks are drawn.
    networks: Vec<motes_scene::NetworkLook>,
    duration: f32,
    fps: f32,
    /// A length that sizes gizmos and walking, metres.
    extent: f32,
}

/// The live viewer and editor.
pub struct ViewerApp {
    /// The scene being edited.
    pub doc: SceneDocument,
    look: SceneLook,
    /// The simulation thread.
    pub worker: Worker,
    camera: ViewCamera,
    gl: Option<Arc<Mutex<(GlView, DrawList)>>>,
    order: Vec<(f32, u32)>,
    /// The grown networks' triangles, and which published copies they were built from.
    network_triangles: (Vec<(usize, Arc<motes::Network>)>, Vec<f32>),
    plots: Plots,
    /// The loader's message for the document as it stands, when it does not load.
    pub load_error: Option<String>,
    warnings: Vec<String>,
    message: String,
    show_gizmos: bool,
    show_velocities: bool,
    show_plots: bool,
    point_scale: f32,
    speed: f32,
    /// Start again from time 0 when the scene's duration is reached.
    looping: bool,
    /// A loop's restart was sent and the worker has not yet gone back before the end.
    loop_sent: bool,
    seek_to: f64,
    seeking: bool,
    seen_until: f64,
    stash: Stash,
    save_path: String,
    last_disk_check: Instant,
    frame_times: std::collections::VecDeque<f64>,
    last_frame: Option<Instant>,
    /// The `--frames` run, if any.
    pub script: Option<Script>,
    show_keys: bool,
    last_rebuild: Instant,
    rebuild_pending: bool,
    /// The value the last single edit set (a drag sets the same one again and again).
    last_target: Option<String>,
    /// The `[[interaction]]` tables as last sent to the simulation.
    interactions_text: String,
    /// The file's text when it changed on disk while there were unsaved edits.
    disk_text: Option<String>,
}

impl ViewerApp {
    /// The viewer for a scene document; `gl` is the window's context (none in tests).
    pub fn new(doc: SceneDocument, gl: Option<&Arc<eframe::glow::Context>>, play: bool) -> Result<Self, String> {
        let scene = load(&doc)?;
        let look = look_of(&scene);
        let camera = camera_of(&look.render);
        let warnings = scene.warnings_plain();
        let scene_view = crate::scene_view::SceneView::of(&scene.system, &scene.render);
        let worker = Worker::start(scene.system, play);
        worker.set_scene_view(scene_view);
        let gl = match gl {
            Some(gl) => match GlView::new(gl) {
                Ok(v) => Some(Arc::new(Mutex::new((v, DrawList::default())))),
                Err(e) => return Err(format!("cannot set up OpenGL drawing: {e}")),
            },
            None => None,
        };
        let interactions_text = interactions_text(&doc);
        let save_path = doc.path.as_ref().map_or("scene.toml".to_string(), |p| p.display().to_string());
        Ok(ViewerApp {
            doc,
            look,
            worker,
            camera,
            gl,
            order: Vec::new(),
            network_triangles: (Vec::new(), Vec::new()),
            plots: Plots::default(),
            load_error: None,
            warnings,
            message: String::new(),
            show_gizmos: true,
            show_velocities: false,
            show_plots: true,
            point_scale: 1.0,
            speed: 1.0,
            looping: true,
            loop_sent: false,
            seek_to: 0.0,
            seeking: false,
            seen_until: 0.0,
            stash: Stash::default(),
            save_path,
            last_disk_check: Instant::now(),
            frame_times: Default::default(),
            last_frame: None,
            script: None,
            show_keys: false,
            last_rebuild: Instant::now() - std::time::Duration::from_secs(1),
            rebuild_pending: false,
            last_target: None,
            interactions_text,
            disk_text: None,
        })
    }

    /// Applies panel changes to the document (one undo step) and the running simulation.
    pub fn apply(&mut self, changes: Vec<Change>) {
        self.apply_changes(changes, true);
    }

    /// [`ViewerApp::apply`]; `forget_switches` when entries may have moved under the switches.
    fn apply_changes(&mut self, changes: Vec<Change>, forget_switches: bool) {
        if changes.is_empty() {
            return;
        }
        if forget_switches && changes.iter().any(|c| !matches!(c, Change::Set(..))) {
            // Entries moved: the switches' remembered places are no longer right.
            self.stash = Stash::default();
        }
        // Only a value being dragged is throttled; anything else applies at once.
        let target = match changes.as_slice() {
            [Change::Set(path, _)] => Some(crate::document::path_text(path)),
            _ => None,
        };
        let dragging = target.is_some() && target == self.last_target;
        self.last_target = target;
        if let Err(e) = self.doc.apply_all(changes) {
            self.message = format!("edit refused: {e}");
        }
        if dragging {
            self.request_rebuild();
        } else {
            self.rebuild(false);
        }
    }

    /// Rebuilds now, or, while edits come faster than ten a second (a slider being dragged),
    /// at the next frame a tenth of a second after the last rebuild.
    fn request_rebuild(&mut self) {
        if self.last_rebuild.elapsed().as_secs_f32() >= 0.1 {
            self.rebuild(false);
        } else {
            self.rebuild_pending = true;
        }
    }

    /// Rebuilds the scene from the document and hands it to the simulation (carrying the
    /// running state over, or restarting). A document that does not load leaves the simulation
    /// as it was and shows the loader's message.
    pub fn rebuild(&mut self, restart: bool) {
        self.rebuild_pending = false;
        self.last_rebuild = Instant::now();
        match load(&self.doc) {
            Ok(scene) => {
                self.warnings = scene.warnings_plain();
                self.look = look_of(&scene);
                // The networks' look may have changed: build their triangles again.
                self.network_triangles = (Vec::new(), Vec::new());
                self.load_error = None;
                let interactions = interactions_text(&self.doc);
                let keep_interactions = !restart && interactions == self.interactions_text;
                self.interactions_text = interactions;
                self.worker.set_scene_view(crate::scene_view::SceneView::of(&scene.system, &scene.render));
                self.worker.send(Command::Replace { system: Box::new(scene.system), restart, keep_interactions });
                if restart {
                    self.plots.clear();
                }
            }
            Err(e) => self.load_error = Some(e),
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        self.stash = Stash::default();
        if self.doc.undo() {
            self.rebuild(false);
            self.message = "undone".into();
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        self.stash = Stash::default();
        if self.doc.redo() {
            self.rebuild(false);
            self.message = "redone".into();
        }
    }

    /// Puts a path in the save field.
    pub fn save_path_set(&mut self, path: &std::path::Path) {
        self.save_path = path.display().to_string();
    }

    /// Saves the document to the path in the save field.
    pub fn save(&mut self) {
        let path = PathBuf::from(self.save_path.trim());
        self.message = match self.doc.save_as(&path) {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => format!("cannot save {}: {e}", path.display()),
        };
    }

    /// The whole window's contents (also what the UI tests drive).
    pub fn show(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        self.plots.extend(self.worker.take_samples());
        if let Some(last) = self.plots.last() {
            self.seen_until = self.seen_until.max(last.time);
        }
        self.watch_file();
        if self.rebuild_pending && self.last_rebuild.elapsed().as_secs_f32() >= 0.1 {
            self.rebuild(false);
        }
        if self.rebuild_pending {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.keys(&ctx);
        egui::Panel::top("transport").show(ui, |ui| self.transport(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui));
        if self.show_plots {
            egui::Panel::bottom("plots").resizable(true).show(ui, |ui| self.plots.show(ui));
        }
        egui::Panel::left("editor").resizable(true).default_size(330.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                if let Some(e) = &self.load_error {
                    ui.colored_label(egui::Color32::from_rgb(255, 110, 100), e);
                    ui.separator();
                }
                for w in &self.warnings {
                    ui.colored_label(egui::Color32::from_rgb(240, 200, 90), w);
                }
                let changes = crate::panel::editor(ui, &self.doc);
                self.apply(changes);
            });
        });
        egui::CentralPanel::default().show(ui, |ui| self.viewport(ui));
        if self.show_keys {
            egui::Window::new("Keys").open(&mut self.show_keys).show(&ctx, |ui| {
                ui.label(KEYS_HELP);
            });
        }
    }

    fn transport(&mut self, ui: &mut Ui) {
        let status = self.worker.status();
        // Looping: past the scene's duration, playback starts again from time 0 (not while a
        // `--frames` script drives the window, which runs on in lock step).
        let now = self.worker.with_frame(|f| f.time);
        let past_end = now >= self.look.duration as f64;
        if self.looping && status.playing && self.script.is_none() && past_end && !self.loop_sent {
            self.worker.send(Command::Restart);
            self.plots.clear();
            self.loop_sent = true;
        }
        self.loop_sent &= past_end;
        // Wraps onto a second row in a narrow window rather than clipping the controls.
        ui.horizontal_wrapped(|ui| {
            if status.playing {
                if ui.button("Pause").clicked() {
                    self.worker.send(Command::Pause);
                }
            } else if ui.button("Play").clicked() {
                self.worker.send(Command::Play);
            }
            if ui.button("Step").on_hover_text("one step (S)").clicked() {
                self.worker.send(Command::Step(1));
            }
            if ui.button("Restart").on_hover_text("from time 0 (R)").clicked() {
                self.worker.send(Command::Restart);
                self.plots.clear();
            }
            ui.checkbox(&mut self.looping, "loop").on_hover_text("start again at the scene's duration");
            let speed = ui.add(egui::Slider::new(&mut self.speed, 0.05..=10.0).logarithmic(true).text("speed ×"));
            if speed.changed() {
                self.worker.send(Command::Speed(self.speed));
            }
            let now = self.worker.with_frame(|f| f.time);
            if !self.seeking {
                self.seek_to = now;
            }
            let end = (self.look.duration as f64).max(self.seen_until).max(now).max(0.1);
            let time = ui.add(egui::Slider::new(&mut self.seek_to, 0.0..=end).text("time s").max_decimals(2));
            self.seeking = time.dragged();
            let by_hand = time.has_focus() || time.clicked() || time.drag_stopped();
            if time.drag_stopped() || (time.changed() && by_hand && !time.dragged()) {
                self.worker.send(Command::Seek(self.seek_to));
            }
            ui.separator();
            if ui.add_enabled(self.doc.can_undo(), egui::Button::new("Undo")).clicked() {
                self.undo();
            }
            if ui.add_enabled(self.doc.can_redo(), egui::Button::new("Redo")).clicked() {
                self.redo();
            }
            let l = ui.label("save to");
            ui.add(egui::TextEdit::singleline(&mut self.save_path).desired_width(160.0)).labelled_by(l.id);
            if ui.button("Save").on_hover_text("write the scene to this file (Ctrl+S)").clicked() {
                self.save();
            }
            if let Some(text) = self.disk_text.clone()
                && ui
                    .button("Reload from disk")
                    .on_hover_text("take the file's version, dropping the unsaved edits")
                    .clicked()
            {
                self.reload_from(text);
            }
            ui.separator();
            ui.checkbox(&mut self.show_gizmos, "gizmos");
            ui.checkbox(&mut self.show_velocities, "velocities");
            ui.checkbox(&mut self.show_plots, "plots");
            if ui.checkbox(&mut self.camera.walk, "walk").changed() && !self.camera.walk {
                self.camera.distance = self.look.extent;
            }
            if ui.button("Reset camera").clicked() {
                self.camera = camera_of(&self.look.render);
            }
            if ui.button("Keys").clicked() {
                self.show_keys = !self.show_keys;
            }
        });
    }

    fn status_bar(&mut self, ui: &mut Ui) {
        let status = self.worker.status();
        let (time, alive) = self.worker.with_frame(|f| (f.time, f.positions.len()));
        let fps = if self.frame_times.is_empty() {
            0.0
        } else {
            self.frame_times.len() as f64 / self.frame_times.iter().sum::<f64>().max(1e-9)
        };
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("t = {time:.3} s"));
            ui.separator();
            ui.label(format!("{alive} particles"));
            ui.separator();
            ui.label(format!("{fps:.0} frames/s"));
            ui.separator();
            ui.label(format!("step {:.2} ms", self.plots.mean_step_seconds(30) * 1e3));
            ui.separator();
            ui.label(if status.playing { format!("playing ×{:.2}", status.speed) } else { "paused".into() });
            if !status.seek.is_empty() {
                ui.separator();
                ui.label(&status.seek);
            }
            if let Some(c) = status.checkpoints.last() {
                ui.separator();
                ui.label(format!("{} checkpoints to {c:.1} s", status.checkpoints.len()));
            }
            if self.doc.dirty {
                ui.separator();
                ui.label("edited, not saved");
            }
            if !self.message.is_empty() {
                ui.separator();
                ui.label(&self.message);
            }
            if let Some(b) = &status.blow_up {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 110, 100), b);
            }
        });
    }

    fn watch_file(&mut self) {
        if self.last_disk_check.elapsed().as_secs_f32() < 0.5 {
            return;
        }
        self.last_disk_check = Instant::now();
        if let Some(text) = self.doc.changed_on_disk() {
            if self.doc.dirty {
                // Unsaved edits here: do not throw them away; offer the file's version.
                self.disk_text = Some(text);
                self.message = format!("{} changed on disk; your unsaved edits are kept", self.doc.name);
            } else {
                self.reload_from(text);
            }
        }
    }

    /// Takes the file's text from disk (one undo step).
    fn reload_from(&mut self, text: String) {
        self.disk_text = None;
        self.stash = Stash::default();
        match self.doc.replace_text(&text) {
            Ok(()) => {
                self.doc.dirty = false;
                self.rebuild(false);
                if self.load_error.is_none() {
                    self.message = format!("reloaded {} from disk", self.doc.name);
                }
            }
            Err(e) => self.load_error = Some(e),
        }
    }

    fn keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (pressed, ctrl) = ctx.input(|i| {
            let keys = [
                Key::Space,
                Key::S,
                Key::R,
                Key::G,
                Key::E,
                Key::P,
                Key::Plus,
                Key::Equals,
                Key::Minus,
                Key::OpenBracket,
                Key::CloseBracket,
                Key::Comma,
                Key::Period,
                Key::Tab,
                Key::F,
                Key::V,
                Key::Z,
                Key::Y,
            ];
            (keys.into_iter().filter(|k| i.key_pressed(*k)).collect::<Vec<_>>(), i.modifiers.command)
        });
        for k in pressed {
            match (k, ctrl) {
                (Key::Z, true) => self.undo(),
                (Key::Y, true) => self.redo(),
                (Key::S, true) => self.save(),
                (Key::Space, _) => {
                    let playing = self.worker.status().playing;
                    self.worker.send(if playing { Command::Pause } else { Command::Play });
                }
                (Key::S, false) if !self.camera.walk => self.worker.send(Command::Step(1)),
                (Key::R, false) => {
                    self.worker.send(Command::Restart);
                    self.plots.clear();
                }
                (Key::G, false) => self.toggle_gravity(),
                (Key::E, false) => self.toggle_restitution(),
                (Key::P, false) => self.toggle_repulsion(),
                (Key::Plus | Key::Equals, false) => self.scale_particles(2.0),
                (Key::Minus, false) => self.scale_particles(0.5),
                (Key::OpenBracket, false) => self.point_scale = (self.point_scale / 1.25).max(0.05),
                (Key::CloseBracket, false) => self.point_scale = (self.point_scale * 1.25).min(50.0),
                (Key::Comma, false) => self.set_speed(self.speed / 1.5),
                (Key::Period, false) => self.set_speed(self.speed * 1.5),
                (Key::Tab, false) => self.camera.walk = !self.camera.walk,
                (Key::F, false) => self.camera = camera_of(&self.look.render),
                (Key::V, false) => self.show_velocities = !self.show_velocities,
                _ => {}
            }
        }
    }

    fn set_speed(&mut self, s: f32) {
        self.speed = s.clamp(0.05, 10.0);
        self.worker.send(Command::Speed(self.speed));
    }

    fn viewport(&mut self, ui: &mut Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        self.camera_input(ui, &response, rect);
        let look = &self.look;
        let eye = self.camera.eye();
        let aspect = rect.width() / rect.height().max(1.0);
        // What this camera sees: emitters outside it are culled from the next frames.
        self.worker.set_view(motes::Frustum::from_clip(self.camera.projection(aspect) * self.camera.view(), eye));
        // Walking, the viewer's eye is the walker the scene's camera triggers watch.
        self.worker.set_walker(self.camera.walk.then_some(eye));
        let alpha = matches!(look.render.blend, RenderBlend::Alpha);
        let bg = look.render.background;
        let srgb = |x: f32| x.clamp(0.0, 1.0).powf(1.0 / 2.2);
        let background = [srgb(bg.x), srgb(bg.y), srgb(bg.z), 1.0];
        let mut lines = Lines::default();
        let time = self.worker.with_frame(|f| f.time) as f32;
        if self.show_gizmos {
            gizmos::scene_lines(&mut lines, &look.config, time, look.extent);
        }
        if self.show_velocities {
            self.worker.with_frame(|f| gizmos::velocity_lines(&mut lines, f, 0.1, 20_000));
        }
        let Some(gl) = &self.gl else {
            self.paint_without_gl(ui, rect, background);
            return;
        };
        {
            let mut guard = crate::worker::lock(gl);
            let list = &mut guard.1;
            list.projection = self.camera.projection(aspect);
            list.view = self.camera.view();
            list.background = background;
            list.additive = matches!(look.render.blend, RenderBlend::Additive);
            list.opaque = matches!(look.render.blend, RenderBlend::Opaque);
            list.size_scale = look.render.size_scale * self.point_scale;
            list.min_pixels = 0.75 * self.point_scale.sqrt();
            list.lines = lines.0;
            if look.moving_props.is_empty() {
                list.triangles.clone_from(&look.props);
            } else {
                list.triangles = gizmos::prop_triangles(&look.moving_props, time);
            }
            if !look.networks.is_empty() {
                // Rebuilt only when the worker published a changed network, outside its lock.
                let nets = self.worker.with_frame(|f| f.networks.clone());
                let cache = &mut self.network_triangles;
                let same = cache.0.len() == nets.len()
                    && cache.0.iter().zip(&nets).all(|(a, b)| a.0 == b.0 && Arc::ptr_eq(&a.1, &b.1));
                if !same {
                    let tris = gizmos::network_triangles(&look.networks, &nets);
                    *cache = (nets, tris);
                }
                list.triangles.extend_from_slice(&self.network_triangles.1);
            }
            let order = &mut self.order;
            let sprites = &mut list.sprites;
            let widest = self.worker.with_frame(|f| push_sprites(sprites, order, f, eye, alpha));
            // Diameter/distance → radius in pixels: × focal length in pixels / 2.
            let focal =
                rect.height() * ui.ctx().pixels_per_point() / (2.0 * (self.camera.fov_deg.to_radians() * 0.5).tan());
            list.max_pixels = 0.5 * widest * list.size_scale * focal;
        }
        let gl = gl.clone();
        let callback = egui::PaintCallback {
            rect,
            callback: Arc::new(egui_glow::CallbackFn::new(move |info, painter| {
                let guard = crate::worker::lock(&gl);
                let px = info.viewport_in_pixels();
                guard.0.paint(painter.gl(), &guard.1, [px.width_px as f32, px.height_px as f32]);
            })),
        };
        ui.painter().add(callback);
        self.end_frame(ui.ctx());
    }

    /// Without OpenGL (tests, headless): particles as discs on egui's painter.
    fn paint_without_gl(&mut self, ui: &mut Ui, rect: egui::Rect, bg: [f32; 4]) {
        let painter = ui.painter_at(rect);
        let to8 = |x: f32| (x.clamp(0.0, 1.0) * 255.0) as u8;
        painter.rect_filled(rect, 0.0, egui::Color32::from_rgb(to8(bg[0]), to8(bg[1]), to8(bg[2])));
        let cam = self.camera;
        let scale = self.look.render.size_scale * self.point_scale;
        self.worker.with_frame(|f| {
            for i in (0..f.positions.len()).step_by(f.positions.len().div_ceil(20_000).max(1)) {
                let Some((x, y, depth)) = cam.project(f.positions[i], rect.width(), rect.height()) else { continue };
                let r = (0.5 * f.sizes[i] * scale / depth * rect.height()
                    / (2.0 * (cam.fov_deg.to_radians() * 0.5).tan()))
                .max(1.0);
                let c = f.colors[i];
                let colour = egui::Color32::from_rgba_unmultiplied(
                    to8(c.x.powf(1.0 / 2.2)),
                    to8(c.y.powf(1.0 / 2.2)),
                    to8(c.z.powf(1.0 / 2.2)),
                    to8(c.w),
                );
                painter.circle_filled(rect.min + egui::vec2(x, y), r, colour);
            }
        });
        self.end_frame(ui.ctx());
    }

    fn camera_input(&mut self, ui: &Ui, response: &egui::Response, rect: egui::Rect) {
        let d = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) && !ui.input(|i| i.modifiers.shift) {
            self.camera.turn(d.x * 0.008, d.y * 0.008);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && ui.input(|i| i.modifiers.shift))
        {
            self.camera.pan(d.x / rect.height(), d.y / rect.height());
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.003).exp());
            }
        }
        if self.camera.walk && !ui.ctx().egui_wants_keyboard_input() {
            let dt = ui.input(|i| i.stable_dt).min(0.1);
            let step = self.look.extent * 0.6 * dt;
            let (f, r, u) = ui.input(|i| {
                let axis = |a: Key, b: Key| f32::from(i.key_down(a)) - f32::from(i.key_down(b));
                (axis(Key::W, Key::S), axis(Key::D, Key::A), axis(Key::Q, Key::Z))
            });
            if f != 0.0 || r != 0.0 || u != 0.0 {
                self.camera.walk_by(f * step, r * step, u * step);
                ui.ctx().request_repaint();
            }
        }
    }

    /// Frame timing, then the scripted run's part of the frame (see `script.rs`).
    fn end_frame(&mut self, ctx: &egui::Context) {
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            self.frame_times.push_back(now.duration_since(last).as_secs_f64());
            if self.frame_times.len() > 60 {
                self.frame_times.pop_front();
            }
        }
        self.last_frame = Some(now);
        self.script_frame(ctx);
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    fn on_exit(&mut self, gl: Option<&eframe::glow::Context>) {
        if let (Some(gl), Some(view)) = (gl, &self.gl) {
            crate::worker::lock(view).0.destroy(gl);
        }
    }
}

const KEYS_HELP: &str = "Space  play / pause\nS  one step\nR  restart\nG  gravity on / off\nE  restitution on / off\nP  repulsion on / off\n+ / −  more / fewer particles (restarts)\n[ / ]  smaller / larger points\n, / .  slower / faster\nTab  walk mode (W A S D, Q Z up and down, drag to look)\nF  reset the camera\nV  velocity vectors\nCtrl+Z / Ctrl+Y  undo / redo\nCtrl+S  save\nDrag: orbit · Shift-drag or right-drag: pan · wheel: zoom";

/// The scene's `[[interaction]]` tables as text (to tell whether an edit touched them).
fn interactions_text(doc: &SceneDocument) -> String {
    doc.root().get("interaction").map(ToString::to_string).unwrap_or_default()
}

fn load(doc: &SceneDocument) -> Result<motes_scene::Scene, String> {
    let dir = doc.path.as_ref().and_then(|p| p.parent().map(std::path::Path::to_path_buf));
    motes_scene::load_str(&doc.name, &doc.text(), dir).map_err(|e| e.plain())
}

fn look_of(scene: &motes_scene::Scene) -> SceneLook {
    let r = &scene.render;
    let extent = ((r.eye - r.target).length() * 0.5).max(0.5);
    SceneLook {
        config: scene.system.clone(),
        render: r.clone(),
        props: gizmos::prop_triangles(&scene.props, 0.0),
        moving_props: if scene.props.iter().any(|p| p.motion.is_moving()) { scene.props.clone() } else { Vec::new() },
        networks: scene.networks.clone(),
        duration: scene.duration,
        fps: scene.fps,
        extent,
    }
}

fn camera_of(r: &RenderConfig) -> ViewCamera {
    let eye = if r.eye == r.target { r.target + Vec3::new(0.0, 0.0, 5.0) } else { r.eye };
    ViewCamera::looking(eye, r.target, r.fov_deg)
}
