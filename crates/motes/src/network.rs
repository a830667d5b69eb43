//! A branching network of paths that flows into one root: the veins of a leaf, a tree's branches
//! (lecture 000, "procedural modeling of plants with particles"). Each node has at most one
//! node downstream (towards the root) and carries a flow: the summed cross-section of the
//! particles that left it, so that the flow out of a node is the flow into it plus what starts
//! there (the notes' axiom 2, no water lost or added).

use crate::surface::Surface;
use glam::DVec3;

/// No node downstream (the root, or a walker's node it has not yet left).
pub const NONE: u32 = u32::MAX;

/// Nodes joined downstream into a tree rooted at [`Network::root`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Network {
    /// Node positions, metres.
    pub positions: Vec<DVec3>,
    /// Each node's downstream node, or [`NONE`].
    pub down: Vec<u32>,
    /// The flow along each node's downstream edge (for the root, all that arrived): summed
    /// cross-sectional area in units of one particle's.
    pub flow: Vec<f64>,
    /// What starts at each node (a particle's unit size at its first node), else 0.
    pub source: Vec<f64>,
    /// The root (the stem, the trunk's base).
    pub root: u32,
    /// A unit flow's tube radius, metres: a node's radius is `radius · √flow` (area ∝ flow).
    pub radius: f64,
}

impl Network {
    /// A network of one node, the root at `at`, whose unit flow has tubes of `radius` metres.
    #[must_use]
    pub fn rooted_at(at: DVec3, radius: f64) -> Self {
        Network { positions: vec![at], down: vec![NONE], flow: vec![0.0], source: vec![0.0], root: 0, radius }
    }

    /// Appends a node at `at` with `flow` starting there if `source`, and returns its index.
    pub fn push(&mut self, at: DVec3, flow: f64, source: f64) -> u32 {
        self.positions.push(at);
        self.down.push(NONE);
        self.flow.push(flow);
        self.source.push(source);
        (self.positions.len() - 1) as u32
    }

    /// Number of nodes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True if there is no node at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Adds `flow` to `from` and every node downstream of it to the root (a particle joining a
    /// path "adds its size from there on until the stem").
    pub fn add_downstream(&mut self, from: u32, flow: f64) {
        let mut n = from;
        let mut guard = self.len();
        while n != NONE && guard > 0 {
            self.flow[n as usize] += flow;
            n = self.down[n as usize];
            guard -= 1;
        }
    }

    /// Node `n`'s tube radius, metres: `radius · √flow`.
    #[must_use]
    pub fn radius_at(&self, n: u32) -> f64 {
        self.radius * self.flow[n as usize].max(0.0).sqrt()
    }

    /// How many nodes flow into each node.
    #[must_use]
    pub fn inflows(&self) -> Vec<u32> {
        let mut into = vec![0u32; self.len()];
        for &d in &self.down {
            if d != NONE {
                into[d as usize] += 1;
            }
        }
        into
    }

    /// True if node `n` reaches the root by going downstream (no dangling end, no cycle).
    #[must_use]
    pub fn reaches_root(&self, n: u32) -> bool {
        let mut n = n;
        for _ in 0..=self.len() {
            if n == self.root {
                return true;
            }
            if n == NONE {
                return false;
            }
            n = self.down[n as usize];
        }
        false
    }

    /// The largest imbalance over the nodes of `flow − (Σ inflow + source)` (zero when the
    /// network conserves what flows through it).
    #[must_use]
    pub fn worst_imbalance(&self) -> f64 {
        let mut sum_in = self.source.clone();
        for (n, &d) in self.down.iter().enumerate() {
            if d != NONE {
                sum_in[d as usize] += self.flow[n];
            }
        }
        sum_in.iter().zip(&self.flow).map(|(i, f)| (f - i).abs()).fold(0.0, f64::max)
    }

