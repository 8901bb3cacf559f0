//! Rendered frames of the explorer's ring view (`model = ring`), driven synchronously on the
//! real engine to a fixed simulated time, so every frame is deterministic: the wheel (the
//! travelling wave and per-blade bars), the max-blade response curve and the ring's status.

mod common;
use common::{app, frame as screen};

use blade_couple::sim::PeriodPoint;
use blade_couple::tui::app::App;
use blade_couple::tui::driver::SyncDriver;
use blade_couple::tui::protocol::SteadyPoint;
use blade_couple::tui::ring::summary;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// One member of a ring family lasts 2π·6 Hz / 2 rad/s² = 18.85 s simulated.
const MEMBER_S: f64 = 18.9;

/// ring-eo's second member (eo = 3, a forward travelling wave) 8 s in, near its resonance.
fn ring_eo() -> App {
    let mut a = app("ring-eo", &[]);
    SyncDriver::new().run_for(&mut a, MEMBER_S + 8.0);
    assert_eq!(a.params.eo, 3);
    assert_eq!(a.kept.len(), 1);
    a
}

#[test]
fn ring_eo_120x40() {
    let a = ring_eo();
    let s = screen(&a, 120, 40);
    for k in [
        "ring N 24 shroud",
        "eo 3: 3 ND forward",
        "σ 45° Δt",
        "wheel: y now",
        "3 ND forward",
        "blade",
        "bars a [",
        "peak so far",
        "amax [mm] vs f [Hz]",
        "amax peak at",
    ] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    // No time history of blades 1 and 2 on a ring: the wheel takes its place.
    assert!(!s.contains("y1 y2"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn ring_eo_80x24() {
    let s = screen(&ring_eo(), 80, 24);
    // At 80 columns the status keeps the wave and the run on its two lines.
    for k in ["eo 3: 3 ND forward", "σ 45°", "f 11", "running", "bars a ["] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    insta::assert_snapshot!(s);
}

#[test]
fn ring_mistuned_120x40() {
    let mut a = app("ring-mistuned", &[]);
    SyncDriver::new().run_for(&mut a, MEMBER_S + 9.0);
    assert_eq!(a.params.mistuning, 0.01);
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("mistuned 1% seed 1") && s.contains("kc 500 N/m"),
        "{s}"
    );
    // Mistuning localises the response: the bars differ from blade to blade.
    let f = a.screen.wheel().unwrap();
    let (lo, hi) = f
        .period_m
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    assert!(hi > 1.3 * lo, "{lo} {hi}");
    insta::assert_snapshot!(s);
}

/// 120 blades in 80 columns: bins of blades, each showing its largest, and the key says so.
#[test]
fn a_wheel_of_120_blades_bins_its_bars() {
    let mut a = app("ring-eo", &[("blades", "120"), ("eo", "7")]);
    SyncDriver::new().run_for(&mut a, 1.0);
    let f = a.screen.wheel().expect("a frame");
    assert_eq!(
        (f.period_m.len(), f.peak_m.len(), f.y_m.len()),
        (120, 120, 120)
    );
    let s = screen(&a, 80, 24);
    assert!(s.contains("max of ≤3/col"), "{s}");
    assert!(s.contains("7 ND forward"), "{s}");
    insta::assert_snapshot!(s);
    let wide = screen(&a, 120, 40);
    assert!(
        wide.contains("up to 2 blades a column, max shown"),
        "{wide}"
    );
}

#[test]
fn the_peak_so_far_is_never_below_the_period() {
    // ring-eo's first member (eo = 0) swept past its resonance: each blade's peak so far is
    // its resonant amplitude, well above the latest period's.
    let mut a = app("ring-eo", &[]);
    let mut d = SyncDriver::new();
    let mut frames = 0;
    let mut t = 0.0;
    while t < MEMBER_S - 1.0 {
        t += d.run_for(&mut a, 0.5);
        let f = a.screen.wheel().expect("a frame after every chunk");
        for (p, q) in f.period_m.iter().zip(&f.peak_m) {
            assert!(q >= p, "peak {q} below period {p} at {t} s");
        }
        frames += 1;
    }
    assert!(frames > 30);
    let f = a.screen.wheel().unwrap();
    assert!(
        f.peak_m.iter().zip(&f.period_m).all(|(q, p)| *q > 5.0 * p),
        "past the resonance: {:?} {:?}",
        f.peak_m,
        f.period_m
    );
    // The bars draw it: a taller grey part over a short bar of the period.
    let s = screen(&a, 120, 40);
    assert!(s.contains("peak so far"), "{s}");
}

#[test]
fn the_response_chart_and_table_read_the_largest_blade() {
    let mut a = ring_eo();
    // The cursor at the curve's peak reads the largest blade amplitude there.
    let (f_pk, a_pk) = a
        .current
        .points
        .iter()
        .map(|p| (p.f_hz, p.amp_m[0]))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    assert!(a.current.points.iter().all(|p| p.amp_m.len() == 1));
    let full = a.full_band();
    a.view.place_cursor(full, f_pk);
    let s = screen(&a, 120, 40);
    let row = s
        .lines()
        .find(|l| l.contains("━━ 3 "))
        .unwrap_or_else(|| panic!("no row for eo = 3:\n{s}"));
    let text = blade_couple::tui::axis::value_text(a_pk * 1e3);
    assert!(row.contains(&text), "{text} not in {row}");
    // `.` from there moves the cursor, and `a` shows the largest contact displacement.
    a.handle_key(&KeyEvent::new(KeyCode::Char('.'), KeyModifiers::NONE));
    assert!(a.view.cursor_hz.unwrap() > f_pk);
    a.handle_key(&KeyEvent::new(KeyCode::Char('a'), KeyModifiers::NONE));
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("arel_max [mm] vs f") || s.contains("arel_max [µm] vs f"),
        "{s}"
    );
}

/// Harmonic balance does not solve rings yet: the status says so. When it does, its points
/// (every body's amplitude, blades first) are drawn as the max-blade steady curve.
#[test]
fn the_steady_curve_is_drawn_when_points_come_and_a_note_otherwise() {
    let mut a = ring_eo();
    if a.current.steady.is_empty() {
        let note = a
            .steady_note
            .clone()
            .expect("a note when HB refuses the ring");
        assert!(note.contains("steady (HB)"), "{note}");
    }
    // Steady points as harmonic balance would give them: 24 blades, then larger entries
    // (an element ring's elements) that the max-blade curve must leave out.
    let blades = 24;
    a.current.steady = (0..60)
        .map(|k| {
            let f = 112.0 + 0.05 * k as f64;
            let a_m = 4e-3 / (1.0 + (f - 113.0).powi(2) * 20.0);
            let mut amp_m: Vec<f64> = (0..blades).map(|j| a_m * (1.0 - 0.01 * j as f64)).collect();
            amp_m.extend([1.0; 24]);
            let point = PeriodPoint {
                f_hz: f,
                t_s: 0.0,
                amp_m,
                arel_m: vec![1e-5; 24],
                phase_deg: vec![0.0; 48],
                contacts: Vec::new(),
            };
            SteadyPoint {
                point: summary(&point, blades),
                stable: Some(k < 40),
                bifurcation: None,
            }
        })
        .collect();
    a.current.steady_finished = true;
    a.steady_note = None;
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("grey: steady (HB)") && s.contains("red: unstable"),
        "{s}"
    );
    let row = s
        .lines()
        .find(|l| l.contains("steady (HB)") && !l.contains("grey:"))
        .unwrap_or_default();
    assert!(
        row.contains("4.00 113.0"),
        "the HB peak is the blades' 4 mm: {row}\n{s}"
    );
}

