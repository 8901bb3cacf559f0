use blade_couple::model::Params;
use blade_couple::sim::Steady;
use blade_couple::sim::hb::{Hb, HbSettings};
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut p = Params::default();
    for kv in &args {
        let (k, v) = kv.split_once('=').unwrap();
        p.set(k, v).unwrap();
    }
    for (h, n) in [
        (1, 256),
        (3, 256),
        (7, 256),
        (7, 1024),
        (15, 1024),
        (31, 4096),
    ] {
        let q = Hb::new(
            &p,
            HbSettings {
                harmonics: h,
                samples: n,
                stability: false,
            },
        )
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
        println!(
            "HB H={h} N={n}: a = {:?} arel {:?} share {:e}",
            q.point.amp_m, q.point.arel_m, q.top_harmonic_share
        );
    }
    for dt in ["1e-4", "5e-5"] {
        let mut p2 = p.clone();
        p2.set("dt", dt).unwrap();
        let st = Steady::new(&p2).unwrap().next().unwrap().unwrap();
        println!(
            "steady dt={dt}: a = {:?} arel {:?} settled {} periods {}",
            st.point.amp_m, st.point.arel_m, st.settled, st.periods
        );
    }
}
