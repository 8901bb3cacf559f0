//! Unit tests of the parameter table: defaults, round trips and refusals.
use super::*;

#[test]
fn specs_follow_the_table() {
    assert_eq!(SPECS.len(), PARAMS.len());
    for (s, p) in SPECS.iter().zip(PARAMS) {
        assert_eq!(*s, p.spec());
        assert_eq!(spec(p.key), Some(s));
    }
    for (i, s) in SPECS.iter().enumerate() {
        assert!(
            !SPECS[..i].iter().any(|t| t.key == s.key),
            "`{}` twice",
            s.key
        );
    }
}

#[test]
fn default_is_what_get_reports() {
    let d = Params::default();
    for p in PARAMS {
        assert_eq!(d.get(p.key).as_deref(), p.default, "default of `{}`", p.key);
    }
}

#[test]
fn every_field_has_a_default() {
    let text = format!("{:?}", Params::default());
    assert!(!text.contains("NaN"), "a real left blank: {text}");
    assert!(
        !text.contains(&u64::MAX.to_string()),
        "a count left blank: {text}"
    );
}

#[test]
fn set_of_get_round_trips_on_the_default() {
    let d = Params::default();
    for p in PARAMS {
        let Some(text) = d.get(p.key) else {
            assert_eq!(p.default, None, "`{}` unset but has a default", p.key);
            continue;
        };
        let mut q = d.clone();
        q.set(p.key, &text).unwrap();
        assert_eq!(q, d, "`{}` = `{text}`", p.key);
    }
}

#[test]
fn options_round_trip_once_set() {
    for (key, value) in [
        ("ls", "7"),
        ("lr", "10"),
        ("rpm", "958.5"),
        ("deltas", "0.01,-0.02"),
    ] {
        let mut q = Params::default();
        q.set(key, value).unwrap();
        assert_eq!(q.get(key).as_deref(), Some(value));
        let before = q.clone();
        q.set(key, &before.get(key).unwrap()).unwrap();
        assert_eq!(q, before, "`{key}`");
    }
}

#[test]
fn every_choice_word_sets_and_reads_back() {
    for p in PARAMS {
        if let Kind::Choice(words) = p.spec().kind {
            for w in words {
                let mut q = Params::default();
                q.set(p.key, w).unwrap();
                assert_eq!(q.get(p.key).as_deref(), Some(*w), "`{}`", p.key);
            }
        }
    }
}

/// Asserts `key = value` is rejected, names the key and leaves the set alone.
fn rejected(key: &str, value: &str) {
    let d = Params::default();
    let mut q = d.clone();
    let err = q.set(key, value).unwrap_err();
    match &err {
        ParamError::BadValue {
            key: k, value: v, ..
        } => {
            assert_eq!((k.as_str(), v.as_str()), (key, value));
        }
        other => panic!("`{key}` = `{value}`: {other:?}"),
    }
    assert!(
        err.to_string().contains(&format!("parameter `{key}`")),
        "{err}"
    );
    assert_eq!(q, d, "`{key}` = `{value}` changed the set");
}

#[test]
fn out_of_range_values_are_rejected_naming_the_key() {
    for p in PARAMS {
        match p.spec().kind {
            Kind::Real { min, max, min_open } => {
                rejected(p.key, &format!("{}", max * 2.0));
                let below = if min_open { min } else { min - 1.0 };
                rejected(p.key, &format!("{below}"));
                rejected(p.key, "inf");
                rejected(p.key, "NaN");
                rejected(p.key, "abc");
            }
            Kind::Int { min, max } => {
                rejected(p.key, &(max + 1).to_string());
                if min > 0 {
                    rejected(p.key, &(min - 1).to_string());
                } else {
                    rejected(p.key, "-1");
                }
                rejected(p.key, "1.5");
            }
            Kind::Choice(_) => rejected(p.key, "nonsense"),
            Kind::List { min, max } => {
                rejected(p.key, &format!("0,{}", max * 2.0));
                rejected(p.key, &format!("{},0", min - 1.0 - min.abs()));
                rejected(p.key, "0,abc");
            }
            Kind::File => {
                rejected(p.key, "/no/such/file.mtx");
                rejected(p.key, "");
            }
        }
    }
}

#[test]
fn unknown_keys_are_named_with_the_known_ones() {
    let mut d = Params::default();
    let err = d.set("nope", "1").unwrap_err();
    assert_eq!(
        err,
        ParamError::UnknownKey {
            key: "nope".into(),
            known: known_keys(),
        }
    );
    assert!(known_keys().starts_with("model, law, blade, m1, m2,"));
    assert_eq!(d.get("nope"), None);
}

#[test]
fn ratio_drops_the_blade_counts_and_ft_writes_both_contacts() {
    let mut p = Params::default();
    p.set("ls", "7").unwrap();
    p.set("lr", "10").unwrap();
    assert_eq!(p.get("ratio").as_deref(), Some("0.7"));
    p.set("ratio", "0.5").unwrap();
    assert_eq!((p.ls, p.lr, p.ratio), (None, None, 0.5));
    p.set("ft", "0.4").unwrap();
    assert_eq!(p.ft_n, [0.4, 0.4]);
    p.set("ft2", "0.1").unwrap();
    assert_eq!(p.get("ft").as_deref(), Some("0.4"));
    assert_eq!(p.ft_n, [0.4, 0.1]);
}
