//! Property tests of everything that reads user input: `--set` pairs, preset TOML, map axes,
//! shards and shard CSVs. Whatever is thrown at them, they answer `Ok` or an error with a
//! message — never a panic — and from the command line that is exit code 0 or 2 with one
//! `error: …` line.

use std::process::Command;

use proptest::prelude::*;

use blade_couple::model::params::SPECS;
use blade_couple::preset::Preset;
use blade_couple::report::map;

/// A key: mostly real ones, sometimes near misses or garbage.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::sample::select(SPECS.iter().map(|s| s.key).collect::<Vec<_>>())
            .prop_map(str::to_string),
        1 => "[a-z_0-9]{0,8}",
        1 => any::<String>(),
    ]
}

/// A value as text: numbers of every kind, words, and garbage.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| x.to_string()),
        (-3.0..200.0f64).prop_map(|x| format!("{x:.3}")),
        any::<i64>().prop_map(|x| x.to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-0".to_string()),
        Just("1e400".to_string()),
        proptest::sample::select(vec![
            "direct", "element", "coulomb", "sign", "modified", "atan", "tanh", "up", "down",
        ])
        .prop_map(str::to_string),
        "[ -~]{0,12}",
        any::<String>(),
    ]
}

/// A TOML value as it would be written in a preset.
fn toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        value().prop_map(|v| format!("{v:?}")),
        value(),
        (-1.0..200.0f64).prop_map(|x| x.to_string()),
        any::<i32>().prop_map(|x| x.to_string()),
        Just("true".to_string()),
        proptest::collection::vec((-1.0..2.0f64).prop_map(|x| x.to_string()), 0..4)
            .prop_map(|v| format!("[{}]", v.join(", "))),
        (key(), value()).prop_map(|(k, v)| format!("{{ {k:?} = {v:?} }}")),
    ]
}

/// Preset text: lines of headers, key = value pairs and garbage, in any order.
fn preset_text() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        3 => (key(), toml_value()).prop_map(|(k, v)| format!("{k} = {v}")),
        1 => proptest::sample::select(vec![
            "[base]", "[vary]", "title = \"t\"", "description = \"d\"", "note = \"n\"",
            "key = \"ratio\"", "key = \"ft\"", "key = \"direction\"", "values = []",
            "values = [0.5, 1.0]", "values = [{ direction = \"down\", f_start = 113, f_end = 112 }]",
            "[[base]]", "[vary.values]", "",
        ])
        .prop_map(str::to_string),
        1 => "[ -~]{0,20}",
    ];
    proptest::collection::vec(line, 0..10).prop_map(|l| l.join("\n"))
}

fn has_message(e: &impl std::fmt::Display) -> bool {
    !e.to_string().trim().is_empty()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn set_values_are_accepted_or_refused_with_a_message(
        pairs in proptest::collection::vec((key(), value()), 0..6)
    ) {
        match Preset::from_sets(&pairs) {
            Ok(p) => prop_assert_eq!(p.members.len(), 1),
            Err(e) => {
                prop_assert!(has_message(&e));
                prop_assert!(!e.to_string().contains("preset `"), "{}", e);
            }
        }
    }

    #[test]
    fn preset_text_parses_or_is_refused_with_a_message(
        text in preset_text(),
        pairs in proptest::collection::vec((key(), value()), 0..3),
    ) {
        match Preset::parse("prop", &text, &pairs) {
            Ok(p) => prop_assert!(!p.members.is_empty()),
            Err(e) => {
                prop_assert!(has_message(&e));
                prop_assert!(!e.to_string().contains('\n'), "one line: {}", e);
            }
        }
    }

    #[test]
    fn any_text_as_a_preset_is_refused_or_parsed(text in any::<String>()) {
        if let Err(e) = Preset::parse("prop", &text, &[]) {
            prop_assert!(has_message(&e));
        }
    }

    #[test]
    fn map_axes_and_shards_parse_or_are_refused(
        k in key(), a in value(), b in value(), s in value(), shard in "[ -~]{0,8}",
        big in any::<f64>(),
    ) {
        for text in [
            format!("{k}={a}:{b}:{s}"),
            format!("{k}={a}:{b}"),
            format!("{k}={big}:{}:{s}", -big),
            format!("{k}=-{big}:{big}:{a}"),
        ] {
            match map::parse_axis("--x", &text) {
                Ok(axis) => prop_assert!(!axis.values.is_empty() && axis.values.len() <= 100_000),
                Err(e) => prop_assert!(has_message(&e)),
            }
        }
        if let Err(e) = map::parse_shard(&shard) {
            prop_assert!(has_message(&e));
        }
    }

    #[test]
    fn shard_csvs_merge_or_are_refused(
        files in proptest::collection::vec(shard_file(), 1..4)
    ) {
        let files: Vec<(String, Vec<u8>)> = files
            .into_iter()
            .enumerate()
            .map(|(i, t)| (format!("s{i}.csv"), t.into_bytes()))
            .collect();
        match map::merge(&files) {
            Ok(csv) => {
                // What merge accepts, the heat map reads.
                match map::heatmap_from_csv(&csv, "t", "s") {
                    Ok(hm) => {
                        blade_couple::figure::heatmap::render(&hm, blade_couple::figure::Format::Svg)
                            .unwrap();
                    }
                    Err(e) => prop_assert!(has_message(&e)),
                }
            }
            Err(e) => prop_assert!(has_message(&e)),
        }
    }

    #[test]
    fn any_csv_as_a_map_is_read_or_refused(text in map_csv()) {
        match map::heatmap_from_csv(text.as_bytes(), "t", "s") {
            Ok(hm) => {
                blade_couple::figure::heatmap::render(&hm, blade_couple::figure::Format::Svg)
                    .unwrap();
            }
            Err(e) => prop_assert!(has_message(&e)),
        }
    }
}

