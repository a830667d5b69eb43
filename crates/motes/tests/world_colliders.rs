//! The world to collide with (issue 17): height fields, triangle meshes, signed-distance
//! primitives, placed and moving colliders. Showers that never leave a particle inside,
//! impacts against closed forms, and the relative-velocity law of a moving paddle.

mod common;
use common::{run, single};
use motes::prelude::*;
use motes::tri_mesh::box_mesh;
use motes::{DVec3, HeightField, Motion, Primitive, TriMesh, Vec2};
use std::sync::Arc;

const G: Vec3 = Vec3::new(0.0, -9.81, 0.0);

/// A shower from a disk above, `steps` steps, asserting after each that no particle is inside
/// any of `inside` (world-space tests), and that it collided a lot.
fn shower(colliders: Vec<Collider>, inside: &dyn Fn(Vec3, f32) -> Option<String>, speed: f32, steps: usize, seed: u64) {
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed, capacity: 4096, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Disk { radius: 0.8 },
        transform: AnimatedTransform::at(Vec3::new(0.0, 1.5, 0.0)),
        direction: Direction::Axis(-Vec3::Y),
        spread: 0.5,
        speed: Distribution::uniform(speed, speed * 0.5),
        rate: 300.0.into(),
        lifetime: Distribution::uniform(0.8, 0.2),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders = colliders;
    let mut collisions = 0usize;
    for step in 0..steps {
        collisions += sys.step().unwrap().collisions;
        let t = sys.time() as f32;
        for (i, p) in sys.particles().positions().iter().enumerate() {
            if let Some(why) = inside(*p, t) {
                panic!("step {step}: particle {} at {p} is {why}", sys.particles().ids()[i]);
            }
        }
    }
    assert!(collisions > steps / 10, "a dense shower collides a lot; got {collisions}");
}

fn floor() -> Collider {
    Collider::new(ColliderShape::Plane { point: Vec3::new(0.0, -0.5, 0.0), normal: Vec3::Y })
}

fn fbm_field() -> Arc<HeightField> {
    Arc::new(HeightField::from_fn(Vec3::new(-1.0, -0.2, -1.0), Vec2::new(2.0, 2.0), 33, 33, |x, z| {
        0.25 + 0.3 * HeightField::fbm(x, z, 1.5, 4, 0.5, 9)
    }))
}

#[test]
fn dense_fast_shower_onto_a_fractal_height_field_never_goes_under_it() {
    let f = fbm_field();
    let c = Collider { resilience: 0.6, friction: 0.2, ..Collider::new(ColliderShape::HeightField(f.clone())) };
    // Fast drops (up to 45 m/s: 4.5 cells per step) never end under the surface.
    shower(
        vec![c, floor()],
        &|p, _| (f.signed_distance(p) < 0.0).then(|| format!("{} m under the terrain", -f.signed_distance(p))),
        30.0,
        100_000,
        3,
    );
}

#[test]
fn dense_shower_onto_a_solid_mesh_beside_a_thin_roof_never_enters_the_solid() {
    let (v, t) = box_mesh(Vec3::new(-0.5, -0.5, -0.3), Vec3::new(0.1, 0.4, 0.3));
    let solid = Arc::new(TriMesh::new(v, t, true).unwrap());
    // A tilted two-sided roof: two triangles of zero thickness, over x in [0.2, 0.8].
    let roof =
        vec![Vec3::new(0.2, 0.3, -0.6), Vec3::new(0.8, 0.6, -0.6), Vec3::new(0.8, 0.6, 0.6), Vec3::new(0.2, 0.3, 0.6)];
    let sheet = Arc::new(TriMesh::new(roof, vec![[0, 2, 1], [0, 3, 2]], false).unwrap());
    let colliders = vec![
        Collider { resilience: 0.5, friction: 0.1, ..Collider::new(ColliderShape::Mesh(solid.clone())) },
        Collider { resilience: 0.3, ..Collider::new(ColliderShape::Mesh(sheet)) },
        floor(),
    ];
    shower(colliders, &|p, _| solid.contains(p).then(|| "inside the solid mesh".to_string()), 25.0, 100_000, 4);
}