#[test]
fn a_live_wheel_draws_its_unstable_stretches() {
    // Falling friction (atan, rise −1 s/m) makes the 8-blade wheel's travelling wave unstable on
    // its resonance's flanks; judged per wave number as the curve grows, the wheel view draws
    // those stretches and names them, with no "without stability" note.
    let mut a = app(
        "ring-eo",
        &[
            ("blades", "8"),
            ("eo", "3"),
            ("law", "atan"),
            ("vr", "0.05"),
            ("rise", "-1"),
            ("f_start", "111"),
            ("f_end", "118"),
        ],
    );
    SyncDriver::new().run_for(&mut a, 4.0);
    assert!(a.current.steady_finished, "the steady curve is done");
    let unstable = a.current.steady.iter().filter(|p| p.stable == Some(false));
    assert!(unstable.count() >= 5);
    assert!(a.current.steady.iter().all(|p| p.stable.is_some()));
    let s = screen(&a, 120, 40);
    assert!(s.contains("red: unstable"), "{s}");
    assert!(!s.contains("without stability"), "{s}");
}

/// A ring preset's sweep (2 rad/s²) passes its resonance far faster than the lightly damped
/// wheel builds up: past the steady curve's peak, the chart's key says that the sweep lags it,
/// beside the two peaks the table shows (issue 23: 3.97 mm swept against 10.1 mm steady).
#[test]
fn a_ring_sweep_past_its_steady_peak_says_it_lags() {
    let mut a = app("ring-eo", &[]);
    let mut d = SyncDriver::new();
    d.run_for(&mut a, MEMBER_S + 1.0);
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("steady (HB)") && !s.contains("lags"),
        "not yet past the peak:\n{s}"
    );
    d.run_for(&mut a, 7.0);
    assert_eq!(a.params.eo, 3);
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("grey: steady (HB) · the sweep at 2 rad/s² lags the steady state"),
        "{s}"
    );
    let s = screen(&a, 80, 24);
    assert!(s.contains("grey: HB · sweep lags"), "{s}");
}

