//! The cell list and the Verlet list return exactly the brute-force neighbour sets (issue 5),
//! over random clouds, open and periodic, at several densities and radii.

use glam::DVec3;
use motes::rng::Stream;
use motes_interact::{CellList, Domain, VerletList};

fn cloud(n: usize, side: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Stream::new(seed, 5);
    (0..n).map(|_| DVec3::new(rng.unit() as f64, rng.unit() as f64, rng.unit() as f64) * side).collect()
}

fn brute(pos: &[DVec3], x: DVec3, r: f64, d: &Domain) -> Vec<u32> {
    (0..pos.len() as u32).filter(|&j| d.delta(x, pos[j as usize]).length_squared() <= r * r).collect()
}

/// Random clouds: `count` cases of up to `most` particles, each with its own size, box, radius and boundary, drawn from
/// `seed` (a property test over the space of clouds, reproducible).
fn random_cases(seed: u64, count: usize, most: usize) -> Vec<(u64, usize, f64, f64, bool)> {
    let mut rng = Stream::new(seed, 13);
    (0..count)
        .map(|k| {
            let n = 20 + (rng.unit() * (most - 20) as f32) as usize;
            let side = 2.0 + rng.unit() as f64 * 10.0;
            // Radii from a tenth of the box to past half of it (where a periodic box is only
            // one or two cells across).
            let r = side * (0.05 + 0.5 * rng.unit() as f64);
            (seed * 1000 + k as u64, n, side, r, rng.unit() < 0.5)
        })
        .collect()
}

#[test]
fn issue_5_cell_list_queries_match_brute_force() {
    let fixed = [
        (1, 500, 10.0, 1.0, false),
        (2, 500, 10.0, 1.0, true),
        (3, 2000, 5.0, 0.7, true),
        (4, 300, 4.0, 1.9, true),
        (5, 100, 3.0, 2.5, false),
        (6, 800, 8.0, 3.1, true),
    ];
    let cases: Vec<_> = fixed.into_iter().chain(random_cases(1, 40, 2000)).collect();
    let mut periodic_cases = 0;
    for (seed, n, side, r, periodic) in cases {
        periodic_cases += periodic as usize;
        let pos = cloud(n, side, seed);
        let domain = if periodic { Domain::periodic_cube(side) } else { Domain::open() };
        let mut cells = CellList::default();
        cells.build(&pos, r, &domain);
        let mut out = Vec::new();
        let mut rng = Stream::new(seed, 9);
        for k in 0..100 {
            // Query at particles and at random points, some outside an open cloud.
            let x = if k % 2 == 0 {
                pos[k % n]
            } else {
                DVec3::new(rng.unit() as f64, rng.unit() as f64, rng.unit() as f64) * (side * 1.2)
                    - DVec3::splat(0.1 * side)
            };
            cells.query(&pos, x, r, &domain, &mut out);
            assert_eq!(out, brute(&pos, x, r, &domain), "seed {seed} (n {n}, side {side}, r {r}), query {k} at {x}");
        }
        // The cell order is a permutation.
        let mut order = cells.order().to_vec();
        order.sort_unstable();
        assert_eq!(order, (0..n as u32).collect::<Vec<_>>());
    }
    assert!(periodic_cases > 10, "both kinds of boundary drawn");
}

