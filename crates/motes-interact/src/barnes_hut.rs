//! Barnes–Hut gravitation: an octree whose cells stand in for their bodies as one point mass at
//! their centre of mass when they look small from the target (side / distance < θ) — lecture
//! 001's "group particles into equivalent point masses".

use glam::DVec3;
use rayon::prelude::*;

/// Bodies per leaf. Small leaves: a group's walk that must open a leaf takes its bodies one by
/// one, so fewer bodies per leaf mean fewer interactions (at N = 50,000, θ = 0.5: 2,925 per
/// body with leaves of 8 against 4,104 with leaves of 32) for a larger tree.
const LEAF: usize = 8;
/// Most bodies sharing one interaction list (one tree walk) in [`Octree::accelerations`]: with
/// leaves of 8 the walks are a large share of the time, and 256 halves their number for ~10 %
/// more interactions (at N = 50,000 the fastest of 64 to 1024, by the least of four runs).
const GROUP: usize = 256;

#[derive(Clone, Copy, Debug, Default)]
struct Node {
    /// Centre of mass and total mass.
    com: DVec3,
    mass: f64,
    /// Side of the cell, and its lower corner.
    side: f64,
    lo: DVec3,
    /// Children: `first..first + count` in `nodes`; none for a leaf.
    first: u32,
    count: u32,
    /// The bodies of the whole subtree: `bodies..bodies + bodies_count` of `order`.
    bodies: u32,
    bodies_count: u32,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.count == 0
    }

    fn children(&self) -> std::ops::Range<u32> {
        self.first..self.first + self.count
    }

    fn body_range(&self) -> std::ops::Range<usize> {
        self.bodies as usize..(self.bodies + self.bodies_count) as usize
    }
}

/// An octree over bodies, rebuilt each step.
#[derive(Clone, Debug, Default)]
pub struct Octree {
    nodes: Vec<Node>,
    order: Vec<u32>,
    /// Positions and masses in tree order (`order`): a node's bodies are one contiguous run,
    /// read in sequence by the walks rather than gathered from all over memory.
    sorted: Vec<(DVec3, f64)>,
}

impl Octree {
    /// Builds the tree over `pos` and `mass`.
    pub fn build(&mut self, pos: &[DVec3], mass: &[f64]) {
        self.nodes.clear();
        self.order.clear();
        self.order.extend(0..pos.len() as u32);
        self.sorted.clear();
        if pos.is_empty() {
            return;
        }
        let lo = pos.iter().copied().fold(DVec3::splat(f64::INFINITY), DVec3::min);
        let hi = pos.iter().copied().fold(DVec3::splat(f64::NEG_INFINITY), DVec3::max);
        let side = (hi - lo).max_element().max(1e-12) * 1.0001;
        self.nodes.push(Node::default());
        let mut order = std::mem::take(&mut self.order);
        self.subdivide((pos, mass), 0, &mut order, 0, (lo, side), 0);
        self.order = order;
        self.sorted.extend(self.order.iter().map(|&k| (pos[k as usize], mass[k as usize])));
    }

