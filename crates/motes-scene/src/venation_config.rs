//! `[[interaction]] venation = { … }`: lecture 000's plants from particles. Walkers start on a
//! leaf's outline or in a tree's crown (where the light lets them) and flow to the stem; their
//! trails are drawn as tubes, with the leaf's blade, the walls and leaves at the twig ends as
//! props.

use crate::checker::{Checker, span_of};
use crate::render_config::{PropConfig, PropShape};
use crate::spec::{ColorSpec, VenationSpec};
use glam::{DVec2, DVec3, Vec2, Vec3, Vec4};
use motes::particles::NewParticle;
use motes::{ParticleSystem, Surface};
use motes_interact::in_system::{Venation, VenationRules};
use motes_interact::light_grid::{LightGrid, Occluder, Shell, crown_points, sky};
use toml::Spanned;

/// How a grown network is drawn: tubes swept along its paths, leaves at its twig ends.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkLook {
    /// The interaction (index into the system's list) whose network it is.
    pub interaction: usize,
    /// The tubes' colour, linear RGBA.
    pub color: Vec4,
    /// Sides of each tube. Default 6.
    pub sides: u32,
    /// Vertices closer than this along a path are merged into one ring, metres.
    pub spacing: f64,
    /// Leaves at the twig ends: size (m) and colour.
    pub leaves: Option<(f64, Vec4)>,
}

impl NetworkLook {
    /// The network of `sys` as meshes with their colours (none if the interaction has none).
    #[must_use]
    pub fn meshes(&self, sys: &ParticleSystem) -> Vec<(Surface, Vec4)> {
        let Some(net) = sys.interactions.get(self.interaction).and_then(|i| i.network()) else { return Vec::new() };
        self.meshes_of(net)
    }

    /// The meshes of `net` drawn this way.
    #[must_use]
    pub fn meshes_of(&self, net: &motes::Network) -> Vec<(Surface, Vec4)> {
        let mut out = vec![(net.tubes(self.sides, self.spacing), self.color)];
        if let Some((size, color)) = self.leaves {
            out.push((net.leaves(size), color));
        }
        out
    }
}

/// The most corners an outline may have (ear clipping is quadratic in them).
const MAX_CORNERS: usize = 4096;

/// What a venation adds to the scene besides the interaction: props and a network's look.
#[derive(Default)]
pub(crate) struct Looks {
    pub props: Vec<PropConfig>,
    pub networks: Vec<NetworkLook>,
}

/// A number from `v` in `[lo, hi]` (default `default`), an error naming `what` otherwise.
fn number(ck: &mut Checker, v: &Option<Spanned<f64>>, default: f64, (lo, hi): (f64, f64), what: &str) -> Option<f64> {
    let Some(v) = v else { return Some(default) };
    let x = *v.get_ref();
    if x.is_finite() && x >= lo && x <= hi {
        Some(x)
    } else {
        ck.error(format!("{what} must be a finite number in [{lo}, {hi}], found {x}"), span_of(v), None);
        None
    }
}

/// Coordinates beyond this many metres are refused (their f32 particles would overflow).
const FAR: f64 = 1e6;

/// True if every coordinate of `v` is finite and within [`FAR`]; an error naming `what` at
/// `at` otherwise.
fn near(ck: &mut Checker, v: DVec3, what: &str, at: Option<std::ops::Range<usize>>) -> bool {
    let ok = v.is_finite() && v.abs().max_element() <= FAR;
    if !ok {
        ck.error(
            format!("{what} must be finite and within {FAR:e} m, found [{:e}, {:e}, {:e}]", v.x, v.y, v.z),
            at,
            None,
        );
    }
    ok
}

fn color(ck: &mut Checker, c: &Option<Spanned<ColorSpec>>, default: Vec4) -> Vec4 {
    c.as_ref().map_or(default, |c| ck.color(c.get_ref(), span_of(c)))
}

