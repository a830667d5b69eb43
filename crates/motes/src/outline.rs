//! A closed 2D outline (a simple polygon: a leaf's blade), cut into triangles by ear clipping so
//! that points can be drawn uniformly inside it or along its rim, and so that it can be drawn.

use glam::DVec2;

/// A simple polygon in the plane, its corners in order (either winding), metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// The corners, counter-clockwise (reordered so on construction).
    pub points: Vec<DVec2>,
    /// Triangles (corner indices) covering the inside, counter-clockwise.
    pub triangles: Vec<[u32; 3]>,
    /// Cumulative area fraction after each triangle (the last is 1).
    area_cdf: Vec<f64>,
    /// Cumulative rim length after each edge, metres (edge k runs from corner k to k + 1).
    rim_cdf: Vec<f64>,
}

/// Why a list of corners is not an outline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum OutlineError {
    /// Fewer than three distinct corners.
    TooFewCorners,
    /// A corner is not finite.
    NotFinite,
    /// The corners enclose no area, or the polygon crosses itself (no ear could be cut).
    NotSimple,
}

impl std::fmt::Display for OutlineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            OutlineError::TooFewCorners => "an outline needs at least three distinct corners",
            OutlineError::NotFinite => "an outline's corners must be finite numbers",
            OutlineError::NotSimple => "the outline encloses no area or crosses itself",
        })
    }
}

impl std::error::Error for OutlineError {}

/// Twice the signed area of triangle abc (positive counter-clockwise).
fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

impl Outline {
    /// The polygon through `points` (closed: the last corner joins the first). Repeated
    /// consecutive corners are dropped.
    pub fn new(points: &[DVec2]) -> Result<Self, OutlineError> {
        if points.iter().any(|p| !p.is_finite()) {
            return Err(OutlineError::NotFinite);
        }
        let mut pts: Vec<DVec2> = Vec::with_capacity(points.len());
        for &p in points {
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if pts.len() < 3 {
            return Err(OutlineError::TooFewCorners);
        }
        let signed: f64 = (0..pts.len()).map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()])).sum();
        if signed.abs() <= f64::EPSILON * pts.iter().map(|p| p.length_squared()).fold(1.0, f64::max) {
            return Err(OutlineError::NotSimple);
        }
        if signed < 0.0 {
            pts.reverse();
        }
        let triangles = ear_clip(&pts).ok_or(OutlineError::NotSimple)?;
        let areas: Vec<f64> =
            triangles.iter().map(|t| 0.5 * cross(pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize])).collect();
        let total: f64 = areas.iter().sum();
        // Ear clipping of a self-crossing polygon can still succeed; its ears then cover more
        // than the polygon's signed area.
        if (total - 0.5 * signed.abs()).abs() > 1e-9 * total.max(1e-300) {
            return Err(OutlineError::NotSimple);
        }
        let mut acc = 0.0;
        let area_cdf = areas
            .iter()
            .map(|a| {
                acc += a / total;
                acc
            })
            .collect();
        let mut len = 0.0;
        let rim_cdf = (0..pts.len())
            .map(|k| {
                len += pts[k].distance(pts[(k + 1) % pts.len()]);
                len
            })
            .collect();
        Ok(Outline { points: pts, triangles, area_cdf, rim_cdf })
    }

    /// The enclosed area, m².
    #[must_use]
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| 0.5 * cross(self.points[t[0] as usize], self.points[t[1] as usize], self.points[t[2] as usize]))
            .sum()
    }

    /// The rim's length, metres.
    #[must_use]
    pub fn perimeter(&self) -> f64 {
        self.rim_cdf.last().copied().unwrap_or(0.0)
    }

    /// True if `p` is inside (even–odd rule; points on the rim may go either way).
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        let n = self.points.len();
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (self.points[i], self.points[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                inside = !inside;
            }
        }
        inside
    }

    /// A point uniform by area inside, from three uniform numbers in [0, 1).
    #[must_use]
    pub fn inside(&self, u: [f64; 3]) -> DVec2 {
        let k = self.area_cdf.partition_point(|&c| c <= u[0]).min(self.triangles.len() - 1);
        let [a, b, c] = self.triangles[k].map(|i| self.points[i as usize]);
        let (mut s, mut t) = (u[1], u[2]);
        if s + t > 1.0 {
            (s, t) = (1.0 - s, 1.0 - t);
        }
        a + (b - a) * s + (c - a) * t
    }

    /// A point uniform by length on the rim, from a uniform number in [0, 1).
    #[must_use]
    pub fn on_rim(&self, u: f64) -> DVec2 {
        let at = u.clamp(0.0, 1.0) * self.perimeter();
        let k = self.rim_cdf.partition_point(|&c| c <= at).min(self.points.len() - 1);
        let start = if k == 0 { 0.0 } else { self.rim_cdf[k - 1] };
        let (a, b) = (self.points[k], self.points[(k + 1) % self.points.len()]);
        let len = self.rim_cdf[k] - start;
        if len > 0.0 { a + (b - a) * ((at - start) / len).clamp(0.0, 1.0) } else { a }
    }
}