/// A CSV field: small and large indices, numbers, empty, garbage.
fn field() -> impl Strategy<Value = String> {
    prop_oneof![
        (0usize..4).prop_map(|i| i.to_string()),
        any::<u64>().prop_map(|i| i.to_string()),
        any::<f64>().prop_map(|x| x.to_string()),
        Just(String::new()),
        Just("-1".to_string()),
        "[ -~]{0,6}",
    ]
}

/// A map CSV: the real header (or not) and rows of fields.
fn map_csv() -> impl Strategy<Value = String> {
    let header = prop_oneof![
        Just(
            "ix,iy,ratio,ft,a1_peak_m,a1_f_hz,a2_peak_m,a2_f_hz,arel_peak_m,arel_f_hz".to_string()
        ),
        Just("ix,iy,x,y,a_peak_m,a_f_hz".to_string()),
        proptest::collection::vec(field(), 0..8).prop_map(|f| f.join(",")),
    ];
    let row = proptest::collection::vec(field(), 0..11).prop_map(|f| f.join(","));
    (header, proptest::collection::vec(row, 0..6))
        .prop_map(|(h, rows)| format!("{h}\n{}", rows.join("\n")))
}

/// A shard file: a shard line (well-formed or not) and a map CSV.
fn shard_file() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        (0usize..3, 1usize..3, 0usize..6).prop_map(|(i, n, c)| format!(
            "# blade-couple map shard {i}/{n} x=ratio=0:1:1 y=ft=0:1:1 cells={c} set="
        )),
        "# blade-couple map shard [ -~]{0,12}",
        "[ -~]{0,20}",
    ];
    (line, map_csv()).prop_map(|(l, csv)| format!("{l}\n{csv}"))
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

proptest! {
    // Each case starts the binary: fewer cases.
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// From the command line: bad input is exit 2 with one `error:` line. The output goes to a
    /// directory that does not exist, so that input good enough to run stops there, exit 2 too,
    /// before any work.
    #[test]
    fn the_command_line_answers_bad_input_with_exit_2(
        pairs in proptest::collection::vec((key(), value()), 0..4),
        text in proptest::option::of(preset_text()),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let mut cmd = bin();
        cmd.arg("run");
        if let Some(text) = &text {
            let path = dir.path().join("p.toml");
            std::fs::write(&path, text).unwrap();
            cmd.arg("--preset").arg(&path);
        }
        for (k, v) in &pairs {
            if k.contains('\0') || v.contains('\0') {
                continue;
            }
            cmd.arg("--set").arg(format!("{k}={v}"));
        }
        cmd.arg("--out").arg(dir.path().join("missing/out.csv"));
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        prop_assert_eq!(o.status.code(), Some(2), "{}", err);
        prop_assert!(err.starts_with("error: "), "{}", err);
        prop_assert_eq!(err.trim_end().lines().count(), 1, "{}", err);
    }
}
