//! Triangle meshes as colliders: solid (closed, with an inside) or two-sided (open sheets,
//! roofs), with a bounding-volume hierarchy for the segment queries of continuous detection.
//!
//! A solid mesh is hit where a particle's segment crosses a triangle from its front (the side
//! its counter-clockwise winding faces) to its back; a two-sided mesh wherever the segment
//! crosses it, with the normal turned toward where the particle came from. The hierarchy is a
//! binary tree of axis-aligned boxes split at the median of the longest axis; queries walk it
//! front to back with the best impact so far as the far limit.

use glam::Vec3;
use std::fmt;

/// Why a mesh cannot be a collider.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// No triangles.
    Empty,
    /// A triangle names a vertex past the end of the vertex list.
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// The index it names.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
    /// A vertex is not finite.
    NotFinite {
        /// The vertex.
        vertex: usize,
    },
    /// A solid mesh with edges not shared by exactly two triangles wound in opposite directions.
    NotClosed {
        /// How many edges are open (or shared wrongly).
        open_edges: usize,
        /// One of them, as the positions of its two ends.
        example: (Vec3, Vec3),
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Empty => write!(f, "the mesh has no triangles"),
            MeshError::IndexOutOfRange { triangle, index, vertices } => {
                write!(f, "triangle {triangle} names vertex {index}, but there are only {vertices} vertices")
            }
            MeshError::NotFinite { vertex } => write!(f, "vertex {vertex} is not a finite point"),
            MeshError::NotClosed { open_edges, example: (a, b) } => write!(
                f,
                "the mesh is not closed: {open_edges} edges are not shared by exactly two triangles wound \
                 opposite ways (one runs from {a} to {b}), so it has no inside to be solid"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    min: Vec3,
    max: Vec3,
    /// A leaf's first triangle in `order`, or an inner node's left child (right is next).
    start: u32,
    /// Triangles in a leaf; 0 for an inner node.
    count: u32,
}

/// Triangles per leaf, at most.
const LEAF: usize = 4;

/// A triangle mesh with its hierarchy, in the collider's local frame (metres).
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    /// Unit normal per triangle (zero for a degenerate one, which is never hit).
    normals: Vec<Vec3>,
    solid: bool,
    nodes: Vec<Node>,
    order: Vec<u32>,
    /// Each triangle's corners and normal in leaf order (`order`), so that a leaf's triangles
    /// are read in one run instead of through three indirections each.
    packed: Vec<Packed>,
}

/// A triangle as the segment query reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Packed {
    a: Vec3,
    e1: Vec3,
    e2: Vec3,
    normal: Vec3,
}

