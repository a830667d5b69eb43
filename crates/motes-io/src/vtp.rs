//! VTK XML PolyData (`.vtp`) as ParaView writes it — appended raw binary data, each array
//! zlib-compressed in blocks — and the collection (`.pvd`) that turns a folder of frames into
//! one animation. Positions are the `Points` (not repeated as an array); every other column is
//! point data. A double-precision store's points, velocities and masses are `Float64` arrays.

use crate::columns::{ExportOptions, Role, Values, clean_time, columns};
use motes::Particles;
use std::fmt::Write as _;
use std::io::Write as _;

/// Uncompressed bytes per compressed block (VTK's own default is 32 KiB).
const BLOCK: usize = 1 << 16;

/// The appended-data section being built: each array's compressed blocks after its header.
struct Appended {
    bytes: Vec<u8>,
}

impl Appended {
    /// Compresses `raw` as one array (header: blocks, block size, last partial block size,
    /// then each block's compressed size, all UInt64); returns its offset.
    fn push(&mut self, raw: &[u8]) -> usize {
        let offset = self.bytes.len();
        let blocks: Vec<Vec<u8>> = raw
            .chunks(BLOCK)
            .map(|b| {
                let mut z =
                    flate2::write::ZlibEncoder::new(Vec::with_capacity(b.len() / 2), flate2::Compression::fast());
                // Writing to a Vec cannot fail.
                let _ = z.write_all(b);
                z.finish().unwrap_or_default()
            })
            .collect();
        let last = raw.len() % BLOCK;
        for h in [blocks.len(), BLOCK, last] {
            self.bytes.extend_from_slice(&(h as u64).to_le_bytes());
        }
        for b in &blocks {
            self.bytes.extend_from_slice(&(b.len() as u64).to_le_bytes());
        }
        for b in &blocks {
            self.bytes.extend_from_slice(b);
        }
        offset
    }
}

/// The raw little-endian bytes of a column's values, and its VTK type.
fn raw(values: &Values) -> (Vec<u8>, &'static str) {
    match values {
        Values::F32(v) => (v.iter().flat_map(|x| x.to_le_bytes()).collect(), "Float32"),
        Values::F64(v) => (v.iter().flat_map(|x| x.to_le_bytes()).collect(), "Float64"),
        Values::U32(v) => (v.iter().flat_map(|x| x.to_le_bytes()).collect(), "UInt32"),
        Values::U64(v) => (v.iter().flat_map(|x| x.to_le_bytes()).collect(), "UInt64"),
    }
}

fn array(s: &mut String, ty: &str, name: &str, components: usize, offset: usize) {
    let _ = writeln!(
        s,
        "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"appended\" offset=\"{offset}\"/>"
    );
}

/// The file's bytes: the XML head, then the appended data.
fn file(head: String, data: Appended) -> Vec<u8> {
    let mut out = head.into_bytes();
    out.extend_from_slice(b"  <AppendedData encoding=\"raw\">\n   _");
    out.extend_from_slice(&data.bytes);
    out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    out
}

const HEAD: &str = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n  <PolyData>\n";

