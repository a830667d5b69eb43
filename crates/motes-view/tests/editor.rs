//! The editor without a display (egui_kittest over AccessKit): a slider changes the scene's
//! parameter and the simulation's next steps, undo restores it, save and load round-trip, a
//! hand-edited file with an error is reported with its line and column, particles.c's keys.

use eframe::egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use motes_view::document::Seg;
use motes_view::worker::Command;
use motes_view::{SceneDocument, ViewerApp};

const SCENE: &str = r#"# a small fountain with drag
[simulation]
dt = 0.01
seed = 3
capacity = 2000

[[emitter]]
name = "jet"
shape = { cone = { angle_deg = 20 } }
rate = 400
speed = { mean = 4.0, range = 0.5 }
lifetime = 3.0

[[force]]
gravity = [0, -9.81, 0]

[[force]]
linear_drag = 0.5   # the knob under test
"#;

fn harness(app: ViewerApp) -> Harness<'static, ViewerApp> {
    let mut h = Harness::builder()
        .with_size(eframe::egui::vec2(1200.0, 800.0))
        .build_ui_state(|ui, app: &mut ViewerApp| app.show(ui), app);
    h.run_steps(2);
    h
}

fn positions(app: &ViewerApp) -> Vec<[u32; 3]> {
    app.worker.sync();
    app.worker.with_frame(|f| f.positions.iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect())
}

/// The system the app should be running: `before` steps of `old`, carried into `new`, then
/// `after` steps.
fn reference(old: &str, new: &str, before: u32, after: u32) -> Vec<[u32; 3]> {
    let mut sys = motes_scene::load_str("old", old, None).unwrap().system;
    for _ in 0..before {
        sys.step().unwrap();
    }
    let mut next = motes_scene::load_str("new", new, None).unwrap().system;
    next.carry_over_from(sys);
    for _ in 0..after {
        next.step().unwrap();
    }
    next.particles().positions().iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect()
}

fn drag_path() -> Vec<Seg> {
    vec![Seg::Key("force".into()), Seg::Index(1), Seg::Key("linear_drag".into())]
}