/// Without colour or UTF-8 the wheel stays readable: the envelope has its own marker, the
/// peak so far its own glyph, and nothing outside ASCII is left.
#[test]
fn the_wheel_in_ascii_without_colour() {
    let mut a = app("ring-eo", &[]);
    SyncDriver::new().run_for(&mut a, MEMBER_S - 1.0);
    a.display.unicode = false;
    a.display.color = false;
    let s = screen(&a, 100, 30);
    assert!(s.is_ascii(), "{s}");
    for k in [
        "+-a",
        "sigma 0 deg",
        "0 ND standing",
        "## this period :: peak so far",
    ] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    let wheel: String = s.lines().skip(2).take(12).collect();
    assert!(wheel.contains('~') && wheel.contains('*'), "{s}");
    // Past the resonance every bar's peak stands above its period.
    assert!(wheel.contains("::"), "{s}");
}

/// The status names the nodal diameter the engine order excites, folded into 0 … N/2, and σ.
#[test]
fn the_status_folds_the_engine_order() {
    for (eo, text) in [
        ("3", "eo 3: 3 ND forward │ σ 45° Δt"),
        ("21", "eo 21: 3 ND backward │ σ 315° Δt"),
        ("12", "eo 12: 12 ND standing (anti-phase) │ σ 180° Δt"),
        ("24", "eo 24: 0 ND standing (in phase) │ σ 360° = 0° Δt"),
        ("27", "eo 27: 3 ND forward │ σ 405° = 45° Δt"),
    ] {
        let a = app("ring-eo", &[("eo", eo)]);
        let s = screen(&a, 120, 40);
        assert!(s.contains(text), "{text} missing:\n{s}");
    }
    let a = app("ring-eo", &[("blades", "7"), ("eo", "1")]);
    let s = screen(&a, 120, 40);
    assert!(s.contains("eo 1: 1 ND forward │ σ 51.4° Δt"), "{s}");
}

