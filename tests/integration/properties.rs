//! Property tests of the model crate across its parts: mass properties,
//! track signals against the profiles they come from, and the reader on
//! mangled files (located errors, or a model that keeps every invariant,
//! the same model where only layout changed).

use proptest::prelude::*;
use railmodal_catalogue::{self as catalogue, random};
use railmodal_model::{
    Dof, LARGEST_MAGNITUDE, LinkEnd, Location, MAX_SAMPLES, MassProperties, Model, ModelErrors, NameKind,
    Quantity, RailProfile, SMALLEST_MAGNITUDE, Scenario,
};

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
    fn mangled_model_files_give_located_errors_or_a_sound_model(
        stem in proptest::sample::select(catalogue::MODELS),
        edits in edits(),
    ) {
        let original = catalogue::model_text(stem);
        let text = mangle(original.clone().into_bytes(), edits);
        // A panic fails the test; so does any of the checks below.
        let result = Model::from_ron(stem, &text);
        if meaning_unchanged(&original, &text) {
            // Only layout and comments changed: the same model, the same
            // warnings.
            let expected = Model::from_ron(stem, &original).expect("the fixture is valid");
            prop_assert_eq!(result.as_ref().ok(), Some(&expected), "{}", text);
        }
        match result {
            Ok((model, _)) => {
                if let Err(broken) = model_is_sound(&model) {
                    prop_assert!(false, "accepted a model that breaks the invariants: {}\n{}", broken, text);
                }
            }
            Err(errors) => {
                if let Err(wrong) = errors_are_located(stem, &text, &errors) {
                    prop_assert!(false, "{}\n{}", wrong, text);
                }
            }
        }
    }

    #[test]
    fn mangled_scenario_files_give_located_errors_or_a_sound_scenario(
        stem in proptest::sample::select(catalogue::SCENARIOS.iter().map(|(stem, _)| *stem).collect::<Vec<_>>()),
        edits in edits(),
    ) {
        let model = catalogue::model("wagon");
        let original = String::from_utf8(std::fs::read(catalogue::scenario_path(stem)).expect("read")).expect("UTF-8");
        let text = mangle(original.clone().into_bytes(), edits);
        let result = Scenario::from_ron(stem, &text, &model);
        if meaning_unchanged(&original, &text) {
            let expected = Scenario::from_ron(stem, &original, &model).expect("the fixture is valid");
            prop_assert_eq!(result.as_ref().ok(), Some(&expected), "{}", text);
        }
        match result {
            Ok((scenario, _)) => {
                if let Err(broken) = scenario_is_sound(&scenario, &model) {
                    prop_assert!(false, "accepted a scenario that breaks the invariants: {}\n{}", broken, text);
                }
            }
            Err(errors) => {
                if let Err(wrong) = errors_are_located(stem, &text, &errors) {
                    prop_assert!(false, "{}\n{}", wrong, text);
                }
            }
        }
    }
}

