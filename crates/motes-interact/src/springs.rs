//! Damped springs and spring networks (lectures 001 and 002): ropes, cloth with structural,
//! shear and bend springs, 3D lattices; pinned particles. A network is stepped as particles of
//! a [`motes::ParticleSystem`] ([`crate::in_system::SpringInteraction::join`]), explicitly by its
//! integrator or by backward Euler ([`crate::implicit`]).
//!
//! A spring between a and b with d = x_a − x_b, rest length s, stiffness k_s (N/m) and damping
//! k_d (N·s/m) pushes a by f_a = −(k_s(|d| − s) + k_d(ḋ·d)/|d|)·d/|d|, and b by −f_a.

use glam::DVec3;

/// One damped spring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// First particle.
    pub a: u32,
    /// Second particle.
    pub b: u32,
    /// Rest length, metres.
    pub rest: f64,
    /// Stiffness k_s, N/m.
    pub ks: f64,
    /// Damping k_d, N·s/m.
    pub kd: f64,
}

impl Spring {
    /// The force on `a` (b feels its negative).
    #[inline]
    #[must_use]
    pub fn force(&self, xa: DVec3, xb: DVec3, va: DVec3, vb: DVec3) -> DVec3 {
        let d = xa - xb;
        let l = d.length();
        if l <= 1e-12 {
            return DVec3::ZERO;
        }
        let n = d / l;
        -(self.ks * (l - self.rest) + self.kd * (va - vb).dot(n)) * n
    }

    /// The elastic energy ½k_s(|x_a − x_b| − s)², joules.
    #[inline]
    #[must_use]
    pub fn energy(&self, xa: DVec3, xb: DVec3) -> f64 {
        let stretch = (xa - xb).length() - self.rest;
        0.5 * self.ks * stretch * stretch
    }
}

/// Particles joined by springs, with pins and gravity.
#[derive(Clone, Debug, Default)]
pub struct SpringNet {
    /// Positions, metres.
    pub pos: Vec<DVec3>,
    /// Velocities, m/s.
    pub vel: Vec<DVec3>,
    /// Masses, kg.
    pub mass: Vec<f64>,
    /// Pinned particles do not move.
    pub pinned: Vec<bool>,
    /// The springs.
    pub springs: Vec<Spring>,
    /// Uniform acceleration, m/s². Default zero.
    pub gravity: DVec3,
    /// Linear air drag on every particle, N·s/m. Default 0.
    pub drag: f64,
    /// Triangles of the surface (cloth), for aerodynamic drag.
    pub triangles: Vec<[u32; 3]>,
    /// The air: wind velocity (m/s), density ρ (kg/m³) and drag coefficient C_d. A triangle of
    /// area A moving at u relative to the wind, with unit normal n, feels
    /// F = −½·ρ·C_d·A·|u|·(u·n)·n, a third on each corner. Default no air (ρ = 0).
    pub air: Air,
    /// Springs stretched beyond this strain (|d|/rest − 1) break after a step. Default none.
    pub tear_strain: Option<f64>,
}

/// The air around a cloth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    /// Wind velocity, m/s.
    pub wind: DVec3,
    /// Density ρ, kg/m³ (1.2 for air at sea level). Default 0: no aerodynamic force.
    pub density: f64,
    /// Drag coefficient C_d of a flat plate. Default 1.
    pub drag_coefficient: f64,
}

impl Default for Air {
    fn default() -> Self {
        Air { wind: DVec3::ZERO, density: 0.0, drag_coefficient: 1.0 }
    }
}

/// The aerodynamic force on a triangle with corners `x` moving at `v` in `air`.
#[must_use]
pub fn triangle_drag(x: [DVec3; 3], v: [DVec3; 3], air: &Air) -> DVec3 {
    let cross = (x[1] - x[0]).cross(x[2] - x[0]);
    let twice_area = cross.length();
    if twice_area <= 1e-18 || air.density == 0.0 {
        return DVec3::ZERO;
    }
    let n = cross / twice_area;
    let u = (v[0] + v[1] + v[2]) / 3.0 - air.wind;
    -0.5 * air.density * air.drag_coefficient * (0.5 * twice_area) * u.length() * u.dot(n) * n
}

/// Keeps the springs `holds` accepts; returns the ends of the others.
pub(crate) fn tear_springs(springs: &mut Vec<Spring>, mut holds: impl FnMut(&Spring) -> bool) -> Vec<(u32, u32)> {
    let mut broken = Vec::new();
    springs.retain(|s| {
        let keep = holds(s);
        if !keep {
            broken.push((s.a.min(s.b), s.a.max(s.b)));
        }
        keep
    });
    broken
}

