//! Figures and peak tables: rendered files have the promised structure, and steady-state peaks
//! agree with the closed form of the linear oscillator.

#![allow(clippy::needless_range_loop)]

use blade_couple::figure::{self, Format, PALETTE};
use blade_couple::preset::Preset;
use blade_couple::report::{self, SteadyPlan, verdict::linear_peak_mm};
use blade_couple::sim::run::{RunOutput, StudyKind, run_family};

/// A preset's figure from fast sweeps.
fn quick_figure(name: &str, offset: f64) -> (Preset, figure::Figure) {
    let p = Preset::load(name, &[("accel".into(), "8".into())]).unwrap();
    let params: Vec<_> = p.members.iter().map(|m| m.params.clone()).collect();
    let outs: Vec<_> = run_family(&params, StudyKind::Sweep, &|_, _| {})
        .into_iter()
        .map(|r| match r.unwrap() {
            RunOutput::Sweep(v) => v,
            _ => unreachable!(),
        })
        .collect();
    let refs: Vec<&[_]> = outs.iter().map(|v| v.as_slice()).collect();
    let fig = figure::from_sweeps(&p, &refs, offset);
    (p, fig)
}

fn hex(c: (u8, u8, u8)) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn svg_is_valid_xml_with_one_curve_per_member_per_panel() {
    for name in ["fig06", "fig13"] {
        let (p, fig) = quick_figure(name, 0.0);
        let text = String::from_utf8(figure::render(&fig, Format::Svg).unwrap()).unwrap();
        let xml = roxmltree::Document::parse(&text).expect("well-formed SVG");
        let root = xml.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        let (w, h) = fig.size();
        assert_eq!(root.attribute("width"), Some(w.to_string().as_str()));
        assert_eq!(root.attribute("height"), Some(h.to_string().as_str()));
        let n = p.members.len();
        for (i, &c) in PALETTE.iter().enumerate() {
            let curves = xml
                .descendants()
                .filter(|d| d.has_tag_name("polyline"))
                .filter(|d| {
                    d.attribute("stroke")
                        .is_some_and(|s| s.eq_ignore_ascii_case(&hex(c)))
                })
                .count();
            let want = if i < n { fig.panels.len() } else { 0 };
            assert_eq!(curves, want, "{name}: curves of colour {i}");
        }
        // The legend names every varied value.
        for m in &p.members {
            assert!(text.contains(&m.value), "{name}: legend lacks {}", m.value);
        }
        assert_eq!(fig.panels.len(), 3);
    }
}

#[test]
fn png_has_the_figure_size_and_pixels_of_every_series_colour() {
    let (p, fig) = quick_figure("fig12", 1.0);
    let bytes = figure::render(&fig, Format::Png).unwrap();
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), fig.size());
    let px = &buf[..info.buffer_size()];
    let step = info.color_type.samples();
    for (i, &c) in PALETTE.iter().enumerate() {
        let count = px.chunks(step).filter(|q| (q[0], q[1], q[2]) == c).count();
        if i < p.members.len() {
            assert!(count > 200, "series {i}: only {count} pixels");
        } else {
            assert_eq!(count, 0, "colour {i} drawn without a series");
        }
    }
}

