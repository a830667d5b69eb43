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

pub use atomic::{forget_pending, note_pending, remove_pending, temp_path, write_atomic};
pub use attributes::{ATTRIBUTES, Attribute};
