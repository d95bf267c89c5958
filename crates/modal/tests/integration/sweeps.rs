//! Parameter sweeps: slices concatenate exactly, and curves follow modes
//! through crossings.

use railmodal_assembly::System;
use railmodal_catalogue as catalogue;
use railmodal_modal::{BLOCK, sweep, sweep_values, undamped_modes};
use railmodal_model::Model;

#[test]
fn slices_of_a_sweep_concatenate_to_the_whole() {
    let values = sweep_values(-2.0, 2.0, 3 * BLOCK + 7);
    // Move the first concrete unit along the deck.
    let text = catalogue::model_text("wagon-D")
        .replacen("position: (2.6, -0.9, 1.305)", "position: (\"x_unit\", -0.9, 1.305)", 1)
        .replacen("parameters: { ", "parameters: { \"x_unit\": 2.6, ", 1);
    let (model_x, _) = Model::from_ron("wagon-D x", &text).expect("valid");
    let whole = sweep(&model_x, "x_unit", &values, 0..values.len(), |_| {}).expect("sweep");
    for cuts in [
        vec![0, 1, values.len()],
        vec![0, BLOCK, BLOCK + 1, 2 * BLOCK + 5, values.len()],
        vec![0, 50, 51, values.len()],
    ] {
        let mut joined = Vec::new();
        for pair in cuts.windows(2) {
            joined.extend(sweep(&model_x, "x_unit", &values, pair[0]..pair[1], |_| {}).expect("slice"));
        }
        assert_eq!(joined, whole, "cuts {cuts:?}");
    }
}

#[test]
fn a_curve_follows_its_mode_through_a_crossing() {
    // Two separate plates, each bouncing on its own springs: a's frequency
    // is fixed at √(4·1000/10) = 20 rad/s, b's rises through it as k_b grows.
    // Sorted by frequency the two would swap at the crossing; tracked, the
    // curve that starts as b keeps rising.
    let text = r#"Model(
        name: "crossing",
        parameters: { "k_b": 200.0 },
        bodies: [
            Body(name: "a", dofs: [Bounce], mass: 10.0, centre_of_mass: (0.0, 0.0, 0.0)),
            Body(name: "b", dofs: [Bounce], mass: 10.0, centre_of_mass: (5.0, 0.0, 0.0)),
        ],
        links: [
            Link(name: "a1", at: (0.0, 0.0), upper: "a", lower: Rail(Left), stiffness: 4000.0),
            Link(name: "b1", at: (5.0, 0.0), upper: "b", lower: Rail(Left), stiffness: "k_b"),
        ],
    )"#;
    let (model, _) = Model::from_ron("crossing", text).expect("valid");
    let values = sweep_values(200.0, 20000.0, 200);
    let rows = sweep(&model, "k_b", &values, 0..values.len(), |_| {}).expect("sweep");
    let a = 20.0 / std::f64::consts::TAU;
    for row in &rows {
        let b = (row.value / 10.0).sqrt() / std::f64::consts::TAU;
        // Curve 0 starts as b (the lower), curve 1 as a.
        assert!((row.frequencies_hz[0] - b).abs() < 1e-12 * b, "step {}: {:?}", row.step, row.frequencies_hz);
        assert!((row.frequencies_hz[1] - a).abs() < 1e-12 * a, "step {}: {:?}", row.step, row.frequencies_hz);
    }
    // And it did cross.
    assert!(rows.last().expect("rows").frequencies_hz[0] > a);
}

#[test]
fn a_step_that_breaks_the_model_is_reported_with_its_step_and_value() {
    let model = catalogue::model("quarter");
    let values = sweep_values(2000.0, -2000.0, 5);
    let error = sweep(&model, "k", &values, 0..5, |_| {}).expect_err("negative stiffness");
    assert!(
        error.to_string().starts_with("at step 3 (k = -1000): stiffness of link `k1` must not be negative"),
        "{error}"
    );
    assert!(
        matches!(error, railmodal_modal::SweepError::Invalid { step: 3, value: -1000.0, .. }),
        "which step and value: {error:?}"
    );
}

