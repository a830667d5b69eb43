//! Built-in closed meshes for scenes that ship without files (`file = "builtin:house"`): a
//! house, a car, a bowl, a cube and a jet, built as lecture 001 builds surfaces — extrusions of a profile and
//! surfaces of revolution — and wound outward.

use motes::Vec2;
use motes::prelude::*;

/// The built-in meshes' names.
pub const NAMES: [&str; 5] = ["house", "car", "bowl", "cube", "jet"];

/// The built-in mesh `name` (vertices in metres, counter-clockwise triangles), if there is one.
#[must_use]
pub fn named(name: &str) -> Option<(Vec<Vec3>, Vec<[u32; 3]>)> {
    let m = match name {
        // A gabled house 4 m wide (x), 3 m deep (z): walls 2.5 m, ridge at 4 m, standing on y = 0.
        "house" => extrude(
            &[
                Vec2::new(-2.0, 0.0),
                Vec2::new(2.0, 0.0),
                Vec2::new(2.0, 2.5),
                Vec2::new(0.0, 4.0),
                Vec2::new(-2.0, 2.5),
            ],
            3.0,
        ),
        // A car 4.2 m long (x), 1.8 m wide (z), 1.45 m high, on y = 0 (wheels left to the eye).
        "car" => extrude(
            &[
                Vec2::new(-2.1, 0.25),
                Vec2::new(2.1, 0.25),
                Vec2::new(2.15, 0.75),
                Vec2::new(1.1, 0.9),
                Vec2::new(0.45, 1.45),
                Vec2::new(-1.2, 1.45),
                Vec2::new(-1.85, 0.95),
                Vec2::new(-2.15, 0.85),
            ],
            1.8,
        ),
        // A bowl 2 m across and 0.65 m high with walls 8 cm thick, standing on y = 0.
        "bowl" => revolve(
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(0.55, 0.0),
                Vec2::new(0.85, 0.3),
                Vec2::new(1.0, 0.65),
                Vec2::new(0.92, 0.65),
                Vec2::new(0.78, 0.35),
                Vec2::new(0.5, 0.08),
                Vec2::new(0.0, 0.08),
            ],
            48,
        ),
        // The unit cube centred on the origin.
        "cube" => motes::tri_mesh::box_mesh(Vec3::splat(-0.5), Vec3::splat(0.5)),
        // A jet 4.4 m long, nose along +x and its nozzle at x = −2.2, wings 5 m across (z), a
        // fin on top: closed parts, each wound outward, that overlap where they join (a prop to
        // draw; as a solid collider, inside-tests fail where two parts overlap).
        "jet" => return Some(jet()),
        _ => return None,
    };
    Some(outward(m))
}

/// The jet: a fuselage of revolution laid along x, wings, tailplane and fin as thin prisms.
fn jet() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (fv, ft) = revolve(
        &[
            Vec2::new(0.0, -2.2),
            Vec2::new(0.22, -2.1),
            Vec2::new(0.32, -1.4),
            Vec2::new(0.34, 0.9),
            Vec2::new(0.24, 1.7),
            Vec2::new(0.0, 2.2),
        ],
        24,
    );
    // +Y onto +x: a quarter turn about z.
    let fuselage = (fv.into_iter().map(|p| Vec3::new(p.y, -p.x, p.z)).collect(), ft);
    let wing = extrude(
        &[
            Vec2::new(-0.9, -0.04),
            Vec2::new(0.5, -0.04),
            Vec2::new(0.7, 0.0),
            Vec2::new(0.5, 0.04),
            Vec2::new(-0.9, 0.04),
        ],
        5.0,
    );
    let tailplane = extrude(
        &[
            Vec2::new(-2.1, 0.06),
            Vec2::new(-1.5, 0.06),
            Vec2::new(-1.4, 0.1),
            Vec2::new(-1.5, 0.14),
            Vec2::new(-2.1, 0.14),
        ],
        1.8,
    );
    let fin =
        extrude(&[Vec2::new(-2.15, 0.1), Vec2::new(-1.4, 0.1), Vec2::new(-1.85, 1.0), Vec2::new(-2.2, 1.0)], 0.08);
    let (mut v, mut t) = (Vec::new(), Vec::new());
    for part in [fuselage, wing, tailplane, fin] {
        let (pv, pt) = outward(part);
        let base = v.len() as u32;
        v.extend(pv);
        t.extend(pt.into_iter().map(|[a, b, c]| [a + base, b + base, c + base]));
    }
    (v, t)
}