#[test]
fn a_chain_shows_its_blades_in_the_wheel_view() {
    // The chain preset's second member (eo = 2) 8 s in; a chain member lasts as a ring's.
    let mut a = app("chain", &[]);
    SyncDriver::new().run_for(&mut a, MEMBER_S + 8.0);
    assert_eq!(a.params.eo, 2);
    let s = screen(&a, 120, 40);
    for k in [
        "chain N 8 shroud",
        "wheel: y now",
        "bars a [",
        "amax [mm] vs f [Hz]",
    ] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    // Its Jenkins shrouds' exact monodromy judges the steady curve.
    assert!(!s.contains("without stability"), "{s}");
    assert!(!s.contains("y1 y2"), "{s}");
    // Nodal diameters are a wheel's, not an open chain's.
    assert!(s.contains("eo 2 │") && !s.contains(" ND "), "{s}");
    insta::assert_snapshot!(s);
}

/// The bars' scale label stays inside the wheel's panel: a wave drawn to ±2 mm leaves two
/// columns left of the axis, and a 2.3 mm peak so far would be labelled "2.5", one column too
/// many (it overwrote the panel's border); the scale goes to 3 mm instead.
#[test]
fn the_bars_scale_keeps_off_the_panel_border() {
    use blade_couple::tui::protocol::{Report, RingFrame, Tagged};
    let mut a = app("ring-mistuned", &[("blades", "8"), ("mistuning", "0.02")]);
    let run_id = a.run_id;
    let blades = 8;
    let frame = RingFrame {
        t_s: 1.0,
        period_f_hz: 113.0,
        period_m: vec![1.6e-3; blades],
        peak_m: (0..blades)
            .map(|j| if j == 4 { 2.3e-3 } else { 1.7e-3 })
            .collect(),
        y_m: (0..blades).map(|j| 1.5e-3 * (j as f64).cos()).collect(),
        open: Vec::new(),
    };
    a.apply_report(Tagged {
        run_id,
        report: Report::Ring(frame),
    });
    for (w, h) in [(80, 24), (120, 40)] {
        let s = screen(&a, w, h);
        let rows: Vec<&str> = s.lines().collect();
        let top = rows
            .iter()
            .position(|r| r.contains("┌ parameters"))
            .unwrap();
        let bottom = rows.iter().position(|r| r.contains("└ bars a [")).unwrap();
        // Every row of the wheel's panel keeps its left border right after the parameters'.
        for r in &rows[top + 1..bottom] {
            assert!(
                r.contains("││"),
                "the border is overwritten at {w}x{h}:\n{s}"
            );
        }
        assert!(!s.contains("2.5 │"), "{s}");
    }
}

/// Every steady curve on the chart has its read-out row, or goes: after ring-eo's eo = 0
/// member (its steady peak 14.1 mm) and a switch to 8 blades, the kept curves' steady curves
/// are drawn only with an "HB" row each (120x40), and where the table has no room for them
/// they go, and the amplitude axis no longer reaches 14 mm (80x24).
#[test]
fn every_steady_curve_drawn_has_its_row() {
    use blade_couple::tui::app::InputMode;
    use blade_couple::tui::keys::Action;
    let mut a = ring_eo();
    a.selected = a.visible().iter().position(|s| s.key == "blades").unwrap();
    a.update(Action::StartInput);
    assert!(matches!(a.mode, InputMode::Input { .. }));
    for _ in 0..4 {
        a.update(Action::InputBackspace);
    }
    a.update(Action::InputChar('8'));
    a.update(Action::Accept);
    assert_eq!(a.params.blades, 8);
    SyncDriver::new().run_for(&mut a, 4.0);
    let wide = screen(&a, 120, 40);
    assert!(wide.contains("━━ HB blades = 24, eo = 0 "), "{wide}");
    assert!(wide.contains("14.1 112.54"), "{wide}");
    let small = screen(&a, 80, 24);
    if !small.contains("━━ HB ") {
        for tick in ["││15 │", "││20 │"] {
            assert!(
                !small.contains(tick),
                "a 14 mm steady curve without its row:\n{small}"
            );
        }
    }
}

