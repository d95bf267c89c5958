//! The single-DOF oscillator `m x'' + b x' + k x = k h + b h'` under a step,
//! a ramp, a ramp-and-hold and a wedge, against closed forms written out
//! here (not produced by the code under test).
//!
//! With ω = √(k/m), ζ = b / (2√(km)), a = ζω, ω_d = ω√(1 − ζ²),
//! E = e^{−aτ}, c = cos ω_d τ, s = sin ω_d τ and τ = t − t₀ ≥ 0:
//!
//! - unit step at t₀ (a damper passes the impulse b·1, so x' jumps by
//!   b/m = 2ζω): `x = 1 − E (c − (a/ω_d) s)`,
//!   `x' = E (2a c + ((ω_d² − a²)/ω_d) s)`;
//! - unit-slope ramp from t₀ (h = τ): `x = τ − E s / ω_d`,
//!   `x' = 1 − E c + (a/ω_d) E s`;
//!
//! and the other inputs are sums of these: ramp-and-hold = ramp(t₀) −
//! ramp(t₁), wedge = ramp(t₀) − ramp(t₁) − height·step(t₁). The
//! acceleration is the equation of motion itself,
//! `x'' = (k (h − x) + b (h' − x')) / m`, away from the jumps.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_duhamel::{Grid, Instant, ModalBasis, Trajectory};
use railmodal_model::{Knot, Model, Signal};
use railmodal_response::{Channel, Measure, channels};

const MASS: f64 = 20.0;
const STIFFNESS: f64 = 8000.0;