/// The prism of the polygon `profile` (x, y; star-shaped about its centroid) from z = −depth/2
/// to depth/2.
fn extrude(profile: &[Vec2], depth: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let n = profile.len() as u32;
    let c = profile.iter().sum::<Vec2>() / profile.len() as f32;
    let (zb, zf) = (-0.5 * depth, 0.5 * depth);
    let mut v: Vec<Vec3> = profile.iter().map(|p| Vec3::new(p.x, p.y, zb)).collect();
    v.extend(profile.iter().map(|p| Vec3::new(p.x, p.y, zf)));
    v.push(Vec3::new(c.x, c.y, zb));
    v.push(Vec3::new(c.x, c.y, zf));
    let (cb, cf) = (2 * n, 2 * n + 1);
    let mut t = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        t.push([i, j, n + j]);
        t.push([i, n + j, n + i]);
        t.push([cb, j, i]);
        t.push([cf, n + i, n + j]);
    }
    (v, t)
}

/// The surface of revolution about +Y of the closed profile (radius, height), whose first and
/// last points lie on the axis.
fn revolve(profile: &[Vec2], slices: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let inner = &profile[1..profile.len() - 1];
    let m = inner.len() as u32;
    let mut v = vec![Vec3::new(0.0, profile[0].y, 0.0), Vec3::new(0.0, profile[profile.len() - 1].y, 0.0)];
    for s in 0..slices {
        let a = std::f32::consts::TAU * s as f32 / slices as f32;
        v.extend(inner.iter().map(|p| Vec3::new(p.x * a.cos(), p.y, p.x * a.sin())));
    }
    let at = |s: u32, k: u32| 2 + (s % slices) * m + k;
    let mut t = Vec::new();
    for s in 0..slices {
        t.push([0, at(s, 0), at(s + 1, 0)]);
        t.push([1, at(s + 1, m - 1), at(s, m - 1)]);
        for k in 0..m - 1 {
            t.push([at(s, k), at(s, k + 1), at(s + 1, k + 1)]);
            t.push([at(s, k), at(s + 1, k + 1), at(s + 1, k)]);
        }
    }
    (v, t)
}

/// Flips every triangle if the mesh's signed volume is negative, so it winds outward.
fn outward((v, mut t): (Vec<Vec3>, Vec<[u32; 3]>)) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let vol: f32 = t.iter().map(|[a, b, c]| v[*a as usize].dot(v[*b as usize].cross(v[*c as usize]))).sum();
    if vol < 0.0 {
        for tri in &mut t {
            tri.swap(1, 2);
        }
    }
    (v, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_mesh_is_closed_and_has_an_inside() {
        for name in NAMES {
            let (v, t) = named(name).unwrap();
            let m = motes::TriMesh::new(v, t, true).unwrap_or_else(|e| panic!("{name}: {e}"));
            let (lo, hi) = m.bounds();
            // A point inside: the house's and car's middle, the bowl's wall.
            let p = match name {
                "bowl" => Vec3::new(0.0, 0.04, 0.0),
                "jet" => Vec3::new(1.5, 0.0, 0.0),
                _ => (lo + hi) * 0.5 * Vec3::new(1.0, 0.5, 1.0) + Vec3::new(0.0, 0.25 * (hi.y + lo.y), 0.0),
            };
            assert!(m.contains(p), "{name}: {p} should be inside");
            assert!(!m.contains(hi + Vec3::ONE), "{name}");
        }
    }
}
