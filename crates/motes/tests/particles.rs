//! The store's one permutation hook (issue 5): every column, optional ones included, moves
//! together, so a particle keeps all its attributes, its trail and its id (parents and recorded
//! trails, which only the crate can set, are checked by its unit test).

use motes::Particles;
use motes::prelude::*;

#[test]
fn issue_5_permute_moves_every_column_together() {
    let mut p = Particles::with_capacity(16);
    p.enable_base_columns();
    p.enable_parents();
    for k in 0..10 {
        let f = k as f32;
        p.push(NewParticle {
            position: Vec3::new(f, 2.0 * f, -f),
            velocity: Vec3::splat(f + 0.5),
            mass: 1.0 + f,
            birth: 0.1 * f,
            lifetime: 5.0 + f,
            color: Vec4::new(f / 10.0, 0.5, 0.25, 1.0),
            size: 0.01 * (f + 1.0),
            rotation: f,
            spin: -f,
            tag: k,
        })
        .unwrap();
    }
    // Trails (each particle's own, from its position when they were enabled) and a moved
    // present, so that history and position differ.
    p.enable_history(3);
    let cols = p.columns_mut();
    for (k, (x, f)) in cols.pos.iter_mut().zip(cols.force.iter_mut()).enumerate() {
        *x += Vec3::splat(100.0);
        *f = Vec3::new(k as f32, -(k as f32), 0.5);
    }
    let before = p.clone();
    let order: Vec<u32> = vec![3, 9, 0, 1, 8, 2, 7, 4, 6, 5];
    p.permute(&order);
    assert_eq!(p.len(), 10);
    assert_eq!(p.capacity(), 16, "the capacity is kept");
    for (k, &old) in order.iter().enumerate() {
        let o = old as usize;
        assert_eq!(p.ids()[k], before.ids()[o]);
        assert_eq!(p.positions()[k], before.positions()[o]);
        assert_eq!(p.velocities()[k], before.velocities()[o]);
        assert_eq!(p.forces()[k], before.forces()[o]);
        assert_eq!(p.masses()[k], before.masses()[o]);
        assert_eq!(p.births()[k], before.births()[o]);
        assert_eq!(p.lifetimes()[k], before.lifetimes()[o]);
        assert_eq!(p.colors()[k], before.colors()[o]);
        assert_eq!(p.sizes()[k], before.sizes()[o]);
        assert_eq!(p.rotations()[k], before.rotations()[o]);
        assert_eq!(p.spins()[k], before.spins()[o]);
        assert_eq!(p.tags()[k], before.tags()[o]);
        assert_eq!(p.base_colors().unwrap()[k], before.base_colors().unwrap()[o]);
        assert_eq!(p.base_sizes().unwrap()[k], before.base_sizes().unwrap()[o]);
        assert_eq!(p.parent_of(k), before.parent_of(o));
        assert_eq!(p.history(k).collect::<Vec<_>>(), before.history(o).collect::<Vec<_>>());
    }
    assert!(p.check_invariants().is_ok());
    // Adding after a permutation neither allocates a column anew nor reuses an id.
    let id = p.push(NewParticle::default()).unwrap();
    assert!(before.ids().iter().all(|&old| old != id.0));
}

#[test]
#[should_panic(expected = "not a permutation")]
fn issue_5_permute_refuses_an_order_that_is_not_a_permutation() {
    let mut p = Particles::with_capacity(4);
    for _ in 0..3 {
        p.push(NewParticle::default()).unwrap();
    }
    p.permute(&[0, 0, 2]);
}