/// Removes the triangles with an edge among `broken` (pairs of ends, smaller first).
pub(crate) fn drop_torn_triangles(triangles: &mut Vec<[u32; 3]>, broken: &[(u32, u32)]) {
    if broken.is_empty() {
        return;
    }
    let broken: std::collections::HashSet<(u32, u32)> = broken.iter().copied().collect();
    let edge = |a: u32, b: u32| broken.contains(&(a.min(b), a.max(b)));
    triangles.retain(|&[a, b, c]| !(edge(a, b) || edge(b, c) || edge(c, a)));
}

impl SpringNet {
    /// Adds a particle; returns its index.
    pub fn add(&mut self, x: DVec3, mass: f64) -> u32 {
        self.pos.push(x);
        self.vel.push(DVec3::ZERO);
        self.mass.push(mass);
        self.pinned.push(false);
        (self.pos.len() - 1) as u32
    }

    /// Joins a and b at their current distance.
    pub fn join(&mut self, a: u32, b: u32, ks: f64, kd: f64) {
        let rest = (self.pos[a as usize] - self.pos[b as usize]).length();
        self.springs.push(Spring { a, b, rest, ks, kd });
    }

    /// Every force (springs, gravity, drag) into `out`.
    pub fn forces(&self, out: &mut Vec<DVec3>) {
        out.clear();
        out.extend(self.mass.iter().zip(&self.vel).map(|(m, v)| self.gravity * *m - *v * self.drag));
        for s in &self.springs {
            let (a, b) = (s.a as usize, s.b as usize);
            let f = s.force(self.pos[a], self.pos[b], self.vel[a], self.vel[b]);
            out[a] += f;
            out[b] -= f;
        }
        if self.air.density != 0.0 {
            for t in &self.triangles {
                let [a, b, c] = t.map(|k| k as usize);
                let f = triangle_drag(
                    [self.pos[a], self.pos[b], self.pos[c]],
                    [self.vel[a], self.vel[b], self.vel[c]],
                    &self.air,
                ) / 3.0;
                out[a] += f;
                out[b] += f;
                out[c] += f;
            }
        }
    }

    /// Breaks the springs stretched beyond [`SpringNet::tear_strain`], and with them the
    /// triangles that have a broken spring as an edge (the cloth is cut there: no air pushes
    /// across the gap); returns how many springs broke.
    pub fn tear(&mut self) -> usize {
        let Some(limit) = self.tear_strain else { return 0 };
        let pos = &self.pos;
        let broken = tear_springs(&mut self.springs, |s| {
            (pos[s.a as usize] - pos[s.b as usize]).length() <= s.rest * (1.0 + limit)
        });
        drop_torn_triangles(&mut self.triangles, &broken);
        broken.len()
    }

    /// A rope of `n` (at least 2) particles from `start` to `end`, total mass `mass`, the first
    /// pinned.
    #[must_use]
    pub fn rope(start: DVec3, end: DVec3, n: usize, mass: f64, ks: f64, kd: f64) -> Self {
        let n = n.max(2);
        let mut net = SpringNet::default();
        for k in 0..n {
            net.add(start.lerp(end, k as f64 / (n - 1).max(1) as f64), mass / n as f64);
        }
        for k in 1..n as u32 {
            net.join(k - 1, k, ks, kd);
        }
        net.pinned[0] = true;
        net
    }

    /// A cloth of `w` × `h` (each at least 2) particles spaced `spacing` in the xy plane from `origin`, with
    /// structural (grid), shear (diagonal) and bend (every other particle) springs; the top row
    /// (largest y) is pinned at its two corners. Its triangles (two per grid square) feel the
    /// [`SpringNet::air`].
    #[must_use]
    pub fn cloth(origin: DVec3, w: usize, h: usize, spacing: f64, mass: f64, ks: f64, kd: f64) -> Self {
        let (w, h) = (w.max(2), h.max(2));
        let mut net = SpringNet::default();
        for y in 0..h {
            for x in 0..w {
                net.add(origin + DVec3::new(x as f64 * spacing, y as f64 * spacing, 0.0), mass / (w * h) as f64);
            }
        }
        let at = |x: usize, y: usize| (y * w + x) as u32;
        for y in 0..h {
            for x in 0..w {
                if x + 1 < w {
                    net.join(at(x, y), at(x + 1, y), ks, kd);
                }
                if y + 1 < h {
                    net.join(at(x, y), at(x, y + 1), ks, kd);
                }
                if x + 1 < w && y + 1 < h {
                    net.join(at(x, y), at(x + 1, y + 1), ks, kd);
                    net.join(at(x + 1, y), at(x, y + 1), ks, kd);
                    net.triangles.push([at(x, y), at(x + 1, y), at(x + 1, y + 1)]);
                    net.triangles.push([at(x, y), at(x + 1, y + 1), at(x, y + 1)]);
                }
                if x + 2 < w {
                    net.join(at(x, y), at(x + 2, y), ks * 0.2, kd);
                }
                if y + 2 < h {
                    net.join(at(x, y), at(x, y + 2), ks * 0.2, kd);
                }
            }
        }
        net.pinned[at(0, h - 1) as usize] = true;
        net.pinned[at(w - 1, h - 1) as usize] = true;
        net
    }