    /// The nodes connected to the root (every node reaching it), as polylines that each run
    /// downstream from a tip or a junction's branch to the next junction or the root: each
    /// node is in one polyline except junctions, which end one and start the next.
    #[must_use]
    pub fn polylines(&self) -> Vec<Vec<u32>> {
        let into = self.inflows();
        let connected = self.connected();
        let mut lines = Vec::new();
        for start in 0..self.len() as u32 {
            // A polyline starts at every connected node but the root that is not a
            // pass-through (one inflow): a tip (none) or a junction (two or more).
            if start == self.root || !connected[start as usize] || into[start as usize] == 1 {
                continue;
            }
            let mut line = vec![start];
            let mut n = self.down[start as usize];
            while n != NONE {
                line.push(n);
                if n == self.root || into[n as usize] != 1 {
                    break;
                }
                n = self.down[n as usize];
            }
            lines.push(line);
        }
        lines
    }

    /// The nodes where flow starts and nothing flows in (twig ends, where leaves go), among
    /// those reaching the root.
    #[must_use]
    pub fn tips(&self) -> Vec<u32> {
        let (into, connected) = (self.inflows(), self.connected());
        (0..self.len() as u32).filter(|&n| into[n as usize] == 0 && n != self.root && connected[n as usize]).collect()
    }

    /// For every node, whether it reaches the root downstream: each node's walk is memoised,
    /// so the whole takes O(nodes).
    #[must_use]
    pub fn connected(&self) -> Vec<bool> {
        let mut state = vec![0u8; self.len()]; // 0 unknown, 1 yes, 2 no
        let mut path = Vec::new();
        for start in 0..self.len() {
            let mut n = start as u32;
            path.clear();
            let verdict = loop {
                if n == self.root {
                    break 1;
                }
                if n == NONE || n as usize >= self.len() {
                    break 2;
                }
                match state[n as usize] {
                    0 if path.len() <= self.len() => {
                        path.push(n);
                        n = self.down[n as usize];
                    }
                    0 => break 2,
                    s => break s,
                }
            };
            for &p in &path {
                state[p as usize] = verdict;
            }
        }
        if let Some(r) = state.get_mut(self.root as usize) {
            *r = 1;
        }
        state.iter().map(|&s| s == 1).collect()
    }

    /// The branches as geometry, lecture 000's "sweeping a disk along the path": a tube of
    /// `sides` around every polyline, its radius [`Network::radius_at`] at each kept vertex
    /// (vertices closer than `spacing` metres to the last kept one are skipped, ends kept),
    /// framed by parallel transport so the tubes do not twist.
    #[must_use]
    pub fn tubes(&self, sides: u32, spacing: f64) -> Surface {
        let sides = sides.max(3);
        let mut m = Surface::default();
        for line in self.polylines() {
            let mut kept: Vec<u32> = Vec::with_capacity(line.len());
            for (k, &n) in line.iter().enumerate() {
                let last = k + 1 == line.len();
                match kept.last() {
                    Some(&p) if !last && self.positions[p as usize].distance(self.positions[n as usize]) < spacing => {}
                    _ => kept.push(n),
                }
            }
            if kept.len() < 2 {
                continue;
            }
            let at = |k: usize| self.positions[kept[k] as usize];
            let tangent = |k: usize| {
                let (a, b) = (at(k.saturating_sub(1)), at((k + 1).min(kept.len() - 1)));
                (b - a).normalize_or(DVec3::Y)
            };
            let mut normal = tangent(0).any_orthonormal_vector();
            let base = m.positions.len() as u32;
            for k in 0..kept.len() {
                let t = tangent(k);
                // Parallel transport: the previous normal with its tangential part removed.
                normal = (normal - t * normal.dot(t)).normalize_or(t.any_orthonormal_vector());
                let binormal = t.cross(normal);
                // A junction's tube ends at the thinner inflow's radius, not the trunk's.
                let r = if k + 1 == kept.len() && kept.len() > 1 {
                    self.radius_at(kept[k - 1]).min(self.radius_at(kept[k]))
                } else {
                    self.radius_at(kept[k])
                };
                for s in 0..sides {
                    let phi = std::f64::consts::TAU * f64::from(s) / f64::from(sides);
                    let dir = normal * phi.cos() + binormal * phi.sin();
                    m.positions.push((at(k) + dir * r).as_vec3());
                    m.normals.push(dir.as_vec3());
                    m.uvs.push(glam::Vec2::new(s as f32 / sides as f32, k as f32 / (kept.len() - 1) as f32));
                }
            }
            for k in 0..kept.len() as u32 - 1 {
                for s in 0..sides {
                    let (a, b) = (base + k * sides + s, base + k * sides + (s + 1) % sides);
                    let (c, d) = (a + sides, b + sides);
                    m.triangles.push([a, b, d]);
                    m.triangles.push([a, d, c]);
                }
            }
        }
        m
    }

