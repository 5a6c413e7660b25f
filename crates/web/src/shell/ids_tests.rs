//! The page's ids: each parses back, none is used twice, unknown ones are refused.

use super::*;
use std::collections::BTreeSet;

#[test]
fn every_id_parses_back_and_no_id_is_used_twice() {
    fn round_trip<T: PageId + FromStr + PartialEq>(all: &[T]) {
        for &v in all {
            assert!(v.id().parse::<T>().ok() == Some(v), "{v:?}");
        }
    }
    round_trip(&Control::ALL);
    round_trip(&Output::ALL);
    round_trip(&Region::ALL);
    round_trip(&Chart::ALL);
    let mut seen = BTreeSet::new();
    for id in all_ids() {
        assert!(
            seen.insert(id),
            "{id} is used twice (the core's and the page's ids must differ)"
        );
    }
}

#[test]
fn every_parametrised_output_is_in_all() {
    for j in JOINTS {
        for o in [
            Output::Q(j),
            Output::Error(j),
            Output::R(j),
            Output::Aq(j),
            Output::U(j),
            Output::IkQ(j),
        ] {
            assert!(Output::ALL.contains(&o), "{o:?}");
        }
    }
    for a in AXES {
        assert!(Output::ALL.contains(&Output::Pen(a)));
        assert!(Output::ALL.contains(&Output::DkPen(a)));
    }
}

#[test]
fn unknown_ids_are_refused_with_their_kind() {
    let e = "chart-x".parse::<Chart>().unwrap_err();
    assert_eq!((e.kind, e.id.as_str()), ("chart", "chart-x"));
    assert!(
        "wn-1".parse::<Control>().is_err(),
        "a cell is no page control"
    );
    assert!(e.to_string().contains("chart-x"));
}

#[test]
fn message_ids_follow_the_control() {
    assert_eq!(message_id(Cell::Wn(J2)), "wn-2-msg");
    assert_eq!(message_id(Switch::Vertical), "vertical-msg");
}
