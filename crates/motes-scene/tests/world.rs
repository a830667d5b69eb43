//! Issue 17's colliders and props from scene files: every new kind loads, mesh files (OBJ and
//! PLY) and height-field images are read, and bad ones are errors that name the file and say
//! what is wrong, at the key's place.

use motes::{ColliderShape, Primitive, Vec3};
use std::path::PathBuf;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motes-world-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CUBE_OBJ: &str = "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n\
f 1 3 4 2\nf 5 6 8 7\nf 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\n";

fn png(path: &std::path::Path, color: png::ColorType, depth: png::BitDepth, w: u32, h: u32, data: &[u8]) {
    let f = std::fs::File::create(path).unwrap();
    let mut e = png::Encoder::new(std::io::BufWriter::new(f), w, h);
    e.set_color(color);
    e.set_depth(depth);
    e.write_header().unwrap().write_image_data(data).unwrap();
}

#[test]
fn issue_17_every_new_collider_kind_loads_with_its_placement_and_motion() {
    let text = r#"
[[collider]]
capsule = { a = [0, 0, 0], b = [0, 1, 0], radius = 0.2, resilience = 0.3 }
[[collider]]
cylinder = { radius = 0.5, top_radius = 0, height = 1 }
position = [1, 0, 0]
[[collider]]
torus = { major = 1, minor = 0.2, friction = 0.4 }
rotation = { axis = [1, 0, 0], angle_deg = 90 }
spin = { axis = [0, 0, 1], deg_per_s = 360 }
[[collider]]
height_field = { noise = { frequency = 0.2, octaves = 4, seed = 3 }, size = [10, 8], heights = [-1, 2], resolution = 33 }
[[collider]]
height_field = { formula = "ripples", amplitude = 0.2, size = [4, 4] }
[[collider]]
mesh = { file = "builtin:house", kill = true }
position = [{ t = 0, value = [0, 0, 0] }, { t = 2, value = [4, 0, 0] }]
"#;
    let s = motes_scene::load_str("t.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    let c = &s.system.colliders;
    assert_eq!(c.len(), 6);
    assert!(matches!(c[0].shape, ColliderShape::Primitive(Primitive::Capsule { radius: 0.2, .. })));
    assert_eq!(c[0].resilience, 0.3);
    assert!(matches!(c[1].shape, ColliderShape::Primitive(Primitive::Cylinder { top_radius: 0.0, .. })));
    assert_eq!(c[1].pose(0.0).translation, Vec3::X);
    let m = c[2].motion.as_ref().unwrap();
    assert!(m.is_moving() && (m.spin.z - std::f32::consts::TAU).abs() < 1e-5);
    let ColliderShape::HeightField(f) = &c[3].shape else { panic!() };
    assert_eq!((f.nx, f.nz), (33, 33));
    let (lo, hi) = f.heights.iter().fold((f32::MAX, f32::MIN), |(a, b), h| (a.min(*h), b.max(*h)));
    assert_eq!((lo, hi), (-1.0, 2.0), "noise spread over heights = [-1, 2]");
    let ColliderShape::Mesh(house) = &c[5].shape else { panic!() };
    assert!(house.is_solid() && c[5].kill);
    assert_eq!(c[5].pose(1.0).translation, Vec3::new(2.0, 0.0, 0.0));
}

#[test]
fn issue_17_obj_and_ply_meshes_load_as_colliders_and_props() {
    let dir = temp_dir("meshes");
    std::fs::write(dir.join("cube.obj"), CUBE_OBJ).unwrap();
    let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 0 1\n0 0 1\n3 0 2 1\n3 0 3 2\n";
    std::fs::write(dir.join("sheet.ply"), ply).unwrap();
    let text = r#"
[[collider]]
mesh = { file = "cube.obj" }
[[collider]]
mesh = { file = "sheet.ply", solid = false }
[[prop]]
mesh = { file = "cube.obj" }
position = [0, 3, 0]
collide = true
"#;
    let s = motes_scene::load_str("t.toml", text, Some(dir.clone())).unwrap_or_else(|e| panic!("{}", e.plain()));
    let c = &s.system.colliders;
    assert_eq!(c.len(), 3, "two colliders and the prop's own");
    let ColliderShape::Mesh(cube) = &c[0].shape else { panic!() };
    assert_eq!(cube.triangles().len(), 12, "quads are split into triangles");
    assert!(cube.contains(Vec3::ZERO));
    let ColliderShape::Mesh(sheet) = &c[1].shape else { panic!() };
    assert!(!sheet.is_solid() && sheet.triangles().len() == 2);
    // The prop's collider is the prop's shape where the prop is.
    assert!(c[2].signed_distance_at(Vec3::new(0.0, 3.0, 0.0), 0.0) < 0.0);
    assert!(c[2].signed_distance_at(Vec3::ZERO, 0.0) > 0.0);
    assert!(matches!(s.props[0].shape, motes_scene::PropShape::Mesh(_)));
}

#[test]
fn issue_17_a_grey_png_is_a_height_field_and_a_colour_one_is_refused() {
    let dir = temp_dir("png");
    // 3 × 2 grey, 8 bits: black, mid, white / white, mid, black.
    png(&dir.join("grey.png"), png::ColorType::Grayscale, png::BitDepth::Eight, 3, 2, &[0, 128, 255, 255, 128, 0]);
    // 2 × 2 grey, 16 bits.
    png(
        &dir.join("grey16.png"),
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        2,
        2,
        &[0, 0, 255, 255, 0, 0, 255, 255],
    );
    png(&dir.join("rgb.png"), png::ColorType::Rgb, png::BitDepth::Eight, 2, 2, &[0; 12]);
    let text = "[[collider]]\nheight_field = { image = \"grey.png\", size = [2, 1], heights = [0, 10] }\n\
[[collider]]\nheight_field = { image = \"grey16.png\", size = [1, 1], heights = [1, 2] }\n";
    let s = motes_scene::load_str("t.toml", text, Some(dir.clone())).unwrap_or_else(|e| panic!("{}", e.plain()));
    let ColliderShape::HeightField(f) = &s.system.colliders[0].shape else { panic!() };
    assert_eq!((f.nx, f.nz), (3, 2));
    assert_eq!(f.heights[0], 0.0);
    assert_eq!(f.heights[2], 10.0);
    assert!((f.heights[1] - 10.0 * 128.0 / 255.0).abs() < 1e-5);
    // The footprint is centred on the collider's position: x from −1 to 1.
    assert!((f.height_at(1.0, -0.5) - 10.0).abs() < 1e-5);
    let ColliderShape::HeightField(g) = &s.system.colliders[1].shape else { panic!() };
    assert_eq!(g.heights, vec![1.0, 2.0, 1.0, 2.0]);
    let e = motes_scene::load_str(
        "t.toml",
        "[[collider]]\nheight_field = { image = \"rgb.png\", size = [1, 1] }\n",
        Some(dir.clone()),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("t.toml:2:") && msg.contains("rgb.png") && msg.contains("not grey-scale"), "{msg}");
    assert!(e.findings[0].help.as_deref().unwrap_or("").contains("grey-scale PNG"));
}

#[test]
fn issue_17_bad_meshes_are_errors_naming_the_file_and_the_fault() {
    let dir = temp_dir("bad");
    // An open box (one face missing), a file that is not OBJ, a face past the vertices.
    let open: String = CUBE_OBJ.lines().take(13).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("open.obj"), open).unwrap();
    std::fs::write(dir.join("broken.obj"), "v 0 0 0\nf 1 2 x\n").unwrap();
    std::fs::write(dir.join("cloud.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n").unwrap();
    std::fs::write(dir.join("mesh.stl"), "solid\n").unwrap();
    for (file, extra, says) in [
        ("missing.obj", "", "does not exist"),
        ("open.obj", "", "not closed"),
        ("broken.obj", "", "not a readable OBJ file"),
        ("cloud.ply", "", "no `face` element"),
        ("mesh.stl", "", "neither .obj nor .ply"),
        ("builtin:teapot", "", "no built-in mesh"),
    ] {
        let text = format!("[[collider]]\nmesh = {{ file = \"{file}\"{extra} }}\n");
        let e = motes_scene::load_str("t.toml", &text, Some(dir.clone())).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("t.toml:2:") && msg.contains(says), "{file}: {msg}");
    }
    // The open box is a fine two-sided sheet, and the hint says so.
    let text = "[[collider]]\nmesh = { file = \"open.obj\" }\n";
    let e = motes_scene::load_str("t.toml", text, Some(dir.clone())).unwrap_err();
    assert!(e.findings[0].help.as_deref().unwrap_or("").contains("solid = false"));
    let text = "[[collider]]\nmesh = { file = \"open.obj\", solid = false }\n";
    motes_scene::load_str("t.toml", text, Some(dir)).unwrap();
}

