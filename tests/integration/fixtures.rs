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

/// The wheelset wagons' contact stiffness is Hertz's at the mean static
/// wheel load, worked out here from its inputs: two steel bodies (E = 210
/// GPa, ν = 0.3: E* = E/(2(1 − ν²))) of radii 0.46 m (the wheel) and 0.30 m
/// (the rail head) crossed, taken as a circular contact of the equivalent
/// radius √(R₁R₂) (Johnson, Contact Mechanics, §4.2), so that
/// δ₀ = (9Q₀²/(16E*²Rₑ))^(1/3) and k_h = dQ/dδ = 3Q₀/(2δ₀), at Q₀ the
/// loaded wagon's weight over its eight wheels. The file writes four digits.
#[test]
fn the_wheelset_wagons_contact_stiffness_is_hertzs_at_the_static_wheel_load() {
    for &stem in catalogue::WHEELSETS {
        let model = catalogue::model(stem);
        let weight = model.total_mass() * model.gravity;
        assert!(
            (model.total_mass() - 27_000.0).abs() < 1e-9,
            "{stem}: 9 t body, 8 t load, 2.2 t bogies, 1.4 t wheelsets"
        );
        let (young, poisson, wheel, rail) = (210e9, 0.3, 0.46, 0.30);
        let contact_modulus = young / (2.0 * (1.0 - poisson * poisson));
        let radius = f64::sqrt(wheel * rail);
        let load = weight / 8.0;
        let approach = (9.0 * load * load / (16.0 * contact_modulus * contact_modulus * radius)).cbrt();
        let stiffness = 1.5 * load / approach;
        let written = model.parameter("k_h").expect("k_h");
        assert!(
            (written - stiffness).abs() <= 5e-4 * stiffness,
            "{stem}: k_h {written} against Hertz's {stiffness}"
        );
        assert!((approach - 5.0e-5).abs() < 1e-6, "about 50 µm of approach: {approach}");
        let sensor = model.sensors.iter().find(|s| s.name == "1L").expect("1L");
        let wheelset = model.body_index("wheelset-11").expect("a wheelset");
        assert_eq!(
            sensor.lower,
            Some(railmodal_model::LinkEnd::Body(wheelset)),
            "{stem}: 1L is frame to wheelset"
        );
    }
}

/// With a stiff contact and a light wheelset the wheelset wagon is wagon B:
/// its nine lowest frequencies are wagon B's to the order of the primary
/// against the contact stiffness (10⁻⁵ at 10¹¹ N/m) and of the wheelsets'
/// frequencies against the wagon's. (Stiffer and lighter still, the
/// eigensolver's ε·ω²_max would swamp the soft modes' relative accuracy:
/// at 10¹³ N/m on 10 g it is 10⁻³.)
#[test]
fn with_stiff_contacts_and_light_wheelsets_the_wheelset_wagon_is_wagon_b() {
    use railmodal_assembly::System;
    use railmodal_modal::undamped_modes;
    let mut model = catalogue::model("wagon-B-wheelsets");
    for (name, value) in [("k_h", 1e11), ("m_ws", 1.0), ("jx_ws", 0.5)] {
        model.set_parameter(name, value).expect("valid");
    }
    let reduced = undamped_modes(&System::new(&model)).expect("modes");
    let wagon = undamped_modes(&System::new(&catalogue::model("wagon-B"))).expect("modes");
    for k in 0..9 {
        let (a, b) = (reduced.omega[k], wagon.omega[k]);
        assert!((a - b).abs() <= 3e-5 * b, "mode {k}: {a} against wagon B's {b}");
    }
}