#[test]
fn a_roof_stops_rain_nothing_passes_through_it() {
    // Rain straight down onto a two-sided roof larger than the rain: nothing gets below it.
    let roof = vec![
        Vec3::new(-2.0, 0.0, -2.0),
        Vec3::new(2.0, 0.4, -2.0),
        Vec3::new(2.0, 0.4, 2.0),
        Vec3::new(-2.0, 0.0, 2.0),
    ];
    let sheet = Arc::new(TriMesh::new(roof, vec![[0, 2, 1], [0, 3, 2]], false).unwrap());
    let c = Collider { resilience: 0.2, ..Collider::new(ColliderShape::Mesh(sheet)) };
    let plane_y = |x: f32| 0.1 * (x + 2.0);
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed: 8, capacity: 4096, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Disk { radius: 1.0 },
        transform: AnimatedTransform::at(Vec3::new(0.0, 1.0, 0.0)),
        direction: Direction::Axis(-Vec3::Y),
        speed: Distribution::uniform(40.0, 20.0),
        rate: 2000.0.into(),
        lifetime: 0.3.into(),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders.push(c);
    for step in 0..20_000 {
        sys.step().unwrap();
        for p in sys.particles().positions() {
            if p.x.abs() < 1.9 && p.z.abs() < 1.9 {
                assert!(p.y >= plane_y(p.x) - 1e-4, "step {step}: a drop at {p} passed through the roof");
            }
        }
    }
}

#[test]
fn dense_shower_onto_capsule_cone_and_torus_never_enters_them() {
    let shapes = [
        (Primitive::Capsule { a: Vec3::new(-0.6, 0.0, -0.3), b: Vec3::new(-0.2, 0.2, 0.3), radius: 0.15 }, Vec3::ZERO),
        (Primitive::Cylinder { radius: 0.3, top_radius: 0.0, height: 0.6 }, Vec3::new(0.4, -0.5, 0.0)),
        (Primitive::Torus { major: 0.3, minor: 0.08 }, Vec3::new(0.0, 0.3, 0.5)),
        (Primitive::Cylinder { radius: 0.2, top_radius: 0.1, height: 0.3 }, Vec3::new(0.0, -0.5, -0.5)),
    ];
    let mut colliders: Vec<Collider> = shapes
        .iter()
        .map(|(s, at)| {
            Collider { resilience: 0.7, friction: 0.1, ..Collider::new(ColliderShape::Primitive(*s)) }
                .with_motion(Motion { transform: AnimatedTransform::at(*at), ..Default::default() })
        })
        .collect();
    colliders.push(floor());
    shower(
        colliders,
        &|p, _| {
            shapes.iter().find_map(|(s, at)| {
                let d = s.distance(p - *at);
                (d < 0.0).then(|| format!("{} m inside {s:?}", -d))
            })
        },
        20.0,
        100_000,
        5,
    );
}

#[test]
fn drop_onto_a_height_field_hill_hits_at_the_closed_form_time_and_point() {
    // A Gaussian hill sampled on a 5 cm grid; the drop lands inside a triangle, whose plane
    // the surface is there, so the impact is the closed form for that plane.
    let hill = |x: f32, z: f32| 0.5 * (-(x * x + z * z) / 0.5).exp();
    let f = Arc::new(HeightField::from_fn(Vec3::new(-2.0, 0.0, -2.0), Vec2::new(4.0, 4.0), 81, 81, hill));
    let (x, z) = (0.317f32, -0.188f32);
    let y0 = 2.0f32;
    let dt = 1e-3f32;
    let mut sys = single(Vec3::new(x, y0, z), Vec3::ZERO, 1.0, dt, Integrator::Heun, vec![ForceKind::Gravity(G)]);
    sys.colliders.push(Collider { resilience: 1.0, ..Collider::new(ColliderShape::HeightField(f.clone())) });
    let h = f.height_at(x, z) as f64;
    // The sampled surface is within a few millimetres of the formula.
    assert!((h - hill(x, z) as f64).abs() < 3e-3);
    let t_hit = (2.0 * (y0 as f64 - h) / 9.81).sqrt();
    let step_of_hit = (t_hit / dt as f64).floor() as usize;
    run(&mut sys, step_of_hit);
    assert!(sys.events().collisions.is_empty());
    sys.step().unwrap();
    let ev = sys.events().collisions[0];
    let t_event = step_of_hit as f64 * dt as f64 + ev.time as f64;
    // Within the step the path is taken as a straight segment: the time is exact to O(g·Δt²).
    assert!((t_event - t_hit).abs() < 1e-5, "impact at {t_event}, exact {t_hit}");
    assert!((ev.point.y as f64 - h).abs() < 1e-5, "impact height {}, exact {h}", ev.point.y);
    // The normal is the triangle's, exactly, and close to the formula's gradient.
    let n = f.normal_at(x, z);
    assert!((ev.normal - n).length() < 1e-5, "normal {}, triangle {n}", ev.normal);
    let (gx, gz) = (-2.0 * x as f64 / 0.5 * h, -2.0 * z as f64 / 0.5 * h);
    let formula = DVec3::new(-gx, 1.0, -gz).normalize();
    assert!((n.as_dvec3() - formula).length() < 0.1, "triangle normal {n}, formula {formula}");
    let speed = (2.0 * 9.81 * (y0 as f64 - h)).sqrt();
    assert!((ev.normal_speed as f64 - speed * n.y as f64).abs() < 0.01 * speed);
    // An elastic bounce reflects the velocity about the normal.
    let v = sys.particles().velocities()[0];
    let vin = Vec3::new(0.0, -speed as f32, 0.0);
    assert!((v - (vin - 2.0 * vin.dot(n) * n)).length() < 0.02 * speed as f32, "left at {v}");
}