    /// Leaf primitives at the twig ends ([`Network::tips`]): a diamond of `size` metres at each,
    /// pointing away from its twig, turned about it by an angle hashed from the tip's index.
    #[must_use]
    pub fn leaves(&self, size: f64) -> Surface {
        let mut m = Surface::default();
        for (k, n) in self.tips().into_iter().enumerate() {
            let p = self.positions[n as usize];
            let d = self.down[n as usize];
            let out = (p - self.positions[d as usize]).normalize_or(DVec3::Y);
            let side0 = out.any_orthonormal_vector();
            let turn = std::f64::consts::TAU * f64::from(crate::rng::hash_unit(k as u64, 0x1EAF));
            let side = side0 * turn.cos() + out.cross(side0) * turn.sin();
            let normal = out.cross(side).normalize_or(DVec3::Y);
            let corners = [
                p,
                p + out * (0.5 * size) + side * (0.25 * size),
                p + out * size,
                p + out * (0.5 * size) - side * (0.25 * size),
            ];
            let base = m.positions.len() as u32;
            for (c, uv) in corners.iter().zip([(0.5, 0.0), (1.0, 0.5), (0.5, 1.0), (0.0, 0.5)]) {
                m.positions.push(c.as_vec3());
                m.normals.push(normal.as_vec3());
                m.uvs.push(glam::Vec2::new(uv.0, uv.1));
            }
            m.triangles.push([base, base + 1, base + 2]);
            m.triangles.push([base, base + 2, base + 3]);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two branches joining at a junction, then to the root.
    fn fork() -> Network {
        let mut n = Network::rooted_at(DVec3::ZERO, 0.01);
        let j = n.push(DVec3::new(0.0, 1.0, 0.0), 0.0, 0.0);
        let a = n.push(DVec3::new(-1.0, 2.0, 0.0), 1.0, 1.0);
        let b = n.push(DVec3::new(1.0, 2.0, 0.0), 1.0, 1.0);
        n.down[a as usize] = j;
        n.down[b as usize] = j;
        n.down[j as usize] = 0;
        n.add_downstream(j, 2.0);
        n
    }

    #[test]
    fn a_fork_conserves_its_flow_and_splits_into_three_polylines() {
        let n = fork();
        assert_eq!(n.worst_imbalance(), 0.0);
        assert_eq!(n.flow[0], 2.0);
        assert!((0..n.len() as u32).all(|k| n.reaches_root(k)));
        let mut lines = n.polylines();
        lines.sort();
        assert_eq!(lines, vec![vec![1, 0], vec![2, 1], vec![3, 1]]);
        assert_eq!(n.tips(), vec![2, 3]);
        assert!((n.radius_at(1) - 0.01 * 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn tubes_sweep_a_ring_per_vertex_at_the_flow_radius() {
        let n = fork();
        let m = n.tubes(6, 0.0);
        // Three polylines of two vertices: a ring of 6 at each end, 12 triangles between.
        assert_eq!(m.positions.len(), 36);
        assert_eq!(m.triangles.len(), 36);
        // The trunk's base ring (at the root) has the root's radius 0.01·√2.
        let r = (0.01 * 2f64.sqrt()) as f32;
        assert!(m.positions.iter().any(|p| (p.length() - r).abs() < 1e-6));
        let leaves = n.leaves(0.1);
        assert_eq!(leaves.triangles.len(), 4, "one diamond per tip");
    }

    #[test]
    fn a_dangling_node_is_in_no_polyline() {
        let mut n = fork();
        n.push(DVec3::ONE, 1.0, 1.0);
        assert!(!n.reaches_root(4));
        assert!(n.polylines().iter().all(|l| !l.contains(&4)));
        assert_eq!(n.worst_imbalance(), 0.0, "a dangling node carries its own source");
    }
}