/// The text as the RON reader sees it, for comparing meanings: comments
/// and the whitespace between tokens removed, strings kept exactly. `None`
/// where the text holds a block comment, whose nesting this does not
/// follow (such texts are then never judged "unchanged").
fn meaning(text: &str) -> Option<String> {
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                out.push(c);
                while let Some(inner) = chars.next() {
                    out.push(inner);
                    match inner {
                        '\\' => out.extend(chars.next()),
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '/' if chars.peek() == Some(&'/') => {
                for skipped in chars.by_ref() {
                    if skipped == '\n' {
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => return None,
            ' ' | '\t' | '\n' | '\r' => {}
            other => out.push(other),
        }
    }
    Some(out)
}

/// Whether the mangled text differs from the original only in layout and
/// comments.
fn meaning_unchanged(original: &str, mangled: &str) -> bool {
    meaning(original).is_some_and(|a| meaning(mangled).is_some_and(|b| a == b))
}

/// Every problem is reported in the file given, at a span inside the text
/// (on character boundaries) whose line and column are those of its start,
/// with a message and, where there is one, a help that say something.
fn errors_are_located(file: &str, text: &str, errors: &ModelErrors) -> Result<(), String> {
    if errors.0.is_empty() {
        return Err("an error without problems".to_owned());
    }
    for error in &errors.0 {
        let Location { line, column, span } = &error.location;
        let message = error.problem.to_string();
        let describe = || format!("`{message}` at {line}:{column} ({span:?}, text of {} bytes)", text.len());
        if error.file != file {
            return Err(format!("{}: reported in `{}`", describe(), error.file));
        }
        if span.start > span.end || span.end > text.len() {
            return Err(format!("{}: the span is not inside the text", describe()));
        }
        if !text.is_char_boundary(span.start) || !text.is_char_boundary(span.end) {
            return Err(format!("{}: the span splits a character", describe()));
        }
        if Location::from_span(text, span.clone()) != error.location {
            return Err(format!("{}: the line and column are not those of the span", describe()));
        }
        if message.trim().is_empty() {
            return Err(format!("{}: no message", describe()));
        }
        if error.problem.help().is_some_and(|help| help.trim().is_empty()) {
            return Err(format!("{}: an empty help", describe()));
        }
    }
    Ok(())
}

/// The architecture's promise for a validated model: every number finite
/// and of a magnitude railmodal computes with, every parameter reference
/// resolved to its value, masses and needed inertias positive, stiffness
/// and damping non-negative, every name valid and unique, every index in
/// range, the DOFs those of the bodies.
fn model_is_sound(model: &Model) -> Result<(), String> {
    let number = |value: f64| {
        value.is_finite() && (value == 0.0 || (SMALLEST_MAGNITUDE..=LARGEST_MAGNITUDE).contains(&value.abs()))
    };
    let quantity = |what: &str, q: &Quantity| -> Result<(), String> {
        if !number(q.value) {
            return Err(format!("{what} is {}", q.value));
        }
        if let Some(name) = &q.parameter {
            match model.parameters.iter().find(|p| &p.name == name) {
                Some(p) if p.value == q.value => {}
                _ => return Err(format!("{what} names parameter `{name}` but holds {}", q.value)),
            }
        }
        Ok(())
    };
    let names = |kind: NameKind, names: Vec<&str>| -> Result<(), String> {
        let mut seen = std::collections::HashSet::new();
        for name in names {
            if let Some(reason) = kind.invalid_reason(name) {
                return Err(format!("{kind} name `{name}` {reason}"));
            }
            if !seen.insert(name) {
                return Err(format!("duplicate {kind} name `{name}`"));
            }
        }
        Ok(())
    };
    if !(model.gravity.is_finite() && model.gravity >= 0.0) {
        return Err(format!("gravity {}", model.gravity));
    }
    names(NameKind::Parameter, model.parameters.iter().map(|p| p.name.as_str()).collect())?;
    if let Some(p) = model.parameters.iter().find(|p| !number(p.value)) {
        return Err(format!("parameter `{}` is {}", p.name, p.value));
    }
    names(NameKind::Body, model.bodies.iter().map(|b| b.name.as_str()).collect())?;
    names(NameKind::Link, model.links.iter().map(|l| l.name.as_str()).collect())?;
    names(NameKind::Sensor, model.sensors.iter().map(|s| s.name.as_str()).collect())?;
    let n = model.bodies.len();
    for body in &model.bodies {
        let base = &body.base;
        for (what, q) in [("mass", &base.mass), ("jx", &base.jx), ("jy", &base.jy), ("dxy", &base.dxy)]
            .into_iter()
            .chain(base.centre_of_mass.iter().map(|q| ("centre", q)))
        {
            quantity(&format!("{what} of `{}`", body.name), q)?;
        }
        names(NameKind::Load, body.loads.iter().map(|l| l.name.as_str()).collect())?;
        for load in &body.loads {
            for q in std::iter::once(&load.mass).chain(&load.position).chain(&load.size) {
                quantity(&format!("load `{}` of `{}`", load.name, body.name), q)?;
            }
            if load.mass.value <= 0.0 || load.size.iter().any(|q| q.value < 0.0) {
                return Err(format!("load `{}` of `{}`: mass or size", load.name, body.name));
            }
        }
        let p = &body.mass_properties;
        let finite = [p.mass, p.jx, p.jy, p.dxy].into_iter().chain(p.centre_of_mass).all(f64::is_finite);
        let inertia_ok = (!body.dofs.roll || p.jx > 0.0)
            && (!body.dofs.pitch || p.jy > 0.0)
            && (!(body.dofs.roll && body.dofs.pitch) || p.jx * p.jy > p.dxy * p.dxy);
        if !(finite
            && base.mass.value > 0.0
            && p.mass > 0.0
            && base.jx.value >= 0.0
            && base.jy.value >= 0.0
            && inertia_ok)
        {
            return Err(format!("body `{}`: {:?}", body.name, p));
        }
    }
    for link in &model.links {
        for q in link.at.iter().chain([&link.stiffness, &link.damping]) {
            quantity(&format!("link `{}`", link.name), q)?;
        }
        let lower_ok = match link.lower {
            LinkEnd::Body(lower) => lower < n,
            LinkEnd::Rail(_) => true,
        };
        if link.upper >= n || !lower_ok || link.stiffness.value < 0.0 || link.damping.value < 0.0 {
            return Err(format!("link `{}`: {:?}", link.name, link));
        }
    }
    for sensor in &model.sensors {
        for q in &sensor.at {
            quantity(&format!("sensor `{}`", sensor.name), q)?;
        }
        if sensor.body >= n {
            return Err(format!("sensor `{}` on body {}", sensor.name, sensor.body));
        }
    }
    let expected: Vec<Dof> = model
        .bodies
        .iter()
        .enumerate()
        .flat_map(|(body, b)| b.dofs.kinds().map(move |kind| Dof { body, kind }))
        .collect();
    if model.dofs != expected {
        return Err(format!("DOFs {:?}, bodies give {:?}", model.dofs, expected));
    }
    Ok(())
}

/// A validated scenario: a positive, finite speed, duration and step within
/// the sample limit, a finite start, profiles of finite heights, and a
/// signal per rail link whose knots are in time order.
fn scenario_is_sound(scenario: &Scenario, model: &Model) -> Result<(), String> {
    let positive = |value: f64| value.is_finite() && value > 0.0;
    if !(positive(scenario.speed) && positive(scenario.duration) && positive(scenario.step)) {
        return Err(format!(
            "speed {}, duration {}, step {}",
            scenario.speed, scenario.duration, scenario.step
        ));
    }
    if !scenario.start.is_finite() || scenario.sample_count() as u64 > MAX_SAMPLES {
        return Err(format!("start {}, {} samples", scenario.start, scenario.sample_count()));
    }
    for profile in [&scenario.left, &scenario.right] {
        for at in profile.breakpoints() {
            let heights = [profile.height(at), profile.height_before(at), profile.slope(at)];
            if !at.is_finite() || !heights.iter().all(|h| h.is_finite()) {
                return Err(format!("profile at {at}: {heights:?}"));
            }
        }
    }
    for signal in scenario.signals(model) {
        if !signal.knots().windows(2).all(|pair| pair[0].at < pair[1].at) {
            return Err(format!("knots out of order: {:?}", signal.knots()));
        }
    }
    Ok(())
}

/// The judge of "unchanged" follows RON: strings keep their spaces and
/// their `//`, comments end at the line's end, and everything else counts.
#[test]
fn only_layout_and_comment_edits_leave_the_meaning_unchanged() {
    let text = "Model(name: \"a b // c\", // note\n  mass: 10.0,\n)\n";
    assert!(meaning_unchanged(text, &text.replacen("  mass", "mass", 1)));
    assert!(meaning_unchanged(text, &text.replacen("// note", "// other", 1)));
    assert!(meaning_unchanged(text, text.trim_end()));
    assert!(!meaning_unchanged(text, &text.replacen("a b", "a  b", 1)), "inside a string");
    assert!(!meaning_unchanged(text, &text.replacen("a b // c", "a b", 1)), "`//` in a string");
    assert!(!meaning_unchanged(text, &text.replacen("note\n", "note ", 1)), "the comment swallows a line");
    assert!(!meaning_unchanged(text, &text.replacen("10.0", "10 0", 1)));
    assert!(
        !meaning_unchanged(text, &text.replacen("// note", "/* note", 1)),
        "block comments are not judged"
    );
}

/// The three outcomes of a mangled file, each met on purpose: a layout edit
/// gives the same model; an edit of a number gives another sound model; a
/// cut gives located errors. (The properties above meet them at random.)
#[test]
fn each_outcome_of_a_mangled_file_is_judged() {
    let original = catalogue::model_text("planar");
    let (expected, _) = Model::from_ron("planar", &original).expect("valid");
    let relaid = original.replace("\n", "\r\n  ").replace(": ", ":\t").replace(",\r\n", " ,\r\n");
    assert!(meaning_unchanged(&original, &relaid));
    assert_eq!(Model::from_ron("planar", &relaid).expect("still valid").0, expected);
    let heavier = original.replacen("1800.0", "1900.0", 1);
    assert!(!meaning_unchanged(&original, &heavier));
    let (model, _) = Model::from_ron("planar", &heavier).expect("still valid");
    assert_ne!(model, expected);
    assert_eq!(model_is_sound(&model), Ok(()));
    let cut = &original[..original.len() / 2];
    let errors = Model::from_ron("planar", cut).expect_err("cut in half");
    assert_eq!(errors_are_located("planar", cut, &errors), Ok(()));
    // The judges can fail: a problem reported at a span beyond the text, a
    // model with a negative stiffness.
    let mut misplaced = errors.clone();
    misplaced.0[0].location.span = cut.len() + 1..cut.len() + 2;
    assert!(errors_are_located("planar", cut, &misplaced).is_err());
    let mut broken = expected.clone();
    broken.links[0].stiffness.value = -1.0;
    assert!(model_is_sound(&broken).is_err());
    broken = expected.clone();
    broken.bodies[0].name = "a.b".to_owned();
    assert!(model_is_sound(&broken).is_err());
}