#[test]
fn issue_17_bad_height_fields_and_primitives_are_errors_at_their_place() {
    for (body, says) in [
        ("height_field = { size = [4, 4] }", "exactly one of image, noise or formula"),
        ("height_field = { formula = \"dome\", size = [4, 4] }", "no height formula \"dome\""),
        ("height_field = { formula = \"hill\", size = [0, 4] }", "two positive lengths"),
        ("height_field = { noise = { frequency = 0.1 }, size = [4, 4], resolution = 100000 }", "between 2 and 2049"),
        ("height_field = { noise = { frequency = 0.1 }, size = [4, 4], heights = [3, 1] }", "low below high"),
        ("torus = { major = 0.2, minor = 0.5 }", "thinner than its ring"),
        ("capsule = { b = [0, 1, 0], radius = -1 }", "capsule radius"),
    ] {
        let e = motes_scene::load_str("t.toml", &format!("[[collider]]\n{body}\n"), None).unwrap_err().to_string();
        assert!(e.contains("t.toml:2:") && e.contains(says), "{body}: {e}");
    }
    let e = motes_scene::load_str("t.toml", "[[collider]]\ntorus = { major = 1, minor = 0.1 }\nscale = 0\n", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("scale must be above 0"), "{e}");
}

#[test]
fn issue_17_a_penalty_contact_loads_on_a_collider_and_a_prop() {
    let text = "[[collider]]\nplane = { normal = [0, 1, 0] }\npenalty = { stiffness = 500, damping = 2, reach = 0.01 }\n\
[[prop]]\nmesh = { sphere = { radius = 1 } }\ncollider = { penalty = { stiffness = 100 } }\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    let p = s.system.colliders[0].penalty.unwrap();
    assert_eq!((p.stiffness, p.damping, p.reach), (500.0, 2.0, 0.01));
    assert_eq!(s.system.colliders[1].penalty.unwrap().stiffness, 100.0);
    let e = motes_scene::load_str(
        "t.toml",
        "[[collider]]\nplane = { normal = [0, 1, 0] }\npenalty = { stiffness = -5 }\n",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("t.toml:3:") && e.contains("penalty stiffness"), "{e}");
}

