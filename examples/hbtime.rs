use blade_couple::model::Params;
use blade_couple::sim::hb::{Hb, HbSettings};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut p = Params::default();
    let (mut h, mut n, mut stab) = (7, 1024, true);
    for kv in &args {
        let (k, v) = kv.split_once('=').unwrap();
        match k {
            "H" => h = v.parse().unwrap(),
            "N" => n = v.parse().unwrap(),
            "stab" => stab = v == "1",
            _ => p.set(k, v).unwrap(),
        }
    }
    let t = Instant::now();
    let pts: Vec<_> = Hb::new(
        &p,
        HbSettings {
            harmonics: h,
            samples: n,
            stability: stab,
        },
    )
    .unwrap()
    .map(|r| r.unwrap())
    .collect();
    let peak = pts.iter().map(|q| q.point.amp_m[0]).fold(0.0, f64::max);
    let unstable = pts.iter().filter(|q| q.stable == Some(false)).count();
    println!(
        "{} points in {:.1} ms, peak a1 {:.6e}, unstable {unstable}, iters {}",
        pts.len(),
        t.elapsed().as_secs_f64() * 1e3,
        peak,
        pts.iter().map(|q| q.iterations).sum::<usize>()
    );
}