#[test]
fn issue_7_slider_changes_the_scene_and_the_next_steps_and_undo_restores_it() {
    let doc = SceneDocument::parse("test.toml", SCENE, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    h.state().worker.send(Command::Step(50));
    h.state().worker.sync();

    h.get_by_role_and_label(Role::Slider, "linear drag").set_value_accesskit(2.0);
    h.run_steps(2);
    let value = h.state().doc.get(&drag_path()).and_then(toml_edit::Value::as_float);
    assert_eq!(value, Some(2.0), "the document holds the new value");
    let edited = h.state().doc.text();
    assert!(edited.contains("linear_drag = 2.0   # the knob under test"), "comments kept: {edited}");

    h.state().worker.send(Command::Step(40));
    assert_eq!(positions(h.state()), reference(SCENE, &edited, 50, 40), "the next steps run with the new drag");
    assert_ne!(positions(h.state()), reference(SCENE, SCENE, 50, 40), "and differ from the unedited run");

    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(h.state().doc.text(), SCENE, "undo restores the text");
    h.state().worker.send(Command::Restart);
    h.state().worker.send(Command::Step(30));
    let mut plain = motes_scene::load_str("s", SCENE, None).unwrap().system;
    for _ in 0..30 {
        plain.step().unwrap();
    }
    let expect: Vec<[u32; 3]> =
        plain.particles().positions().iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect();
    assert_eq!(positions(h.state()), expect, "and the simulation runs the original scene again");

    h.get_by_label("Redo").click();
    h.run_steps(2);
    assert_eq!(h.state().doc.text(), edited);
}

#[test]
fn issue_7_save_writes_a_scene_that_loads_back_the_same() {
    let dir = std::env::temp_dir().join(format!("motes-view-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let doc = SceneDocument::parse("test.toml", SCENE, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    h.get_by_role_and_label(Role::Slider, "rate").set_value_accesskit(650.0);
    h.run_steps(2);
    let path = dir.join("saved.toml");
    h.state_mut().save_path_set(&path);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let saved = std::fs::read_to_string(&path).unwrap();
    assert_eq!(saved, h.state().doc.text());
    assert!(!h.state().doc.dirty);
    let leftovers: Vec<_> =
        std::fs::read_dir(&dir).unwrap().filter_map(Result::ok).filter(|e| e.file_name() != "saved.toml").collect();
    assert!(leftovers.is_empty(), "nothing half-written is left: {leftovers:?}");
    // Loads back to exactly the scene the window runs: the file from disk, stepped on its own,
    // gives the bits the window's simulation gives after a restart.
    let reloaded = motes_scene::load(path.to_str().unwrap()).unwrap();
    assert_eq!(reloaded.system.emitters[0].rate.eval(0.0), 650.0);
    h.state().worker.send(Command::Restart);
    h.state().worker.send(Command::Step(60));
    assert_eq!(positions(h.state()), run_plain(&saved, 60));
    assert_ne!(run_plain(&saved, 60), run_plain(SCENE, 60), "the edit is in the file");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every built-in scene survives the editor's document: saved unedited, it is the same text.
#[test]
fn issue_7_every_builtin_scene_round_trips_through_the_document() {
    for (name, _, text) in motes_scene::BUILTIN {
        let doc = SceneDocument::parse(name, text, None).unwrap();
        assert_eq!(doc.text(), *text, "{name}");
    }
}

#[test]
fn issue_7_a_hand_edited_file_is_reloaded_and_its_errors_shown_with_line_and_column() {
    let dir = std::env::temp_dir().join(format!("motes-view-watch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.toml");
    std::fs::write(&path, SCENE).unwrap();
    let doc = motes_view::open_document(path.to_str().unwrap()).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    std::thread::sleep(std::time::Duration::from_millis(1100));
    std::fs::write(&path, SCENE.replace("rate = 400", "rate = -5")).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    h.run_steps(2);
    let err = h.state().load_error.clone().expect("the bad file is reported");
    assert!(err.contains("scene.toml:10:8"), "{err}");
    h.get_by_label_contains("scene.toml:10:8");
    std::thread::sleep(std::time::Duration::from_millis(1100));
    std::fs::write(&path, SCENE.replace("rate = 400", "rate = 800")).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    h.run_steps(2);
    assert!(h.state().load_error.is_none());
    assert!(h.state().doc.text().contains("rate = 800"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn issue_7_particles_c_keys_switch_gravity_restitution_and_repulsion() {
    let doc = motes_view::open_document("box").unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    let gravity = vec![Seg::Key("force".into()), Seg::Index(0), Seg::Key("gravity".into())];
    let text = |h: &Harness<'_, ViewerApp>| {
        let mut v = h.state().doc.get(&gravity).cloned();
        v.as_mut().map(|v| {
            v.decor_mut().clear();
            v.to_string()
        })
    };
    assert_eq!(text(&h), Some("[0, -1, 0]".to_string()));
    h.key_press(eframe::egui::Key::G);
    h.run_steps(2);
    assert_eq!(text(&h), Some("[0, 0, 0]".to_string()));
    // The simulation runs without gravity from here: the same bits as the edited text.
    let box_text = motes_scene::builtin("box").unwrap();
    h.state().worker.send(Command::Step(30));
    assert_eq!(positions(h.state()), reference(box_text, &h.state().doc.text(), 0, 30));
    h.key_press(eframe::egui::Key::G);
    h.run_steps(2);
    assert_eq!(text(&h), Some("[0, -1, 0]".to_string()));

    h.key_press(eframe::egui::Key::E);
    h.run_steps(2);
    assert!(h.state().doc.text().contains("resilience = 0.0"));
    h.key_press(eframe::egui::Key::E);
    h.run_steps(2);
    assert!(h.state().doc.text().contains("resilience = 0.9"));

    h.key_press(eframe::egui::Key::P);
    h.run_steps(2);
    assert!(h.state().doc.text().contains("inverse_square"));
    h.state().worker.sync();
    assert!(h.state().load_error.is_none());
    h.key_press(eframe::egui::Key::P);
    h.run_steps(2);
    assert!(!h.state().doc.text().contains("inverse_square"));

    // More particles: the box's burst doubles (and the capacity), and the scene restarts.
    h.key_press(eframe::egui::Key::Plus);
    h.run_steps(2);
    assert!(h.state().doc.text().contains("count = 2000"), "{}", h.state().doc.text());
    h.state().worker.send(Command::Step(1));
    h.state().worker.sync();
    assert_eq!(h.state().worker.with_frame(|f| f.positions.len()), 2000);
    h.key_press(eframe::egui::Key::Minus);
    h.run_steps(2);
    h.state().worker.send(Command::Step(1));
    h.state().worker.sync();
    assert_eq!(h.state().worker.with_frame(|f| f.positions.len()), 1000);
    // Speed: faster and slower.
    h.key_press(eframe::egui::Key::Period);
    h.run_steps(1);
    h.state().worker.sync();
    assert!((h.state().worker.status().speed - 1.5).abs() < 1e-6);
    // One undo step per key press: undoing "fewer" gives "more" back whole.
    h.state_mut().undo();
    assert!(h.state().doc.text().contains("count = 2000") && h.state().doc.text().contains("capacity = 2000"));
}

/// After seeking back past an edit, running forward replays the edit at its time: one history.
#[test]
fn issue_7_a_seek_across_an_edit_replays_it() {
    let doc = SceneDocument::parse("test.toml", SCENE, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    h.state().worker.send(Command::Step(130));
    h.get_by_role_and_label(Role::Slider, "linear drag").set_value_accesskit(2.0);
    h.run_steps(2);
    let edited = h.state().doc.text();
    h.state().worker.send(Command::Step(70));
    let at_2 = positions(h.state());
    assert_eq!(at_2, reference(SCENE, &edited, 130, 70));
    let w = &h.state().worker;
    w.send(Command::Seek(0.6));
    assert_eq!(positions(h.state()), run_plain(SCENE, 60), "before the edit: the scene as it was");
    w.send(Command::Seek(2.0));
    assert_eq!(positions(h.state()), at_2, "past it: the edit replayed at 1.3 s");
    w.send(Command::Seek(1.7));
    assert_eq!(positions(h.state()), reference(SCENE, &edited, 130, 40));
    assert!(w.status().seek.contains("checkpoint"), "{}", w.status().seek);
}

fn run_plain(text: &str, steps: u32) -> Vec<[u32; 3]> {
    let mut sys = motes_scene::load_str("s", text, None).unwrap().system;
    for _ in 0..steps {
        sys.step().unwrap();
    }
    sys.particles().positions().iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect()
}

/// A seek lands on the same particles as a straight run, from a checkpoint or from the start,
/// and says which.
#[test]
fn issue_7_seeking_back_restores_a_checkpoint_or_reruns_and_lands_on_the_same_bits() {
    let doc = SceneDocument::parse("test.toml", SCENE, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let h = harness(app);
    let w = &h.state().worker;
    w.send(Command::Step(150));
    w.send(Command::Seek(1.2));
    assert_eq!(positions(h.state()), run_plain(SCENE, 120));
    assert!(
        w.status().seek.contains("from the checkpoint at 1.00 s"),
        "{} {:?}",
        w.status().seek,
        w.status().checkpoints
    );
    w.send(Command::Seek(0.5));
    assert_eq!(positions(h.state()), run_plain(SCENE, 50));
    assert!(w.status().seek.contains("re-ran from the start"), "{}", w.status().seek);
    w.send(Command::Seek(0.8));
    assert_eq!(positions(h.state()), run_plain(SCENE, 80));
    assert!(w.status().seek.contains("stepped on"), "{}", w.status().seek);
}

/// Forces and emitters are added from the templates and removed, and the simulation follows.
#[test]
fn issue_7_forces_and_emitters_are_added_and_removed_from_the_panel() {
    let doc = SceneDocument::parse("test.toml", SCENE, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    h.get_by_label("+ add force").click_accesskit();
    h.run_steps(4);
    h.get_by_label("vortex").click_accesskit();
    h.run_steps(2);
    assert!(h.state().doc.text().contains("[[force]]\nvortex = {"), "{}", h.state().doc.text());
    assert!(h.state().load_error.is_none());
    let forces = motes_scene::load_str("t", &h.state().doc.text(), None).unwrap().system.forces.len();
    assert_eq!(forces, 3);

    h.get_by_label("+ add emitter").click_accesskit();
    h.run_steps(2);
    h.get_by_label("sphere").click_accesskit();
    h.run_steps(2);
    let emitters = motes_scene::load_str("t", &h.state().doc.text(), None).unwrap().system.emitters.len();
    assert_eq!(emitters, 2);
    let with_both = h.state().doc.text();
    h.state().worker.send(Command::Step(20));
    // The running system has the vortex and both emitters: the same bits as the edited text
    // stepped on its own (the edits came at time 0).
    assert_eq!(positions(h.state()), run_plain(&with_both, 20));

    // Remove the linear drag (force 2): the third "remove" button from the top is force 2's
    // (emitter 1, force 1, force 2, ...).
    let removes = h.get_all_by_label("remove").count();
    assert!(removes >= 4, "{removes}");
    h.get_all_by_label("remove").nth(2).unwrap().click_accesskit();
    h.run_steps(2);
    let text = h.state().doc.text();
    assert!(!text.contains("linear_drag"), "{text}");
    assert!(text.contains("vortex"));
    h.state().worker.send(Command::Step(20));
    assert_eq!(positions(h.state()), reference(&with_both, &text, 20, 20), "and the drag is gone from the simulation");
}

/// The window does not wait for the simulation: with steps far slower than a frame, frames
/// keep coming.
#[test]
fn issue_7_the_interface_does_not_wait_for_a_slow_simulation() {
    let slow = r#"
[simulation]
dt = 0.01
capacity = 300000
[[emitter]]
shape = { sphere = { radius = 1.0 } }
bursts = [{ time = 0, count = 300000 }]
lifetime = 100.0
[[force]]
curl_noise = { amplitude = 1.0, frequency = 0.5 }
"#;
    let doc = SceneDocument::parse("slow.toml", slow, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    h.state().worker.send(Command::Play);
    std::thread::sleep(std::time::Duration::from_millis(200));
    let started = std::time::Instant::now();
    let frames = 10;
    for _ in 0..frames {
        h.step();
    }
    let per_frame = started.elapsed().as_secs_f64() / frames as f64;
    h.state().worker.send(Command::Pause);
    h.state().worker.sync();
    let samples = h.state().worker.take_samples();
    let step = samples.iter().map(|s| s.step_seconds).sum::<f64>() / samples.len().max(1) as f64;
    assert!(!samples.is_empty());
    assert!(per_frame < step, "a frame took {per_frame:.3} s, a step {step:.3} s: the window waited");
}

/// Issue 23: keys read as words with their documentation as tooltips, vectors label their
/// components, colour stops can be placed at ages, and playback loops.
#[test]
fn issue_23_the_panel_speaks_words_labels_components_and_loops() {
    let text = SCENE.replace(
        "[[emitter]]\nname = \"jet\"",
        "[[emitter]]\nname = \"jet\"\nspread_deg = 30\ncolor_over_life = [[0, \"#ffffff\"], [0.25, \"#ff8800\"], [1, \"#33000000\"]]\nposition = [1, 2, 3]",
    );
    assert_ne!(text, SCENE);
    let doc = SceneDocument::parse("test.toml", &text, None).unwrap();
    let app = ViewerApp::new(doc, None, false).unwrap();
    let mut h = harness(app);
    for words in ["spread", "colour over life", "linear drag", "loop"] {
        assert!(h.query_all_by_label(words).next().is_some(), "no control labelled {words:?}");
    }
    assert!(h.query_all_by_label("spread_deg").next().is_none(), "raw key names are not labels");
    // The three components of a vector are told apart.
    for axis in ["x 1.0", "y 2.0", "z 3.0"] {
        assert!(h.query_all_by_value(axis).next().is_some(), "no field {axis:?}");
    }
    // Keyed stops load, and the gradient shows one handle per stop.
    assert!(h.state().load_error.is_none(), "{:?}", h.state().load_error);
    let scene = motes_scene::load_str("t", &text, None).unwrap();
    let Some(motes::Curve::Keys(keys)) = &scene.system.emitters[0].over_life.color else { panic!("a keyed ramp") };
    assert_eq!(keys.iter().map(|k| k.t).collect::<Vec<_>>(), [0.0, 0.25, 1.0]);
    h.run_steps(1);
}
