//! # motes-io — particle caches other tools open
//!
//! Every column of a [`motes::Particles`] store ([`columns()`]), named by motes' convention or
//! Houdini's ([`Naming`]), written as:
//! - **PLY** (binary little-endian): one file per frame, a `vertex` element with one property
//!   per component; colour as sRGB bytes `red, green, blue, alpha` and the radius as `radius`,
//!   as Blender, MeshLab and CloudCompare read them.
//! - **VTP** (VTK XML PolyData, appended binary data compressed with zlib, as ParaView writes
//!   it) with a **PVD** collection, so ParaView opens the frames as one animation; trails as
//!   polylines.
//! - **CSV** with a header, one row per particle.
//! - **GEO** (Houdini's classic ASCII geometry) per frame, with Houdini's attribute names and
//!   the emitter's name as a string attribute.
//! - **USDA** (USD text): one file, a `Points` prim whose positions, widths, velocities and
//!   primvars are time samples, streamed to disk frame by frame; Blender and Houdini import it.
//!
//! A grown network (veins, branches) goes out as OBJ polylines and CSV with the thickness at
//! each vertex ([`network`]).
//!
//! Each export also writes what its tags mean ([`TagNames`]). Files are written to a temporary
//! name beside the target and renamed when complete ([`write_atomic`]), so no reader ever sees
//! half a file.

#![warn(missing_docs)]

mod atomic;
pub mod columns;
pub mod csv;
pub mod geo;
pub mod network;
pub mod ply;
pub mod usda;
pub mod vtp;

pub use atomic::{forget_pending, note_pending, remove_pending, temp_path, write_atomic};
pub use columns::{Column, ExportOptions, Naming, Role, TagNames, Values, clean_time, columns};
