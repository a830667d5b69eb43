//! Culling (issue 18): an emitter whose bounds are out of view is skipped before projection,
//! and the frame is the same bits as when it is drawn (it was out of view anyway).

use motes::prelude::*;
use motes_render::*;

fn two_puffs() -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { seed: 3, capacity: 20_000, ..Default::default() });
    for z in [0.0, 30.0] {
        sys.emitters.push(Emitter {
            shape: Shape::Sphere { radius: 1.0, surface: false },
            transform: AnimatedTransform::at(Vec3::new(0.0, 1.0, z)),
            bursts: vec![Burst { count: 5000, ..Default::default() }],
            lifetime: 10.0.into(),
            speed: 0.2.into(),
            size: 0.05.into(),
            ..Default::default()
        });
    }
    sys.step().unwrap();
    sys
}

#[test]
fn issue_18_a_culled_emitter_is_not_drawn_and_the_frame_is_unchanged() {
    let sys = two_puffs();
    // The eye at z = 8 looking towards −z: the puff at z = 30 is behind it.
    let camera = Camera { eye: Vec3::new(0.0, 1.0, 8.0), target: Vec3::new(0.0, 1.0, 0.0), ..Default::default() };
    let s = RenderSettings { width: 160, height: 90, ..Default::default() };
    let mut plain = Renderer::default();
    plain.draw(sys.particles(), &camera, 0.0, &s);
    let mut culling = Renderer::default();
    let mut bounds = Vec::new();
    assert_eq!(culling.cull(&sys, &camera, 0.0, (s.width, s.height), &mut bounds), 1);
    assert_eq!(culling.culled, vec![false, true]);
    culling.draw(sys.particles(), &camera, 0.0, &s);
    assert_eq!(plain.image.pixels, culling.image.pixels);
    // Turned round, the other one is culled and the near one drawn.
    let back = Camera { target: Vec3::new(0.0, 1.0, 30.0), ..camera };
    culling.cull(&sys, &back, 0.0, (s.width, s.height), &mut bounds);
    assert_eq!(culling.culled, vec![true, false]);
}
