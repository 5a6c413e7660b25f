//! The link format: round trips of any state, and every truncation and single-character change
//! refused with an error (never a panic, never another state).

use super::*;
use proptest::prelude::*;

/// The base64url alphabet, the characters a link's data is made of.
const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// A state like the page's: every field set, a real script.
fn sample() -> LinkState {
    let mut cells = BTreeMap::new();
    cells.insert("wn-1".to_string(), 8.5);
    cells.insert("setpoint-x".to_string(), 0.45);
    cells.insert("control-period".to_string(), 20.0);
    let mut switches = BTreeMap::new();
    switches.insert("vertical".to_string(), true);
    switches.insert("friction".to_string(), false);
    LinkState {
        rot_up_deg: 90.0,
        cells,
        switches,
        id: IdState {
            on: true,
            wn: Some([5.0, 6.0, 7.0]),
            setpoint: Some([0.6, 0.4, 0.0]),
        },
        script: ScriptState {
            text: Some(crate::script::examples::starting_point().to_string()),
            applied: Some("fn control(s) { s.phi }\n".to_string()),
        },
        camera: Some(CameraState {
            yaw_rad: -0.35,
            pitch_rad: 0.75,
            distance_m: 2.6,
            target: [0.0, 0.0, -0.1],
        }),
        page: PageState {
            speed: 2.0,
            running: false,
            dh_frames: true,
            pen_color: Some("#ff8800".to_string()),
        },
        guide_step: Some(3),
        compare_with: Some(crate::link::codec::CompareState {
            controller: "file".to_string(),
            name: Some("mine.rhai".to_string()),
            text: Some("fn control(s) { s.phi }\n".to_string()),
        }),
    }
}

fn value(link: &str) -> &str {
    link.strip_prefix(KEY).unwrap()
}

#[test]
fn a_state_round_trips_and_its_link_is_short() {
    let state = sample();
    let link = encode(&state).unwrap();
    assert!(link.starts_with("lab=v1."), "{link}");
    let back = decode(value(&link)).unwrap();
    assert_eq!(back.state, state);
    assert!(back.ignored.is_empty());
    // The starting script dominates; zlib shrinks it well below its text.
    let json = serde_json::to_string(&state).unwrap();
    assert!(link.len() < json.len(), "{} >= {}", link.len(), json.len());
    assert_eq!(find(&format!("#{link}")), Some(value(&link)));
    assert_eq!(find(&format!("#x=1&{link}")), Some(value(&link)));
    assert_eq!(find("#lib=v1.abc"), None);
    assert_eq!(find(""), None);
}

#[test]
fn the_default_state_has_exactly_the_known_fields() {
    let v = serde_json::to_value(LinkState::default()).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let mut known = FIELDS.to_vec();
    known.sort_unstable();
    assert_eq!(keys, known, "FIELDS lists every top-level field");
}

/// A version-1 link written by hand: zlib of `json`.
fn link_of_json(json: &str) -> String {
    let mut packed = miniz_oxide::deflate::compress_to_vec_zlib(json.as_bytes(), 6);
    let sum = adler2::adler32_slice(&packed);
    packed.extend_from_slice(&sum.to_be_bytes());
    format!("v1.{}", URL_SAFE_NO_PAD.encode(packed))
}

