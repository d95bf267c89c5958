//! Studies: the lift-off threshold against one-sided runs just below and
//! just above it, and a study's rows against the runs they summarise.

use railmodal_catalogue::{model, scenario, scenario_path};
use railmodal_model::{Scenario, Study};
use railmodal_report::{
    Cell, CriticalCause, RespondReport, RespondRequest, RunSummary, ScenarioSource, StudyPlan, critical_scale,
};
use railmodal_response::ContactMode;

/// A one-sided run's wheel contact, and no extremes.
fn wheels_request() -> RespondRequest {
    RespondRequest {
        outputs: vec!["force".to_owned()],
        contact: ContactMode::OneSided,
        at: None,
        extremes: false,
        absolute: false,
        wheel_contact: true,
        plot: None,
    }
}

fn one_sided_summary(model: &railmodal_model::Model, scenario: &Scenario) -> RunSummary {
    RespondReport::summary(model, scenario, &wheels_request()).expect("the run")
}

fn flights(summary: &RunSummary) -> Vec<(String, f64)> {
    summary
        .wheels
        .iter()
        .flat_map(|wheel| wheel.contact_lost.iter().map(|flight| (wheel.link.clone(), flight.start)))
        .collect()
}

/// Fixture model `stem` over the wedges of case III, and its lift-off
/// threshold from the linear run.
fn over_case_three(stem: &str) -> (railmodal_model::Model, Scenario, railmodal_report::CriticalScale) {
    let model = model(stem);
    let scenario = scenario("wedges-III", &model);
    let (_, linear) =
        RespondReport::summary_and_linear_contact(&model, &scenario, &wheels_request()).expect("runs");
    let critical =
        critical_scale(&model, &scenario, &linear).unwrap_or_else(|| panic!("{stem}: nothing unloads"));
    (model, scenario, critical)
}

/// On every undamped wagon over the wedges of case III, scaling every track
/// height by `critical_scale`·(1 − 10⁻⁹) keeps every wheel on its rail for
/// the whole record, and by `critical_scale`·(1 + 10⁻⁹) lifts
/// `critical_wheel` first, at `critical_time`: the threshold is the
/// one-sided runs' own, to 10⁻⁹ (the issue's goal). A 10⁻⁹ overshoot
/// dips the force 10⁻⁹·Q₀ below zero for microseconds, between the
/// samples: found only because flights are located on the exact response.
#[test]
fn the_critical_scale_is_where_one_sided_runs_first_lift_a_wheel() {
    for stem in ["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"] {
        let (model, scenario, critical) = over_case_three(stem);
        assert_eq!(critical.cause, CriticalCause::Unloading, "{stem}: no damper");
        assert!(critical.scale > 0.0 && critical.scale < 1.0, "{stem}: {critical:?}");
        let below = one_sided_summary(&model, &scenario.with_heights_scaled(critical.scale * (1.0 - 1e-9)));
        assert!(flights(&below).is_empty(), "{stem}: lifts below the threshold: {:?}", flights(&below));
        let above = one_sided_summary(&model, &scenario.with_heights_scaled(critical.scale * (1.0 + 1e-9)));
        let first = flights(&above).into_iter().min_by(|a, b| a.1.total_cmp(&b.1));
        let (wheel, time) = first.unwrap_or_else(|| panic!("{stem}: nothing lifts just above {critical:?}"));
        assert_eq!(wheel, critical.wheel, "{stem}");
        // The force's minimum is flat: a 10⁻⁹ overshoot crosses zero
        // within about √(2·10⁻⁹·Q₀/|F''|) of it, well under a millisecond.
        assert!(
            (time - critical.time).abs() < 1e-3,
            "{stem}: lifts at {time}, threshold at {}",
            critical.time
        );
    }
}