/// The leaf's blade: the outline's triangles, flat in the plane z, facing +Z.
fn blade(o: &motes::Outline, z: f64) -> Surface {
    let (lo, hi) = o.points.iter().fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
    let span = (hi - lo).max(DVec2::splat(1e-12));
    Surface {
        positions: o.points.iter().map(|p| p.extend(z).as_vec3()).collect(),
        normals: vec![Vec3::Z; o.points.len()],
        uvs: o.points.iter().map(|p| ((*p - lo) / span).as_vec2()).collect::<Vec<Vec2>>(),
        triangles: o.triangles.clone(),
    }
}

/// A still prop of `mesh` (in world space) and `color`.
fn still_prop(mesh: Surface, color: Vec4) -> PropConfig {
    PropConfig {
        shape: PropShape::Surface(std::sync::Arc::new(mesh)),
        motion: motes::Motion::default(),
        color,
        texture: None,
    }
}

/// Checks a venation table, makes its walkers' particles in `sys` and returns the interaction
/// (to be pushed as interaction `k`), adding its props and look to `looks`.
pub(crate) fn venation(
    s: &VenationSpec,
    k: usize,
    sys: &mut ParticleSystem,
    looks: &mut Looks,
    ck: &mut Checker,
) -> Option<Venation> {
    let at = span_of(&s.walkers);
    let stem = Vec3::from_array(*s.stem.get_ref()).as_dvec3();
    if !near(ck, stem, "the stem", span_of(&s.stem)) {
        return None;
    }
    let walkers = *s.walkers.get_ref();
    if !(1..=1_000_000).contains(&walkers) {
        ck.error(format!("walkers must be from 1 to 1000000, found {walkers}"), at.clone(), None);
        return None;
    }
    let merge = number(ck, &s.merge, 0.01, (1e-9, 1e6), "the merge distance (m)");
    let rules = (|| {
        let merge = merge?;
        Some(VenationRules {
            alpha: number(ck, &s.alpha, 0.3, (0.0, 1.0), "alpha")?,
            beta_distance: number(ck, &s.beta_distance, 0.1, (1e-9, 1e6), "beta_distance (m)")?,
            gamma: number(ck, &s.gamma, 0.5, (0.0, 1.0), "gamma")?,
            speed: number(ck, &s.speed, 0.5, (1e-9, 1e6), "the speed (m/s)")?,
            merge,
            stem_radius: number(ck, &s.stem_radius, merge, (1e-9, 1e6), "the stem radius (m)")?,
        })
    })();
    let radius = number(ck, &s.radius, 0.002, (1e-9, 1e3), "the tube radius (m)");
    let sides = match &s.sides {
        Some(n) if !(3..=64).contains(n.get_ref()) => {
            ck.error(format!("sides must be from 3 to 64, found {}", n.get_ref()), span_of(n), None);
            None
        }
        n => Some(n.as_ref().map_or(6, |n| *n.get_ref())),
    };
    let size = s.size.unwrap_or(0.01);
    if !(size.is_finite() && size > 0.0 && size <= 100.0) {
        ck.error(format!("the walkers' size must be in (0, 100] m, found {size}"), at.clone(), None);
        return None;
    }
    let (Some(rules), Some(radius), Some(sides)) = (rules, radius, sides) else { return None };
    // Room for the walkers before any work on them (a light grid can take a while).
    if !crate::interaction_config::fits(ck, sys, u64::from(walkers), "the venation's walkers", at.clone()) {
        return None;
    }
    if s.crown.is_some() {
        for (given, key) in [(s.on.as_ref().map(span_of), "on"), (s.blade.as_ref().map(span_of), "blade")] {
            if let Some(span) = given {
                ck.error(
                    format!("{key} is for a leaf's outline, not a tree's crown"),
                    span,
                    Some("remove it, or give outline instead of crown"),
                );
                return None;
            }
        }
    }
    let substep = sys.settings.dt / f64::from(sys.settings.substeps.max(1));
    if rules.speed * substep > rules.merge * (1.0 + 1e-6) {
        ck.warn(
            format!(
                "walkers would move {:.3e} m a step, more than the merge distance {} m: their steps are cut to it",
                rules.speed * substep,
                rules.merge
            ),
            s.speed.as_ref().map_or(at.clone(), span_of),
            "lower speed (or dt), or raise merge, so that walkers cannot step past each other",
        );
    }
    let seed = s.seed.unwrap_or(sys.settings.seed);
    let count = walkers as usize;
    let mut kept_light = None;
    let seeds = match (&s.outline, &s.crown) {
        (Some(o), None) => {
            if let Some(l) = &s.light {
                ck.error(
                    "light is for a tree's crown, not a leaf's outline",
                    span_of(l),
                    Some("remove light, or give crown instead of outline"),
                );
                return None;
            }
            let pts: Vec<DVec2> = o.get_ref().iter().map(|p| DVec2::from_array(*p)).collect();
            if pts.len() > MAX_CORNERS {
                ck.error(
                    format!("an outline has at most {MAX_CORNERS} corners, found {}", pts.len()),
                    span_of(o),
                    None,
                );
                return None;
            }
            if !pts.iter().all(|p| near(ck, p.extend(0.0), "an outline corner", span_of(o))) {
                return None;
            }
            let outline = match motes::Outline::new(&pts) {
                Ok(x) => x,
                Err(e) => {
                    ck.error(
                        format!("the outline: {e}"),
                        span_of(o),
                        Some("give at least three [x, y] corners in order around the leaf, its edges not crossing"),
                    );
                    return None;
                }
            };
            let rim = match s.on.as_ref().map(|o| (o.get_ref().as_str(), span_of(o))) {
                None | Some(("surface", _)) => false,
                Some(("rim", _)) => true,
                Some((other, span)) => {
                    ck.error(format!("on must be \"surface\" or \"rim\", found \"{other}\""), span, None);
                    return None;
                }
            };
            let mut rng = motes::rng::Stream::new(seed, 0x1EAF);
            let seeds = (0..count)
                .map(|_| {
                    let p = if rim {
                        outline.on_rim(rng.unit64())
                    } else {
                        outline.inside([rng.unit64(), rng.unit64(), rng.unit64()])
                    };
                    p.extend(stem.z)
                })
                .collect();
            if let Some(b) = &s.blade {
                let c = ck.color(b.get_ref(), span_of(b));
                // Just behind the veins, so that they show on it.
                looks.props.push(still_prop(blade(&outline, stem.z - 1e-3), c));
            }
            seeds
        }
        (None, Some(c)) => {
            let cs = c.get_ref();
            let radii = match (cs.radii, cs.radius) {
                (Some(r), None) => Vec3::from_array(r).as_dvec3(),
                (None, Some(r)) => DVec3::splat(f64::from(r)),
                _ => {
                    ck.error("a crown needs radii = [x, y, z] or radius = r (one of them)", span_of(c), None);
                    return None;
                }
            };
            let centre = Vec3::from_array(cs.centre).as_dvec3();
            if !(near(ck, centre, "the crown's centre", span_of(c)) && near(ck, radii, "the crown's radii", span_of(c)))
            {
                return None;
            }
            if radii.min_element() <= 0.0 {
                ck.error(format!("the crown's radii must be positive, found {radii}"), span_of(c), None);
                return None;
            }
            let light = match &s.light {
                None => None,
                Some(l) => Some(light_grid(l, centre, radii, looks, ck)?),
            };
            let points = crown_points(centre, radii, count, light.as_ref(), seed);
            kept_light = light.map(std::sync::Arc::new);
            match points {
                Some(p) => p,
                None => {
                    ck.error(
                        "no light reaches the crown: walkers cannot be created",
                        span_of(c),
                        Some("move the walls, or lower the shell's density"),
                    );
                    return None;
                }
            }
        }
        _ => {
            ck.error(
                "a venation needs outline = [[x, y], …] (a leaf) or crown = { centre, radii } (a tree): one of them",
                at,
                None,
            );
            return None;
        }
    };
    let mut v = Venation::new(seeds, stem, rules, radius);
    v.light = kept_light;
    let particle = NewParticle {
        color: color(ck, &s.color, Vec4::new(0.9, 1.0, 0.7, 1.0)),
        size,
        tag: crate::interaction_config::tag(k, 0),
        ..Default::default()
    };
    if v.add_to(sys, particle).is_none() {
        ck.error("the venation's walkers do not fit the system's capacity", at, Some("raise [simulation] capacity"));
        return None;
    }
    // Walkers that another kill removes never reach the stem.
    let tag = particle.tag;
    let killed_by_rule = sys.kill_rules.iter().any(|r| r.scope.contains(tag));
    let killed_by_collider = sys.colliders.iter().any(|c| c.kill && c.scope.contains(tag));
    if killed_by_rule || killed_by_collider {
        ck.warn(
            "a kill rule or a killing collider applies to the venation's walkers: those it removes never reach the stem, and their veins dangle",
            at,
            "give the kill `emitters = [...]` that leave the walkers out",
        );
    }
    let leaves = match &s.leaves {
        None => None,
        Some(l) => {
            let size = *l.get_ref().size.get_ref();
            if !(size.is_finite() && size > 0.0 && size <= 100.0) {
                ck.error(
                    format!("the leaves' size must be in (0, 100] m, found {size}"),
                    span_of(&l.get_ref().size),
                    None,
                );
                return None;
            }
            Some((size, color(ck, &l.get_ref().color, Vec4::new(0.18, 0.45, 0.12, 1.0))))
        }
    };
    looks.networks.push(NetworkLook {
        // The index it is pushed at, next.
        interaction: sys.interactions.len(),
        color: color(ck, &s.tube_color, Vec4::new(0.75, 0.85, 0.45, 1.0)),
        sides,
        spacing: 2.0 * rules.merge,
        leaves,
    });
    Some(v)
}