#[test]
fn missing_fields_take_their_defaults_and_unknown_ones_are_named() {
    // An older link (only the cells) and a newer one (a field this version does not know).
    let back = decode(&link_of_json(r#"{"cells":{"wn-2":9}}"#)).unwrap();
    assert_eq!(back.state.cells.get("wn-2"), Some(&9.0));
    assert_eq!(back.state.page, PageState::default());
    assert_eq!(back.state.id, IdState::default());
    let newer = r#"{"lesson_plan":3,"annotations":"pen","id":{"on":true,"later":1}}"#;
    let back = decode(&link_of_json(newer)).unwrap();
    assert!(back.state.id.on);
    assert_eq!(back.ignored, vec!["annotations", "lesson_plan"]);
    assert_eq!(
        decode(&link_of_json("{}")).unwrap().state,
        LinkState::default()
    );
}

#[test]
fn newer_versions_say_so_and_other_texts_are_not_links() {
    let e = decode("v2.anything").unwrap_err();
    assert_eq!(e, LinkError::Newer { version: 2 });
    assert_eq!(
        e.to_string(),
        "this link was made by a newer idlab (format v2); this page reads v1"
    );
    for bad in [
        "", "1.abc", "vx.abc", "v+1.abc", "v0.abc", "v1abc", "version",
    ] {
        assert!(
            matches!(
                decode(bad),
                Err(LinkError::Malformed(_) | LinkError::Truncated)
            ),
            "{bad:?}: {:?}",
            decode(bad)
        );
    }
    assert_eq!(decode("v1").unwrap_err(), LinkError::Truncated);
    assert_eq!(decode("v1.").unwrap_err(), LinkError::Truncated);
    let not_state = decode(&link_of_json(r#"{"rot_up_deg":"ninety"}"#)).unwrap_err();
    assert!(
        matches!(not_state, LinkError::NotAState(_)),
        "{not_state:?}"
    );
    assert!(matches!(
        decode(&link_of_json("[1, 2]")),
        Err(LinkError::NotAState(_))
    ));
    assert!(matches!(
        decode(&link_of_json("not json")),
        Err(LinkError::NotAState(_))
    ));
}

#[test]
fn a_link_that_unpacks_too_far_is_refused() {
    let big = format!(
        r#"{{"script":{{"text":"{}"}}}}"#,
        "a".repeat(MAX_JSON_BYTES)
    );
    assert_eq!(
        decode(&link_of_json(&big)).unwrap_err(),
        LinkError::TooLarge
    );
}

#[test]
fn every_truncation_is_refused() {
    let link = encode(&sample()).unwrap();
    let full = value(&link);
    for n in 0..full.len() {
        let cut = &full[..n];
        let e = decode(cut).expect_err("a cut link is refused");
        // Past the version, the message says it may be cut short, whatever the cut hits.
        if n > 3 {
            assert!(
                e.to_string().contains("cut short"),
                "cut to {n} of {}: {e}",
                full.len()
            );
        }
    }
    // The whole fragment cut anywhere: no link at all, or an error.
    let fragment = format!("#{link}");
    for n in 0..fragment.len() {
        if let Some(v) = find(&fragment[..n]) {
            assert!(decode(v).is_err(), "fragment cut to {n} was accepted");
        }
    }
}

#[test]
fn every_single_character_change_is_refused() {
    let link = encode(&sample()).unwrap();
    let full = value(&link).as_bytes().to_vec();
    let data_start = "v1.".len();
    let mut tried = 0;
    for at in data_start..full.len() {
        for &c in ALPHABET.iter().chain(b"=.%+/ ") {
            if c == full[at] {
                continue;
            }
            let mut changed = full.clone();
            changed[at] = c;
            let text = String::from_utf8(changed).unwrap();
            let e = decode(&text);
            assert!(e.is_err(), "{} at {at} was accepted", c as char);
            tried += 1;
        }
    }
    assert!(tried > 60 * (full.len() - data_start), "{tried}");
    // And characters added at the end.
    for c in ALPHABET {
        let longer = format!("{}{}", value(&link), *c as char);
        assert!(
            decode(&longer).is_err(),
            "{} appended was accepted",
            *c as char
        );
    }
}

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3f64..1e3,
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
    ]
}

fn state_strategy() -> impl Strategy<Value = LinkState> {
    let cells = prop::collection::btree_map("[a-z0-9-]{1,14}", finite(), 0..24);
    let switches = prop::collection::btree_map("[a-z-]{1,22}", any::<bool>(), 0..5);
    let triple = || prop::option::of([finite(), finite(), finite()]);
    let id = (any::<bool>(), triple(), triple()).prop_map(|(on, wn, setpoint)| IdState {
        on,
        wn,
        setpoint,
    });
    let script = (
        prop::option::of(any::<String>()),
        prop::option::of("[ -~\n]{0,200}"),
    )
        .prop_map(|(text, applied)| ScriptState { text, applied });
    let camera = prop::option::of((finite(), finite(), finite(), [finite(), finite(), finite()]))
        .prop_map(|c| {
            c.map(|(yaw_rad, pitch_rad, distance_m, target)| CameraState {
                yaw_rad,
                pitch_rad,
                distance_m,
                target,
            })
        });
    let page = (
        finite(),
        any::<bool>(),
        any::<bool>(),
        prop::option::of("#[0-9a-f]{6}"),
    )
        .prop_map(|(speed, running, dh_frames, pen_color)| PageState {
            speed,
            running,
            dh_frames,
            pen_color,
        });
    let compare = prop::option::of((
        "[a-z:-]{0,20}",
        prop::option::of("[ -~]{0,20}"),
        prop::option::of(any::<String>()),
    ))
    .prop_map(|c| {
        c.map(
            |(controller, name, text)| crate::link::codec::CompareState {
                controller,
                name,
                text,
            },
        )
    });
    let extra = (prop::option::of(0usize..10), compare);
    (finite(), cells, switches, id, script, camera, page, extra).prop_map(
        |(rot_up_deg, cells, switches, id, script, camera, page, (guide_step, compare_with))| {
            LinkState {
                rot_up_deg,
                cells,
                switches,
                id,
                script,
                camera,
                page,
                guide_step,
                compare_with,
            }
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn any_state_round_trips_exactly(state in state_strategy()) {
        let link = encode(&state).unwrap();
        let back = decode(value(&link)).unwrap();
        prop_assert_eq!(back.state, state);
        prop_assert!(back.ignored.is_empty());
    }

    #[test]
    fn any_text_is_refused_or_read_without_a_panic(text in "[ -~]{0,80}") {
        // Anything at all: an error or a state, never a panic.
        let _ = decode(&text);
        let _ = decode(&format!("v1.{text}"));
    }

    #[test]
    fn a_truncated_or_changed_random_state_is_refused(
        state in state_strategy(),
        cut in 0.0f64..1.0,
        at in 0.0f64..1.0,
        c in 0usize..64,
    ) {
        let link = encode(&state).unwrap();
        let full = value(&link);
        let n = ((full.len() as f64) * cut) as usize;
        prop_assert!(decode(&full[..n]).is_err());
        let data = "v1.".len();
        let k = data + (((full.len() - data) as f64) * at) as usize;
        let k = k.min(full.len() - 1);
        let mut changed = full.as_bytes().to_vec();
        if changed[k] != ALPHABET[c] {
            changed[k] = ALPHABET[c];
            let changed = String::from_utf8(changed).unwrap();
            prop_assert!(decode(&changed).is_err(), "{} at {}", ALPHABET[c] as char, k);
        }
    }
}
