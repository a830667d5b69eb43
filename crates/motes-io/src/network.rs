//! A grown network (leaf veins, tree branches: [`motes::Network`]) as polylines, with the
//! thickness at every vertex:
//! - **OBJ**: `v x y z` per vertex and one `l` line per polyline (Blender, Houdini, MeshLab and
//!   ParaView import them as curves or edges); each vertex's radius and flow follow it as a
//!   `# radius flow` comment (write the CSV too to have them as columns).
//! - **CSV**: `polyline,vertex,x,y,z,radius,flow`, one row per vertex of each polyline.
//!
//! Junction vertices appear in each polyline they end or start, so every polyline is whole.

use motes::Network;
use std::fmt::Write as _;

/// The OBJ text of `net`'s polylines (see the module).
#[must_use]
pub fn obj(net: &Network) -> String {
    let mut s = String::new();
    let lines = net.polylines();
    let _ = writeln!(
        s,
        "# motes network: {} polylines, {} nodes; radius (m) and flow (walkers) follow each vertex",
        lines.len(),
        net.len()
    );
    // Each node written once; polylines index them.
    let mut index = vec![0u32; net.len()];
    let mut next = 1u32;
    for line in &lines {
        for &n in line {
            if index[n as usize] == 0 {
                index[n as usize] = next;
                next += 1;
                let p = net.positions[n as usize];
                let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
                let _ = writeln!(s, "# {} {}", net.radius_at(n), net.flow[n as usize]);
            }
        }
    }
    for line in &lines {
        s.push('l');
        for &n in line {
            let _ = write!(s, " {}", index[n as usize]);
        }
        s.push('\n');
    }
    s
}

/// The CSV text of `net`'s polylines (see the module).
#[must_use]
pub fn csv(net: &Network) -> String {
    let mut s = String::from("polyline,vertex,x,y,z,radius,flow\n");
    for (k, line) in net.polylines().iter().enumerate() {
        for (j, &n) in line.iter().enumerate() {
            let p = net.positions[n as usize];
            let _ = writeln!(s, "{k},{j},{},{},{},{},{}", p.x, p.y, p.z, net.radius_at(n), net.flow[n as usize]);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use motes::DVec3;

    fn fork() -> Network {
        let mut n = Network::rooted_at(DVec3::ZERO, 0.5);
        let j = n.push(DVec3::Y, 0.0, 0.0);
        let a = n.push(DVec3::new(-1.0, 2.0, 0.0), 1.0, 1.0);
        let b = n.push(DVec3::new(1.0, 2.0, 0.0), 1.0, 1.0);
        n.down[a as usize] = j;
        n.down[b as usize] = j;
        n.down[j as usize] = 0;
        n.add_downstream(j, 2.0);
        n
    }

    #[test]
    fn obj_writes_each_node_once_and_a_line_per_polyline() {
        let text = obj(&fork());
        assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 4);
        let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("l ")).collect();
        assert_eq!(lines, ["l 1 2", "l 3 1", "l 4 1"]);
        // The junction's radius: 0.5·√2.
        assert!(text.contains(&format!("# {} 2", 0.5 * 2f64.sqrt())));
    }

    #[test]
    fn csv_has_a_row_per_polyline_vertex_with_its_thickness() {
        let text = csv(&fork());
        let rows: Vec<&str> = text.lines().collect();
        assert_eq!(rows[0], "polyline,vertex,x,y,z,radius,flow");
        assert_eq!(rows.len(), 1 + 6);
        assert_eq!(rows[1], format!("0,0,0,1,0,{},2", 0.5 * 2f64.sqrt()));
        assert!(rows[3].starts_with("1,0,-1,2,0,0.5,1"));
    }
}
