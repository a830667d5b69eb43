//! Boids (Reynolds 1987) as an interaction: each bird of the flock steers by what it sees of its
//! neighbours within a radius — away from those too close (separation), toward their mean
//! velocity (alignment) and toward their centre (cohesion) — found through a cell grid.

use crate::cells::{CellList, Domain};
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, Scope, SubStep};
use rayon::prelude::*;

/// A flock's steering rules. The accelerations (m/s²) of bird i with neighbours j (within
/// `radius`, of the flock):
///
/// - separation: `separation_weight` · Σ_{d < separation} (1 − d/separation) · (xᵢ − xⱼ)/d;
/// - alignment: `alignment` · (mean vⱼ − vᵢ);
/// - cohesion: `cohesion` · (mean xⱼ − xᵢ).
///
/// Speeds are not limited here: a `speed_limit` force does that.
#[derive(Clone, Debug)]
pub struct Boids {
    /// Neighbours within this distance are seen, metres.
    pub radius: f64,
    /// Neighbours nearer than this push away, metres (at most `radius`).
    pub separation: f64,
    /// Acceleration of the separation at zero distance, m/s².
    pub separation_weight: f64,
    /// Rate at which a bird takes its neighbours' mean velocity, 1/s.
    pub alignment: f64,
    /// Rate at which a bird is drawn to its neighbours' centre, 1/s².
    pub cohesion: f64,
    /// The birds: the particles of these emitters. Default all.
    pub scope: Scope,
    cells: CellList,
    members: Vec<u32>,
    pos: Vec<DVec3>,
    vel: Vec<DVec3>,
    acc: Vec<DVec3>,
}

impl Boids {
    /// A flock seeing `radius` metres, keeping `separation` metres apart, with the weights of
    /// the three rules.
    #[must_use]
    pub fn new(radius: f64, separation: f64, separation_weight: f64, alignment: f64, cohesion: f64) -> Self {
        Boids {
            radius,
            separation: separation.min(radius),
            separation_weight,
            alignment,
            cohesion,
            scope: Scope::All,
            cells: CellList::default(),
            members: Vec::new(),
            pos: Vec::new(),
            vel: Vec::new(),
            acc: Vec::new(),
        }
    }

    /// Each bird's acceleration into `self.acc` (by member), from the store's state.
    fn compute(&mut self, p: &Particles) {
        super::read_members(p, self.scope, &mut self.members, &mut self.pos, Some(&mut self.vel));
        self.acc.clear();
        self.acc.resize(self.members.len(), DVec3::ZERO);
        if self.members.len() < 2 || self.radius.is_nan() || self.radius <= 0.0 {
            return;
        }
        let domain = Domain::open();
        self.cells.build(&self.pos, self.radius, &domain);
        let (pos, vel, cells) = (&self.pos, &self.vel, &self.cells);
        let (r2, s) = (self.radius * self.radius, self.separation);
        let (ws, wa, wc) = (self.separation_weight, self.alignment, self.cohesion);
        // Each bird alone, its neighbours in the grid's fixed order: the same bits on any
        // number of threads.
        self.acc.par_iter_mut().enumerate().with_min_len(256).for_each(|(i, a)| {
            let xi = pos[i];
            let (mut push, mut mean_v, mut mean_x, mut n) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, 0u32);
            cells.for_each_candidate(xi, &domain, |j| {
                let j = j as usize;
                if j == i {
                    return;
                }
                let d = xi - pos[j];
                let d2 = d.length_squared();
                if d2 > r2 {
                    return;
                }
                n += 1;
                mean_v += vel[j];
                mean_x += pos[j];
                let dist = d2.sqrt();
                if dist < s && dist > 0.0 {
                    push += d * ((1.0 - dist / s) / dist);
                }
            });
            if n > 0 {
                let k = 1.0 / f64::from(n);
                *a = push * ws + (mean_v * k - vel[i]) * wa + (mean_x * k - xi) * wc;
            }
        });
    }
}

impl Interaction for Boids {
    fn reads_velocity(&self) -> bool {
        true
    }

    fn describe(&self) -> String {
        format!(
            "boids: neighbours within {} m, separation {} m (weight {} m/s²), alignment {} /s, cohesion {} /s² (a cell grid: about N × neighbours per evaluation)",
            self.radius, self.separation, self.separation_weight, self.alignment, self.cohesion
        )
    }

    /// Steering is not a sum of equal and opposite pairs.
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

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