impl TriMesh {
    /// A mesh from vertices and counter-clockwise triangles. A solid one must be closed.
    ///
    /// # Errors
    /// No triangles, an index out of range, a vertex not finite, or a solid mesh not closed.
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>, solid: bool) -> Result<Self, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        if let Some(vertex) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(MeshError::NotFinite { vertex });
        }
        for (triangle, t) in triangles.iter().enumerate() {
            if let Some(&index) = t.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(MeshError::IndexOutOfRange { triangle, index, vertices: vertices.len() });
            }
        }
        if solid {
            check_closed(&vertices, &triangles)?;
        }
        let normals = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let mut mesh =
            TriMesh { vertices, triangles, normals, solid, nodes: Vec::new(), order: Vec::new(), packed: Vec::new() };
        mesh.build();
        mesh.packed = mesh
            .order
            .iter()
            .map(|&t| {
                let [a, b, c] = mesh.corners(t);
                Packed { a, e1: b - a, e2: c - a, normal: mesh.normals[t as usize] }
            })
            .collect();
        Ok(mesh)
    }

    /// The vertices, metres.
    #[must_use]
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The triangles, counter-clockwise seen from outside.
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Whether the mesh is solid (closed, with an inside) rather than a two-sided sheet.
    #[must_use]
    pub fn is_solid(&self) -> bool {
        self.solid
    }

    /// The bounding box `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.nodes[0].min, self.nodes[0].max)
    }

    fn corners(&self, t: u32) -> [Vec3; 3] {
        self.triangles[t as usize].map(|i| self.vertices[i as usize])
    }

    fn build(&mut self) {
        let centroids: Vec<Vec3> =
            (0..self.triangles.len() as u32).map(|t| self.corners(t).iter().sum::<Vec3>() / 3.0).collect();
        self.order = (0..self.triangles.len() as u32).collect();
        self.nodes = vec![Node { min: Vec3::ZERO, max: Vec3::ZERO, start: 0, count: 0 }];
        // (node, first, end) ranges of `order` still to split.
        let mut work = vec![(0usize, 0usize, self.order.len())];
        while let Some((node, first, end)) = work.pop() {
            let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            let (mut clo, mut chi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            for &t in &self.order[first..end] {
                for v in self.corners(t) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
                clo = clo.min(centroids[t as usize]);
                chi = chi.max(centroids[t as usize]);
            }
            let extent = chi - clo;
            if end - first <= LEAF || extent.max_element() <= 0.0 {
                self.nodes[node] = Node { min: lo, max: hi, start: first as u32, count: (end - first) as u32 };
                continue;
            }
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = first + (end - first) / 2;
            self.order[first..end].select_nth_unstable_by(mid - first, |a, b| {
                centroids[*a as usize][axis].total_cmp(&centroids[*b as usize][axis])
            });
            let left = self.nodes.len();
            self.nodes.push(Node { min: Vec3::ZERO, max: Vec3::ZERO, start: 0, count: 0 });
            self.nodes.push(Node { min: Vec3::ZERO, max: Vec3::ZERO, start: 0, count: 0 });
            self.nodes[node] = Node { min: lo, max: hi, start: left as u32, count: 0 };
            work.push((left, first, mid));
            work.push((left + 1, mid, end));
        }
    }

    /// Where the segment `p0 → p1` first enters the mesh (a solid one through a front face; a
    /// two-sided one through either): the fraction of the segment and the unit normal there,
    /// facing `p0`'s side.
    #[must_use]
    pub fn first_hit(&self, p0: Vec3, p1: Vec3) -> Option<(f32, Vec3)> {
        let d = p1 - p0;
        // A zero component gets a tiny stand-in, so the slab test needs no branch and no NaN.
        let safe = Vec3::select(d.abs().cmplt(Vec3::splat(1e-30)), Vec3::splat(1e-30), d);
        let inv = glam::Vec3A::from(safe.recip());
        let o = glam::Vec3A::from(p0);
        // Where the segment enters a node's box (a fraction), or None if it misses it before `limit`.
        let enter = |n: &Node, limit: f32| {
            let t0 = (glam::Vec3A::from(n.min) - o) * inv;
            let t1 = (glam::Vec3A::from(n.max) - o) * inv;
            let near = t0.min(t1).max_element().max(0.0);
            (near <= t1.max(t0).min_element().min(limit)).then_some(near)
        };
        let mut best: Option<(f32, Vec3)> = None;
        enter(&self.nodes[0], 1.0)?;
        // Nodes still to visit, with where the segment enters them: nearer ones on top.
        let mut stack = [(0u32, 0.0f32); 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let (index, near) = stack[top];
            let limit = best.map_or(1.0, |b| b.0);
            if near > limit {
                continue;
            }
            let node = &self.nodes[index as usize];
            if node.count > 0 {
                for tri in &self.packed[node.start as usize..(node.start + node.count) as usize] {
                    let facing = d.dot(tri.normal);
                    if tri.normal == Vec3::ZERO || (self.solid && facing >= 0.0) {
                        continue;
                    }
                    if let Some(s) = packed_hit(p0, d, tri, 1e-6)
                        && best.is_none_or(|b| s < b.0)
                    {
                        best = Some((s, if facing < 0.0 { tri.normal } else { -tri.normal }));
                    }
                }
                continue;
            }
            let (l, r) = (node.start, node.start + 1);
            let (el, er) = (enter(&self.nodes[l as usize], limit), enter(&self.nodes[r as usize], limit));
            let mut push = |i: u32, t: f32| {
                if top < stack.len() {
                    stack[top] = (i, t);
                    top += 1;
                }
            };
            match (el, er) {
                (Some(a), Some(b)) if a <= b => {
                    push(r, b);
                    push(l, a);
                }
                (Some(a), Some(b)) => {
                    push(l, a);
                    push(r, b);
                }
                (Some(a), None) => push(l, a),
                (None, Some(b)) => push(r, b),
                (None, None) => {}
            }
        }
        best
    }

    /// Whether `p` is inside a solid mesh (always false for a two-sided one): the parity of the
    /// crossings of a ray from `p`.
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        if !self.solid {
            return false;
        }
        let (lo, hi) = self.bounds();
        if p.cmplt(lo).any() || p.cmpgt(hi).any() {
            return false;
        }
        // A ray in a direction no axis-aligned or diagonal face lies along, long enough to leave.
        let dir = Vec3::new(0.5773, 0.5802, 0.5747).normalize() * ((hi - lo).length() * 2.0 + 1.0);
        let inv = dir.recip();
        let mut crossings = 0u32;
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !segment_meets_box(p, inv, 1.0, node.min, node.max) {
                continue;
            }
            if node.count > 0 {
                for &t in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    if self.normals[t as usize] != Vec3::ZERO
                        && segment_triangle_exact(p, dir, self.corners(t)).is_some()
                    {
                        crossings += 1;
                    }
                }
            } else if top + 2 <= stack.len() {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
        crossings % 2 == 1
    }

    /// The nearest point of the surface to `p` and the normal of its triangle.
    #[must_use]
    pub fn closest_point(&self, p: Vec3) -> (Vec3, Vec3) {
        let mut best = (f32::INFINITY, p, Vec3::Y);
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            let gap = (node.min - p).max(p - node.max).max(Vec3::ZERO);
            if gap.length_squared() >= best.0 {
                continue;
            }
            if node.count > 0 {
                for &t in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    let q = closest_on_triangle(p, self.corners(t));
                    let d2 = (q - p).length_squared();
                    if d2 < best.0 {
                        best = (d2, q, self.normals[t as usize]);
                    }
                }
            } else if top + 2 <= stack.len() {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
        (best.1, best.2)
    }

    /// Signed distance: negative inside a solid mesh; a two-sided mesh has no inside.
    #[must_use]
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        let (q, _) = self.closest_point(p);
        let d = (p - q).length();
        if self.contains(p) { -d } else { d }
    }

    /// Moves a point inside a solid mesh to just outside its nearest surface point, returning
    /// the new point and the outward normal there; `None` if `p` is not inside.
    #[must_use]
    pub fn project_out(&self, p: Vec3) -> Option<(Vec3, Vec3)> {
        if !self.contains(p) {
            return None;
        }
        let (q, n) = self.closest_point(p);
        let (lo, hi) = self.bounds();
        let hair = 1e-6 * (hi - lo).max_element().max(1e-3);
        Some((q + n * hair, n))
    }

    /// The triangles' areas, m².
    #[must_use]
    pub fn areas(&self) -> Vec<f32> {
        (0..self.triangles.len() as u32)
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * (b - a).cross(c - a).length()
            })
            .collect()
    }

    /// The corners of triangle `t` and its unit normal.
    #[must_use]
    pub fn triangle(&self, t: usize) -> ([Vec3; 3], Vec3) {
        (self.corners(t as u32), self.normals[t])
    }
}

