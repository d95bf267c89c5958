//! The fixtures themselves: they round-trip through RON, the wagon variants
//! differ from the base wagon only where they say, and the scenarios put the
//! wheels where the fixture README says.

use railmodal_catalogue as catalogue;
use railmodal_model::{BodyFile, LinkFile, Model, ModelFile, Num, Scenario, ScenarioFile, to_ron};

#[test]
fn every_model_fixture_round_trips_through_ron() {
    for &stem in catalogue::MODELS {
        let text = catalogue::model_text(stem);
        let file = ModelFile::from_ron(stem, &text).expect("parses");
        let written = to_ron(&file);
        let again = ModelFile::from_ron(stem, &written).unwrap_or_else(|e| panic!("{stem}: {e}\n{written}"));
        assert_eq!(file, again, "{stem}");
        let (model, _) = Model::from_ron(stem, &text).expect("valid");
        let (model_again, _) = Model::from_ron(stem, &written).expect("valid");
        assert_eq!(model, model_again, "{stem}");
    }
}

#[test]
fn every_scenario_fixture_round_trips_through_ron() {
    let model = catalogue::model("wagon");
    for &(stem, _) in catalogue::SCENARIOS {
        let text = std::fs::read_to_string(catalogue::scenario_path(stem)).expect("read");
        let file = ScenarioFile::from_ron(stem, &text).expect("parses");
        let written = to_ron(&file);
        assert_eq!(ScenarioFile::from_ron(stem, &written).expect("parses"), file, "{stem}");
        let (scenario, _) = Scenario::from_ron(stem, &text, &model).expect("valid");
        let (again, _) = Scenario::from_ron(stem, &written, &model).expect("valid");
        assert_eq!(scenario, again, "{stem}");
    }
}

#[test]
fn every_scenario_is_valid_for_its_models_without_warnings() {
    for &(stem, models) in catalogue::SCENARIOS {
        for &model_stem in models {
            let model = catalogue::model(model_stem);
            let text = std::fs::read_to_string(catalogue::scenario_path(stem)).expect("read");
            let (_, warnings) = Scenario::from_ron(stem, &text, &model).expect("valid");
            assert!(warnings.is_empty(), "{stem} on {model_stem}: {warnings:?}");
        }
    }
}

fn without_loads_and_dampers(mut file: ModelFile) -> ModelFile {
    file.name = String::new();
    file.parameters.0.retain(|(name, _)| !name.starts_with("b_"));
    file.bodies.iter_mut().for_each(|body: &mut BodyFile| body.loads.clear());
    file.links.iter_mut().for_each(|link: &mut LinkFile| link.damping = Num::Value(0.0));
    file
}

#[test]
fn wagon_variants_differ_from_the_base_wagon_only_in_loads_and_dampers() {
    let base = ModelFile::from_ron("wagon", &catalogue::model_text("wagon")).expect("parses");
    for &load in catalogue::WAGON_LOADS {
        for stem in [format!("wagon-{load}"), format!("wagon-{load}-damped")] {
            let variant = ModelFile::from_ron(&stem, &catalogue::model_text(&stem)).expect("parses");
            let loads = &variant.bodies[0].loads;
            assert_eq!(loads.len(), 2, "{stem}");
            assert!(
                loads.iter().all(|l| l.mass == Num::Value(4000.0) && l.position.2 == Num::Value(1.305)),
                "{stem}"
            );
            assert_eq!(without_loads_and_dampers(variant), without_loads_and_dampers(base.clone()), "{stem}");
        }
    }
    let damped = catalogue::model("wagon-D-damped");
    for link in &damped.links {
        let expected = if link.name.starts_with("primary") { 5.0e3 } else { 8.0e3 };
        assert_eq!(link.damping.value, expected, "{}", link.name);
    }
}

#[test]
fn the_wagon_has_the_stated_masses_and_geometry() {
    let model = catalogue::model("wagon");
    // Tare: 9000 kg body + 2 × 2200 kg sprung bogie parts (wheelsets on the rails).
    assert_eq!(model.total_mass(), 13_400.0);
    let x: Vec<f64> = model.rail_links().iter().map(|&i| model.links[i].at[0].value).collect();
    assert_eq!(x, [5.6, 5.6, 3.8, 3.8, -3.8, -3.8, -5.6, -5.6]);
    // Load B: 8000 kg at y = −0.9 on a 9000 kg body at y = 0.
    let b = catalogue::model("wagon-B");
    let centre = b.bodies[0].mass_properties.centre_of_mass;
    assert!((centre[1] - (-0.9 * 8000.0 / 17000.0)).abs() < 1e-12);
    assert!((centre[2] - (9000.0 * 1.0 + 8000.0 * 1.305) / 17000.0).abs() < 1e-12);
}

#[test]
fn the_wedge_scenarios_reach_the_wheels_when_the_readme_says() {
    let model = catalogue::model("wagon");
    let scenario = catalogue::scenario("wedges-I", &model);
    let signals = scenario.signals(&model);
    // Leading wheelset (x = 5.6) at 1 s; trailing (x = −5.6) at 12.2 s.
    let first = |input: usize| signals[input].knots()[0].at;
    assert!((first(0) - 1.0).abs() < 1e-12);
    assert!((first(7) - 12.2).abs() < 1e-12);
    // Each wedge: up at 0.06 m/s for 0.5 s, then a 30 mm drop.
    let knots = signals[0].knots();
    assert_eq!(knots.len(), 2);
    assert!((knots[0].slope_after - 0.06).abs() < 1e-15);
    assert!((knots[1].jump() + 0.03).abs() < 1e-15);
    assert_eq!(scenario.sample_count(), 30_001);
    // IV: three connected wedges on each rail, the right ones 0.25 m
    // later: a rise, three drops back to the rail's level (rising again at
    // once), so four knots, on both rails; the right wheel meets its first
    // wedge 0.25 s after the left.
    let scenario = catalogue::scenario("wedges-IV", &model);
    let signals = scenario.signals(&model);
    assert_eq!(signals[0].knots().len(), 4);
    assert_eq!(signals[1].knots().len(), 4);
    assert!((signals[1].knots()[0].at - signals[0].knots()[0].at - 0.25).abs() < 1e-12);
    // II: the left rail only.
    let scenario = catalogue::scenario("wedges-II", &model);
    assert!(scenario.signals(&model)[1].is_zero());
}