/// One frame at simulation time `time` (seconds): the particles as points, one vertex cell
/// each, every other column as point data, and the time as field data `TimeValue`.
#[must_use]
pub fn to_vtp(p: &Particles, time: f64, opts: &ExportOptions) -> Vec<u8> {
    let n = p.len();
    let cols = columns(p, time, opts);
    let mut data = Appended { bytes: Vec::with_capacity(n * 40) };
    let mut s = String::from(HEAD);
    let _ = writeln!(s, "    <FieldData>");
    let t = data.push(&clean_time(time).to_le_bytes());
    let _ = writeln!(
        s,
        "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"appended\" offset=\"{t}\"/>\n    </FieldData>"
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    let _ = writeln!(s, "      <PointData>");
    let mut points = None;
    for c in &cols {
        let (bytes, ty) = raw(&c.values);
        let offset = data.push(&bytes);
        if c.role == Role::Position {
            points = Some((ty, offset));
        } else {
            array(&mut s, ty, c.name, c.width(), offset);
        }
    }
    let _ = writeln!(s, "      </PointData>");
    let (ty, offset) = points.unwrap_or(("Float32", 0));
    let _ = writeln!(s, "      <Points>");
    array(&mut s, ty, "Points", 3, offset);
    let _ = writeln!(s, "      </Points>");
    let conn: Vec<u8> = (0..n as i64).flat_map(|i| i.to_le_bytes()).collect();
    let offs: Vec<u8> = (1..=n as i64).flat_map(|i| i.to_le_bytes()).collect();
    let (c, o) = (data.push(&conn), data.push(&offs));
    let _ = writeln!(s, "      <Verts>");
    array(&mut s, "Int64", "connectivity", 1, c);
    array(&mut s, "Int64", "offsets", 1, o);
    let _ = writeln!(s, "      </Verts>\n    </Piece>\n  </PolyData>");
    file(s, data)
}

/// The particles' trails at simulation time `time`: one polyline per particle through its kept
/// positions, oldest to newest (the current position last), with the particle's `id` and `tag`
/// as cell data. Empty (no lines) when the store keeps no history.
#[must_use]
pub fn trails_to_vtp(p: &Particles, time: f64) -> Vec<u8> {
    let n = p.len();
    let k = p.history_len().unwrap_or(0);
    let mut pts: Vec<f32> = Vec::with_capacity(n * (k + 1) * 3);
    let mut offs: Vec<i64> = Vec::with_capacity(n);
    if k > 0 {
        // One particle's kept positions, newest first, reused from particle to particle.
        let mut hist: Vec<motes::Vec3> = Vec::with_capacity(k);
        for i in 0..n {
            hist.clear();
            hist.extend(p.history(i));
            for x in hist.iter().rev().chain(std::iter::once(&p.positions()[i])) {
                pts.extend_from_slice(&x.to_array());
            }
            offs.push((pts.len() / 3) as i64);
        }
    }
    let lines = offs.len();
    let npts = pts.len() / 3;
    let mut data = Appended { bytes: Vec::new() };
    let mut s = String::from(HEAD);
    let t = data.push(&clean_time(time).to_le_bytes());
    let _ = writeln!(
        s,
        "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"appended\" offset=\"{t}\"/>\n    </FieldData>"
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{npts}\" NumberOfVerts=\"0\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    let ids: Vec<u8> = if k > 0 { p.ids().iter().flat_map(|x| x.to_le_bytes()).collect() } else { Vec::new() };
    let tags: Vec<u8> = if k > 0 { p.tags().iter().flat_map(|x| x.to_le_bytes()).collect() } else { Vec::new() };
    let _ = writeln!(s, "      <CellData>");
    let o = data.push(&ids);
    array(&mut s, "UInt64", "id", 1, o);
    let o = data.push(&tags);
    array(&mut s, "UInt32", "tag", 1, o);
    let _ = writeln!(s, "      </CellData>\n      <Points>");
    let o = data.push(&pts.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>());
    array(&mut s, "Float32", "Points", 3, o);
    let _ = writeln!(s, "      </Points>\n      <Lines>");
    let conn: Vec<u8> = (0..npts as i64).flat_map(|i| i.to_le_bytes()).collect();
    let o = data.push(&conn);
    array(&mut s, "Int64", "connectivity", 1, o);
    let o = data.push(&offs.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>());
    array(&mut s, "Int64", "offsets", 1, o);
    let _ = writeln!(s, "      </Lines>\n    </Piece>\n  </PolyData>");
    file(s, data)
}

/// The `.pvd` collection listing `(time, file name)` frames; times are written as
/// [`clean_time`] gives them.
#[must_use]
pub fn to_pvd(frames: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(s, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{file}\"/>", clean_time(*t));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}