/// An undirected edge's uses: forward minus backward, the count, and one use's vertex indices.
type EdgeUse = (i32, u32, (u32, u32));

fn check_closed(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    use std::collections::HashMap;
    // Vertices are welded by position first (to a millionth of the mesh's size, so that a
    // seam computed twice, as at θ = 0 and 2π, meets), so files that repeat a vertex per face
    // still close.
    let (lo, hi) = vertices.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let quantum = ((hi - lo).max_element() * 1e-6).max(f32::MIN_POSITIVE);
    let mut weld: HashMap<[i64; 3], u32> = HashMap::new();
    let ids: Vec<u32> = vertices
        .iter()
        .map(|v| {
            let key = ((*v - lo) / quantum).round().to_array().map(|x| x as i64);
            let next = weld.len() as u32;
            *weld.entry(key).or_insert(next)
        })
        .collect();
    // For each undirected edge: uses a → b minus uses b → a, and the total. Triangles that
    // weld to a line or a point (a sphere's poles) have no edges.
    let mut edges: HashMap<(u32, u32), EdgeUse> = HashMap::new();
    for t in triangles {
        let w = t.map(|i| ids[i as usize]);
        if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (ia, ib) = (ids[a as usize], ids[b as usize]);
            if ia == ib {
                continue;
            }
            let key = (ia.min(ib), ia.max(ib));
            let e = edges.entry(key).or_insert((0, 0, (a, b)));
            e.0 += if ia < ib { 1 } else { -1 };
            e.1 += 1;
        }
    }
    let open: Vec<(u32, u32)> = edges.values().filter(|(bal, n, _)| *bal != 0 || *n != 2).map(|e| e.2).collect();
    if let Some(&(a, b)) = open.first() {
        return Err(MeshError::NotClosed {
            open_edges: open.len(),
            example: (vertices[a as usize], vertices[b as usize]),
        });
    }
    Ok(())
}

