//! Scenario files name their numbers as models do (issue 27, item 1): a
//! `parameters: { … }` block, any number of the scenario (speed, start,
//! duration, step, every track element's fields) written as a name, and
//! unknown or unused names located as in models.

use railmodal_model::{Model, Problem, Scenario};

fn model() -> Model {
    let text = "Model(name: \"plate\", bodies: [Body(name: \"p\", dofs: [Bounce], mass: 20.0, \
                centre_of_mass: (0.0, 0.0, 0.0))], links: [\
                Link(name: \"l\", at: (0.3, 0.0), upper: \"p\", lower: Rail(Left), stiffness: 2000.0), \
                Link(name: \"r\", at: (-0.3, 0.0), upper: \"p\", lower: Rail(Right), stiffness: 2000.0)])";
    Model::from_ron("plate.ron", text).expect("a valid model").0
}

const NAMED: &str = r#"Scenario(
    name: "named",
    parameters: { "v": 1.5, "x0": -0.5, "T": 2.0, "dt": 0.01, "h_w": 0.03, "s_w": 0.4 },
    speed: "v",
    start: "x0",
    duration: "T",
    step: "dt",
    track: (
        left: [Wedge(start: "s_w", length: 0.2, height: "h_w"), Step(at: 1.0, height: "h_w")],
        right: [Ramp(start: "s_w", length: "s_w", height: 0.01), Profile([(0.0, 0.0), ("s_w", "h_w")])],
    ),
)"#;

const WRITTEN: &str = r#"Scenario(
    name: "named",
    speed: 1.5,
    start: -0.5,
    duration: 2.0,
    step: 0.01,
    track: (
        left: [Wedge(start: 0.4, length: 0.2, height: 0.03), Step(at: 1.0, height: 0.03)],
        right: [Ramp(start: 0.4, length: 0.4, height: 0.01), Profile([(0.0, 0.0), (0.4, 0.03)])],
    ),
)"#;

#[test]
fn a_scenario_with_named_numbers_is_the_scenario_written_with_their_values() {
    let model = model();
    let (named, warnings) = Scenario::from_ron("named.ron", NAMED, &model).expect("valid");
    assert!(warnings.is_empty(), "{warnings:?}");
    let (written, _) = Scenario::from_ron("written.ron", WRITTEN, &model).expect("valid");
    let names: Vec<(&str, f64)> = named.parameters.iter().map(|p| (p.name.as_str(), p.value)).collect();
    assert_eq!(names, [("v", 1.5), ("x0", -0.5), ("T", 2.0), ("dt", 0.01), ("h_w", 0.03), ("s_w", 0.4)]);
    assert!(written.parameters.is_empty());
    assert_eq!(Scenario { parameters: Vec::new(), ..named.clone() }, written);
    assert_eq!(named.signals(&model), written.signals(&model));
}

/// Where `needle` starts in `text`: (1-based line, 1-based column).
fn position(text: &str, needle: &str) -> (usize, usize) {
    let offset = text.find(needle).unwrap_or_else(|| panic!("`{needle}` in the text"));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |tail| tail.chars().count()) + 1;
    (line, column)
}

#[test]
fn an_unknown_name_is_located_at_it_with_the_closest_parameter() {
    let text = NAMED
        .replace("height: \"h_w\"), Step", "height: \"h_ww\"), Step")
        .replace("step: \"dt\"", "step: \"ddt\"");
    let errors = Scenario::from_ron("named.ron", &text, &model()).expect_err("unknown names").0;
    assert_eq!(errors.len(), 2, "{errors:?}");
    let step = &errors[0];
    assert_eq!((step.location.line, step.location.column), position(&text, "\"ddt\""));
    assert!(matches!(&step.problem, Problem::UnknownParameter { name, .. } if name == "ddt"));
    assert_eq!(step.problem.help().as_deref(), Some("did you mean `dt`?"));
    let height = &errors[1];
    assert_eq!((height.location.line, height.location.column), position(&text, "\"h_ww\""));
    assert_eq!(height.problem.help().as_deref(), Some("did you mean `h_w`?"));
}

#[test]
fn an_unknown_name_in_a_profile_point_is_located_and_the_point_is_not_judged_again() {
    let text = NAMED.replace("(\"s_w\", \"h_w\")", "(\"s_w\", \"hw\")");
    let errors = Scenario::from_ron("named.ron", &text, &model()).expect_err("an unknown name").0;
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].location.line, errors[0].location.column), position(&text, "\"hw\""));
}

#[test]
fn an_unused_parameter_is_a_warning_at_its_name() {
    let text = NAMED.replace("\"dt\": 0.01", "\"dt\": 0.01, \"spare\": 7.0");
    let (_, warnings) = Scenario::from_ron("named.ron", &text, &model()).expect("valid");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0].message, "parameter `spare` is defined but never used");
    assert_eq!((warnings[0].location.line, warnings[0].location.column), position(&text, "\"spare\""));
}

#[test]
fn a_named_value_is_judged_as_the_field_judges_it_at_the_field() {
    // A negative speed and a negative wedge length, each through a name.
    let text = NAMED.replace("\"v\": 1.5", "\"v\": -1.5").replace("length: 0.2", "length: \"x0\"");
    let errors = Scenario::from_ron("named.ron", &text, &model()).expect_err("invalid values").0;
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(matches!(errors[0].problem, Problem::NotPositive { value, .. } if value == -1.5), "{errors:?}");
    assert_eq!((errors[0].location.line, errors[0].location.column), position(&text, "\"v\","));
    assert!(matches!(errors[1].problem, Problem::Negative { value, .. } if value == -0.5), "{errors:?}");
    assert_eq!((errors[1].location.line, errors[1].location.column), position(&text, "\"x0\", height"));
}