#[test]
fn a_moving_paddle_bats_a_ball_with_the_relative_velocity_law() {
    // A box paddle moving at u = +4 m/s along x; a ball coming at v = −2 m/s. With resilience ε
    // the ball leaves at u − ε·(v − u) along the normal: 4 + 0.8·6 = 8.8 m/s.
    let (v, t) = box_mesh(Vec3::new(-0.1, -0.5, -0.5), Vec3::new(0.1, 0.5, 0.5));
    let paddle = Arc::new(TriMesh::new(v, t, true).unwrap());
    let motion = Motion {
        transform: AnimatedTransform {
            translation: Curve::keys([(0.0, Vec3::new(-1.0, 0.0, 0.0)), (10.0, Vec3::new(39.0, 0.0, 0.0))]),
            ..Default::default()
        },
        ..Default::default()
    };
    for shape in [
        ColliderShape::Mesh(paddle),
        ColliderShape::Box { min: Vec3::new(-0.1, -0.5, -0.5), max: Vec3::new(0.1, 0.5, 0.5), container: false },
    ] {
        let mut sys =
            single(Vec3::new(1.0, 0.1, 0.0), Vec3::new(-2.0, 0.0, 0.0), 1.0, 1e-3, Integrator::SymplecticEuler, vec![]);
        sys.colliders.push(Collider { resilience: 0.8, ..Collider::new(shape.clone()) }.with_motion(motion.clone()));
        let mut hits = 0;
        for _ in 0..600 {
            sys.step().unwrap();
            hits += sys.events().collisions.len();
            let t = sys.time() as f32;
            let p = sys.particles().positions()[0];
            // Never inside the paddle, whose front face is at x = −1 + 4t + 0.1.
            assert!(p.x >= -1.0 + 4.0 * t + 0.1 - 1e-4, "{shape:?}: inside the paddle at t = {t}: {p}");
        }
        assert_eq!(hits, 1, "{shape:?}");
        let v = sys.particles().velocities()[0];
        assert!((v.x - 8.8).abs() < 1e-3 && v.y.abs() < 1e-6, "{shape:?}: left at {v}");
    }
}

