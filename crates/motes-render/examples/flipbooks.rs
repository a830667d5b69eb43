//! Writes the built-in flipbook sheets (procedural noise, no downloads) as PNG files, so they
//! can be looked at, edited in a paint program and used as any sprite sheet:
//! `cargo run -p motes-render --example flipbooks -- assets/flipbooks`.

fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "assets/flipbooks".into()));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("cannot create {}: {e}", dir.display());
        std::process::exit(1);
    }
    for name in ["smoke-sheet", "flame-sheet"] {
        let t = motes_render::Texture::builtin(name).expect("a built-in sheet");
        // Straight alpha, white: the particle's colour tints it.
        let rgba: Vec<u8> = t
            .texels
            .iter()
            .flat_map(|c| {
                let a = (c.w.clamp(0.0, 1.0) * 255.0).round() as u8;
                [255, 255, 255, a]
            })
            .collect();
        let png = motes_render::encode_png(t.width, t.height, &rgba).expect("an encodable image");
        let path = dir.join(format!("{name}.png"));
        if let Err(e) = std::fs::write(&path, png) {
            eprintln!("cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
        let (rows, cols) = motes_render::Texture::builtin_sheet(name).expect("a sheet");
        println!("{} ({}×{} frames of {}×{} texels)", path.display(), rows, cols, t.width / cols, t.height / rows);
    }
}
