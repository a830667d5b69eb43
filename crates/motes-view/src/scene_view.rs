//! The scene camera's view volume over time: what the simulation's levels of detail and
//! simulate-when-visible emitters read ([`motes::ParticleSystem::view`]), the same in
//! `motes run`, `motes render` and the viewer (whose own camera only culls what it draws), so
//! every front end simulates the same particles.

use motes_render::{Camera, Projection};
use motes_scene::RenderConfig;

/// The camera `[render]` describes.
#[must_use]
pub fn camera_of(c: &RenderConfig) -> Camera {
    Camera {
        projection: match c.ortho_height {
            Some(h) => Projection::Orthographic { height: h },
            None => Projection::Perspective { fov_y_deg: c.fov_deg },
        },
        eye: c.eye,
        target: c.target,
        up: c.up,
        orbit_period: c.orbit_period,
        near: 0.05,
        eye_path: c.eye_path.clone(),
        target_path: c.target_path.clone(),
    }
}

/// The scene camera at the scene's own image size.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneView {
    camera: Camera,
    width: u32,
    height: u32,
}

impl SceneView {
    /// The scene's camera, when one of its emitters reads a view (a level of detail, or
    /// simulate when visible) or a trigger watches the camera; `None` otherwise, so nothing
    /// else changes.
    #[must_use]
    pub fn of(system: &motes::ParticleSystem, render: &RenderConfig) -> Option<SceneView> {
        let reads = system.emitters.iter().any(|e| e.lod.is_some() || e.simulate == motes::Simulate::WhenVisible)
            || system.triggers.iter().any(|t| t.watch == motes::trigger::Watch::Observer);
        reads.then(|| SceneView { camera: camera_of(render), width: render.width, height: render.height })
    }

    /// What it sees at simulation time `t`.
    #[must_use]
    pub fn at(&self, t: f32) -> motes::Frustum {
        self.camera.view(t, self.width, self.height).frustum()
    }
}
