//! The colour of a black body: Planck's law integrated against the CIE 1931 standard observer
//! (Wyman, Sloan and Shirley's multi-lobe fit of the colour-matching functions), converted to
//! linear sRGB. Fire's colours are those of hot soot, close to a black body's, so a temperature
//! ramp through these colours is the "reference photo" of lecture 000 made physical.

use glam::Vec3;

/// The second radiation constant hc/k, metre-kelvin.
const C2: f64 = 1.438_776_877e-2;

/// One lobe of the fit: a Gaussian with a different width on each side of its peak.
fn lobe(lambda_nm: f64, mu: f64, below: f64, above: f64) -> f64 {
    let s = if lambda_nm < mu { below } else { above };
    let d = (lambda_nm - mu) / s;
    (-0.5 * d * d).exp()
}

/// The CIE 1931 2° colour-matching functions x̄, ȳ, z̄ at `lambda_nm` (the multi-lobe fit,
/// within a few per cent of the tabulated values).
#[must_use]
pub fn cie_xyz(lambda_nm: f64) -> [f64; 3] {
    let l = lambda_nm;
    [
        1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) - 0.065 * lobe(l, 501.1, 20.4, 26.2),
        0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1),
        1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8),
    ]
}

/// Planck's spectral radiance at `lambda_nm` and `kelvin`, up to the constant factor 2hc²
/// (per metre of wavelength, so the factor λ⁻⁵ is in metres).
#[must_use]
pub fn planck(lambda_nm: f64, kelvin: f64) -> f64 {
    let l = lambda_nm * 1e-9;
    1.0 / (l.powi(5) * ((C2 / (l * kelvin)).exp_m1()))
}

/// The CIE XYZ of a black body at `kelvin`, up to a constant factor: Planck's law summed
/// against the colour-matching functions from 360 to 830 nm in 1 nm steps.
#[must_use]
pub fn xyz(kelvin: f64) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for nm in 360..=830 {
        let b = planck(nm as f64, kelvin);
        let c = cie_xyz(nm as f64);
        for k in 0..3 {
            sum[k] += b * c[k];
        }
    }
    sum
}

/// The linear-sRGB colour of a black body at `kelvin`, scaled to luminance 1 (its chromaticity
/// only), negative components (outside the sRGB gamut, below about 1,000 K) clipped to 0.
#[must_use]
pub fn chromaticity(kelvin: f32) -> Vec3 {
    let [x, y, z] = xyz(f64::from(kelvin.max(100.0)));
    let (x, z) = (x / y, z / y);
    let rgb = Vec3::new(
        (3.240_454_2 * x - 1.537_138_5 - 0.498_531_4 * z) as f32,
        (-0.969_266 * x + 1.876_010_8 + 0.041_556 * z) as f32,
        (0.055_643_4 * x - 0.204_025_9 + 1.057_225_2 * z) as f32,
    );
    rgb.max(Vec3::ZERO)
}

/// Chromaticities tabulated from 300 K to 12,300 K in steps of [`LUT_STEP`] kelvin.
const LUT_LEN: usize = 241;
const LUT_FROM: f32 = 300.0;
const LUT_STEP: f32 = 50.0;

/// [`chromaticity`] from a table built once, linear between its entries (within 0.5 % of the
/// exact value).
#[must_use]
pub fn chromaticity_fast(kelvin: f32) -> Vec3 {
    static LUT: std::sync::OnceLock<Vec<Vec3>> = std::sync::OnceLock::new();
    let lut = LUT.get_or_init(|| (0..LUT_LEN).map(|k| chromaticity(LUT_FROM + LUT_STEP * k as f32)).collect());
    let f = ((kelvin - LUT_FROM) / LUT_STEP).clamp(0.0, (LUT_LEN - 1) as f32);
    let k = (f as usize).min(LUT_LEN - 2);
    lut[k].lerp(lut[k + 1], f - k as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit's ȳ peaks at 555 nm with value near 1, as the tabulated function does.
    #[test]
    fn the_luminosity_function_peaks_near_555_nm() {
        let peak = (400..700).max_by(|a, b| cie_xyz(*a as f64)[1].total_cmp(&cie_xyz(*b as f64)[1])).unwrap();
        assert!((550..=562).contains(&peak), "{peak}");
        assert!((cie_xyz(555.0)[1] - 1.0).abs() < 0.03);
    }

    /// Wien's displacement law: Planck's spectrum peaks at b/T, b = 2.897771955e-3 m·K.
    #[test]
    fn plancks_law_peaks_where_wien_says() {
        for kelvin in [3000.0, 5000.0, 7000.0] {
            let peak =
                (200..2000).max_by(|a, b| planck(*a as f64, kelvin).total_cmp(&planck(*b as f64, kelvin))).unwrap();
            let wien = 2.897_771_955e-3 / kelvin * 1e9;
            assert!((peak as f64 - wien).abs() <= 1.0, "{kelvin} K: {peak} nm against {wien}");
        }
    }

    /// Known chromaticities of the Planckian locus (CIE 1931 x, y): 2856 K (illuminant A,
    /// 0.4476, 0.4074), 6504 K (near D65, 0.3135, 0.3237), 1500 K (0.5857, 0.3931).
    #[test]
    fn the_locus_passes_through_known_chromaticities() {
        for (kelvin, ex, ey) in [(2856.0, 0.4476, 0.4074), (6504.0, 0.3135, 0.3237), (1500.0, 0.5857, 0.3931)] {
            let [x, y, z] = xyz(kelvin);
            let (cx, cy) = (x / (x + y + z), y / (x + y + z));
            assert!((cx - ex).abs() < 0.006 && (cy - ey).abs() < 0.006, "{kelvin} K: ({cx}, {cy})");
        }
    }

    /// Hot is white-blue, warm is orange, cool is red: blue over red rises with temperature,
    /// and near 6500 K the three channels are within a tenth of each other.
    #[test]
    fn colours_run_from_red_through_white_to_blue() {
        let mut last = -1.0;
        for kelvin in (800..12000).step_by(400) {
            let c = chromaticity(kelvin as f32);
            let ratio = c.z / c.x;
            assert!(ratio > last - 1e-6, "{kelvin} K");
            last = ratio;
        }
        let white = chromaticity(6504.0);
        assert!(white.max_element() - white.min_element() < 0.1 * white.max_element(), "{white}");
        let ember = chromaticity(1200.0);
        assert!(ember.x > 3.0 * ember.y && ember.z < 0.01, "{ember}");
    }

    #[test]
    fn the_table_matches_the_integral() {
        for kelvin in [500.0, 1234.0, 1900.0, 3333.0, 8000.0] {
            let (a, b) = (chromaticity(kelvin), chromaticity_fast(kelvin));
            assert!((a - b).abs().max_element() < 0.005 * a.max_element(), "{kelvin}: {a} {b}");
        }
    }
}
