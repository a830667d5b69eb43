//! # motes-io — particle caches other tools open
//!
//! Every column of a [`motes::Particles`] store, written as:
//! - **PLY** (binary little-endian): one file per frame, a `vertex` element with one property
//!   per component; Blender and Houdini read it.
//! - **VTP** (VTK XML PolyData) with a **PVD** collection, so ParaView opens the frames as one
//!   animation.
//! - **CSV** with a header, one row per particle.
//! - **USDA** (USD text): one file, a `Points` prim whose positions, widths, velocities and
//!   primvars are time samples; Blender and Houdini import it.
//!
//! Files are written to a temporary name beside the target and renamed when complete
//! ([`write_atomic`]), so no reader ever sees half a file.

#![warn(missing_docs)]

mod atomic;
mod attributes;
pub mod csv;
pub mod ply;
pub mod usda;
pub mod vtp;

pub use atomic::{temp_path, write_atomic};
pub use attributes::{ATTRIBUTES, Attribute};

/// The export formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Binary little-endian PLY, one file per frame.
    Ply,
    /// VTK XML PolyData, one file per frame, plus a `.pvd` collection.
    Vtp,
    /// CSV with a header, one file per frame.
    Csv,
    /// USD text, one file with time samples.
    Usda,
}

impl Format {
    /// The file extension.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Format::Ply => "ply",
            Format::Vtp => "vtp",
            Format::Csv => "csv",
            Format::Usda => "usda",
        }
    }
}