/// Below the threshold no wheel lifts, and the one-sided run's own wheel
/// contact stands for the linear run's (none is run a second time): the
/// same values, bit for bit, as a linear-contact run's.
#[test]
fn a_run_that_lifts_no_wheel_is_its_own_linear_run() {
    let (model, scenario, critical) = over_case_three("wagon-B");
    let below = scenario.with_heights_scaled(critical.scale * 0.9);
    let (summary, one_sided) =
        RespondReport::summary_and_linear_contact(&model, &below, &wheels_request()).expect("runs");
    assert!(flights(&summary).is_empty() && summary.contact_events == 0, "lifts below the threshold");
    let bonded = RespondRequest { contact: ContactMode::Linear, ..wheels_request() };
    let (_, linear) = RespondReport::summary_and_linear_contact(&model, &below, &bonded).expect("runs");
    assert_eq!(one_sided, linear);
}

/// A drop of the rail under a damped link lifts its massless wheel at any
/// height: the threshold is 0 at the first drop, and a run over the track
/// scaled to a millionth does lift that wheel there.
#[test]
fn under_a_damped_link_the_first_drop_lifts_a_wheel_at_any_scale() {
    let (model, scenario, critical) = over_case_three("wagon-B-damped");
    assert_eq!((critical.scale, critical.cause), (0.0, CriticalCause::DampedDrop));
    let tiny = one_sided_summary(&model, &scenario.with_heights_scaled(1e-6));
    let first = flights(&tiny).into_iter().min_by(|a, b| a.1.total_cmp(&b.1)).expect("a flight");
    assert_eq!(first.0, critical.wheel);
    assert!((first.1 - critical.time).abs() < 1e-12, "{first:?} against {critical:?}");
}

fn plan(study_text: &str) -> StudyPlan {
    let (study, _) = Study::from_ron("study.ron", study_text).unwrap_or_else(|e| panic!("{e}"));
    let model = model(&study.model);
    let scenario = scenario(&study.scenario, &model);
    let source = ScenarioSource {
        file: study.scenario.clone(),
        text: std::fs::read_to_string(scenario_path(&study.scenario)).expect("the fixture"),
        profiles: Vec::new(),
    };
    StudyPlan::new(study, model, scenario, source).unwrap_or_else(|e| panic!("{e}"))
}

fn number(row: &[Cell], plan: &StudyPlan, column: &str) -> f64 {
    let index = plan.columns().iter().position(|c| c.name == column).unwrap_or_else(|| panic!("no {column}"));
    match &row[index] {
        Cell::Number(value) => *value,
        other => panic!("{column}: {other:?}"),
    }
}

/// Each row is the run of its configuration: a wheel's smallest force, its
/// flights and a sensor's extremes are what `respond --summary` gives for
/// the model with the factors' values set, bit for bit.
#[test]
fn a_row_is_the_summary_of_its_configuration() {
    let plan = plan(
        r#"Study(name: "t", model: "wagon-B", scenario: "wedges-III",
            factors: [Factor(name: "m_b", values: List([6000.0, 12000.0])), Factor(name: "k_s", values: Log(from: 1.0e6, to: 1.5e6, steps: 2))])"#,
    );
    assert_eq!(plan.count(), 4);
    // A factor's unit is its parameter's role's: m_b a mass, k_s a
    // stiffness.
    let unit = |name: &str| plan.columns().iter().find(|c| c.name == name).map(|c| c.unit);
    assert_eq!((unit("m_b"), unit("k_s")), (Some("kg"), Some("N/m")));
    let sampler = plan.study().sampler();
    for index in [0, 3] {
        let row = plan.row(&sampler, index);
        assert_eq!(row[3], Cell::Text("ok".to_owned()));
        let mut model = model("wagon-B");
        model.set_parameter("m_b", number(&row, &plan, "m_b")).expect("valid");
        model.set_parameter("k_s", number(&row, &plan, "k_s")).expect("valid");
        let scenario = scenario("wedges-III", &model);
        let request = RespondRequest { outputs: vec!["3L".to_owned()], extremes: true, ..wheels_request() };
        let summary = RespondReport::summary(&model, &scenario, &request).expect("the run");
        for wheel in &summary.wheels {
            assert_eq!(number(&row, &plan, &format!("{}:min_force", wheel.link)), wheel.minimum_force);
            let flights = plan.columns().iter().position(|c| c.name == format!("{}:flights", wheel.link));
            assert_eq!(row[flights.expect("a column")], Cell::Integer(wheel.contact_lost.len() as u64));
        }
        let extremes = &summary.extremes.as_ref().expect("asked for")[0];
        assert_eq!(number(&row, &plan, "3L:max"), extremes.maximum);
        assert_eq!(number(&row, &plan, "3L:min"), extremes.minimum);
    }
}

