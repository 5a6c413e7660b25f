//! The guide shots' reading of the page's state and of screenshots ([`super::read`]), with
//! made-up states and PNGs, and the shipped guide file itself.

use super::read::*;
use super::{shot_path, GRAVITY, GUIDE, SOLUTION};

const STATE: &str = r#"[
    {"title": "1. Analyse", "current": false, "checks": []},
    {"title": "3. Vertical", "current": true, "checks": [
        {"id": "3c-set-point", "name": "n", "passed": true, "value": 0.002,
         "threshold": 0.1, "comparison": "<", "unit": "deg", "note": ""},
        {"id": "3e-beats-pid", "name": "n", "passed": false, "value": null,
         "threshold": null, "comparison": "<", "unit": "deg", "note": "no PID run yet"}
    ]}
]"#;

fn check(passed: bool, value: Option<f64>, comparison: &str) -> Check {
    Check {
        id: String::from("4-vertical-gives-way"),
        passed,
        value,
        threshold: Some(2.0),
        comparison: comparison.to_string(),
        unit: String::from("deg"),
        note: String::new(),
    }
}

#[test]
fn the_state_reads_as_steps_and_checks_with_nulls_kept() {
    let s = steps(STATE).expect("steps");
    assert_eq!(s.len(), 2);
    assert!(s[0].checks.is_empty() && !s[0].current && s[1].current);
    assert_eq!(s[1].checks[0].value, Some(0.002));
    assert_eq!(s[1].checks[1].value, None);
    assert_eq!(s[1].checks[1].threshold, None);
    assert_eq!(s[1].checks[1].note, "no PID run yet");
    assert_eq!(
        line(&s[1].checks[0]),
        "3c-set-point passed: 0.0020 deg < 0.1000 deg"
    );
    assert_eq!(
        line(&s[1].checks[1]),
        "3e-beats-pid NOT passed: - < - (no PID run yet)"
    );
}

#[test]
fn a_bad_state_is_named_by_its_path() {
    let bad = STATE.replace("\"passed\": false", "\"passed\": \"no\"");
    let e = steps(&bad).expect_err("refused");
    assert!(e.starts_with("guide[1].checks[1].passed"), "{e}");
    let bad = STATE.replace("0.002", "\"small\"");
    let e = steps(&bad).expect_err("refused");
    assert!(e.starts_with("guide[1].checks[0].value"), "{e}");
    assert!(steps("{}")
        .expect_err("not an array")
        .starts_with("guide is"));
    assert!(steps("[1,").is_err());
}

#[test]
fn the_shipped_guide_has_thirteen_checks_over_four_steps() {
    let ids = guide_checks(GUIDE).expect("the shipped guide");
    let counts: Vec<usize> = ids.iter().map(Vec::len).collect();
    assert_eq!(counts, [0, 3, 4, 6]);
    assert_eq!(ids[1][0], "2c-set-point");
    assert_eq!(ids[3][5], "4-vertical-stays");
    assert!(
        guide_checks(r#"{"steps": [{"checks": [{"threshold": 1}]}]}"#)
            .expect_err("no id")
            .starts_with("steps[0].checks[0].check")
    );
}

#[test]
fn a_verdict_is_read_again_from_its_numbers() {
    assert_eq!(holds(&check(true, Some(2.5), ">=")), Some(true));
    assert_eq!(holds(&check(true, Some(1.5), ">=")), Some(false));
    assert_eq!(holds(&check(true, Some(2.0), "<")), Some(false));
    assert_eq!(holds(&check(true, Some(2.0), "<=")), Some(true));
    assert_eq!(holds(&check(true, Some(f64::NAN), "<=")), Some(false));
    assert_eq!(holds(&check(true, Some(1.0), "~")), None);
    assert_eq!(holds(&check(true, None, "<")), None);
    let step = |c: Check| Step {
        title: String::new(),
        current: true,
        checks: vec![c],
    };
    assert!(problems(&step(check(true, Some(2.5), ">="))).is_empty());
    for (c, says) in [
        (check(false, Some(2.5), ">="), "NOT passed"),
        (check(true, Some(1.0), ">="), "against its numbers"),
        (check(true, None, ">="), "no verdict"),
    ] {
        let p = problems(&step(c));
        assert!(p.len() == 1 && p[0].contains(says), "{p:?}");
    }
}

#[test]
fn the_drag_is_measured_on_the_revolute_joints_only() {
    let moved = revolute_change_deg("[67.5,-89.9,0.04]", "[48.2,-73.0,0.5]").expect("q");
    assert!((moved - 19.3).abs() < 1e-9, "{moved}");
    assert_eq!(revolute_change_deg("[1,2,3]", "[1,2,9]"), Ok(0.0));
    assert!(revolute_change_deg("[1]", "[1]").is_err());
    assert!(revolute_change_deg("null", "[1,2]").is_err());
}

/// A `w` x `h` RGB PNG whose pixel (x, y) is `color(x, y)`.
fn png_of(w: u32, h: u32, color: impl Fn(u32, u32) -> [u8; 3]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, w, h);
    e.set_color(png::ColorType::Rgb);
    let mut writer = e.write_header().expect("header");
    let data: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| color(x, y))
        .collect();
    writer.write_image_data(&data).expect("data");
    writer.finish().expect("finish");
    out
}

const GREY: [u8; 3] = [200, 200, 200];
/// Link 2's colour, lit at 80 %.
const BLUE: [u8; 3] = [31, 92, 184];
const ORANGE: [u8; 3] = [242, 140, 26];

#[test]
fn a_blank_screenshot_is_told_from_one_with_a_picture() {
    let grey = decode(&png_of(40, 30, |_, _| GREY)).expect("a PNG");
    assert_eq!((grey.width, grey.height, grey.rgba.len()), (40, 30, 4800));
    assert!(blank(&grey));
    let dot = decode(&png_of(
        40,
        30,
        |x, y| if (x, y) == (7, 9) { BLUE } else { GREY },
    ))
    .expect("a PNG");
    assert!(!blank(&dot));
    assert_eq!(&dot.rgba[4 * (9 * 40 + 7)..][..4], &[31, 92, 184, 255]);
    assert!(decode(b"\x89PNG not really").is_err());
}

#[test]
fn link_2_is_found_on_its_blue_inside_the_canvas_only() {
    // An L of blue (its centroid off the L), an orange bar, blue outside the rect.
    let pic = decode(&png_of(100, 60, |x, y| {
        let l = (10..40).contains(&x) && (10..14).contains(&y)
            || (10..14).contains(&x) && (10..40).contains(&y);
        if l || x >= 90 {
            BLUE
        } else if (50..80).contains(&x) && (30..34).contains(&y) {
            ORANGE
        } else {
            GREY
        }
    }))
    .expect("a PNG");
    let (x, y) = link2_pixel(&pic, [0, 0, 85, 60], 10).expect("found");
    let on_l = (10..40).contains(&x) && (10..14).contains(&y)
        || (10..14).contains(&x) && (10..40).contains(&y);
    assert!(on_l, "({x}, {y})");
    assert_eq!(
        link2_pixel(&pic, [45, 0, 40, 60], 1),
        None,
        "orange is not link 2"
    );
    assert_eq!(link2_pixel(&pic, [0, 0, 85, 60], 10_000), None, "too few");
}

#[test]
fn the_shots_go_to_artifacts_by_step() {
    let p = shot_path(3);
    assert!(p.ends_with("artifacts/guide-step-3.png"), "{}", p.display());
    assert!(SOLUTION.1.contains("fn control") && GRAVITY.1.contains("fn control"));
}