#[test]
fn steady_peak_of_the_linear_oscillator_matches_theory() {
    // Ft = 0: each blade is a linear oscillator. Peak of the displacement amplitude:
    // omega_p = sqrt(k/m - b^2/(2 m^2)), a = F0 / (b sqrt(k/m - b^2/(4 m^2))).
    for (m, b) in [(0.2_f64, 0.1_f64), (0.25, 0.4)] {
        let k = 1e5_f64;
        let fp = (k / m - b * b / (2.0 * m * m)).sqrt() / std::f64::consts::TAU;
        let sets: Vec<(String, String)> = [
            ("ft", "0".to_string()),
            ("m1", m.to_string()),
            ("m2", m.to_string()),
            ("b1", b.to_string()),
            ("b2", b.to_string()),
            ("f_start", format!("{:.2}", fp - 0.5)),
            ("f_end", format!("{:.2}", fp + 0.5)),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        let mut p = Preset::load("demo", &sets).unwrap();
        p.members.truncate(2);
        let params = &p.members[1].params; // ratio 0.75: the blades move differently
        let outs = run_family(std::slice::from_ref(params), StudyKind::Sweep, &|_, _| {});
        let RunOutput::Sweep(sweep) = outs.into_iter().next().unwrap().unwrap() else {
            unreachable!()
        };
        let sp = report::sweep_peaks(params, &sweep);
        let st = report::steady::steady_curve(params, SteadyPlan::FULL.hb).unwrap();
        let want = linear_peak_mm(params) * 1e-3;
        for k in 0..2 {
            let got = st.peaks[k];
            let rel = (got.a_m - want).abs() / want;
            assert!(
                rel < 1e-4,
                "m {m} b {b} blade {k}: {} vs {want} ({rel:.2e})",
                got.a_m
            );
            assert!(
                (got.f_hz - fp).abs() < 2e-3,
                "m {m} b {b}: f {} vs {fp}",
                got.f_hz
            );
            // The sweep cannot exceed the stationary peak of a linear system by much.
            assert!(sp[k].a_m < want * 1.01);
        }
        assert_eq!(st.unstable, 0);
        assert!(st.stopped.is_none());
    }
}

#[test]
fn decimation_keeps_every_peak() {
    let (p, _) = quick_figure("fig09", 0.0);
    let params = p.members[0].params.clone();
    let RunOutput::Sweep(s) = blade_couple::sim::run::run(&params, StudyKind::Sweep).unwrap()
    else {
        unreachable!()
    };
    let d = report::decimate(&params, &s, 10);
    assert!(d.len() < s.len() / 2);
    assert_eq!(
        report::sweep_peaks(&params, &d),
        report::sweep_peaks(&params, &s)
    );
}

#[test]
fn jaggedness_is_one_for_a_smooth_peak_and_large_for_noise() {
    let smooth: Vec<f64> = (0..200)
        .map(|i| 1.0 / (1.0 + ((i as f64 - 80.0) / 10.0).powi(2)))
        .collect();
    assert!((report::jaggedness(&smooth) - 1.0).abs() < 1e-9);
    let noisy: Vec<f64> = smooth
        .iter()
        .enumerate()
        .map(|(i, y)| y + 0.2 * (i % 2) as f64)
        .collect();
    assert!(report::jaggedness(&noisy) > 10.0);
}

#[test]
fn offset_shifts_the_blade_panels_only() {
    let (_, fig) = quick_figure("fig12", 2.0);
    let text = String::from_utf8(figure::render(&fig, Format::Svg).unwrap()).unwrap();
    assert_eq!(
        text.matches("curves shifted by 2 mm").count(),
        2,
        "a1 and a2 are shifted, a3 is not"
    );
    let (_, plain) = quick_figure("fig12", 0.0);
    let text = String::from_utf8(figure::render(&plain, Format::Svg).unwrap()).unwrap();
    assert!(!text.contains("shifted"));
}

#[test]
fn a_ring_figure_has_per_blade_bars_at_the_peak() {
    // A tuned ring under an engine order moves as a travelling wave: at the peak every blade
    // has the same amplitude, so its bars are level; a mistuned ring's are not.
    let (p, fig) = quick_figure("ring-eo", 0.0);
    let bars = fig.bars.as_ref().expect("a ring figure has bars");
    assert_eq!(bars.members.len(), p.members.len());
    for (m, b) in p.members.iter().zip(&bars.members) {
        assert_eq!(b.len(), 24);
        let (lo, hi) = b
            .iter()
            .fold((f64::MAX, 0.0_f64), |(l, h), &a| (l.min(a), h.max(a)));
        assert!(lo > 0.0 && hi / lo - 1.0 < 1e-2, "{}: {lo} … {hi}", m.value);
    }
    let (_, fig) = quick_figure("ring-mistuned", 0.0);
    let b = &fig.bars.as_ref().unwrap().members[2];
    let (lo, hi) = b
        .iter()
        .fold((f64::MAX, 0.0_f64), |(l, h), &a| (l.min(a), h.max(a)));
    assert!(hi > 2.0 * lo, "the mistuned ring localises: {lo} … {hi}");
    let svg = String::from_utf8(figure::render(&fig, figure::Format::Svg).unwrap()).unwrap();
    assert!(svg.contains("each blade at the peak"));
    assert_eq!(fig.size().0, figure::MARGIN_W + 4 * figure::PANEL_W);
    // The couples have none.
    assert!(quick_figure("fig07", 0.0).1.bars.is_none());
}

/// A heat map's labels are readable: whole-number ticks without decimals, no label past the
/// image's edge (the colour bar's included), the colour bar's unit said, and the y axis's
/// caption clear of its tick values (kt's four-digit ticks beside "kt [N/m]").
#[test]
fn heat_map_labels_fit_and_say_their_units() {
    let xs: Vec<f64> = (0..11).map(|i| 0.1 + 0.05 * f64::from(i)).collect();
    let ys: Vec<f64> = (0..9).map(|i| 1000.0 + 250.0 * f64::from(i)).collect();
    let values: Vec<f64> = (0..xs.len() * ys.len())
        .map(|i| 4.0 + 8.0 * (i % xs.len()) as f64 / 10.0)
        .collect();
    let map = figure::heatmap::HeatMap {
        title: "t".into(),
        subtitle: "s".into(),
        x_desc: "ft [N]".into(),
        y_desc: "kt [N/m]".into(),
        xs,
        ys,
        panels: vec![
            ("peak a1 [mm]".into(), values.clone()),
            ("peak a2 [mm]".into(), values),
        ],
    };
    let svg = String::from_utf8(figure::heatmap::render(&map, Format::Svg).unwrap()).unwrap();
    let xml = roxmltree::Document::parse(&svg).unwrap();
    let width: f64 = map.size().0.into();
    let texts: Vec<(f64, f64, &str, bool, String)> = xml
        .descendants()
        .filter(|d| d.has_tag_name("text"))
        .map(|d| {
            let num = |a: &str| d.attribute(a).unwrap().parse::<f64>().unwrap();
            (
                num("x"),
                num("font-size"),
                d.attribute("text-anchor").unwrap(),
                d.attribute("transform").is_some(),
                d.text().unwrap_or("").trim().to_string(),
            )
        })
        .collect();
    // A generous text width: 0.65 em per character.
    let w = |font: f64, t: &str| 0.65 * font * t.chars().count() as f64;
    for (x, font, anchor, rotated, t) in &texts {
        if t.parse::<f64>().is_ok() {
            assert!(
                !(t.contains('.') && t.ends_with('0')),
                "a tick with needless decimals: {t}"
            );
        }
        let (left, right) = match *anchor {
            "start" => (*x, x + w(*font, t)),
            "end" => (x - w(*font, t), *x),
            _ if *rotated => (x - font, x + font),
            _ => (x - w(*font, t) / 2.0, x + w(*font, t) / 2.0),
        };
        assert!(
            left >= 0.0 && right <= width,
            "`{t}` at {left}..{right} past 0..{width}"
        );
    }
    assert!(texts.iter().any(|t| t.4 == "1000"), "{svg}");
    assert_eq!(
        texts.iter().filter(|t| t.4 == "mm").count(),
        2,
        "the colour bars' unit"
    );
    // Each rotated y caption lies left of the y tick labels of its panel.
    for (x, font, _, _, t) in texts.iter().filter(|t| t.3) {
        assert_eq!(t, "kt [N/m]");
        let ticks = texts
            .iter()
            .filter(|u| u.2 == "end" && u.0 > *x && u.0 < x + 120.0)
            .map(|u| u.0 - w(u.1, &u.4));
        let nearest = ticks.fold(f64::INFINITY, f64::min);
        assert!(nearest.is_finite(), "no y ticks beside the caption at {x}");
        assert!(
            x + font / 2.0 < nearest,
            "caption at {x} overprints ticks from {nearest}"
        );
    }
}