#[test]
fn a_collider_that_moves_onto_resting_particles_pushes_them_ahead() {
    // A solid box (analytic, then as a closed mesh) sweeps at 3 m/s through a grid of still
    // particles (no gravity): after every step, none is inside it.
    let half = Vec3::new(0.2, 0.5, 0.5);
    let (v, t) = box_mesh(-half, half);
    let mesh = Arc::new(TriMesh::new(v, t, true).unwrap());
    for shape in [ColliderShape::Box { min: -half, max: half, container: false }, ColliderShape::Mesh(mesh)] {
        let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed: 1, capacity: 4096, ..Default::default() });
        for i in 0..10 {
            for j in 0..10 {
                let p = Vec3::new(0.1 * i as f32, -0.4 + 0.09 * j as f32, 0.0);
                sys.add_particle(NewParticle { position: p, lifetime: f32::INFINITY, ..Default::default() }).unwrap();
            }
        }
        let motion = Motion {
            transform: AnimatedTransform {
                translation: Curve::keys([(0.0, Vec3::new(-0.5, 0.0, 0.0)), (1.0, Vec3::new(2.5, 0.0, 0.0))]),
                ..Default::default()
            },
            ..Default::default()
        };
        sys.colliders.push(Collider { resilience: 0.0, ..Collider::new(shape.clone()) }.with_motion(motion));
        for _ in 0..1000 {
            sys.step().unwrap();
            let cx = -0.5 + 3.0 * sys.time() as f32;
            for p in sys.particles().positions() {
                let q = (*p - Vec3::new(cx, 0.0, 0.0)).abs() - half;
                assert!(q.max_element() >= -1e-4, "{shape:?}: a particle at {p} is inside the box at x = {cx}");
            }
        }
        // Everything the box met was pushed ahead of it, at least at its speed.
        assert!(sys.particles().velocities().iter().all(|v| v.x >= 3.0 - 1e-3), "{shape:?}");
    }
}