/// A progress callback that breaks stops the sweep at once, with how far
/// it got: what an interrupt from Python relies on.
#[test]
fn a_sweep_stops_when_its_progress_callback_breaks() {
    let model = railmodal_catalogue::model("wagon");
    let values = railmodal_modal::sweep_values(1e5, 1e6, 100);
    let mut calls = 0;
    let error = railmodal_modal::sweep_until(&model, "k_s", &values, 0..values.len(), |done| {
        calls += 1;
        if done == 7 { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) }
    })
    .expect_err("stopped");
    assert_eq!(error, railmodal_modal::SweepError::Stopped { done: 7, total: 100 });
    assert_eq!(calls, 7, "no step after the break");
}

/// A stiffness sweep continues each step's modes from the last (M fixed,
/// K = K₀ + k K₁), and tracking labels every step's modes; every step must
/// still be the pencil's own solution, each mode on one curve:
/// each frequency equals a fresh `undamped_modes` of the model at that
/// value to 10⁻¹² relative (the warm start changes only which roundings
/// are made: a few ε·κ, κ = (ω_max/ω_min)² ≈ 10² here), on the asymmetric
/// wagons, undamped and damped (damping does not enter the undamped modes),
/// including the repeated bogie frequencies of the symmetric wagon.
#[test]
fn every_step_of_a_sweep_is_the_pencil_solved_afresh() {
    // The last two: a mass (M changes, every step assembled) in steps so
    // coarse that shapes change much between checkpoints. Regression: a
    // shortcut in the MAC tracking gave two curves one mode there.
    for (stem, parameter, steps) in [
        ("wagon-B", "k_s", 97),
        ("wagon-B", "k_p", 97),
        ("wagon", "k_s", 97),
        ("wagon-D-damped", "k_p", 97),
        ("wagon-D", "m_b", 5),
        ("wagon-D", "m_b", 40),
    ] {
        let model = catalogue::model(stem);
        let Some(start) = model.parameters.iter().find(|p| p.name == parameter).map(|p| p.value) else {
            panic!("{stem} has no parameter {parameter}")
        };
        let values = sweep_values(0.5 * start, 2.0 * start, steps);
        let rows = sweep(&model, parameter, &values, 0..values.len(), |_| {}).expect("sweep");
        for row in &rows {
            let mut fresh = model.clone();
            fresh.set_parameter(parameter, row.value).expect("valid");
            let modes = undamped_modes(&System::new(&fresh)).expect("modes");
            let mut tracked = row.frequencies_hz.clone();
            tracked.sort_by(f64::total_cmp);
            for (k, (&ours, expected)) in
                tracked.iter().zip((0..modes.len()).map(|k| modes.frequency_hz(k))).enumerate()
            {
                assert!(
                    (ours - expected).abs() <= 1e-12 * expected,
                    "{stem} {parameter} = {}: mode {k} {ours} Hz against {expected} Hz",
                    row.value
                );
            }
        }
    }
}

/// Slices of a stiffness sweep (solved by continuation) concatenate to the
/// whole, bit for bit, wherever they are cut: a step's result depends only
/// on its block, not on where the slice began.
#[test]
fn slices_of_a_stiffness_sweep_concatenate_to_the_whole() {
    let model = catalogue::model("wagon-D");
    let values = sweep_values(4e5, 3e6, 3 * BLOCK + 7);
    let whole = sweep(&model, "k_s", &values, 0..values.len(), |_| {}).expect("sweep");
    for cuts in [vec![0, 1, values.len()], vec![0, BLOCK - 3, BLOCK + 1, 2 * BLOCK + 5, values.len()]] {
        let mut joined = Vec::new();
        for pair in cuts.windows(2) {
            joined.extend(sweep(&model, "k_s", &values, pair[0]..pair[1], |_| {}).expect("slice"));
        }
        assert_eq!(joined, whole, "cuts {cuts:?}");
    }
}
