//! Spreading points evenly over a surface by repulsion (Turk 1992, "Re-tiling polygonal
//! surfaces"; lecture 001): particles held on a sphere or a triangle mesh push each other apart
//! within a radius until they are evenly spaced, to place leaves, grass or hair roots.

use crate::cells::{CellList, Domain};
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, Scope, SubStep, TriMesh};
use rayon::prelude::*;
use std::sync::Arc;

/// The surface the points are held on.
#[derive(Clone, Debug)]
pub enum Surface {
    /// A sphere, metres.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// A triangle mesh (its closest point).
    Mesh(Arc<TriMesh>),
}

impl Surface {
    /// The nearest point of the surface to `x`, and the surface's unit normal there.
    #[must_use]
    pub fn project(&self, x: Vec3) -> (Vec3, Vec3) {
        match self {
            Surface::Sphere { center, radius } => {
                let n = (x - *center).normalize_or(Vec3::Y);
                (*center + n * *radius, n)
            }
            Surface::Mesh(m) => m.closest_point(x),
        }
    }

    /// Its area, m².
    #[must_use]
    pub fn area(&self) -> f64 {
        match self {
            Surface::Sphere { radius, .. } => 4.0 * std::f64::consts::PI * f64::from(*radius).powi(2),
            Surface::Mesh(m) => m.areas().iter().map(|a| f64::from(*a)).sum(),
        }
    }
}

/// Points that repel within `radius` — a push of `strength`·(1 − d/radius) m/s² along the
/// line between them — and are held on `surface`: after every step each is moved to the
/// surface's nearest point and loses the velocity along its normal. With a drag they settle
/// evenly spaced; Turk's radius for n points on area A is 2·√(A/n).
#[derive(Clone, Debug)]
pub struct Spread {
    /// The surface.
    pub surface: Surface,
    /// Reach of the repulsion, metres.
    pub radius: f64,
    /// Push at zero distance, m/s².
    pub strength: f64,
    /// The points: the particles of these emitters. Default all.
    pub scope: Scope,
    cells: CellList,
    members: Vec<u32>,
    pos: Vec<DVec3>,
    acc: Vec<DVec3>,
}

impl Spread {
    /// Points on `surface` repelling within `radius` with a push of `strength` m/s².
    #[must_use]
    pub fn new(surface: Surface, radius: f64, strength: f64) -> Self {
        Spread {
            surface,
            radius,
            strength,
            scope: Scope::All,
            cells: CellList::default(),
            members: Vec::new(),
            pos: Vec::new(),
            acc: Vec::new(),
        }
    }

    /// Turk's repulsion radius for `n` points on the surface: 2·√(area / n).
    #[must_use]
    pub fn turk_radius(surface: &Surface, n: usize) -> f64 {
        2.0 * (surface.area() / n.max(1) as f64).sqrt()
    }

    fn compute(&mut self, p: &Particles) {
        super::read_members(p, self.scope, &mut self.members, &mut self.pos, None);
        self.acc.clear();
        self.acc.resize(self.members.len(), DVec3::ZERO);
        if self.members.len() < 2 || self.radius.is_nan() || self.radius <= 0.0 {
            return;
        }
        let domain = Domain::open();
        self.cells.build(&self.pos, self.radius, &domain);
        let (pos, cells, r, k) = (&self.pos, &self.cells, self.radius, self.strength);
        // Each point alone, its neighbours in the grid's fixed order: the same bits on any
        // number of threads.
        self.acc.par_iter_mut().enumerate().with_min_len(256).for_each(|(i, a)| {
            let xi = pos[i];
            let mut push = DVec3::ZERO;
            cells.for_each_candidate(xi, &domain, |j| {
                let j = j as usize;
                if j == i {
                    return;
                }
                let d = xi - pos[j];
                let dist = d.length();
                if dist < r && dist > 0.0 {
                    push += d * ((1.0 - dist / r) / dist);
                }
            });
            *a = push * k;
        });
    }
}

impl Interaction for Spread {
    fn reads_velocity(&self) -> bool {
        false
    }

    fn describe(&self) -> String {
        format!(
            "points spread over a {} by repulsion within {} m (push {} m/s²; a cell grid)",
            match self.surface {
                Surface::Sphere { .. } => "sphere",
                Surface::Mesh(_) => "mesh",
            },
            self.radius,
            self.strength
        )
    }

    fn conserves_momentum(&self) -> bool {
        false
    }

    fn forces(&mut self, p: &Particles, _step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        self.compute(p);
        super::add_member_forces(p, &self.members, &self.acc, force);
        None
    }

    fn forces64(&mut self, p: &Particles, _step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        self.compute(p);
        super::add_member_forces64(p, &self.members, &self.acc, force);
        None
    }

    /// Back onto the surface, velocity along the normal removed: the members of the last force
    /// evaluation (the same sub-step, so the same indices).
    fn constrain(&mut self, pos: &mut [Vec3], vel: &mut [Vec3], _ids: &[u64]) -> bool {
        let mut moved = false;
        for &i in &self.members {
            let i = i as usize;
            if i >= pos.len() {
                continue;
            }
            let (q, n) = self.surface.project(pos[i]);
            if q != pos[i] {
                pos[i] = q;
                moved = true;
            }
            let vn = vel[i].dot(n);
            if vn != 0.0 {
                vel[i] -= n * vn;
                moved = true;
            }
        }
        moved
    }

    /// The same in f64: onto the surface (a sphere exactly; a mesh by its f32 closest point),
    /// the normal velocity removed.
    fn constrain64(&mut self, pos: &mut [DVec3], vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        let mut moved = false;
        for &i in &self.members {
            let i = i as usize;
            if i >= pos.len() {
                continue;
            }
            let (q, n) = match &self.surface {
                Surface::Sphere { center, radius } => {
                    let c = center.as_dvec3();
                    let n = (pos[i] - c).normalize_or(DVec3::Y);
                    (c + n * f64::from(*radius), n)
                }
                Surface::Mesh(_) => {
                    let (q, n) = self.surface.project(pos[i].as_vec3());
                    (q.as_dvec3(), n.as_dvec3())
                }
            };
            if q != pos[i] {
                pos[i] = q;
                moved = true;
            }
            let vn = vel[i].dot(n);
            if vn != 0.0 {
                vel[i] -= n * vn;
                moved = true;
            }
        }
        Some(moved)
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
