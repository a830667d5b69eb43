//! Binning and the per-tile depth order (issue 16's faster sort): more splats on one tile than
//! one binning chunk holds, all at one depth, are blended in store order across the chunk
//! boundary, and the frame is the same bits on one thread and on four.

use motes::prelude::*;
use motes_render::*;

#[test]
fn equal_depths_blend_in_store_order_across_chunks_on_any_thread_count() {
    let n = 40_000;
    let mut sys = ParticleSystem::new(Settings { capacity: n, ..Default::default() });
    for k in 0..n {
        let c = if k % 3 == 0 {
            Vec4::new(1.0, 0.0, 0.0, 0.05)
        } else {
            Vec4::new(0.0, 0.2 + 0.6 * ((k % 7) as f32 / 7.0), 1.0, 0.05)
        };
        sys.add_particle(NewParticle { position: Vec3::ZERO, size: 0.5, color: c, ..Default::default() }).unwrap();
    }
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let s = RenderSettings { width: 64, height: 64, background: Vec4::new(0.0, 0.0, 0.0, 1.0), ..Default::default() };
    let draw = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(sys.particles(), &camera, 0.0, &s))
    };
    let (one, four) = (draw(1), draw(4));
    let bits = |img: &Image| img.pixels.iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&four));
    // The centre pixel, blended over the background particle by particle in store order.
    let centre = pixel(&one, 32, 32);
    let mut want = Vec4::new(0.0, 0.0, 0.0, 1.0);
    // Centre weight of a splat at a pixel centre half a pixel from the particle in x and y:
    // the renderer's quadratic falloff (1 − d²/r²)², r = 0.25 m = 4 px.
    let r = 4.0f32;
    let u = 1.0 - (0.5f32 * 0.5 + 0.5 * 0.5) / (r * r);
    for i in 0..n {
        let c = sys.particles().colors()[i];
        let src = Vec4::new(c.x * c.w, c.y * c.w, c.z * c.w, c.w) * (u * u);
        want = src + want * (1.0 - src.w);
    }
    assert!((centre - want).abs().max_element() < 1e-4, "{centre} against {want}");
}
