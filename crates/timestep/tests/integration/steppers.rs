//! The steppers on their own: a single-DOF oscillator against its closed
//! form written out here, the orders of convergence, the impulse rule, and
//! the crate's independence from the modal route.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_model::{Knot, Model, Signal};
use railmodal_response::{Channel, Measure, channels};
use railmodal_timestep::{Method, MethodParameter, TimestepError, integrate};

const MASS: f64 = 20.0;
const STIFFNESS: f64 = 8000.0;

fn oscillator(damping: f64) -> (Model, System, Vec<Channel>) {
    let text = format!(
        "Model(name: \"oscillator\", bodies: [Body(name: \"mass\", dofs: [Bounce], mass: {MASS}, centre_of_mass: (0.0, 0.0, 0.0))],
         links: [Link(name: \"spring\", at: (0.0, 0.0), upper: \"mass\", lower: Rail(Left), stiffness: {STIFFNESS}, damping: {damping})])"
    );
    let model = Model::from_ron("oscillator.ron", &text).expect("valid").0;
    let system = System::new(&model);
    let chosen = channels(&model, &static_equilibrium(&model, &system).expect("statics"))
        .into_iter()
        .filter(|c| c.name.starts_with("mass.bounce") && c.measure != Measure::Deflection)
        .collect();
    (model, system, chosen)
}

/// A 2 cm step at t₀ = 0.1 s: `x = H (1 − e^{−aτ}(cos ω_d τ − (a/ω_d) sin ω_d τ))`,
/// a = ζω, with the damper's velocity jump 2ζω·H at the step.
fn step_response(damping: f64, t: f64) -> f64 {
    let (height, start) = (0.02, 0.1);
    let tau = t - start;
    if tau < 0.0 {
        return 0.0;
    }
    let omega = (STIFFNESS / MASS).sqrt();
    let a = damping / (2.0 * MASS);
    let wd = (omega * omega - a * a).sqrt();
    height * (1.0 - (-a * tau).exp() * ((wd * tau).cos() - a / wd * (wd * tau).sin()))
}

fn step_signal() -> Signal {
    Signal::from_knots(vec![Knot { at: 0.1, before: 0.0, after: 0.02, slope_after: 0.0 }])
}

fn times() -> Vec<f64> {
    (0..=2000).map(|i| i as f64 * 1e-3).collect()
}

fn largest_error(values: &[f64], damping: f64, times: &[f64]) -> f64 {
    values.iter().zip(times).map(|(v, &t)| (v - step_response(damping, t)).abs()).fold(0.0, f64::max)
}

/// RK45 at tolerance 10⁻¹⁰ meets the closed form to 10⁻⁸ of the step's
/// height, damped (the impulse rule at the step) and undamped.
#[test]
fn rk45_matches_the_step_response_and_the_impulse_rule() {
    for damping in [0.0, 60.0] {
        let (_, system, chosen) = oscillator(damping);
        let times = times();
        let stepped =
            integrate(&system, &[step_signal()], &times, &chosen, Method::Rk45 { tolerance: 1e-10 })
                .expect("integrates");
        let error = largest_error(stepped.response.channel(0), damping, &times);
        assert!(error <= 1e-8 * 0.02, "b = {damping}: error {error:e}");
        assert!(
            stepped.statistics.accepted > 10
                && stepped.statistics.evaluations >= 6 * stepped.statistics.accepted
        );
        // Just after the step the velocity is 2ζω·H = b H / m.
        let at_step = times.iter().position(|&t| t == 0.1).expect("sample at the step");
        let velocity = stepped.response.channel(1)[at_step];
        assert!((velocity - damping * 0.02 / MASS).abs() <= 1e-9, "velocity after the step {velocity}");
    }
}

/// Newmark average acceleration converges at second order: halving the step
/// quarters the error (observed order 2 ± 0.1 on this smooth problem once
/// the step resolves the period).
#[test]
fn newmark_converges_at_second_order() {
    for damping in [0.0, 60.0] {
        let (_, system, chosen) = oscillator(damping);
        let times = times();
        let error = |step: f64| {
            let stepped =
                integrate(&system, &[step_signal()], &times, &chosen[..1], Method::Newmark { step })
                    .expect("integrates");
            largest_error(stepped.response.channel(0), damping, &times)
        };
        let errors: Vec<f64> = [2e-3, 1e-3, 5e-4].iter().map(|&step| error(step)).collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((order - 2.0).abs() < 0.1, "b = {damping}: errors {errors:?}, order {order}");
        }
    }
}

/// Undamped Newmark average acceleration conserves the energy of free
/// vibration exactly (up to rounding): the trapezoidal rule is symplectic
/// for linear systems and preserves the quadratic invariant. Started from a
/// step (then free vibration about the new level), the energy
/// `½ m v² + ½ k (x − H)²` stays at its value after the step.
#[test]
fn undamped_newmark_conserves_energy() {
    let (_, system, chosen) = oscillator(0.0);
    let times: Vec<f64> = (0..=5000).map(|i| 0.1 + i as f64 * 1e-3).collect();
    let stepped = integrate(&system, &[step_signal()], &times, &chosen, Method::Newmark { step: 4e-3 })
        .expect("integrates");
    let energy: Vec<f64> = (0..times.len())
        .map(|s| {
            let (x, v) = (stepped.response.channel(0)[s], stepped.response.channel(1)[s]);
            0.5 * MASS * v * v + 0.5 * STIFFNESS * (x - 0.02) * (x - 0.02)
        })
        .collect();
    let initial = 0.5 * STIFFNESS * 0.02 * 0.02;
    // Only the samples at step ends carry the scheme's own state; between
    // steps the interpolation adds its own O(Δt⁴) error. Every fourth
    // sample is a step end.
    for s in (0..times.len()).step_by(4) {
        assert!(
            (energy[s] - initial).abs() <= 1e-12 * initial,
            "t = {}: energy {} vs {initial}",
            times[s],
            energy[s]
        );
    }
}

/// A parameter outside its range is an error that names the parameter and
/// carries the value given; one just inside is accepted.
#[test]
fn bad_parameters_are_errors_not_panics() {
    let (_, system, chosen) = oscillator(10.0);
    let run = |method| integrate(&system, &[step_signal()], &[0.0, 0.2], &chosen, method);
    let bad = [
        (Method::Rk45 { tolerance: 0.0 }, MethodParameter::Rk45Tolerance),
        (Method::Rk45 { tolerance: 1.0 }, MethodParameter::Rk45Tolerance),
        (Method::Rk45 { tolerance: f64::NAN }, MethodParameter::Rk45Tolerance),
        (Method::Newmark { step: -1.0 }, MethodParameter::NewmarkStep),
        (Method::Newmark { step: 0.0 }, MethodParameter::NewmarkStep),
        (Method::Newmark { step: f64::INFINITY }, MethodParameter::NewmarkStep),
    ];
    for (method, expected) in bad {
        match run(method) {
            Err(TimestepError::InvalidParameter { parameter, value }) => {
                assert_eq!(parameter, expected, "{method:?}");
                assert_eq!(value.to_bits(), method.parameter().1.to_bits(), "{method:?}");
                let (low, high) = parameter.valid_range();
                assert!(!(value > low && value < high), "{method:?}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
    for method in [Method::Rk45 { tolerance: 0.5 }, Method::Newmark { step: 1e-3 }] {
        assert!(run(method).is_ok(), "{method:?}");
    }
}
