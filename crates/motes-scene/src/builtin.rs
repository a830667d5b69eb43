//! The scenes in `scenes/`, built into the library so `motes run fountain` needs no file.

/// Built-in scenes: (name, one-line description, TOML text).
pub const BUILTIN: &[(&str, &str, &str)] = &[
    (
        "fountain",
        "a fountain: a cone of drops under gravity, falling back on the ground",
        include_str!("../../../scenes/fountain.toml"),
    ),
    (
        "box",
        "particles.c of lecture 001: particles bouncing in a box under gravity",
        include_str!("../../../scenes/box.toml"),
    ),
    ("snow", "snow falling with spirals and a light wind onto the ground", include_str!("../../../scenes/snow.toml")),
    (
        "fireworks",
        "rockets bursting into sparks that crackle (sub-emitters, three generations)",
        include_str!("../../../scenes/fireworks.toml"),
    ),
    (
        "million",
        "a million particles bouncing in a unit box (throughput)",
        include_str!("../../../scenes/million.toml"),
    ),
    (
        "lorentz",
        "charged particles spiralling in a magnetic field (Lorentz force)",
        include_str!("../../../scenes/lorentz.toml"),
    ),
    (
        "vortex",
        "a vortex of lecture 000 swirling a column of rising particles",
        include_str!("../../../scenes/vortex.toml"),
    ),
];

/// The text of the built-in scene `name`.
#[must_use]
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|b| b.0 == name).map(|b| b.2)
}