fn oscillator(damping: f64) -> Model {
    let text = format!(
        "Model(name: \"oscillator\", bodies: [Body(name: \"mass\", dofs: [Bounce], mass: {MASS}, centre_of_mass: (0.0, 0.0, 0.0))],
         links: [Link(name: \"spring\", at: (0.0, 0.0), upper: \"mass\", lower: Rail(Left), stiffness: {STIFFNESS}, damping: {damping})])"
    );
    Model::from_ron("oscillator.ron", &text).expect("valid model").0
}

/// The closed form of one oscillator.
#[derive(Clone, Copy)]
struct Closed {
    omega: f64,
    a: f64,
    omega_d: f64,
}

impl Closed {
    fn new(damping: f64) -> Self {
        let omega = (STIFFNESS / MASS).sqrt();
        let zeta = damping / (2.0 * (STIFFNESS * MASS).sqrt());
        Closed { omega, a: zeta * omega, omega_d: omega * (1.0 - zeta * zeta).sqrt() }
    }

    /// (x, x') of the unit step at τ.
    fn step(&self, tau: f64) -> (f64, f64) {
        if tau < 0.0 {
            return (0.0, 0.0);
        }
        let (a, wd) = (self.a, self.omega_d);
        let (e, c, s) = ((-a * tau).exp(), (wd * tau).cos(), (wd * tau).sin());
        (1.0 - e * (c - a / wd * s), e * (2.0 * a * c + (wd * wd - a * a) / wd * s))
    }

    /// (x, x') of the unit-slope ramp at τ.
    fn ramp(&self, tau: f64) -> (f64, f64) {
        if tau < 0.0 {
            return (0.0, 0.0);
        }
        let (a, wd) = (self.a, self.omega_d);
        let (e, c, s) = ((-a * tau).exp(), (wd * tau).cos(), (wd * tau).sin());
        (tau - e * s / wd, 1.0 - e * c + a / wd * e * s)
    }
}

/// An input as a sum of scaled steps and ramps: (kind, t₀, scale).
#[derive(Clone, Copy)]
enum Piece {
    Step(f64, f64),
    Ramp(f64, f64),
}

struct Case {
    name: &'static str,
    pieces: Vec<Piece>,
    signal: Signal,
}

fn cases() -> Vec<Case> {
    let (t0, t1, slope) = (0.25, 0.85, 0.05);
    let height = slope * (t1 - t0);
    let knot = |at, before, after, slope_after| Knot { at, before, after, slope_after };
    vec![
        Case {
            name: "step",
            pieces: vec![Piece::Step(t0, 0.02)],
            signal: Signal::from_knots(vec![knot(t0, 0.0, 0.02, 0.0)]),
        },
        Case {
            name: "ramp",
            pieces: vec![Piece::Ramp(t0, slope)],
            signal: Signal::from_knots(vec![knot(t0, 0.0, 0.0, slope)]),
        },
        Case {
            name: "ramp and hold",
            pieces: vec![Piece::Ramp(t0, slope), Piece::Ramp(t1, -slope)],
            signal: Signal::from_knots(vec![knot(t0, 0.0, 0.0, slope), knot(t1, height, height, 0.0)]),
        },
        Case {
            name: "wedge",
            pieces: vec![Piece::Ramp(t0, slope), Piece::Ramp(t1, -slope), Piece::Step(t1, -height)],
            signal: Signal::from_knots(vec![knot(t0, 0.0, 0.0, slope), knot(t1, height, 0.0, 0.0)]),
        },
    ]
}

/// (h, h', x, x', x'') of the closed form at t (the value after a jump).
fn closed(closed: Closed, damping: f64, case: &Case, t: f64) -> [f64; 5] {
    let (mut x, mut v) = (0.0, 0.0);
    for piece in &case.pieces {
        let (scale, (dx, dv)) = match *piece {
            Piece::Step(t0, scale) => (scale, closed.step(t - t0)),
            Piece::Ramp(t0, scale) => (scale, closed.ramp(t - t0)),
        };
        x += scale * dx;
        v += scale * dv;
    }
    let (h, rate) = (case.signal.value(t), case.signal.slope(t));
    let acceleration = (STIFFNESS * (h - x) + damping * (rate - v)) / MASS;
    [h, rate, x, v, acceleration]
}

fn motion_channels(model: &Model, system: &System) -> Vec<Channel> {
    let statics = static_equilibrium(model, system).expect("statics");
    channels(model, &statics)
        .into_iter()
        .filter(|c| matches!(c.measure, Measure::Displacement | Measure::Velocity | Measure::Acceleration))
        .filter(|c| c.name.starts_with("mass.bounce"))
        .collect()
}

/// Every case, damped and undamped, at arbitrary instants and on a grid,
/// agrees with the closed form to 10⁻¹² of the channel's peak: the
/// computation is a few dozen roundings of quantities of the size of the
/// peak, so a few 10⁻¹⁵ is expected; 10⁻¹² leaves room for the phase
/// ω·t ≈ 200 rad, known only to ε·200.
#[test]
fn step_ramp_ramp_and_hold_and_wedge_match_the_written_out_closed_forms() {
    for damping in [0.0, 60.0] {
        let model = oscillator(damping);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let form = Closed::new(damping);
        let chosen = motion_channels(&model, &system);
        assert_eq!(chosen.len(), 3);
        for case in cases() {
            let grid = Grid { step: 1e-3, count: 10_001 };
            let trajectory = Trajectory::new(&basis, std::slice::from_ref(&case.signal), grid.end());
            let sampled = trajectory.sample(grid, &chosen);
            let times: Vec<f64> = (0..400).map(|i| i as f64 * 0.0250137).collect();
            let instants: Vec<Instant> = times.iter().map(|&t| Instant::at(t)).collect();
            let evaluated = trajectory.evaluate(&instants, &chosen);
            for channel in 0..3 {
                let expected: Vec<f64> =
                    sampled.times.iter().map(|&t| closed(form, damping, &case, t)[2 + channel]).collect();
                let peak = expected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (s, &t) in sampled.times.iter().enumerate() {
                    let error = (sampled.channel(channel)[s] - expected[s]).abs();
                    assert!(
                        error <= 1e-12 * peak,
                        "{} (b = {damping}), {} at t = {t}: {} against {} (error {:.1e} of the peak)",
                        case.name,
                        chosen[channel].name,
                        sampled.channel(channel)[s],
                        expected[s],
                        error / peak
                    );
                }
                for (row, &t) in times.iter().enumerate() {
                    let value = evaluated.values[(row, channel)];
                    let error = (value - closed(form, damping, &case, t)[2 + channel]).abs();
                    assert!(
                        error <= 1e-12 * peak,
                        "{} at t = {t} (instant): error {:.1e}",
                        case.name,
                        error / peak
                    );
                }
            }
        }
    }
}

/// At the wedge's drop the damped oscillator's velocity jumps by
/// b·Δh/m = −2ζω·height (the impulse rule) while its displacement does not
/// move; undamped, neither jumps and only the acceleration does, by
/// −ω²·height.
#[test]
fn the_drop_of_a_wedge_jumps_the_velocity_through_the_damper() {
    let wedge = cases().into_iter().find(|case| case.name == "wedge").expect("wedge case");
    let drop = wedge.signal.knots()[1];
    let height = drop.before;
    for damping in [0.0, 60.0] {
        let model = oscillator(damping);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let chosen = motion_channels(&model, &system);
        let trajectory = Trajectory::new(&basis, std::slice::from_ref(&wedge.signal), 2.0);
        let limits = trajectory.evaluate(&[Instant::before(drop.at), Instant::at(drop.at)], &chosen);
        let jump = |channel: usize| limits.values[(1, channel)] - limits.values[(0, channel)];
        let form = Closed::new(damping);
        let zeta = form.a / form.omega;
        let scale = form.omega * height;
        assert!(jump(0).abs() <= 1e-15, "displacement jumps by {}", jump(0));
        let expected_velocity = -2.0 * zeta * form.omega * height;
        assert!(
            (jump(1) - expected_velocity).abs() <= 1e-13 * scale,
            "velocity jump {} ≠ {expected_velocity}",
            jump(1)
        );
        // x'' = (k (h − x) + b (h' − x'))/m: h drops by `height`, h' by the
        // ramp's slope, x' by 2ζω·height, so x'' jumps by
        // −ω²·height − 2ζω·slope + 4ζ²ω²·height.
        let slope = wedge.signal.knots()[0].slope_after;
        let expected_acceleration =
            -form.omega * form.omega * height * (1.0 - 4.0 * zeta * zeta) - 2.0 * zeta * form.omega * slope;
        assert!(
            (jump(2) - expected_acceleration).abs() <= 1e-12 * scale * form.omega,
            "acceleration jump {} ≠ {expected_acceleration}",
            jump(2)
        );
    }
}

/// Critical damping makes the state matrix defective: one double root
/// −ω with one eigenvector, which no eigenvector basis can represent. The
/// basis keeps the pair whole as a 2 × 2 Schur block (`ModeBlock`), and
/// the step response is the critically damped one written out,
/// `x = h (1 − e^{−ωτ}(1 − ωτ))` (the damper's velocity jump 2ωh at the
/// step), to 10⁻¹²; so it is (to what the 10⁻¹² change of b moves) a part
/// in 10¹² above critical (where the roots
/// split by 1.4·10⁻⁶ relative and their eigenvectors are nearly parallel,
/// κ ≈ 10⁶: a block again) and just below it (a pair with Im λ ≈ 10⁻⁶ ω).
/// Well away from critical, each root keeps its own eigenvector.
#[test]
fn a_critically_damped_oscillator_is_exact() {
    let critical = 2.0 * (STIFFNESS * MASS).sqrt();
    let omega = (STIFFNESS / MASS).sqrt();
    let step = Signal::from_knots(vec![Knot { at: 0.1, before: 0.0, after: 1.0, slope_after: 0.0 }]);
    for factor in [1.0, 1.0 + 1e-12, 1.0 - 1e-12] {
        let model = oscillator(critical * factor);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("critical damping is answered");
        assert_eq!(basis.blocks.len(), 1, "factor {factor}: one block");
        assert!(basis.condition < 10.0, "Schur vectors are orthonormal: κ = {}", basis.condition);
        let trajectory = Trajectory::new(&basis, std::slice::from_ref(&step), 1.0);
        let accuracy = trajectory.phase_accuracy(1.0);
        assert!(accuracy < 1e-10, "the block's bound {accuracy:e}");
        let channels = motion_channels(&model, &system);
        let response = trajectory.sample(Grid { step: 0.001, count: 1001 }, &channels[..2]);
        let instants: Vec<Instant> = response.times.iter().map(|&t| Instant::at(t)).collect();
        let evaluated = trajectory.evaluate(&instants, &channels[..2]);
        for (s, &t) in response.times.iter().enumerate() {
            let tau = t - 0.1;
            let (expected, rate) = if tau < 0.0 {
                (0.0, 0.0)
            } else {
                let decay = (-omega * tau).exp();
                (1.0 - decay * (1.0 - omega * tau), omega * decay * (2.0 - omega * tau))
            };
            for (value, truth, scale) in [
                (response.channel(0)[s], expected, 1.0),
                (evaluated.values[(s, 0)], expected, 1.0),
                (response.channel(1)[s], rate, 2.0 * omega),
                (evaluated.values[(s, 1)], rate, 2.0 * omega),
            ] {
                // Off critical by 10⁻¹², the truth differs from the
                // critical formula by about that much of the scale.
                let tolerance = if factor == 1.0 { 1e-12 } else { 4e-12 };
                assert!(
                    (value - truth).abs() <= tolerance * scale,
                    "factor {factor}, t = {t}: {value} vs {truth}"
                );
            }
        }
    }
    let basis = ModalBasis::new(&System::new(&oscillator(critical * 1.1))).expect("overdamped is fine");
    assert!(basis.blocks.is_empty(), "distinct roots keep their eigenvectors");
    assert!(basis.condition < 100.0, "κ = {}", basis.condition);
    assert!(basis.eigenvalues.iter().all(|lambda| lambda.im == 0.0 && lambda.re < 0.0));
}

/// A body that no spring holds has a zero-frequency mode: refused with the
/// mode named.
#[test]
fn a_free_rigid_body_motion_is_refused() {
    let text = "Model(name: \"loose\", bodies: [
        Body(name: \"held\", dofs: [Bounce], mass: 10.0, centre_of_mass: (0.0, 0.0, 0.0)),
        Body(name: \"free\", dofs: [Bounce], mass: 3.0, centre_of_mass: (0.0, 0.0, 0.0))],
        links: [Link(name: \"spring\", at: (0.0, 0.0), upper: \"held\", lower: Rail(Left), stiffness: 1000.0)])";
    let model = Model::from_ron("loose.ron", text).expect("valid file").0;
    match ModalBasis::new(&System::new(&model)) {
        Err(error @ railmodal_duhamel::DuhamelError::ZeroFrequency { mode: 1, .. }) => {
            assert!(error.to_string().contains("free rigid-body motion"), "{error}");
        }
        other => panic!("expected a zero-frequency refusal, got {other:?}"),
    }
}