/// Whether the segment `p0 + s·d`, s in [0, limit], meets the box (`inv` = 1/d per axis,
/// infinite where d is 0: then the axis only asks that `p0` lie within the slab).
fn segment_meets_box(p0: Vec3, inv: Vec3, limit: f32, min: Vec3, max: Vec3) -> bool {
    let (mut near, mut far) = (0.0f32, limit);
    for a in 0..3 {
        if inv[a].is_infinite() {
            if p0[a] < min[a] || p0[a] > max[a] {
                return false;
            }
            continue;
        }
        let t0 = (min[a] - p0[a]) * inv[a];
        let t1 = (max[a] - p0[a]) * inv[a];
        near = near.max(t0.min(t1));
        far = far.min(t0.max(t1));
    }
    near <= far
}

/// Möller–Trumbore for the segment `p0 + s·d`, s in [0, 1], with no margin on the barycentric
/// bounds, for counting crossings (where a doubled edge hit would flip parity). The segment
/// query uses a margin of 10⁻⁶, so that a segment through a shared edge meets at least one of
/// its two triangles whatever the rounding.
fn segment_triangle_exact(p0: Vec3, d: Vec3, tri: [Vec3; 3]) -> Option<f32> {
    hit_with_margin(p0, d, tri, 0.0)
}

fn hit_with_margin(p0: Vec3, d: Vec3, [a, b, c]: [Vec3; 3], margin: f32) -> Option<f32> {
    packed_hit(p0, d, &Packed { a, e1: b - a, e2: c - a, normal: Vec3::ZERO }, margin)
}

fn packed_hit(p0: Vec3, d: Vec3, tri: &Packed, margin: f32) -> Option<f32> {
    let (a, e1, e2) = (tri.a, tri.e1, tri.e2);
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = p0 - a;
    let u = tv.dot(pv) * inv;
    if u < -margin || u > 1.0 + margin {
        return None;
    }
    let qv = tv.cross(e1);
    let v = d.dot(qv) * inv;
    if v < -margin || u + v > 1.0 + margin {
        return None;
    }
    let s = e2.dot(qv) * inv;
    (0.0..=1.0).contains(&s).then_some(s)
}

