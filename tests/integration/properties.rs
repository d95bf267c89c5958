//! Property tests of the model crate across its parts: mass properties,
//! track signals against the profiles they come from, and the reader on
//! mangled files.

use proptest::prelude::*;
use railmodal_catalogue::{self as catalogue, random};
use railmodal_model::{MassProperties, Model, RailProfile, Scenario};

fn config() -> ProptestConfig {
    let mut config = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = 128;
    }
    config
}

fn part() -> impl Strategy<Value = MassProperties> {
    (0.1..100.0f64, [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64], 0.0..10.0f64, 0.0..10.0f64, -1.0..1.0f64)
        .prop_map(|(mass, centre, jx, jy, dxy)| MassProperties { mass, centre_of_mass: centre, jx, jy, dxy })
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

/// One random edit: overwrite a byte, cut the text, delete a byte, or swap
/// two tokens.
type Edit = (prop::sample::Index, prop::sample::Index, u8, u8);

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    proptest::collection::vec(
        (any::<prop::sample::Index>(), any::<prop::sample::Index>(), any::<u8>(), 0..4u8),
        1..4,
    )
}

/// The text after the edits, as the reader would see it.
fn mangle(mut bytes: Vec<u8>, edits: Vec<Edit>) -> String {
    for (index, other, byte, kind) in edits {
        if bytes.is_empty() {
            break;
        }
        let at = index.index(bytes.len());
        match kind {
            0 => bytes[at] = byte,
            1 => bytes.truncate(at),
            2 => {
                bytes.remove(at);
            }
            _ => bytes = swap_tokens(&bytes, at, other.index(bytes.len())),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The text with the tokens (runs of non-space bytes) around `first` and
/// `second` exchanged: `mass: 10.0, jx:` can become `jx: 10.0, mass:`.
fn swap_tokens(bytes: &[u8], first: usize, second: usize) -> Vec<u8> {
    let token = |at: usize| {
        let start = bytes[..at].iter().rposition(|b| b.is_ascii_whitespace()).map_or(0, |p| p + 1);
        let end = bytes[at..].iter().position(|b| b.is_ascii_whitespace()).map_or(bytes.len(), |p| at + p);
        (start, end.max(start))
    };
    let (a, b) = (token(first.min(second)), token(first.max(second)));
    if a.1 > b.0 || a == b {
        return bytes.to_vec();
    }
    [&bytes[..a.0], &bytes[b.0..b.1], &bytes[a.1..b.0], &bytes[a.0..a.1], &bytes[b.1..]].concat()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn combining_mass_properties_is_associative(a in part(), b in part(), c in part()) {
        let all = MassProperties::combine(&[a, b, c]);
        let nested = MassProperties::combine(&[MassProperties::combine(&[a, b]), c]);
        let scale = all.jx.abs() + all.jy.abs() + all.dxy.abs() + 100.0;
        prop_assert!(close(all.mass, nested.mass, all.mass));
        for axis in 0..3 {
            prop_assert!(close(all.centre_of_mass[axis], nested.centre_of_mass[axis], 2.0));
        }
        prop_assert!(close(all.jx, nested.jx, scale));
        prop_assert!(close(all.jy, nested.jy, scale));
        prop_assert!(close(all.dxy, nested.dxy, scale));
    }

    #[test]
    fn the_combined_inertia_is_the_inertia_about_the_combined_centre(a in part(), b in part()) {
        // Jx about the combined centre equals Jx about any point minus
        // m·d², the parallel-axis theorem run backwards.
        let all = MassProperties::combine(&[a, b]);
        let about_origin = |p: &MassProperties| {
            p.jx + p.mass * (p.centre_of_mass[1].powi(2) + p.centre_of_mass[2].powi(2))
        };
        let expected = about_origin(&a) + about_origin(&b)
            - all.mass * (all.centre_of_mass[1].powi(2) + all.centre_of_mass[2].powi(2));
        prop_assert!((all.jx - expected).abs() <= 1e-9 * (about_origin(&a) + about_origin(&b) + 1.0));
    }

    #[test]
    fn a_signal_is_its_profile_seen_from_the_wheel(
        elements in proptest::collection::vec(random::profile_element(), 1..5),
        speed in 0.1..10.0f64,
        start in -3.0..0.0f64,
        x in -6.0..6.0f64,
        times in proptest::collection::vec(-1.0..60.0f64, 20),
    ) {
        let profile = RailProfile::new(elements);
        let signal = profile.signal(speed, start, x);
        let knots = signal.knots();
        prop_assert!(knots.windows(2).all(|pair| pair[0].at < pair[1].at));
        // Heights are at most 5 × 5 cm; the knots' own values are exact
        // evaluations of the profile, so 10⁻¹² m is rounding only.
        let size = 1e-12;
        for &t in &times {
            // Away from knots (a rounding of s could cross one) the signal
            // is the profile at s = start + speed·t + x; the rounding of s
            // itself (a few ε of its terms) moves h by that times the slope.
            let s = start + speed * t + x;
            if profile.breakpoints().iter().all(|b| (b - s).abs() > 1e-9) {
                let slope = profile.slope(s);
                let rounding = 8.0 * f64::EPSILON * (start.abs() + (speed * t).abs() + x.abs()) * slope.abs();
                prop_assert!((signal.value(t) - profile.height(s)).abs() <= size + rounding,
                    "t = {}: {} vs {}", t, signal.value(t), profile.height(s));
                prop_assert_eq!(signal.slope(t), speed * slope);
            }
        }
        for (index, knot) in knots.iter().enumerate() {
            prop_assert_eq!(signal.value(knot.at), knot.after);
            prop_assert_eq!(signal.value_before(knot.at), knot.before);
            // Linear between knots: the next knot's value before is where
            // this knot's segment arrives.
            if let Some(next) = knots.get(index + 1) {
                let arrives = knot.after + knot.slope_after * (next.at - knot.at);
                // The knot times carry a rounding of a few ε of their size each.
                let rounding = 16.0 * f64::EPSILON * knot.slope_after.abs() * (knot.at.abs() + next.at.abs())
                    + 4.0 * f64::EPSILON * (knot.after.abs() + next.before.abs());
                prop_assert!((arrives - next.before).abs() <= size + rounding, "{} vs {}", arrives, next.before);
            } else {
                prop_assert_eq!(knot.slope_after, 0.0);
            }
        }
    }

    #[test]
    fn mangled_model_files_give_errors_not_panics(
        stem in proptest::sample::select(catalogue::MODELS),
        edits in edits(),
    ) {
        let text = mangle(catalogue::model_text(stem).into_bytes(), edits);
        // Ok or located errors; a panic fails the test.
        if let Err(errors) = Model::from_ron(stem, &text) {
            prop_assert!(!errors.0.is_empty());
            for error in &errors.0 {
                prop_assert!(error.location.line >= 1 && error.location.span.end <= text.len());
            }
        }
    }

    #[test]
    fn mangled_scenario_files_give_errors_not_panics(
        stem in proptest::sample::select(catalogue::SCENARIOS.iter().map(|(stem, _)| *stem).collect::<Vec<_>>()),
        edits in edits(),
    ) {
        let model = catalogue::model("wagon");
        let text = mangle(std::fs::read(catalogue::scenario_path(stem)).expect("read"), edits);
        if let Err(errors) = Scenario::from_ron(stem, &text, &model) {
            prop_assert!(!errors.0.is_empty());
            for error in &errors.0 {
                prop_assert!(error.location.line >= 1 && error.location.span.end <= text.len());
            }
        }
    }
}
