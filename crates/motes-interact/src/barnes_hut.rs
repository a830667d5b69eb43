//! Barnes–Hut gravitation: an octree whose cells stand in for their bodies as one point mass at
//! their centre of mass when they look small from the target (side / distance < θ) — lecture
//! 001's "group particles into equivalent point masses".

use glam::DVec3;
use rayon::prelude::*;

/// Bodies per leaf.
const LEAF: usize = 8;

#[derive(Clone, Copy, Debug, Default)]
struct Node {
    /// Centre of mass and total mass.
    com: DVec3,
    mass: f64,
    /// Side of the cell.
    side: f64,
    /// Children: `first..first + count` in `nodes` when internal; bodies
    /// `first..first + count` of `order` when a leaf.
    first: u32,
    count: u32,
    leaf: bool,
}

/// An octree over bodies, rebuilt each step.
#[derive(Clone, Debug, Default)]
pub struct Octree {
    nodes: Vec<Node>,
    order: Vec<u32>,
    pos: Vec<DVec3>,
    mass: Vec<f64>,
}

impl Octree {
    /// Builds the tree over `pos` and `mass`.
    pub fn build(&mut self, pos: &[DVec3], mass: &[f64]) {
        self.nodes.clear();
        self.order.clear();
        self.order.extend(0..pos.len() as u32);
        self.pos.clear();
        self.pos.extend_from_slice(pos);
        self.mass.clear();
        self.mass.extend_from_slice(mass);
        if pos.is_empty() {
            return;
        }
        let lo = pos.iter().copied().fold(DVec3::splat(f64::INFINITY), DVec3::min);
        let hi = pos.iter().copied().fold(DVec3::splat(f64::NEG_INFINITY), DVec3::max);
        let side = (hi - lo).max_element().max(1e-12) * 1.0001;
        self.nodes.push(Node::default());
        let mut order = std::mem::take(&mut self.order);
        self.subdivide(0, &mut order, 0, lo, side, 0);
        self.order = order;
    }

    fn subdivide(&mut self, node: usize, order: &mut [u32], offset: usize, lo: DVec3, side: f64, depth: u32) {
        let (mut com, mut m) = (DVec3::ZERO, 0.0);
        for &k in order.iter() {
            com += self.pos[k as usize] * self.mass[k as usize];
            m += self.mass[k as usize];
        }
        let com = if m > 0.0 { com / m } else { lo + DVec3::splat(0.5 * side) };
        if order.len() <= LEAF || depth > 40 {
            self.nodes[node] = Node { com, mass: m, side, first: offset as u32, count: order.len() as u32, leaf: true };
            return;
        }
        // Partition the bodies by octant (a counting sort on the octant index, stable).
        let mid = lo + DVec3::splat(0.5 * side);
        let octant =
            |x: DVec3| ((x.x >= mid.x) as usize) | (((x.y >= mid.y) as usize) << 1) | (((x.z >= mid.z) as usize) << 2);
        let mut counts = [0usize; 8];
        for &k in order.iter() {
            counts[octant(self.pos[k as usize])] += 1;
        }
        let mut starts = [0usize; 9];
        for o in 0..8 {
            starts[o + 1] = starts[o] + counts[o];
        }
        let copy: Vec<u32> = order.to_vec();
        let mut cursor = starts;
        for k in copy {
            let o = octant(self.pos[k as usize]);
            order[cursor[o]] = k;
            cursor[o] += 1;
        }
        let children: Vec<usize> = (0..8).filter(|&o| counts[o] > 0).collect();
        let first = self.nodes.len();
        self.nodes.extend(std::iter::repeat_n(Node::default(), children.len()));
        self.nodes[node] = Node { com, mass: m, side, first: first as u32, count: children.len() as u32, leaf: false };
        for (c, &o) in children.iter().enumerate() {
            let off = DVec3::new((o & 1) as f64, ((o >> 1) & 1) as f64, ((o >> 2) & 1) as f64) * (0.5 * side);
            let (a, b) = (starts[o], starts[o + 1]);
            self.subdivide(first + c, &mut order[a..b], offset + a, lo + off, 0.5 * side, depth + 1);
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
            if n.leaf {
                for &k in &self.order[n.first as usize..(n.first + n.count) as usize] {
                    let d = self.pos[k as usize] - x;
                    let r2 = d.length_squared() + eps2;
                    if r2 > 0.0 {
                        let inv = 1.0 / r2.sqrt();
                        acc += d * (self.mass[k as usize] * inv * inv * inv);
                    }
                }
            } else if n.side * n.side < theta2 * r2 {
                let inv = 1.0 / (r2 + eps2).sqrt();
                acc += d * (n.mass * inv * inv * inv);
            } else {
                for c in n.first..n.first + n.count {
                    stack[top] = c;
                    top += 1;
                }
            }
        }
        acc
    }

    /// Accelerations of every body (G times [`Octree::acceleration_at`]), in parallel.
    pub fn accelerations(&self, g: f64, theta: f64, eps: f64, acc: &mut [DVec3]) {
        acc.par_iter_mut().enumerate().with_min_len(256).for_each(|(i, a)| {
            *a = self.acceleration_at(self.pos[i], theta, eps) * g;
        });
    }
}