#[test]
fn a_spinning_wheel_throws_sparks_off_tangentially() {
    // A grinder wheel (a cylinder of radius 0.3 about z) spinning at ω = 50 rad/s; grit dropped
    // onto its rim with friction leaves with a tangential speed toward ω·R = 15 m/s.
    let wheel = Primitive::Cylinder { radius: 0.3, top_radius: 0.3, height: 0.05 };
    let motion = Motion {
        transform: AnimatedTransform {
            // The cylinder's axis (+Y) turned onto +Z, centred on the origin.
            translation: Curve::Constant(Vec3::new(0.0, 0.0, -0.025)),
            rotation: Curve::Constant(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
            ..Default::default()
        },
        spin: Vec3::new(0.0, 0.0, -50.0),
        frame: None,
    };
    let mut sys = single(
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::ZERO,
        1.0,
        1e-4,
        Integrator::SymplecticEuler,
        vec![ForceKind::Gravity(G)],
    );
    sys.colliders.push(
        Collider { resilience: 0.2, friction: 2.0, ..Collider::new(ColliderShape::Primitive(wheel)) }
            .with_motion(motion),
    );
    // Step to the first impact on the rim's top.
    let mut steps = 0;
    while sys.events().collisions.is_empty() {
        sys.step().unwrap();
        steps += 1;
        assert!(steps < 10_000, "the grit never reached the wheel");
    }
    let ev = sys.events().collisions[0];
    assert!((ev.normal - Vec3::Y).length() < 1e-2, "hit at {} with normal {}", ev.point, ev.normal);
    // Clockwise seen from +z, the rim's top moves toward +x at ω·R = 15 m/s. Coulomb's law
    // limits the tangential impulse to μ times the normal one, (1 + ε)·|v_N|: the grit, at rest
    // along x before, leaves at μ·(1 + ε)·|v_N| toward +x (below the rim's 15 m/s, so it slips).
    let v = sys.particles().velocities()[0];
    let expected = 2.0 * 1.2 * ev.normal_speed;
    assert!((v.x - expected).abs() < 0.02 * expected, "the grit left at {v}, expected v_x = {expected}");
    assert!((v.y - 0.2 * ev.normal_speed).abs() < 0.05, "bounced up at {}", v.y);
}

#[test]
fn a_penalty_contact_stops_a_drop_within_the_spring_penetration_and_gives_it_back() {
    // A ball of 0.2 kg at 3 m/s onto a plane that pushes with k = 2000 N/m from its surface (no
    // reach, no damping), under gravity: energy gives the deepest point, ½kδ² = ½mv² + mgδ.
    let (m, v0, k) = (0.2f64, 3.0f64, 2000.0f64);
    let depth = (m * 9.81 + ((m * 9.81).powi(2) + k * m * v0 * v0).sqrt()) / k;
    for integrator in [Integrator::SymplecticEuler, Integrator::Rk4, Integrator::VelocityVerlet] {
        let mut sys = single(
            Vec3::ZERO,
            Vec3::new(0.0, -v0 as f32, 0.0),
            m as f32,
            1e-4,
            integrator,
            vec![ForceKind::Gravity(G)],
        );
        sys.colliders.push(Collider {
            penalty: Some(motes::Penalty { stiffness: k as f32, damping: 0.0, reach: 0.0 }),
            ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
        });
        let (mut deepest, mut left_at) = (0.0f64, None);
        for _ in 0..1000 {
            let was_in = sys.particles().positions()[0].y < 0.0;
            sys.step().unwrap();
            let (y, v) = (sys.particles().positions()[0].y, sys.particles().velocities()[0].y);
            deepest = deepest.min(y as f64);
            if was_in && y >= 0.0 && left_at.is_none() {
                left_at = Some(v as f64);
            }
            assert!(sys.events().collisions.is_empty(), "a penalty contact is not an exact bounce");
        }
        assert!((-deepest / depth - 1.0).abs() < 0.01, "{integrator:?}: sank {} m, expected {depth}", -deepest);
        // Undamped, it leaves the surface at the speed it came (within the step's error).
        let v = left_at.expect("it came back out");
        assert!((v / v0 - 1.0).abs() < 0.01, "{integrator:?}: left at {v}");
    }
    // With damping it leaves slower, and with a reach it stops above the surface.
    let mut sys = single(
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::ZERO,
        0.2,
        1e-4,
        Integrator::SymplecticEuler,
        vec![ForceKind::Gravity(G)],
    );
    sys.colliders.push(Collider {
        penalty: Some(motes::Penalty { stiffness: 2000.0, damping: 20.0, reach: 0.05 }),
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    run(&mut sys, 30_000);
    // At rest where the spring holds the weight: 0.05 − m·g/k above the plane.
    let y = sys.particles().positions()[0].y;
    assert!((y - (0.05 - 0.2 * 9.81 / 2000.0)).abs() < 1e-4, "rests at {y}");
}

#[test]
fn mesh_emission_is_uniform_by_area_over_triangles_and_leaves_along_their_normals() {
    // A fan of six triangles of areas 1 : 2 : … : 6 in the plane y = 0, wound to face +y.
    let mut v = vec![Vec3::ZERO];
    let mut t = vec![];
    let mut angle = 0.0f32;
    for k in 1..=6 {
        let a0 = Vec3::new(angle.cos(), 0.0, angle.sin()) * 2.0;
        // Triangle area ½·|a0|·|a1|·sin(Δ) = 2·sin(Δ): pick Δ for area k/6 of the largest.
        let d = (k as f32 / 7.0).asin() * 0.9;
        angle += d;
        let a1 = Vec3::new(angle.cos(), 0.0, angle.sin()) * 2.0;
        let i = v.len() as u32;
        v.push(a0);
        v.push(a1);
        t.push([0, i + 1, i]);
    }
    let mesh = TriMesh::new(v, t, false).unwrap();
    let areas = mesh.areas();
    let total: f32 = areas.iter().sum();
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 12, capacity: 70_000, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Mesh(Arc::new(motes::MeshSource::surface(&mesh))),
        direction: Direction::Normal,
        speed: 1.0.into(),
        lifetime: f32::INFINITY.into(),
        bursts: vec![Burst { time: 0.0, count: 60_000, interval: 1.0, cycles: 1 }],
        ..Default::default()
    });
    sys.step().unwrap();
    let mut counts = [0usize; 6];
    for (p, vel) in sys.particles().positions().iter().zip(sys.particles().velocities()) {
        // Back to the birth place (they moved along +y for part of the step).
        let q = Vec3::new(p.x, 0.0, p.z);
        assert!((vel.normalize() - Vec3::Y).length() < 1e-5, "left along {vel}, not the normal");
        let k = (0..6)
            .find(|&k| {
                let ([a, b, c], _) = mesh.triangle(k);
                let inside = |u: Vec3, w: Vec3| (w - u).cross(q - u).y;
                let s = [inside(a, b), inside(b, c), inside(c, a)];
                s.iter().all(|x| *x >= -1e-5) || s.iter().all(|x| *x <= 1e-5)
            })
            .expect("every birth is on a triangle");
        counts[k] += 1;
    }
    let n = 60_000.0;
    let chi2: f64 = (0..6)
        .map(|k| {
            let e = n * (areas[k] / total) as f64;
            (counts[k] as f64 - e).powi(2) / e
        })
        .sum();
    // 5 degrees of freedom: 20.5 at p = 0.001.
    assert!(chi2 < 20.5, "χ² = {chi2} over {counts:?}");
}

#[test]
fn volume_emission_fills_a_closed_mesh_uniformly() {
    let (v, t) = box_mesh(Vec3::new(-1.0, 0.0, -0.5), Vec3::new(1.0, 1.0, 0.5));
    let mesh = Arc::new(TriMesh::new(v, t, true).unwrap());
    let src = motes::MeshSource::volume(mesh.clone());
    let mut rng = motes::rng::Stream::new(4, 0);
    let n = 20_000;
    let mut left = 0;
    for _ in 0..n {
        let (p, _) = src.sample(&mut rng);
        assert!(mesh.contains(p), "{p} is outside");
        left += (p.x < 0.0) as usize;
    }
    // Half the volume is at x < 0: within 4 standard errors.
    let se = (0.25 / n as f64).sqrt();
    assert!((left as f64 / n as f64 - 0.5).abs() < 4.0 * se);
}

#[test]
fn dense_shower_onto_a_baked_distance_grid_never_goes_below_its_zero_level() {
    // An octahedron (8 faces), baked on a grid of 24 cells across.
    let v = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z].into_iter().map(|p| p * 0.5).collect();
    let t = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    let mesh = TriMesh::new(v, t, true).unwrap();
    let grid = Arc::new(motes::SdfGrid::bake(&mesh, 24));
    // The grid's distance is within a cell of the mesh's exact one.
    for p in [Vec3::ZERO, Vec3::new(0.3, 0.3, 0.0), Vec3::new(0.7, -0.2, 0.1)] {
        assert!((grid.distance(p) - mesh.signed_distance(p)).abs() < grid.cell(), "{p}");
    }
    let c = Collider { resilience: 0.5, friction: 0.2, ..Collider::new(ColliderShape::Sdf(grid.clone())) };
    let tol = 1e-4 * grid.cell();
    shower(
        vec![c, floor()],
        &|p, _| (grid.distance(p) < -tol).then(|| format!("{} m under the grid's surface", -grid.distance(p))),
        20.0,
        40_000,
        6,
    );
}