    /// A network from a triangle mesh (lecture 001's car blown away by the wind): its vertices
    /// (those in one cell of a grid 10⁻⁵ of the mesh's diagonal welded into one, so a mesh split
    /// along seams holds together) become particles sharing `mass` equally, each edge a spring, and each pair
    /// of triangles sharing an edge a bend spring (a fifth as stiff) between their opposite
    /// corners, so the surface keeps its shape; its triangles feel the [`SpringNet::air`].
    /// Degenerate triangles (two corners welded) are dropped. Nothing is pinned.
    #[must_use]
    pub fn mesh(positions: &[DVec3], triangles: &[[u32; 3]], mass: f64, ks: f64, kd: f64) -> Self {
        use std::collections::BTreeMap;
        // Cells 10⁻⁵ of the mesh's own size, counted from its lowest corner (so where it is
        // placed does not change what is welded).
        let lo = positions.iter().fold(DVec3::INFINITY, |m, p| m.min(*p));
        let hi = positions.iter().fold(DVec3::NEG_INFINITY, |m, p| m.max(*p));
        let quantum = ((hi - lo).length() * 1e-5).max(f64::MIN_POSITIVE);
        let mut net = SpringNet::default();
        let mut welded: BTreeMap<(i64, i64, i64), u32> = BTreeMap::new();
        let mut index = Vec::with_capacity(positions.len());
        for p in positions {
            let q = ((*p - lo) / quantum).round();
            let key = (q.x as i64, q.y as i64, q.z as i64);
            let next = welded.len() as u32;
            let k = *welded.entry(key).or_insert(next);
            if k == next {
                net.add(*p, 0.0);
            }
            index.push(k);
        }
        let n = net.pos.len().max(1);
        net.mass.iter_mut().for_each(|m| *m = mass / n as f64);
        // Each edge once (its ends in order), with the corners opposite it.
        let mut edges: BTreeMap<(u32, u32), Vec<u32>> = BTreeMap::new();
        for t in triangles {
            let Some(c) = t.iter().map(|&i| index.get(i as usize).copied()).collect::<Option<Vec<u32>>>() else {
                continue;
            };
            if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] {
                continue;
            }
            net.triangles.push([c[0], c[1], c[2]]);
            for k in 0..3 {
                let (a, b, o) = (c[k], c[(k + 1) % 3], c[(k + 2) % 3]);
                edges.entry((a.min(b), a.max(b))).or_default().push(o);
            }
        }
        for ((a, b), opposite) in &edges {
            net.join(*a, *b, ks, kd);
            if let [o1, o2] = opposite[..]
                && o1 != o2
            {
                net.join(o1, o2, ks * 0.2, kd);
            }
        }
        net
    }

    /// A jelly cube: an `n`³ lattice spaced `spacing` from `origin`, joined to its 26
    /// neighbours (edges, face and body diagonals).
    #[must_use]
    pub fn lattice(origin: DVec3, n: usize, spacing: f64, mass: f64, ks: f64, kd: f64) -> Self {
        let mut net = SpringNet::default();
        let at = |x: usize, y: usize, z: usize| ((z * n + y) * n + x) as u32;
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    net.add(origin + DVec3::new(x as f64, y as f64, z as f64) * spacing, mass / (n * n * n) as f64);
                }
            }
        }
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    for (dx, dy, dz) in (0..27).map(|k| (k % 3, (k / 3) % 3, k / 9)) {
                        let (ox, oy, oz) = (x + dx, y + dy, z + dz);
                        // Each pair once: offsets in {0, 1, 2} − 1, taken with a positive first
                        // non-zero component.
                        let o = (dx as i32 - 1, dy as i32 - 1, dz as i32 - 1);
                        let positive = o.2 > 0 || (o.2 == 0 && (o.1 > 0 || (o.1 == 0 && o.0 > 0)));
                        if !positive || ox < 1 || oy < 1 || oz < 1 || ox > n || oy > n || oz > n {
                            continue;
                        }
                        net.join(at(x, y, z), at(ox - 1, oy - 1, oz - 1), ks, kd);
                    }
                }
            }
        }
        net
    }
}