/// A study of scenario factors alone makes its model once and shares the
/// contact regimes' bases between its configurations and threads: every
/// row is the row of a plan that ran that configuration alone, bit for
/// bit (the damped wagon, whose regimes each cost an eigensolution, over
/// two wedge heights at two speeds).
#[test]
fn rows_that_share_their_model_are_the_rows_of_their_own_runs() {
    let scenario_text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/studies/wedges-III-h.ron"
    ))
    .expect("the fixture");
    let study_text = r#"Study(name: "t", model: "wagon-B-damped", scenario: "wedges-III-h",
        factors: [Factor(name: "h_w", values: List([0.02, 0.03])), Factor(name: "v", values: List([1.0, 1.5]))])"#;
    let plan = || {
        let (study, _) = Study::from_ron("study.ron", study_text).unwrap_or_else(|e| panic!("{e}"));
        let model = model(&study.model);
        let (scenario, _) =
            Scenario::from_ron("wedges-III-h.ron", &scenario_text, &model).unwrap_or_else(|e| panic!("{e}"));
        let source = ScenarioSource {
            file: "wedges-III-h.ron".to_owned(),
            text: scenario_text.clone(),
            profiles: Vec::new(),
        };
        StudyPlan::new(study, model, scenario, source).unwrap_or_else(|e| panic!("{e}"))
    };
    let shared = plan();
    let mut rows = Vec::new();
    shared
        .rows(0..4, 2, |_, batch| {
            rows.extend(batch);
            std::ops::ControlFlow::Continue(())
        })
        .expect("a pool");
    for (index, row) in rows.iter().enumerate() {
        let alone = plan();
        assert_eq!(row, &alone.row(&alone.study().sampler(), index as u64), "configuration {index}");
        assert_eq!(row[3], Cell::Text("ok".to_owned()));
    }
    // The runs lift wheels: the regimes' bases were shared, not only the
    // bonded one.
    let flights = shared.columns().iter().position(|c| c.name == "primary-11L:flights").expect("a column");
    assert!(rows.iter().all(|row| matches!(row[flights], Cell::Integer(n) if n > 0)), "every run lifts 11L");
}

/// A configuration that makes the model non-physical is a row that says
/// why, and the study goes on.
#[test]
fn a_configuration_that_cannot_run_is_a_row_with_its_reason() {
    let plan = plan(
        r#"Study(name: "t", model: "wagon-B", scenario: "wedges-III",
            factors: [Factor(name: "k_p", values: List([-1.0, 9.0e5]))])"#,
    );
    let sampler = plan.study().sampler();
    let bad = plan.row(&sampler, 0);
    let Cell::Text(reason) = &bad[2] else { panic!("{:?}", bad[2]) };
    assert!(reason.starts_with("k_p = -1: ") && reason.contains("negative"), "{reason}");
    assert!(bad[3..].iter().all(|cell| *cell == Cell::Empty));
    assert_eq!(plan.row(&sampler, 1)[2], Cell::Text("ok".to_owned()));
}

/// A factor that names no parameter of either file is refused, located at
/// its name in the study file, with the names that exist.
#[test]
fn a_factor_naming_nothing_is_located_in_the_study() {
    let text = "Study(name: \"t\", model: \"wagon-B\", scenario: \"wedges-III\",\n    factors: [Factor(name: \"k_q\", values: List([1.0]))])";
    let (study, _) = Study::from_ron("study.ron", text).expect("a valid file");
    let model = model("wagon-B");
    let scenario = scenario("wedges-III", &model);
    let source = ScenarioSource { file: "s".to_owned(), text: String::new(), profiles: Vec::new() };
    let error = StudyPlan::new(study, model, scenario, source).expect_err("refused").to_string();
    assert!(error.contains("study.ron:2:") && error.contains("k_q"), "{error}");
}