/// Types `value` into the parameter `key`.
fn set_by_typing(a: &mut App, key: &str, value: &str) {
    use blade_couple::tui::keys::Action;
    a.selected = a.visible().iter().position(|s| s.key == key).unwrap();
    a.update(Action::StartInput);
    for _ in 0..12 {
        a.update(Action::InputBackspace);
    }
    for c in value.chars() {
        a.update(Action::InputChar(c));
    }
    a.update(Action::Accept);
}

/// A preset's members never vanish: editing eo and then accel while ring-eo's last member
/// (eo = 12) plays makes that member's curve the "before" one, which the second change keeps
/// beside the other three members (it used to drop it), and says the family stopped.
#[test]
fn a_family_stopped_by_edits_keeps_every_member() {
    let mut a = app("ring-eo", &[]);
    let mut d = SyncDriver::new();
    d.run_for(&mut a, 3.0 * MEMBER_S + 5.0);
    assert_eq!(a.params.eo, 12);
    set_by_typing(&mut a, "eo", "6");
    assert!(
        a.message
            .as_deref()
            .is_some_and(|m| m.contains("ring-eo stopped"))
    );
    assert!(a.ghost.as_ref().is_some_and(|g| g.params.eo == 12));
    d.run_for(&mut a, 2.0);
    set_by_typing(&mut a, "accel", "4");
    d.run_for(&mut a, 2.0);
    let eos: Vec<u64> = a.kept.iter().map(|c| c.params.eo).collect();
    assert_eq!(eos, [0, 3, 6, 12], "the members kept");
    // The ghost is now the user's eo = 6 curve at the first accel.
    assert!(
        a.ghost
            .as_ref()
            .is_some_and(|g| g.params.eo == 6 && g.params.accel_rad_s2 == 2.0)
    );
    let s = screen(&a, 120, 40);
    for label in ["eo = 12", "eo = 0", "before"] {
        assert!(s.contains(label), "{label} missing:\n{s}");
    }
}

#[test]
fn the_zzenf_panel_names_the_engine_order_s_modes_in_the_band() {
    // ring-damper (24 blades, eo 6, Jenkins shrouds kt = 2000 N/m, no disk spring): `i` puts
    // the interference diagram in the wheel panel's place. Engine order 6 excites ND 6; its
    // free mode is the bare blade's √(k/m)/2π = 112.54 Hz, its stuck one
    // √((k + 4kt·sin²(π·6/24))/m)/2π = 114.77 Hz, both in the band 111.5 … 116 Hz.
    let mut a = app("ring-damper", &[]);
    SyncDriver::new().run_for(&mut a, 2.0);
    let (m, k, kt) = (0.2_f64, 1e5_f64, 2000.0_f64);
    let free = (k / m).sqrt() / std::f64::consts::TAU;
    let s6 = (std::f64::consts::PI * 6.0 / 24.0).sin().powi(2);
    let stuck = ((k + 4.0 * kt * s6) / m).sqrt() / std::f64::consts::TAU;
    assert_eq!((a.params.mass_kg[0], a.params.stiffness_n_m[0]), (m, k));
    a.handle_key(&KeyEvent::new(KeyCode::Char('i'), KeyModifiers::NONE));
    let s = screen(&a, 120, 40);
    for k in [
        "ZZENF: natural frequency per nodal diameter, EO 6".to_string(),
        "EO 6 -> ND 6".to_string(),
        format!("in the band: free {free:.2} Hz, stuck {stuck:.2} Hz"),
        "ND".to_string(),
    ] {
        assert!(s.contains(&k), "{k} missing:\n{s}");
    }
    assert!(!s.contains("wheel: y now"), "{s}");
    // At 80×24 the key is shortened to fit the border.
    let s = screen(&a, 80, 24);
    let short = format!("EO 6 -> ND 6 | band: {free:.2}, {stuck:.2} Hz");
    assert!(s.contains(&short), "{short} missing:\n{s}");
    // A model change keeps the diagram, for the new wheel: eo 5 excites ND 5.
    set_by_typing(&mut a, "eo", "5");
    let s = screen(&a, 120, 40);
    assert!(s.contains("EO 5 -> ND 5"), "{s}");
    // `i` again: the wheel.
    a.handle_key(&KeyEvent::new(KeyCode::Char('i'), KeyModifiers::NONE));
    let s = screen(&a, 120, 40);
    assert!(!s.contains("ZZENF: natural frequency per"), "{s}");
    assert!(s.contains("wheel panel shown"), "{s}");
}