/// The list's rows within the cutoff are exactly the brute-force pairs `j > i` within it, at
/// every round while particles move; it rebuilds exactly when some particle has moved more
/// than skin/2 from where it was at the last build (tracked here, independently of the list).
#[test]
fn issue_5_verlet_lists_match_brute_force_and_rebuild_only_past_half_the_skin() {
    let fixed = [(7, 1200, 8.0, 1.2, false), (8, 1200, 8.0, 1.2, true)];
    let cases: Vec<_> = fixed.into_iter().chain(random_cases(2, 12, 600)).collect();
    let (mut rebuilds, mut kept) = (0, 0);
    for (seed, n, side, cutoff, periodic) in cases {
        let mut pos = cloud(n, side, seed);
        let domain = if periodic { Domain::periodic_cube(side) } else { Domain::open() };
        let skin = 0.3;
        let mut list = VerletList::new(cutoff, skin);
        list.update(&pos, &domain);
        let mut at_build = pos.clone();
        let mut rng = Stream::new(seed, 11);
        // Steps that move some particles by up to a third of the skin each round.
        let scale = skin / 3.0 / 3f64.sqrt();
        for round in 0..25 {
            for i in 0..pos.len() {
                let within: Vec<u32> =
                    brute(&pos, pos[i], cutoff, &domain).into_iter().filter(|&j| j as usize > i).collect();
                let listed: Vec<u32> = list
                    .of(i)
                    .iter()
                    .copied()
                    .filter(|&j| domain.delta(pos[i], pos[j as usize]).length_squared() <= cutoff * cutoff)
                    .collect();
                assert_eq!(listed, within, "seed {seed}, round {round}, particle {i}");
            }
            if round == 0 {
                for i in 0..pos.len() {
                    let reach: Vec<u32> =
                        brute(&pos, pos[i], cutoff + skin, &domain).into_iter().filter(|&j| j as usize > i).collect();
                    assert_eq!(list.of(i), &reach[..], "built list is exactly the pairs within cutoff + skin");
                }
            }
            for x in &mut pos {
                let step = DVec3::new(rng.signed() as f64, rng.signed() as f64, rng.signed() as f64) * scale;
                *x = domain.wrap(*x + step * rng.unit() as f64);
            }
            let moved_far = pos.iter().zip(&at_build).any(|(x, r)| domain.delta(*r, *x).length() > 0.5 * skin);
            let rebuilt = list.update(&pos, &domain);
            assert_eq!(
                rebuilt, moved_far,
                "seed {seed}, round {round}: rebuilt {rebuilt}, someone past skin/2 {moved_far}"
            );
            if rebuilt {
                at_build = pos.clone();
                rebuilds += 1;
            } else {
                kept += 1;
            }
        }
        assert!(!list.sorted_build, "a random cloud is not in cell order");
        if seed > 8 {
            continue;
        }
        // In the list's cell order the build takes its fast path: the same pairs exactly.
        // Sorted by the list's reach-wide cells (what `Md` does before each rebuild).
        let mut grid = CellList::default();
        grid.build(&pos, cutoff + skin, &domain);
        let order = grid.order().to_vec();
        let sorted: Vec<DVec3> = order.iter().map(|&k| pos[k as usize]).collect();
        list.build_sorted(&sorted, &domain);
        assert!(list.sorted_build, "seed {seed}: sorted particles take the fast path");
        for i in 0..sorted.len() {
            let reach: Vec<u32> =
                brute(&sorted, sorted[i], cutoff + skin, &domain).into_iter().filter(|&j| j as usize > i).collect();
            assert_eq!(list.of(i), &reach[..], "seed {seed}, particle {i}: the fast build's row");
        }
    }
    assert!(rebuilds > 20 && kept > 20, "both outcomes exercised: {rebuilds} rebuilds, {kept} kept");
}

/// The sorted build (particles in the order of the reach-wide cell list) gives exactly the
/// brute-force rows on small, coarse and open grids too, or falls back when a periodic axis is
/// one cell across.
#[test]
fn issue_5_the_sorted_build_matches_brute_force_on_small_and_coarse_grids() {
    // (seed, particles, side, cutoff, periodic, fast path expected)
    for (seed, n, side, cutoff, periodic, fast) in [
        (21, 600, 5.0, 1.3, true, true),   // three cells across
        (22, 1500, 9.0, 1.0, true, true),  // seven across
        (23, 60, 20.0, 1.2, true, true),   // coarsened: few particles, many cells
        (24, 400, 12.0, 1.5, false, true), // open
        (25, 30, 30.0, 2.0, false, true),  // open and coarsened
        (26, 300, 4.0, 1.6, true, false),  // two cells across: one cell, minimum image instead
    ] {
        let pos = cloud(n, side, seed);
        let domain = if periodic { Domain::periodic_cube(side) } else { Domain::open() };
        let skin = 0.3;
        let mut grid = CellList::default();
        grid.build(&pos, cutoff + skin, &domain);
        let sorted: Vec<DVec3> = grid.order().iter().map(|&k| pos[k as usize]).collect();
        let mut list = VerletList::new(cutoff, skin);
        list.build_sorted(&sorted, &domain);
        assert_eq!(list.sorted_build, fast, "seed {seed}");
        for i in 0..n {
            let reach: Vec<u32> =
                brute(&sorted, sorted[i], cutoff + skin, &domain).into_iter().filter(|&j| j as usize > i).collect();
            assert_eq!(list.of(i), &reach[..], "seed {seed}, particle {i}");
        }
    }
}