    fn subdivide(
        &mut self,
        (pos, mass): (&[DVec3], &[f64]),
        node: usize,
        order: &mut [u32],
        offset: usize,
        (lo, side): (DVec3, f64),
        depth: u32,
    ) {
        let (mut com, mut m) = (DVec3::ZERO, 0.0);
        for &k in order.iter() {
            com += pos[k as usize] * mass[k as usize];
            m += mass[k as usize];
        }
        let com = if m > 0.0 { com / m } else { lo + DVec3::splat(0.5 * side) };
        let cell = Node {
            com,
            mass: m,
            side,
            lo,
            first: 0,
            count: 0,
            bodies: offset as u32,
            bodies_count: order.len() as u32,
        };
        if order.len() <= LEAF || depth > 40 {
            self.nodes[node] = cell;
            return;
        }
        // Partition the bodies by octant (a counting sort on the octant index, stable).
        let mid = lo + DVec3::splat(0.5 * side);
        let octant =
            |x: DVec3| ((x.x >= mid.x) as usize) | (((x.y >= mid.y) as usize) << 1) | (((x.z >= mid.z) as usize) << 2);
        let mut counts = [0usize; 8];
        for &k in order.iter() {
            counts[octant(pos[k as usize])] += 1;
        }
        let mut starts = [0usize; 9];
        for o in 0..8 {
            starts[o + 1] = starts[o] + counts[o];
        }
        let copy: Vec<u32> = order.to_vec();
        let mut cursor = starts;
        for k in copy {
            let o = octant(pos[k as usize]);
            order[cursor[o]] = k;
            cursor[o] += 1;
        }
        let children: Vec<usize> = (0..8).filter(|&o| counts[o] > 0).collect();
        let first = self.nodes.len();
        self.nodes.extend(std::iter::repeat_n(Node::default(), children.len()));
        self.nodes[node] = Node { first: first as u32, count: children.len() as u32, ..cell };
        for (c, &o) in children.iter().enumerate() {
            let off = DVec3::new((o & 1) as f64, ((o >> 1) & 1) as f64, ((o >> 2) & 1) as f64) * (0.5 * side);
            let (a, b) = (starts[o], starts[o + 1]);
            self.subdivide((pos, mass), first + c, &mut order[a..b], offset + a, (lo + off, 0.5 * side), depth + 1);
        }
    }

    /// The acceleration at `x` (G = 1, softening ε), opening cells with side/distance ≥ θ.
    #[must_use]
    pub fn acceleration_at(&self, x: DVec3, theta: f64, eps: f64) -> DVec3 {
        let eps2 = eps * eps;
        let mut acc = DVec3::ZERO;
        if self.nodes.is_empty() {
            return acc;
        }
        let mut stack = [0u32; 64 * 8];
        let mut top = 1usize;
        stack[0] = 0;
        let theta2 = theta * theta;
        while top > 0 {
            top -= 1;
            let n = &self.nodes[stack[top] as usize];
            let d = n.com - x;
            let r2 = d.length_squared();
            // A cell that holds the target is always opened (at large θ its centre of mass
            // could otherwise look far enough).
            let inside = (x - n.lo).min_element() >= 0.0 && (n.lo + DVec3::splat(n.side) - x).min_element() >= 0.0;
            if !inside && n.side * n.side < theta2 * r2 {
                let inv = 1.0 / (r2 + eps2).sqrt();
                acc += d * (n.mass * inv * inv * inv);
            } else if n.is_leaf() {
                for &(y, m) in &self.sorted[n.body_range()] {
                    let d = y - x;
                    let r2 = d.length_squared() + eps2;
                    if r2 > 0.0 {
                        let inv = 1.0 / r2.sqrt();
                        acc += d * (m * inv * inv * inv);
                    }
                }
            } else {
                for c in n.children() {
                    stack[top] = c;
                    top += 1;
                }
            }
        }
        acc
    }

    /// Groups: the highest subtrees of at most [`GROUP`] bodies (or leaves), in body order.
    fn groups(&self) -> Vec<&Node> {
        let mut groups: Vec<&Node> = Vec::new();
        let mut pending = vec![0usize];
        while let Some(k) = pending.pop() {
            let n = &self.nodes[k];
            if n.is_leaf() || n.bodies_count as usize <= GROUP {
                groups.push(n);
            } else {
                pending.extend(n.children().map(|c| c as usize));
            }
        }
        groups.sort_by_key(|n| n.bodies);
        groups
    }