#[test]
fn the_damper_view_draws_the_engine_s_damper_curve_as_it_grows() {
    // ring-damper: `D` holds the sweep and continues the peak over Ft = 0 … 4 N (41 values);
    // after three values the curve has three, after all the lowest is the engine's damper
    // curve's lowest grid value over the same axis (`damper --vary ft=0:4:0.1`).
    use blade_couple::report::damper::DamperSpec;
    use blade_couple::report::map::parse_axis;
    let mut a = app("ring-damper", &[]);
    let mut d = SyncDriver::new();
    d.run_for(&mut a, 1.0);
    a.handle_key(&KeyEvent::new(KeyCode::Char('D'), KeyModifiers::NONE));
    assert_eq!(d.run_damper(&mut a, 3), 3);
    let s = screen(&a, 120, 40);
    assert!(s.contains("3/41 values"), "{s}");
    assert!(s.contains("lowest so far"), "{s}");
    d.run_damper(&mut a, 100);
    let s = screen(&a, 120, 40);
    assert!(s.contains("41/41 values"), "{s}");
    assert!(s.contains("damper curve 41/41 │ curve done"), "{s}");
    assert!(s.contains("sweep waits (D)"), "{s}");
    // The footer names the view's own keys, not the response chart's.
    assert!(s.contains("read a value") && !s.contains("z zoom"), "{s}");
    let mut base = a.params.clone();
    base.mistuning = 0.0;
    let curve = DamperSpec {
        base,
        axis: parse_axis("--vary", "ft=0:4:0.1").unwrap(),
        samples: 0,
    }
    .run(&|| {})
    .unwrap();
    let low = curve
        .points
        .iter()
        .min_by(|x, y| x.peak.peak_m.total_cmp(&y.peak.peak_m))
        .unwrap();
    let want = format!(
        "lowest Ft {} N: {:.4} mm, {:.3} Hz",
        blade_couple::preset::trim_num(low.value),
        low.peak.peak_m * 1e3,
        low.peak.f_hz
    );
    assert!(s.contains(&want), "{want} missing:\n{s}");
    assert!(!s.contains("so far"), "{s}");
    // The cursor reads each value: three to the right is Ft = 0.3 N.
    for _ in 0..3 {
        a.handle_key(&KeyEvent::new(KeyCode::Char('.'), KeyModifiers::NONE));
    }
    let p3 = &curve.points[3].peak;
    let read = format!(
        "cursor Ft 0.3 N: {:.4} mm, {:.3} Hz",
        p3.peak_m * 1e3,
        p3.f_hz
    );
    assert!(screen(&a, 120, 40).contains(&read), "{read}");
    // `D` again: the wheel view and its sweep.
    a.handle_key(&KeyEvent::new(KeyCode::Char('D'), KeyModifiers::NONE));
    assert!(!a.screen.is_damper());
    let s = screen(&a, 80, 24);
    assert!(s.contains("damper view closed"), "{s}");
}
