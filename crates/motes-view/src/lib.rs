//! # motes-view — the live viewer and editor
//!
//! `motes view SCENE` opens a window (eframe with its OpenGL backend) in which the scene runs
//! live: particles drawn on the GPU as instanced sprites with the scene's colours, sizes and
//! blend mode, props as shaded meshes, colliders, kill regions and emitters as wireframes,
//! velocity vectors on demand. The simulation runs on its own thread ([`worker`]) so the window
//! never waits for it; play, pause, step, restart, speed and a time slider that seeks by
//! re-running from the nearest checkpoint. The editor panel ([`panel`]) is generated from the
//! scene file's own tables with units and ranges from `motes_scene::schema`; an edit applies to
//! the running simulation at once (the state is carried over into the rebuilt scene), with
//! undo and redo, saving to TOML, errors with line and column, and reloading when the file
//! changes on disk. Plots ([`plots`]) show alive count, births and deaths, energies, momentum,
//! collisions and step time as it runs.

#![warn(missing_docs)]

pub mod app;
pub mod camera;
pub mod document;
pub mod gizmos;
pub mod gl_view;
pub mod panel;
pub mod plots;
pub mod scene_view;
pub mod worker;

pub use app::{Script, ViewerApp};
pub use document::SceneDocument;

use std::path::PathBuf;

/// What `motes view` was asked to do.
#[derive(Clone, Debug, Default)]
pub struct ViewOptions {
    /// A scene file or a built-in scene's name.
    pub scene: String,
    /// Run this many frames, then exit (for tests and people without a display).
    pub frames: Option<u64>,
    /// Write the window's last frame here (PNG) before exiting.
    pub screenshot: Option<PathBuf>,
    /// Print the frame rate and the simulation's share of the frame at the end.
    pub report: bool,
    /// With `frames`: let the simulation play on its own thread rather than in lock step.
    pub free: bool,
    /// Open at this simulation time, seconds (simulated before the window shows). Default 0.
    pub at: Option<f64>,
    /// Window size in points. Default 1280 × 800.
    pub size: Option<[f32; 2]>,
}

/// Opens the scene as a document: a file when one exists at that path, else a built-in scene.
pub fn open_document(scene: &str) -> Result<SceneDocument, String> {
    let path = std::path::Path::new(scene);
    if path.exists() {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {scene}: {e}"))?;
        return SceneDocument::parse(scene, &text, Some(path.to_path_buf()));
    }
    match motes_scene::builtin(scene) {
        Some(text) => SceneDocument::parse(&format!("builtin:{scene}"), text, None),
        None => Err(format!(
            "no scene file or built-in scene named `{scene}`; built-in scenes are {}",
            motes_scene::BUILTIN.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// Runs the viewer until its window closes.
pub fn run(options: ViewOptions) -> Result<(), String> {
    let doc = open_document(&options.scene)?;
    // Check the scene before opening a window, so a bad file is reported on the terminal.
    let dir = doc.path.as_ref().and_then(|p| p.parent().map(std::path::Path::to_path_buf));
    motes_scene::load_str(&doc.name, &doc.text(), dir).map_err(|e| e.plain())?;
    let size = options.size.unwrap_or([1280.0, 800.0]);
    let native = eframe::NativeOptions {
        renderer: eframe::Renderer::Glow,
        depth_buffer: 24,
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title(format!("motes — {}", options.scene))
            .with_inner_size(size),
        ..Default::default()
    };
    let scripted = options.frames.is_some();
    let failure: std::sync::Arc<std::sync::Mutex<Option<String>>> = std::sync::Arc::default();
    let failed = failure.clone();
    let result = eframe::run_native(
        "motes view",
        native,
        Box::new(move |cc| {
            let mut app = ViewerApp::new(doc, cc.gl.as_ref(), !scripted)?;
            if let Some(n) = options.frames {
                let mut script = Script::new(n, options.screenshot.clone(), options.report, options.free);
                script.failure = failed;
                app.script = Some(script);
            }
            if let Some(t) = options.at {
                app.worker.send(worker::Command::Seek(t));
                app.worker.sync();
            }
            let ctx = cc.egui_ctx.clone();
            app.worker.on_frame(move || ctx.request_repaint());
            Ok(Box::new(app))
        }),
    );
    result.map_err(|e| format!("the viewer failed: {e}"))?;
    match worker::lock(&failure).take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