#[test]
fn fast_particles_in_a_height_field_crease_bounce_consistently_and_keep_their_speed() {
    // A V valley y = |x| (45° walls, its crease on a grid line): elastic drops at 30 m/s hit
    // both walls within single steps, never end under either, and keep their speed.
    let f = Arc::new(HeightField::from_fn(Vec3::new(-2.0, 0.0, -2.0), Vec2::new(4.0, 4.0), 41, 41, |x, _| x.abs()));
    let mut sys = ParticleSystem::new(Settings { dt: 2e-3, seed: 2, capacity: 512, ..Default::default() });
    for k in 0..200 {
        let x = -0.3 + 0.003 * k as f32;
        let v = Vec3::new(0.2 * (k as f32 * 0.37).sin(), -30.0, 0.1 * (k as f32 * 0.11).cos());
        let p = Vec3::new(x, 1.0, 0.013 * (k % 17) as f32);
        sys.add_particle(NewParticle { position: p, velocity: v, lifetime: f32::INFINITY, ..Default::default() })
            .unwrap();
    }
    let speeds: Vec<f32> = sys.particles().velocities().iter().map(|v| v.length()).collect();
    sys.colliders.push(Collider { resilience: 1.0, ..Collider::new(ColliderShape::HeightField(f.clone())) });
    let mut hits = 0;
    for step in 0..400 {
        sys.step().unwrap();
        hits += sys.events().collisions.len();
        for (p, v) in sys.particles().positions().iter().zip(sys.particles().velocities()) {
            if f.covers(p.x, p.z) {
                assert!(f.signed_distance(*p) >= -1e-5, "step {step}: {p} under the valley");
            }
            assert!(v.is_finite());
        }
    }
    assert!(hits > 200, "{hits} impacts");
    let ids = sys.particles().ids().to_vec();
    for (i, v) in sys.particles().velocities().iter().enumerate() {
        let k = ids[i] as usize;
        assert!(
            (v.length() / speeds[k] - 1.0).abs() < 1e-3,
            "particle {k} changed speed: {} → {}",
            speeds[k],
            v.length()
        );
    }
}
