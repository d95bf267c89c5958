//! Numerically hard models: the tool answers to its stated accuracy —
//! checked against the stepper — or says why it cannot; it never prints
//! silent garbage.

use crate::support::{json, railmodal, write_temp};

/// A wedge crossed quickly: 0.05 s of record is enough to excite every mode
/// and keeps the stepper's work small even for a 10⁵ rad/s tyre mode.
const SHORT_WEDGE: &str = "Scenario(name: \"short wedge\", speed: 10.0, start: -0.05, duration: 0.05, step: 0.0001,
    track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)], right: [Ramp(start: 0.1, length: 0.1, height: 0.005)]))";

fn verify(model: &str, scenario: &str, extra: &[&str]) -> serde_json::Value {
    let model = write_temp("robust-model", model);
    let scenario = write_temp("robust-scenario", scenario);
    let mut args = vec![
        "verify".to_owned(),
        model.display().to_string(),
        scenario.display().to_string(),
        "--format".to_owned(),
        "json".to_owned(),
        // The numerics of the basis, not the contact: the linear model (a
        // 36 kHz tyre mode lifting the wheel is a different difficulty).
        "--contact".to_owned(),
        "linear".to_owned(),
    ];
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    json(&railmodal(args))
}

fn assert_agrees(name: &str, value: &serde_json::Value, bound: f64) {
    let relative = value["max_relative_difference"].as_f64().expect("contract key");
    assert!(
        value["passed"] == true && relative <= bound,
        "{name}: {relative:e} (worst {})",
        value["worst_channel"]
    );
}

