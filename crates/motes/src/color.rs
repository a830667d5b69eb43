//! Colours as people write them and as the simulation keeps them: sRGB-encoded bytes and
//! `#rrggbb[aa]` text on one side, linear RGBA (the particles' colour column, what the renderer
//! blends) on the other. One place for the conversions every crate needs.

use glam::Vec4;

/// An sRGB-encoded channel in [0, 1] to linear light (IEC 61966-2-1).
#[must_use]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// A linear channel to sRGB encoding, clamped to [0, 1].
#[must_use]
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// `#rrggbb` or `#rrggbbaa` to its sRGB bytes (alpha 255 when left out); `None` for anything
/// else.
#[must_use]
pub fn parse_hex(s: &str) -> Option<[u8; 4]> {
    let h = s.strip_prefix('#')?;
    if !(h.len() == 6 || h.len() == 8) || !h.chars().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some([byte(0)?, byte(2)?, byte(4)?, if h.len() == 8 { byte(6)? } else { 255 }])
}

/// sRGB bytes to `#rrggbb` (or `#rrggbbaa` when not opaque).
#[must_use]
pub fn to_hex(c: [u8; 4]) -> String {
    if c[3] == 255 {
        format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
    } else {
        format!("#{:02x}{:02x}{:02x}{:02x}", c[0], c[1], c[2], c[3])
    }
}

/// sRGB bytes (straight alpha) to linear RGBA, alpha as it is.
#[must_use]
pub fn srgb8_to_linear(c: [u8; 4]) -> Vec4 {
    let f = |b: u8| f32::from(b) / 255.0;
    Vec4::new(srgb_to_linear(f(c[0])), srgb_to_linear(f(c[1])), srgb_to_linear(f(c[2])), f(c[3]))
}

/// `#rrggbb[aa]` to linear RGBA.
#[must_use]
pub fn hex_to_linear(s: &str) -> Option<Vec4> {
    parse_hex(s).map(srgb8_to_linear)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_colours_round_trip_and_decode_to_linear_light() {
        assert_eq!(parse_hex("#ff8000"), Some([255, 128, 0, 255]));
        assert_eq!(parse_hex("#ff800040"), Some([255, 128, 0, 64]));
        assert_eq!(parse_hex("ff8000"), None);
        assert_eq!(parse_hex("#ff80zz"), None);
        assert_eq!(parse_hex("#ff80"), None);
        for c in [[1, 2, 3, 255], [200, 100, 50, 7]] {
            assert_eq!(parse_hex(&to_hex(c)), Some(c));
        }
        let mid = hex_to_linear("#808080").unwrap();
        assert!((mid.x - 0.2158605).abs() < 1e-6 && mid.w == 1.0);
        for k in 0..=255u8 {
            let c = f32::from(k) / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-5);
        }
    }
}
