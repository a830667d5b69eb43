//! Barnes–Hut gravity as an interaction.

use super::read;
use crate::barnes_hut::Octree;
use crate::cells::Domain;
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, SubStep};

/// Newton's gravitation between every two particles by Barnes–Hut.
#[derive(Clone, Debug)]
pub struct TreeGravity {
    /// The gravitational constant G (m³/(kg·s²), or 1 in reduced units).
    pub g: f64,
    /// Opening angle θ.
    pub theta: f64,
    /// Softening length, metres.
    pub softening: f64,
    /// How the interaction lists are summed. Default [`crate::barnes_hut::Accuracy::Fast`].
    pub accuracy: crate::barnes_hut::Accuracy,
    tree: Octree,
    pos: Vec<DVec3>,
    mass: Vec<f64>,
    acc: Vec<DVec3>,
}

impl TreeGravity {
    /// Gravity with constant `g`, opening angle `theta` and `softening`.
    #[must_use]
    pub fn new(g: f64, theta: f64, softening: f64) -> Self {
        TreeGravity {
            g,
            theta,
            softening,
            accuracy: Default::default(),
            tree: Octree::default(),
            pos: Vec::new(),
            mass: Vec::new(),
            acc: Vec::new(),
        }
    }
}

impl TreeGravity {
    /// Accelerations at the present positions into `self.acc`.
    fn compute(&mut self, p: &Particles) {
        read(p, &Domain::open(), &mut self.pos, Some(&mut self.mass));
        self.tree.build(&self.pos, &self.mass);
        self.acc.clear();
        self.acc.resize(self.pos.len(), DVec3::ZERO);
        self.tree.accelerations_with(self.g, self.theta, self.softening, self.accuracy, &mut self.acc);
    }
}

impl Interaction for TreeGravity {
    fn reads_velocity(&self) -> bool {
        false
    }

    /// To its force error (Barnes–Hut is not a sum of pairs).
    fn conserves_momentum(&self) -> bool {
        true
    }

    /// Nothing to constrain.
    fn constrain64(&mut self, _pos: &mut [DVec3], _vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        Some(false)
    }

    fn reads_f32_view(&self) -> bool {
        false
    }

    fn describe(&self) -> String {
        format!(
            "Barnes–Hut gravity, G = {}, θ = {}, softening {}, {:?} sums (a tree build and walk: about N log N per evaluation)",
            self.g, self.theta, self.softening, self.accuracy
        )
    }

    fn forces(&mut self, p: &Particles, _step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        self.compute(p);
        for ((f, a), m) in force.iter_mut().zip(&self.acc).zip(&self.mass) {
            *f += (*a * *m).as_vec3();
        }
        // The potential is not a by-product of the tree's forces: see `potential`.
        None
    }

    fn forces64(&mut self, p: &Particles, _step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        self.compute(p);
        for ((f, a), m) in force.iter_mut().zip(&self.acc).zip(&self.mass) {
            *f += *a * *m;
        }
        None
    }

    fn potential(&mut self, p: &Particles) -> Option<f64> {
        read(p, &Domain::open(), &mut self.pos, Some(&mut self.mass));
        self.tree.build(&self.pos, &self.mass);
        Some(self.tree.potential(self.g, self.theta, self.softening))
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
