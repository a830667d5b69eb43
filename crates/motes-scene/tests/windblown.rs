//! A mesh blown away by the wind (issue 19, lecture 001's Lexus advertisement): the built-in
//! car as a spring network from its (subdivided) mesh, bolted down at its lowest points, tears
//! into pieces in a gale and flies downwind; in a breeze it stays whole.

use motes_interact::in_system::SpringInteraction;

fn run(wind: &str) -> (usize, f64, usize) {
    let text = motes_scene::builtin("windblown").unwrap().replace("wind = [28, 2, 0]", wind);
    let mut sys = motes_scene::load_str("windblown.toml", &text, None).unwrap().system;
    let start: Vec<f64> = sys.particles().positions().iter().map(|p| f64::from(p.x)).collect();
    for _ in 0..6000 {
        sys.step().unwrap();
    }
    let net = sys.interactions[0].as_any().and_then(|a| a.downcast_ref::<SpringInteraction>()).expect("springs");
    let p = sys.particles();
    let moved = p.positions().iter().zip(&start).map(|(x, x0)| f64::from(x.x) - x0).sum::<f64>() / start.len() as f64;
    let far = p.positions().iter().zip(&start).filter(|(x, x0)| f64::from(x.x) - **x0 > 2.0).count();
    // Pieces of ten particles or more: torn-off fragments, not single vertices.
    (net.piece_sizes().iter().filter(|&&s| s >= 10).count(), moved, far)
}

#[test]
fn issue_19_the_car_tears_into_pieces_in_a_gale_and_holds_in_a_breeze() {
    let (pieces, moved, far) = run("wind = [28, 2, 0]");
    assert!(pieces >= 2, "the gale tears it: {pieces} pieces of ten particles or more");
    assert!(moved > 0.5 && far > 20, "the pieces fly downwind: mean {moved} m, {far} beyond 2 m");
    let (pieces, moved, _) = run("wind = [3, 0, 0]");
    assert_eq!(pieces, 1, "a breeze leaves it whole");
    assert!(moved.abs() < 0.2, "and in place: {moved} m");
}