fn two_masses(tyre: f64, damping: f64) -> String {
    format!(
        "Model(name: \"stiff tyre\", bodies: [
            Body(name: \"sprung\", dofs: [Bounce], mass: 400.0, centre_of_mass: (0.0, 0.0, 1.0)),
            Body(name: \"unsprung\", dofs: [Bounce], mass: 40.0, centre_of_mass: (0.0, 0.0, 0.3))],
         links: [
            Link(name: \"suspension\", at: (0.0, 0.0), upper: \"sprung\", lower: Body(\"unsprung\"), stiffness: 2.0e4, damping: {damping}),
            Link(name: \"tyre\", at: (0.0, 0.5), upper: \"unsprung\", lower: Rail(Left), stiffness: {tyre})])"
    )
}

/// A tyre 10⁸ times stiffer than the suspension (ω 1.1 Hz and 36 kHz):
/// undamped and damped, the closed form agrees with RK45 to 10⁻⁷.
#[test]
fn a_stiffness_ratio_of_ten_to_the_eight() {
    for damping in [0.0, 1000.0] {
        let value = verify(&two_masses(2.0e12, damping), SHORT_WEDGE, &[]);
        assert_agrees(&format!("stiff tyre, b = {damping}"), &value, 1e-7);
    }
}

/// Two identical plates joined by a spring a millionth of their supports:
/// frequencies a part in 10⁶ apart (and exactly repeated without the
/// spring), damped identically — the repeated damped pair that faer's
/// eigenvectors got wrong.
#[test]
fn nearly_and_exactly_repeated_frequencies() {
    for coupling in [0.0, 0.002] {
        for damping in [0.0, 40.0] {
            let coupling_link = if coupling > 0.0 {
                format!(
                    ", Link(name: \"c\", at: (0.0, 0.0), upper: \"a\", lower: Body(\"b\"), stiffness: {coupling})"
                )
            } else {
                String::new()
            };
            let model = format!(
                "Model(name: \"twins\", bodies: [
                    Body(name: \"a\", dofs: [Bounce], mass: 10.0, centre_of_mass: (0.0, 0.5, 0.0)),
                    Body(name: \"b\", dofs: [Bounce], mass: 10.0, centre_of_mass: (0.0, -0.5, 0.0))],
                 links: [
                    Link(name: \"ka\", at: (0.0, 0.5), upper: \"a\", lower: Rail(Left), stiffness: 2000.0, damping: {damping}),
                    Link(name: \"kb\", at: (0.0, -0.5), upper: \"b\", lower: Rail(Right), stiffness: 2000.0, damping: {damping}){coupling_link}])"
            );
            let scenario = "Scenario(name: \"wedges\", speed: 1.0, start: -0.1, duration: 2.0, step: 0.001,
                track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)], right: [Wedge(start: 0.3, length: 0.2, height: 0.02)]))";
            assert_agrees(
                &format!("twins, coupling {coupling}, b = {damping}"),
                &verify(&model, scenario, &[]),
                1e-7,
            );
        }
    }
}

fn oscillator(damping: f64) -> String {
    format!(
        "Model(name: \"oscillator\", bodies: [Body(name: \"mass\", dofs: [Bounce], mass: 20.0, centre_of_mass: (0.0, 0.0, 0.0))],
         links: [Link(name: \"spring\", at: (0.0, 0.5), upper: \"mass\", lower: Rail(Left), stiffness: 8000.0, damping: {damping})])"
    )
}

/// At critical damping the state matrix is defective (one double root, one
/// eigenvector), a millionth above it nearly so: both are answered (the
/// pair is kept whole as a Schur block), agree with the numeric stepper to
/// 10⁻⁷, and `respond` writes the record. Regression: critical damping was
/// refused as "nearly defective" with exit status 2.
#[test]
fn critical_damping_is_answered() {
    let critical = 2.0 * (8000.0f64 * 20.0).sqrt();
    let scenario = "Scenario(name: \"step\", speed: 1.0, start: -0.1, duration: 1.0, step: 0.001,
        track: (left: [Step(at: 0.0, height: 0.01)], right: []))";
    assert_agrees("near critical", &verify(&oscillator(critical * (1.0 + 1e-6)), scenario, &[]), 1e-7);
    assert_agrees("critical", &verify(&oscillator(critical), scenario, &[]), 1e-7);
    let model = write_temp("critical", &oscillator(critical));
    let scenario = write_temp("critical-scenario", scenario);
    let run = railmodal(["respond".as_ref(), model.as_os_str(), scenario.as_os_str(), "--summary".as_ref()]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("mass"), "{}", run.stdout);
}

/// Ten plates of three DOFs each in a chain (30 DOFs, beyond the small-matrix
/// kernel), each on three rail springs and joined to the next: modes,
/// polynomial and response all answer, and the response agrees with RK45.
#[test]
fn thirty_dofs() {
    let mut bodies = Vec::new();
    let mut links = Vec::new();
    for i in 0..10 {
        let x = 2.0 * i as f64;
        bodies.push(format!(
            "Body(name: \"p{i}\", dofs: [Bounce, Roll, Pitch], mass: {}, centre_of_mass: ({x}, 0.0{}, 0.5), inertia: (jx: 40.0, jy: 60.0, dxy: 3.0))",
            100.0 + 7.0 * i as f64,
            i % 3
        ));
        for (corner, (dx, y)) in [(0.6, 0.8), (-0.6, 0.8), (0.0, -0.8)].into_iter().enumerate() {
            let rail = if y > 0.0 { "Left" } else { "Right" };
            links.push(format!(
                "Link(name: \"s{i}{corner}\", at: ({}, {y}), upper: \"p{i}\", lower: Rail({rail}), stiffness: {}, damping: 300.0)",
                x + dx,
                4.0e4 + 1.0e3 * (i + corner) as f64
            ));
        }
        if i > 0 {
            links.push(format!(
                "Link(name: \"c{i}\", at: ({}, 0.3), upper: \"p{i}\", lower: Body(\"p{}\"), stiffness: 2.0e4, damping: 100.0)",
                x - 1.0,
                i - 1
            ));
        }
    }
    let model =
        format!("Model(name: \"chain\", bodies: [{}], links: [{}])", bodies.join(", "), links.join(", "));
    let path = write_temp("chain", &model);
    let modes = json(&railmodal(["modes".as_ref(), path.as_os_str(), "--format".as_ref(), "json".as_ref()]));
    assert_eq!(modes["dofs"].as_array().expect("dofs").len(), 30);
    assert!(modes["modes"][0]["omega_relative_error_estimate"].as_f64().expect("estimate") < 1e-12);
    assert!(modes["damped_eigenvector_condition"].as_f64().expect("κ") < 1e3);
    let polynomial =
        json(&railmodal(["polynomial".as_ref(), path.as_os_str(), "--format".as_ref(), "json".as_ref()]));
    assert!(
        polynomial["root_condition_numbers"].as_array().is_some_and(|list| list.len() == 30),
        "{polynomial}"
    );
    let scenario = "Scenario(name: \"wedge\", speed: 5.0, start: -1.0, duration: 5.0, step: 0.002,
        track: (left: [Wedge(start: 0.0, length: 0.5, height: 0.02)], right: []))";
    assert_agrees("30 DOF chain", &verify(&model, scenario, &[]), 1e-7);
}
