//! The parse and validate API on the catalogue's fixtures: every fixture
//! reads, validates, writes back and reads again to the same thing, and the
//! validated form keeps what the file says.

use railmodal_catalogue as catalogue;
use railmodal_model::{DofKind, LinkEnd, Model, ModelFile, Num, Scenario, ScenarioFile, locate_body, to_ron};

fn load(stem: &str) -> (String, ModelFile, Model) {
    let text = catalogue::model_text(stem);
    let file = ModelFile::from_ron(stem, &text).unwrap_or_else(|errors| panic!("{stem}:\n{errors}"));
    let (model, warnings) = Model::from_ron(stem, &text).unwrap_or_else(|errors| panic!("{stem}:\n{errors}"));
    assert!(warnings.is_empty(), "{stem}: {warnings:?}");
    (text, file, model)
}

#[test]
fn every_model_fixture_validates_and_keeps_what_the_file_says() {
    for &stem in catalogue::MODELS {
        let (_, file, model) = load(stem);
        assert_eq!(model.name, file.name, "{stem}");
        assert_eq!(model.bodies.len(), file.bodies.len(), "{stem}");
        assert_eq!(model.links.len(), file.links.len(), "{stem}");
        assert_eq!(model.sensors.len(), file.sensors.len(), "{stem}");
        // The DOFs: by body in file order, then bounce, roll, pitch.
        let expected: Vec<String> = file
            .bodies
            .iter()
            .flat_map(|body| {
                DofKind::ALL
                    .into_iter()
                    .filter(|kind| body.dofs.contains(kind))
                    .map(move |kind| format!("{}.{kind}", body.name))
            })
            .collect();
        assert_eq!(model.dof_names(), expected, "{stem}");
        // Names resolve to the bodies the file names.
        for (link, raw) in model.links.iter().zip(&file.links) {
            assert_eq!(model.bodies[link.upper].name, raw.upper, "{stem}: {}", raw.name);
            match (link.lower, &raw.lower) {
                (LinkEnd::Body(lower), railmodal_model::LowerFile::Body(name)) => {
                    assert_eq!(&model.bodies[lower].name, name, "{stem}: {}", raw.name)
                }
                (LinkEnd::Rail(rail), railmodal_model::LowerFile::Rail(written)) => {
                    assert_eq!(rail, *written, "{stem}: {}", raw.name)
                }
                (lower, written) => panic!("{stem}: {}: {lower:?} from {written:?}", raw.name),
            }
        }
        // A parameter's value reaches every number written as its name.
        for (body, raw) in model.bodies.iter().zip(&file.bodies) {
            let value = match &raw.mass {
                Num::Value(value) => *value,
                Num::Parameter(name) => model.parameter(name).expect("a known parameter"),
            };
            assert_eq!(body.base.mass.value, value, "{stem}: {}", body.name);
            let loads: f64 = body.loads.iter().map(|load| load.mass.value).sum();
            assert!(
                (body.mass_properties.mass - value - loads).abs() <= 1e-12 * body.mass_properties.mass,
                "{stem}: {}",
                body.name
            );
        }
        assert!(model.rail_links().iter().all(|&index| model.links[index].rail().is_some()), "{stem}");
    }
}

#[test]
fn every_model_fixture_reads_back_what_it_writes() {
    for &stem in catalogue::MODELS {
        let (_, file, model) = load(stem);
        let written = to_ron(&file);
        let again = ModelFile::from_ron(stem, &written).unwrap_or_else(|errors| panic!("{stem}:\n{errors}"));
        assert_eq!(again, file, "{stem}");
        let (model_again, _) =
            Model::from_ron(stem, &written).unwrap_or_else(|errors| panic!("{stem}:\n{errors}"));
        assert_eq!(model_again, model, "{stem}");
    }
}

#[test]
fn every_scenario_fixture_validates_for_its_models_and_reads_back_what_it_writes() {
    for &(stem, models) in catalogue::SCENARIOS {
        let path = catalogue::scenario_path(stem);
        let text = std::fs::read_to_string(&path).expect("scenario fixture");
        let file = ScenarioFile::from_ron(stem, &text).unwrap_or_else(|errors| panic!("{stem}:\n{errors}"));
        let written = to_ron(&file);
        assert_eq!(ScenarioFile::from_ron(stem, &written).expect("written scenario"), file, "{stem}");
        for &model_stem in models {
            let model = catalogue::model(model_stem);
            let (scenario, warnings) = Scenario::from_ron(stem, &text, &model)
                .unwrap_or_else(|errors| panic!("{stem} for {model_stem}:\n{errors}"));
            assert!(warnings.is_empty(), "{stem} for {model_stem}: {warnings:?}");
            // The fixtures write their numbers out.
            let value = |num: &Num| match num {
                Num::Value(value) => *value,
                Num::Parameter(name) => panic!("{stem}: a parameter `{name}`"),
            };
            assert_eq!((scenario.speed, scenario.start), (value(&file.speed), value(&file.start)), "{stem}");
            assert_eq!(
                (scenario.duration, scenario.step),
                (value(&file.duration), value(&file.step)),
                "{stem}"
            );
            // One signal per rail link, each starting from a level rail.
            let signals = scenario.signals(&model);
            assert_eq!(signals.len(), model.rail_links().len(), "{stem} for {model_stem}");
            assert_eq!(
                scenario.sample_count(),
                (value(&file.duration) / value(&file.step)).round() as usize + 1,
                "{stem}"
            );
        }
    }
}

#[test]
fn a_body_is_located_at_its_name() {
    let (text, file, _) = load("wagon-A");
    for (index, body) in file.bodies.iter().enumerate() {
        let location = locate_body(&text, index);
        assert_eq!(&text[location.span.clone()], format!("\"{}\"", body.name));
        let line = text.lines().nth(location.line - 1).expect("the line");
        assert!(line.contains(&format!("name: \"{}\"", body.name)), "{line}");
    }
}

#[test]
fn every_problem_of_a_fixture_is_reported_at_once_each_at_its_value() {
    // Two independent mistakes in one fixture: both reported, in file order.
    let text = catalogue::model_text("wagon-A")
        .replacen("mass: 4000.0, position: (2.6", "mass: -4000.0, position: (2.6", 1)
        .replacen(r#"at: (0.0, -1.2)"#, r#"at: (0.0, inf)"#, 1);
    let errors = Model::from_ron("wagon-A", &text).expect_err("two problems");
    let messages: Vec<String> = errors.0.iter().map(|error| error.problem.to_string()).collect();
    assert_eq!(
        messages,
        [
            "mass of load `unit-1` on body `body` must be positive, found -4000 kg",
            "position y of sensor `3R` is inf, not a finite number",
        ]
    );
    assert_eq!(&text[errors.0[0].location.span.clone()], "-4000.0");
    assert_eq!(&text[errors.0[1].location.span.clone()], "inf");
    assert!(errors.0[0].location.line < errors.0[1].location.line);
}