/// The light grid over the crown's box, with its walls (also added as props).
fn light_grid(
    l: &Spanned<crate::spec::SkyLightSpec>,
    centre: DVec3,
    radii: DVec3,
    looks: &mut Looks,
    ck: &mut Checker,
) -> Option<LightGrid> {
    let ls = l.get_ref();
    let dims = ls.grid.as_ref().map_or([12, 12, 12], |g| *g.get_ref());
    if dims.iter().any(|&d| !(2..=128).contains(&d)) {
        ck.error(
            format!("the light grid needs 2 to 128 nodes per axis, found {dims:?}"),
            ls.grid.as_ref().and_then(span_of),
            None,
        );
        return None;
    }
    let thickness = number(ck, &ls.thickness, 0.3, (0.01, 1.0), "the shell's thickness (a fraction of the radii)")?;
    let density = number(ck, &ls.density, 2.0, (0.0, 1e6), "the shell's density (1/m)")?;
    let rays = ls.rays.as_ref().map_or(64, |r| *r.get_ref());
    if !(1..=4096).contains(&rays) {
        ck.error(format!("rays must be from 1 to 4096, found {rays}"), ls.rays.as_ref().and_then(span_of), None);
        return None;
    }
    let cost = dims.iter().map(|&d| d as f64).product::<f64>() * f64::from(rays) * (ls.walls.len() as f64 + 1.0);
    if cost > 2e8 {
        ck.error(
            format!("the light grid would cast {cost:.2e} rays against the shell and walls, more than 2e8"),
            span_of(l),
            Some("use fewer nodes, rays or walls"),
        );
        return None;
    }
    let mut walls = Vec::new();
    for w in &ls.walls {
        let ws = w.get_ref();
        let (c, h) = (Vec3::from_array(ws.centre), Vec3::from_array(ws.half));
        if !(near(ck, c.as_dvec3(), "a wall's centre", span_of(w))
            && near(ck, h.as_dvec3(), "a wall's half extents", span_of(w)))
        {
            return None;
        }
        if h.min_element() <= 0.0 {
            ck.error("a wall needs positive half extents", span_of(w), None);
            return None;
        }
        walls.push(Occluder { min: (c - h).as_dvec3(), max: (c + h).as_dvec3() });
        let mesh = crate::collider_config::cuboid(h).transformed(glam::Mat4::from_translation(c));
        looks.props.push(still_prop(mesh, color(ck, &ws.color, Vec4::new(0.6, 0.58, 0.55, 1.0))));
    }
    let shell = Shell { centre, radii, thickness, density };
    let dims = dims.map(|d| d as usize);
    Some(LightGrid::compute(centre - radii, centre + radii, dims, &shell, &walls, &sky(rays as usize)))
}