    /// The interaction list of a group whose bodies lie in the box `lo..hi`: `visit` gets each
    /// cell taken as a point mass (its side below θ times its centre of mass's distance to the
    /// box; θ² is `theta2`) and each body of the leaves that are opened.
    fn walk(&self, lo: DVec3, hi: DVec3, theta2: f64, stack: &mut Vec<u32>, mut visit: impl FnMut(DVec3, f64)) {
        stack.clear();
        stack.push(0);
        while let Some(k) = stack.pop() {
            let n = &self.nodes[k as usize];
            let gap = n.com - n.com.clamp(lo, hi);
            // Any cell, leaf or not, that looks small enough is one point mass, unless its box
            // overlaps the group's (it may hold the group's own bodies).
            let hi_n = n.lo + DVec3::splat(n.side);
            let overlaps = (hi - n.lo).min_element() >= 0.0 && (hi_n - lo).min_element() >= 0.0;
            if !overlaps && n.side * n.side < theta2 * gap.length_squared() {
                visit(n.com, n.mass);
            } else if n.is_leaf() {
                for &(y, m) in &self.sorted[n.body_range()] {
                    visit(y, m);
                }
            } else {
                stack.extend(n.children());
            }
        }
    }

    /// Potential energy −½·Σ_i Σ_j G·m_i·m_j/√(r² + ε²) (each pair once), G = `g`, with the
    /// tree's approximation: the same interaction lists as [`Octree::accelerations`] (a cell far
    /// enough for the opening angle θ is its centre of mass), summed in f64. A body does not
    /// count itself (nor a body at exactly its position). For diagnostics: about the cost of a
    /// force evaluation on the scalar units.
    #[must_use]
    pub fn potential(&self, g: f64, theta: f64, eps: f64) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        let eps2 = eps * eps;
        let theta2 = theta * theta;
        let groups = self.groups();
        let sums: Vec<f64> = groups
            .into_par_iter()
            .with_min_len(8)
            .map_init(
                || (Vec::<(DVec3, f64)>::new(), Vec::<u32>::new()),
                |(list, stack), group| {
                    let bodies = &self.sorted[group.body_range()];
                    let (lo, hi) = bounds(bodies);
                    list.clear();
                    self.walk(lo, hi, theta2, stack, |y, m| list.push((y, m)));
                    let mut u = 0.0;
                    for &(x, mi) in bodies {
                        let mut ui = 0.0;
                        for &(y, mj) in list.iter() {
                            let r2 = (y - x).length_squared();
                            if r2 > 0.0 {
                                ui -= mj / (r2 + eps2).sqrt();
                            }
                        }
                        u += mi * ui;
                    }
                    u
                },
            )
            .collect();
        0.5 * g * sums.iter().sum::<f64>()
    }

    /// Accelerations of every body, G = `g`, in parallel. The tree is walked once per group (the
    /// highest subtrees of at most 256 bodies) for all its bodies together (Barnes 1990): a cell
    /// is taken as a point mass when its side is below θ times its centre of mass's distance to
    /// the group's bounding box (so at least as accurate as the per-body criterion of
    /// [`Octree::acceleration_at`]); the list of point masses and bodies is then summed for the
    /// group's bodies, eight at a time, by the f32 vector kernel of [`crate::gravity`]
    /// (coordinates relative to the group, so f32 keeps ~1e-7 of the distances that matter; the
    /// tree's own error is ~1e-3). Groups larger than the leaves mean fewer walks and full
    /// vector lanes for a few more interactions each.
    pub fn accelerations(&self, g: f64, theta: f64, eps: f64, acc: &mut [DVec3]) {
        self.accelerations_with(g, theta, eps, Accuracy::Fast, acc);
    }

    /// [`Octree::accelerations`] with the summation chosen: [`Accuracy::Fast`] (the f32 vector
    /// kernel with the 12-bit reciprocal square root: a force-error floor near 1e-4 whatever θ)
    /// or [`Accuracy::Exact`] (each group's list summed in f64 with a full square root: the
    /// error is the opening angle's alone, and θ = 0 is the direct sum to rounding).
    pub fn accelerations_with(&self, g: f64, theta: f64, eps: f64, accuracy: Accuracy, acc: &mut [DVec3]) {
        if self.nodes.is_empty() {
            return;
        }
        // One walk per group builds the interaction list all its bodies share; its bodies are a
        // contiguous run of `order`, so the accelerations come out in tree order.
        let groups = self.groups();
        let mut in_order = vec![DVec3::ZERO; self.order.len()];
        let mut runs: Vec<(&Node, &mut [DVec3])> = Vec::with_capacity(groups.len());
        let mut rest: &mut [DVec3] = &mut in_order;
        for group in groups {
            let (mine, tail) = std::mem::take(&mut rest).split_at_mut(group.bodies_count as usize);
            runs.push((group, mine));
            rest = tail;
        }
        let eps2 = eps * eps;
        let theta2 = theta * theta;
        runs.into_par_iter().with_min_len(8).for_each_init(
            || (crate::gravity::Bodies32::default(), Vec::<u32>::new()),
            |(list, stack), (group, out)| {
                let bodies = &self.sorted[group.body_range()];
                let (lo, hi) = bounds(bodies);
                // The list in f32 relative to the group's centre, so that nearby bodies keep
                // their digits; summed by the vector kernel.
                let centre = 0.5 * (lo + hi);
                let push = |list: &mut crate::gravity::Bodies32, y: DVec3, m: f64| {
                    let r = y - centre;
                    list.x.push(r.x as f32);
                    list.y.push(r.y as f32);
                    list.z.push(r.z as f32);
                    list.m.push(m as f32);
                };
                list.x.clear();
                list.y.clear();
                list.z.clear();
                list.m.clear();
                if accuracy == Accuracy::Exact {
                    // The list in f64, each body's sum in f64 (a body meets itself at distance
                    // 0, which adds nothing).
                    let mut exact: Vec<(DVec3, f64)> = Vec::new();
                    self.walk(lo, hi, theta2, stack, |y, m| exact.push((y, m)));
                    for (b, a) in bodies.iter().zip(out.iter_mut()) {
                        let mut sum = DVec3::ZERO;
                        for &(y, m) in &exact {
                            let d = y - b.0;
                            let r2 = d.length_squared();
                            if r2 == 0.0 {
                                continue;
                            }
                            let s = r2 + eps2;
                            sum += d * (m / (s * s.sqrt()));
                        }
                        *a = sum * g;
                    }
                    return;
                }
                self.walk(lo, hi, theta2, stack, |y, m| push(list, y, m));
                for (chunk, outs) in bodies.chunks(8).zip(out.chunks_mut(8)) {
                    let mut t = ([0f32; 8], [0f32; 8], [0f32; 8]);
                    for (k, b) in chunk.iter().enumerate() {
                        let r = b.0 - centre;
                        (t.0[k], t.1[k], t.2[k]) = (r.x as f32, r.y as f32, r.z as f32);
                    }
                    // The 12-bit 1/√r² estimate: its ~1e-3 is a tenth of the opening angle's error.
                    let sums = crate::gravity::sum_on_targets(
                        t,
                        chunk.len(),
                        list,
                        eps2 as f32,
                        crate::gravity::Rsqrt::Estimate,
                    );
                    for (a, s) in outs.iter_mut().zip(sums) {
                        *a = DVec3::new(s[0] as f64, s[1] as f64, s[2] as f64) * g;
                    }
                }
            },
        );
        for (&k, a) in self.order.iter().zip(&in_order) {
            acc[k as usize] = *a;
        }
    }
}

/// How a tree's interaction lists are summed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Accuracy {
    /// The f32 vector kernel with the 12-bit reciprocal square root (force error floor ~1e-4).
    /// The default: effects and galaxies.
    #[default]
    Fast,
    /// f64 sums with a full square root: only the opening angle's error remains, and θ = 0 is
    /// the direct sum to rounding. About an order of magnitude slower.
    Exact,
}

/// The bounding box of `bodies`.
fn bounds(bodies: &[(DVec3, f64)]) -> (DVec3, DVec3) {
    let lo = bodies.iter().map(|b| b.0).fold(DVec3::splat(f64::INFINITY), DVec3::min);
    let hi = bodies.iter().map(|b| b.0).fold(DVec3::splat(f64::NEG_INFINITY), DVec3::max);
    (lo, hi)
}
