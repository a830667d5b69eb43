//! The `[render]` table's `volume` (how particles drawn as a volume become a medium) and the
//! `transmit` colour of coloured transparency, checked into plain configuration.

use crate::checker::{Checker, span_of};
use crate::spec::*;
use motes::prelude::*;
use toml::Spanned;

/// `volume`, checked: how the particles drawn as a volume become a medium (the renderer's
/// `Volume` of the same fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeConfig {
    /// Voxels along the longest side of the volume's bounds, 8 to 512. Default 128.
    pub resolution: u32,
    /// Optical depth through a lone particle's centre per unit of alpha. Default 1.
    pub absorption: f32,
    /// Multiplier on the emitted light. Default 1.
    pub emission: f32,
    /// Black-body light (`light = "blackbody"`): temperatures at birth and at the end of life,
    /// kelvin, and the smoke's colour; `None` for the particles' colours.
    pub blackbody: Option<(f32, f32, Vec3)>,
    /// The march's step in voxels. Default 0.75.
    pub step: f32,
    /// Coloured transparency: per channel, the share of the optical depth the medium lacks,
    /// linear RGB in [0, 1]. Default black (every channel absorbed alike).
    pub transmit: Vec3,
}

impl Default for VolumeConfig {
    fn default() -> Self {
        VolumeConfig {
            resolution: 128,
            absorption: 1.0,
            emission: 1.0,
            blackbody: None,
            step: 0.75,
            transmit: Vec3::ZERO,
        }
    }
}

/// The words `volume.light` takes.
pub const VOLUME_LIGHTS: [&str; 2] = ["color", "blackbody"];

pub(crate) fn volume(v: &Spanned<VolumeSpec>, ck: &mut Checker) -> VolumeConfig {
    let spec = v.get_ref();
    let mut c = VolumeConfig::default();
    if let Some(r) = &spec.resolution {
        c.resolution = *r.get_ref();
        if !(8..=512).contains(&c.resolution) {
            ck.error(
                format!("a volume's resolution is 8 to 512 voxels, not {}", c.resolution),
                span_of(r),
                Some("64 is quick, 128 the default, 256 fine detail"),
            );
            c.resolution = c.resolution.clamp(8, 512);
        }
    }
    if let Some(a) = &spec.absorption {
        c.absorption = ck.non_negative(a, "the volume's absorption");
    }
    if let Some(e) = &spec.emission {
        c.emission = ck.non_negative(e, "the volume's emission");
    }
    if let Some(st) = &spec.step {
        c.step = ck.positive(st, "the volume's step", "voxels");
        if !(0.1..=4.0).contains(&c.step) {
            ck.error(format!("a volume's step is 0.1 to 4 voxels, not {}", c.step), span_of(st), None);
            c.step = c.step.clamp(0.1, 4.0);
        }
    }
    if let Some(t) = &spec.transmit {
        c.transmit = transmit(t, ck);
    }
    let blackbody = match spec.light.as_ref().map(|l| (l, l.get_ref().as_str())) {
        None | Some((_, "color")) => false,
        Some((_, "blackbody")) => true,
        Some((l, other)) => {
            let hint = crate::diagnostic::did_you_mean(other, VOLUME_LIGHTS)
                .map_or(String::new(), |m| format!("did you mean \"{m}\"? "));
            ck.error(
                format!("unknown volume light \"{other}\""),
                span_of(l),
                Some(&format!("{hint}a volume's light is {}", VOLUME_LIGHTS.join(" or "))),
            );
            false
        }
    };
    // A temperature given and valid, given and wrong (reported once, here), or not given.
    let kelvin = |ck: &mut Checker, k: &Option<Spanned<f32>>, what: &str| -> Result<Option<f32>, ()> {
        let Some(k) = k else { return Ok(None) };
        let v = *k.get_ref();
        if !(v.is_finite() && (100.0..=50_000.0).contains(&v)) {
            ck.error(format!("{what} is 100 to 50,000 K, not {v}"), span_of(k), Some("a flame is 1,000 to 2,500 K"));
            return Err(());
        }
        Ok(Some(v))
    };
    let hot_given = kelvin(ck, &spec.hot, "the volume's hot temperature");
    let cold_given = kelvin(ck, &spec.cold, "the volume's cold temperature");
    let hot = hot_given.ok().flatten().unwrap_or(2000.0);
    let cold = cold_given.ok().flatten().unwrap_or(700.0);
    let smoke = spec.smoke.as_ref().map_or(Vec3::splat(0.05), |s| ck.color(s.get_ref(), span_of(s)).truncate());
    if blackbody {
        // Only temperatures the scene gave, and gave well, are compared.
        if hot <= cold && hot_given.is_ok() && cold_given.is_ok() {
            let at = match (&hot_given, &spec.hot, &spec.cold) {
                (Ok(Some(_)), Some(h), _) => span_of(h),
                (_, _, Some(c)) => span_of(c),
                _ => span_of(v),
            };
            ck.error(
                format!("a volume's hot temperature ({hot} K) must be above its cold one ({cold} K)"),
                at,
                Some("particles cool from hot at birth to cold at the end of their life"),
            );
        }
        c.blackbody = Some((hot, cold.min(hot), smoke));
    } else if let Some(k) = spec.hot.as_ref().or(spec.cold.as_ref()) {
        ck.error(
            "hot and cold are the temperatures of black-body light",
            span_of(k),
            Some("add light = \"blackbody\", or leave them out"),
        );
    } else if let Some(sm) = &spec.smoke {
        ck.error(
            "smoke is the colour of black-body light's cool smoke",
            span_of(sm),
            Some("add light = \"blackbody\"; with colour light the particles' colours are the smoke's"),
        );
    }
    c
}

/// A `transmit` colour: linear shares in [0, 1].
pub(crate) fn transmit(t: &Spanned<ColorSpec>, ck: &mut Checker) -> Vec3 {
    let v = ck.color(t.get_ref(), span_of(t)).truncate();
    if !(v.cmpge(Vec3::ZERO).all() && v.cmple(Vec3::ONE).all()) {
        ck.error(
            format!("transmit is a share of each channel, 0 to 1; found {v}"),
            span_of(t),
            Some("\"#ff8000\" passes red whole and absorbs blue fully"),
        );
    }
    v.clamp(Vec3::ZERO, Vec3::ONE)
}
