//! VTK XML PolyData (`.vtp`, ASCII data arrays) and the ParaView collection (`.pvd`) that turns
//! a folder of frames into one animation. A double-precision store's points, velocities and
//! masses are `Float64` arrays, printed so that they read back exactly.

use crate::attributes::{ATTRIBUTES, doubles, floats, is_f64};
use motes::Particles;
use std::fmt::Write;

/// The XML of one frame: points, one vertex cell per point, every attribute as point data.
#[must_use]
pub fn to_vtp(p: &Particles) -> String {
    let n = p.len();
    let mut s = String::with_capacity(256 + n * 200);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n");
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    let points = if is_f64(p, 0) { "Float64" } else { "Float32" };
    let _ = writeln!(
        s,
        "      <Points>\n        <DataArray type=\"{points}\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for i in 0..n {
        let (x, _, _) = p.state64(i);
        if is_f64(p, 0) {
            let _ = writeln!(s, "          {} {} {}", x.x, x.y, x.z);
        } else {
            let x = p.positions()[i];
            let _ = writeln!(s, "          {} {} {}", x.x, x.y, x.z);
        }
    }
    s.push_str("        </DataArray>\n      </Points>\n      <PointData>\n");
    let (mut buf, mut wide) = ([0.0f32; 4], [0.0f64; 4]);
    for (a, attr) in ATTRIBUTES.iter().enumerate() {
        let k = attr.components.len();
        let ty = match attr.name {
            "tag" => "UInt32",
            "id" => "UInt64",
            _ if is_f64(p, a) => "Float64",
            _ => "Float32",
        };
        let _ = writeln!(
            s,
            "        <DataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{k}\" format=\"ascii\">",
            attr.name
        );
        for i in 0..n {
            s.push_str("          ");
            match attr.name {
                "tag" => {
                    let _ = write!(s, "{}", p.tags()[i]);
                }
                "id" => {
                    let _ = write!(s, "{}", p.ids()[i]);
                }
                _ if is_f64(p, a) => {
                    let m = doubles(p, a, i, &mut wide);
                    let parts: Vec<String> = wide[..m].iter().map(|v| v.to_string()).collect();
                    s.push_str(&parts.join(" "));
                }
                _ => {
                    let m = floats(p, a, i, &mut buf);
                    let parts: Vec<String> = buf[..m].iter().map(|v| v.to_string()).collect();
                    s.push_str(&parts.join(" "));
                }
            }
            s.push('\n');
        }
        s.push_str("        </DataArray>\n");
    }
    s.push_str("      </PointData>\n      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "          {i}");
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "          {}", i + 1);
    }
    s.push_str("        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// The `.pvd` collection listing `(time, file name)` frames.
#[must_use]
pub fn to_pvd(frames: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(s, "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>");
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}