#[test]
fn issue_17_emitters_draw_from_mesh_surfaces_volumes_and_height_fields() {
    let text = "[[emitter]]\nshape = { mesh = { file = \"builtin:bowl\" } }\n\
[[emitter]]\nshape = { mesh = { file = \"builtin:cube\", volume = true } }\n\
[[emitter]]\nshape = { height_field = { formula = \"hill\", size = [4, 4], resolution = 17 } }\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    let shapes: Vec<_> = s.system.emitters.iter().map(|e| e.shape.clone()).collect();
    let motes::Shape::Mesh(bowl) = &shapes[0] else { panic!() };
    assert!(!bowl.is_volume() && bowl.triangles() > 100);
    let motes::Shape::Mesh(cube) = &shapes[1] else { panic!() };
    assert!(cube.is_volume());
    let motes::Shape::Mesh(hill) = &shapes[2] else { panic!() };
    assert_eq!(hill.triangles(), 2 * 16 * 16);
    let e = motes_scene::load_str("t.toml", "[[emitter]]\nshape = { mesh = { file = \"nope.obj\" } }\n", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.toml:2:") && e.contains("does not exist"), "{e}");
}

#[test]
fn issue_17_a_mesh_baked_into_a_distance_grid_collides_by_its_distance() {
    let s = motes_scene::load_str("t.toml", "[[collider]]\nmesh = { file = \"builtin:bowl\", sdf = 48 }\n", None)
        .unwrap_or_else(|e| panic!("{}", e.plain()));
    let ColliderShape::Sdf(g) = &s.system.colliders[0].shape else { panic!("not a grid") };
    // The bowl's wall 8 cm thick at its bottom: inside at y = 0.04 on the axis, outside above.
    assert!(g.distance(Vec3::new(0.0, 0.04, 0.0)) < 0.0 && g.distance(Vec3::new(0.0, 0.3, 0.0)) > 0.0);
    for (body, says) in [
        ("mesh = { file = \"builtin:bowl\", sdf = 1000 }", "4 to 256"),
        ("mesh = { file = \"builtin:bowl\", sdf = 16, solid = false }", "needs a closed mesh"),
    ] {
        let e = motes_scene::load_str("t.toml", &format!("[[collider]]\n{body}\n"), None).unwrap_err().to_string();
        assert!(e.contains("t.toml:2:") && e.contains(says), "{body}: {e}");
    }
}

#[test]
fn issue_17_lecture_001_surfaces_are_props_that_collide_as_themselves() {
    let s = motes_scene::load("surfaces").unwrap_or_else(|e| panic!("{}", e.plain()));
    assert_eq!(s.props.len(), 12);
    // One collider per prop, plus the ground; the Platonic solids are solid, the strips sheets.
    assert_eq!(s.system.colliders.len(), 13);
    let solid: Vec<bool> = s.system.colliders[1..]
        .iter()
        .map(|c| match &c.shape {
            ColliderShape::Mesh(m) => m.is_solid(),
            _ => panic!("a procedural prop collides as its triangles"),
        })
        .collect();
    assert!(!solid[1], "the Möbius strip has no inside");
    assert!(solid[7..].iter().all(|s| *s), "the Platonic solids close up");
    for (body, says) in [
        ("platonic = { solid = \"teapot\", radius = 1 }", "no Platonic solid \"teapot\""),
        ("revolution = { profile = [[1, 0]] }", "two or more [radius, height] points"),
        ("tube = { points = [[0, 0, 0]], radius = 0.1 }", "two or more finite points"),
        ("mobius = { radius = 1, width = -1 }", "the width"),
    ] {
        let e =
            motes_scene::load_str("t.toml", &format!("[[prop]]\nmesh = {{ {body} }}\n"), None).unwrap_err().to_string();
        assert!(e.contains("t.toml:2:") && e.contains(says), "{body}: {e}");
    }
}

#[test]
fn issue_17_hostile_numbers_in_new_shapes_are_errors_not_panics() {
    for body in [
        "[[collider]]\nheight_field = { noise = { frequency = 0.1 }, size = [4, 4], heights = [-3e38, 3e38] }",
        "[[collider]]\nheight_field = { formula = \"hill\", size = [4, 4], width = 1e-30 }",
        "[[collider]]\nheight_field = { formula = \"ripples\", size = [1e20, 1e20] }",
        "[[prop]]\nmesh = { ribbon_candy = { radius = 1, height = 1, amplitude = nan } }\ncollide = true",
        "[[prop]]\nmesh = { double_helix = { radius = 1, height = 1, turns = inf } }\ncollide = true",
        "[[prop]]\nmesh = { coons = { corners = [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]], bulge = [nan, 0, 0, 0] } }\ncollide = true",
        "[[collider]]\nmesh = { file = \"builtin:cube\", solid = false }\npenalty = { stiffness = 10 }",
    ] {
        let r = std::panic::catch_unwind(|| motes_scene::load_str("t.toml", body, None));
        let result = r.unwrap_or_else(|_| panic!("panicked on\n{body}"));
        assert!(result.is_err(), "accepted\n{body}");
    }
}

#[test]
fn issue_17_noise_finer_than_the_grid_is_a_warning() {
    let s = motes_scene::load_str(
        "t.toml",
        "[[collider]]\nheight_field = { noise = { frequency = 1e37 }, size = [4, 4] }\n",
        None,
    )
    .unwrap_or_else(|e| panic!("{}", e.plain()));
    let w = s.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>().join("; ");
    assert!(w.contains("finer than the grid"), "{w}");
}

#[test]
fn issue_17_a_still_placement_is_baked_into_meshes_and_height_fields() {
    let text = "[[collider]]\nmesh = { file = \"builtin:cube\" }\nposition = [0, 5, 0]\n\
[[collider]]\nheight_field = { formula = \"hill\", size = [4, 4] }\nposition = [10, 1, 0]\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    let c = &s.system.colliders;
    assert!(c[0].motion.is_none() && c[1].motion.is_none(), "baked, no motion left");
    let ColliderShape::Mesh(m) = &c[0].shape else { panic!() };
    assert!(m.contains(Vec3::new(0.0, 5.0, 0.0)) && !m.contains(Vec3::ZERO));
    let ColliderShape::HeightField(f) = &c[1].shape else { panic!() };
    assert!(f.covers(10.0, 0.0) && (f.height_at(10.0, 0.0) - 2.0).abs() < 1e-3);
}

#[test]
fn issue_17_mesh_emitters_take_vertex_colours_from_obj_and_ply_files() {
    let dir = temp_dir("colours");
    // A square in y = 0, red on its x = 0 edge and blue on its x = 1 edge (sRGB in the files).
    std::fs::write(
        dir.join("sq.obj"),
        "v 0 0 0 1 0 0\nv 1 0 0 0 0 1\nv 1 0 1 0 0 1\nv 0 0 1 1 0 0\nf 1 3 2\nf 1 4 3\n",
    )
    .unwrap();
    let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n0 0 0 255 0 0\n1 0 0 0 0 255\n1 0 1 0 0 255\n0 0 1 255 0 0\n4 0 3 2 1\n";
    std::fs::write(dir.join("sq.ply"), ply).unwrap();
    for file in ["sq.obj", "sq.ply"] {
        let text = format!(
            "[simulation]\ndt = 0.01\n[[emitter]]\nshape = {{ mesh = {{ file = \"{file}\", colors = true }} }}\nbursts = [{{ count = 4000 }}]\nspeed = 0\nlifetime = 5\n"
        );
        let mut s = motes_scene::load_str("t.toml", &text, Some(dir.clone()))
            .unwrap_or_else(|e| panic!("{file}: {}", e.plain()));
        s.system.step().unwrap();
        let p = s.system.particles();
        assert_eq!(p.len(), 4000);
        for (x, c) in p.positions().iter().zip(p.colors()) {
            // Linear interpolation of linear red (1, 0, 0) and blue (0, 0, 1) across x.
            assert!((c.x - (1.0 - x.x)).abs() < 1e-4 && (c.z - x.x).abs() < 1e-4 && c.y == 0.0, "{file}: {c} at {x}");
        }
    }
    // Asking for colours a file does not have is an error at the key.
    std::fs::write(dir.join("plain.obj"), "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n").unwrap();
    let e = motes_scene::load_str(
        "t.toml",
        "[[emitter]]\nshape = { mesh = { file = \"plain.obj\", colors = true } }\n",
        Some(dir),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("t.toml:2:") && e.contains("no vertex colours"), "{e}");
}

#[test]
fn issue_18_per_metre_loads_and_warns_on_a_still_emitter() {
    let text = "[[emitter]]\nposition = [{ t = 0, value = [0, 0, 0] }, { t = 1, value = [2, 0, 0] }]\nper_metre = 50\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    assert_eq!(s.system.emitters[0].per_metre, 50.0);
    assert!(!s.warnings.iter().any(|w| w.message.contains("does not move")));
    let s = motes_scene::load_str("t.toml", "[[emitter]]\nper_metre = 50\n", None).unwrap();
    assert!(s.warnings.iter().any(|w| w.message.contains("does not move")));
    let e = motes_scene::load_str("t.toml", "[[emitter]]\nper_metre = -1\n", None).unwrap_err().to_string();
    assert!(e.contains("t.toml:2:") && e.contains("per_metre"), "{e}");
}