/// Ear clipping of a counter-clockwise simple polygon: n − 2 triangles, or `None` if no ear is
/// found (the polygon crosses itself). O(n²) per ear at worst, fine for hand-written outlines.
fn ear_clip(pts: &[DVec2]) -> Option<Vec<[u32; 3]>> {
    let mut idx: Vec<u32> = (0..pts.len() as u32).collect();
    let mut out = Vec::with_capacity(pts.len().saturating_sub(2));
    let at = |i: u32| pts[i as usize];
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&k| {
            let (a, b, c) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            if cross(at(a), at(b), at(c)) <= 0.0 {
                return false; // reflex or flat
            }
            // No other corner inside (or on) the candidate ear.
            idx.iter().all(|&j| {
                if j == a || j == b || j == c {
                    return true;
                }
                let p = at(j);
                !(cross(at(a), at(b), p) >= 0.0 && cross(at(b), at(c), p) >= 0.0 && cross(at(c), at(a), p) >= 0.0)
            })
        })?;
        out.push([idx[(ear + n - 1) % n], idx[ear], idx[(ear + 1) % n]]);
        idx.remove(ear);
    }
    if cross(at(idx[0]), at(idx[1]), at(idx[2])) > 0.0 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L-shaped (non-convex) outline of area 3.
    fn ell() -> Vec<DVec2> {
        [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)].map(|(x, y)| DVec2::new(x, y)).to_vec()
    }

    #[test]
    fn ear_clipping_covers_a_concave_outline_in_either_winding() {
        for pts in [ell(), ell().into_iter().rev().collect()] {
            let o = Outline::new(&pts).unwrap();
            assert_eq!(o.triangles.len(), 4);
            assert!((o.area() - 3.0).abs() < 1e-12);
            assert!((o.perimeter() - 8.0).abs() < 1e-12);
        }
    }

    #[test]
    fn inside_points_are_uniform_and_never_in_the_notch() {
        let o = Outline::new(&ell()).unwrap();
        let mut rng = crate::rng::Stream::new(7, 0);
        let n = 30_000;
        let mut lower = 0;
        for _ in 0..n {
            let p = o.inside([rng.unit64(), rng.unit64(), rng.unit64()]);
            assert!(o.contains(p) || p.x == 0.0 || p.y == 0.0, "{p}");
            assert!(!(p.x > 1.0 + 1e-12 && p.y > 1.0 + 1e-12), "in the notch: {p}");
            lower += usize::from(p.y < 1.0);
        }
        // Two thirds of the area lies below y = 1: binomial σ ≈ 0.0027.
        let frac = lower as f64 / n as f64;
        assert!((frac - 2.0 / 3.0).abs() < 0.012, "{frac}");
    }

    #[test]
    fn rim_points_lie_on_the_edges_uniformly_by_length() {
        let o = Outline::new(&ell()).unwrap();
        let on_edge = |p: DVec2| {
            (0..6).any(|k| {
                let (a, b) = (o.points[k], o.points[(k + 1) % 6]);
                let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                (a + (b - a) * t).distance(p) < 1e-12
            })
        };
        let bottom = (0..1000).map(|k| o.on_rim((k as f64 + 0.5) / 1000.0)).filter(|p| {
            assert!(on_edge(*p));
            p.y == 0.0
        });
        // The bottom edge is 2 of the 8 metres of rim.
        assert_eq!(bottom.count(), 250);
    }

    #[test]
    fn degenerate_and_crossing_outlines_are_refused() {
        let v = |a: &[(f64, f64)]| a.iter().map(|&(x, y)| DVec2::new(x, y)).collect::<Vec<_>>();
        assert_eq!(Outline::new(&v(&[(0.0, 0.0), (1.0, 0.0)])), Err(OutlineError::TooFewCorners));
        assert_eq!(Outline::new(&v(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)])), Err(OutlineError::NotSimple));
        assert_eq!(Outline::new(&v(&[(0.0, 0.0), (1.0, f64::NAN), (2.0, 0.0)])), Err(OutlineError::NotFinite));
        // A bow tie crosses itself.
        let bow = v(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]);
        assert!(Outline::new(&bow).is_err());
    }
}