/// The nearest point of triangle `abc` to `p` (by the regions of Ericson's Real-Time Collision
/// Detection, 5.1.5).
fn closest_on_triangle(p: Vec3, [a, b, c]: [Vec3; 3]) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// A closed axis-aligned box of triangles (12, outward), for tests and examples.
#[must_use]
pub fn box_mesh(min: Vec3, max: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let v = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        })
        .collect();
    let t = vec![
        [0, 2, 3],
        [0, 3, 1], // −z
        [4, 5, 7],
        [4, 7, 6], // +z
        [0, 4, 6],
        [0, 6, 2], // −x
        [1, 3, 7],
        [1, 7, 5], // +x
        [0, 1, 5],
        [0, 5, 4], // −y
        [2, 6, 7],
        [2, 7, 3], // +y
    ];
    (v, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> TriMesh {
        let (v, t) = box_mesh(Vec3::splat(-1.0), Vec3::splat(1.0));
        TriMesh::new(v, t, true).unwrap()
    }

    #[test]
    fn the_box_mesh_winds_outward_and_is_closed() {
        let m = cube();
        for t in 0..12 {
            let ([a, b, c], n) = m.triangle(t);
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "triangle {t} faces inward");
        }
    }

    #[test]
    fn a_segment_hits_the_front_face_at_its_closed_form_fraction() {
        let m = cube();
        let (s, n) = m.first_hit(Vec3::new(-3.0, 0.2, 0.1), Vec3::new(1.0, 0.2, 0.1)).unwrap();
        assert!((s - 0.5).abs() < 1e-6 && (n + Vec3::X).length() < 1e-6, "{s} {n}");
        // Leaving from inside is not an entry.
        assert!(m.first_hit(Vec3::ZERO, Vec3::new(5.0, 0.0, 0.0)).is_none());
        // Through the shared diagonal edge of the −x face, exactly.
        assert!(m.first_hit(Vec3::new(-3.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.0)).is_some());
    }

    #[test]
    fn inside_and_closest_point() {
        let m = cube();
        assert!(m.contains(Vec3::new(0.3, -0.2, 0.9)));
        assert!(!m.contains(Vec3::new(1.3, 0.0, 0.0)));
        let (q, n) = m.closest_point(Vec3::new(0.2, 0.9, 0.0));
        assert!((q - Vec3::new(0.2, 1.0, 0.0)).length() < 1e-6 && n == Vec3::Y);
        assert!((m.signed_distance(Vec3::new(0.0, 0.5, 0.0)) + 0.5).abs() < 1e-6);
    }

    #[test]
    fn surfaces_with_computed_seams_and_poles_close_up() {
        for m in [crate::Surface::sphere(1.0, 16, 12), crate::Surface::torus(1.0, 0.3, 24, 12)] {
            let t = TriMesh::new(m.positions.clone(), m.triangles.clone(), true).unwrap();
            assert!(t.contains(Vec3::new(0.0, 0.0, 0.0)) != t.contains(Vec3::new(1.0, 0.0, 0.0)));
        }
    }

    /// The tree against a linear scan of every triangle: random segments, long and short,
    /// against a closed sphere of 1,152 triangles and the same triangles as a sheet.
    #[test]
    fn the_tree_finds_what_a_scan_of_every_triangle_finds() {
        let s = crate::Surface::sphere(1.0, 24, 24);
        let mut rng = crate::rng::Stream::new(11, 0);
        for solid in [true, false] {
            let m = TriMesh::new(s.positions.clone(), s.triangles.clone(), solid).unwrap();
            let mut hits = 0;
            for k in 0..3000 {
                let p0 = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * 1.6;
                let reach = if k % 2 == 0 { 0.3 } else { 3.0 };
                let p1 = p0 + Vec3::new(rng.signed(), rng.signed(), rng.signed()) * reach;
                let d = p1 - p0;
                let scan = (0..m.triangles().len())
                    .filter_map(|t| {
                        let (c, n) = m.triangle(t);
                        let facing = d.dot(n);
                        if n == Vec3::ZERO || (solid && facing >= 0.0) {
                            return None;
                        }
                        segment_triangle_exact(p0, d, c).map(|s| (s, if facing < 0.0 { n } else { -n }))
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let tree = m.first_hit(p0, p1);
                match (scan, tree) {
                    (Some(a), Some(b)) => {
                        hits += 1;
                        assert!((a.0 - b.0).abs() < 1e-5 && (a.1 - b.1).length() < 1e-5, "segment {k}: {a:?} vs {b:?}");
                    }
                    (None, Some(b)) => assert!(b.0 >= 0.0, "segment {k}"),
                    (Some(a), None) => panic!("segment {k} ({solid}): the tree missed the hit at {}", a.0),
                    (None, None) => {}
                }
            }
            assert!(hits > 150, "{hits} hits");
        }
    }

    #[test]
    fn an_open_mesh_cannot_be_solid_but_can_be_a_sheet() {
        let (v, mut t) = box_mesh(Vec3::splat(-1.0), Vec3::splat(1.0));
        t.pop();
        assert!(matches!(TriMesh::new(v.clone(), t.clone(), true), Err(MeshError::NotClosed { open_edges: 3, .. })));
        let sheet = TriMesh::new(v, t, false).unwrap();
        // From inside, a sheet is hit too, its normal facing the particle.
        let (_, n) = sheet.first_hit(Vec3::ZERO, Vec3::new(0.0, -3.0, 0.0)).unwrap();
        assert_eq!(n, Vec3::Y);
    }

    #[test]
    fn many_triangles_build_a_tree_that_finds_the_nearest_hit() {
        // A 40 × 40 grid sheet of 3,200 triangles at y = 0.
        let n = 40;
        let v: Vec<Vec3> = (0..=n)
            .flat_map(|j| (0..=n).map(move |i| Vec3::new(i as f32 / n as f32, 0.0, j as f32 / n as f32)))
            .collect();
        let w = n + 1;
        let mut t = vec![];
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i);
                t.push([a as u32, c as u32, b as u32]);
                t.push([a as u32, d as u32, c as u32]);
            }
        }
        let sheet = TriMesh::new(v, t, false).unwrap();
        for k in 0..100 {
            let x = (k as f32 * 0.618).fract();
            let z = (k as f32 * 0.382).fract();
            let (s, n) = sheet.first_hit(Vec3::new(x, 1.0, z), Vec3::new(x, -1.0, z)).unwrap();
            assert!((s - 0.5).abs() < 1e-6 && n.y.abs() > 0.999);
        }
    }
}
