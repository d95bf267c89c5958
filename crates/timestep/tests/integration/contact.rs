//! One-sided wheel–rail contact in the steppers: a plate dropped off a step
//! bounces on undamped springs (every lift-off and touchdown against the
//! closed form written out here, and the energy), lands late on damped ones
//! (the dampers hold the wheels up), and models on which no wheel lifts
//! give the linear response; the linear mode is `integrate` itself, and a
//! wheel in tension at the start is refused.

use railmodal_catalogue::Case;
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{ContactMode, Measure, Subject};
use railmodal_timestep::{
    ContactEvent, EventKind, Method, Stepped, TimestepError, integrate, integrate_contact,
};

const MASS: f64 = 1000.0;
const STIFFNESS: f64 = 1e5;
const GRAVITY: f64 = 9.81;
/// The drop of both rails at t = 1 s, larger than the static compression.
const DROP: f64 = 0.05;
const DROP_TIME: f64 = 1.0;
const RK45: Method = Method::Rk45 { tolerance: 1e-10 };

/// The static compression of each spring, `s = m g / (4 k)` (24.5 mm).
fn compression() -> f64 {
    MASS * GRAVITY / (4.0 * STIFFNESS)
}

/// A model over a scenario (its system, wheels and every channel), with
/// the scenario's signals and sample times.
struct Setup {
    case: Case,
    signals: Vec<Signal>,
    times: Vec<f64>,
}

impl std::ops::Deref for Setup {
    type Target = Case;

    fn deref(&self) -> &Case {
        &self.case
    }
}

impl Setup {
    fn new(model_text: &str, scenario_text: &str) -> Setup {
        let model = Model::from_ron("model.ron", model_text).expect("valid model").0;
        let scenario = Scenario::from_ron("scenario.ron", scenario_text, &model).expect("valid scenario").0;
        let case = Case::of(model, scenario);
        let (signals, times) = (case.signals(), case.times());
        Setup { case, signals, times }
    }

    fn run(&self, method: Method, contact: ContactMode) -> Result<Stepped, TimestepError> {
        integrate_contact(
            &self.system,
            &self.wheels,
            &self.signals,
            &self.times,
            &self.channels,
            method,
            contact,
        )
    }

    fn linear(&self, method: Method) -> Stepped {
        integrate(&self.system, &self.signals, &self.times, &self.channels, method).expect("integrates")
    }

    /// The index of the channel `measure` of `subject`.
    fn channel(&self, measure: Measure, subject: Subject) -> usize {
        self.channels
            .iter()
            .position(|channel| channel.measure == measure && channel.subject == subject)
            .expect("channel")
    }

    /// The link indices of the wheels.
    fn links(&self) -> Vec<usize> {
        self.wheels.iter().map(|wheel| wheel.link).collect()
    }
}

/// A rigid plate of mass m with bounce only on four equal springs k (and
/// dampers b), two under each rail, all at x = 0 and symmetric about the
/// centre, so that both rails' steps reach every wheel at once.
fn plate_text(damping: f64) -> String {
    let link = |name: &str, y: f64, rail: &str| {
        format!(
            "Link(name: \"{name}\", at: (0.0, {y}), upper: \"plate\", lower: Rail({rail}), stiffness: {STIFFNESS:e}, damping: {damping:e})"
        )
    };
    format!(
        "Model(name: \"bouncing plate\", gravity: {GRAVITY}, bodies: [Body(name: \"plate\", dofs: [Bounce], mass: {MASS:e}, centre_of_mass: (0.0, 0.0, 0.0))], links: [{}, {}, {}, {}])",
        link("left-1", 0.3, "Left"),
        link("left-2", 0.7, "Left"),
        link("right-1", -0.3, "Right"),
        link("right-2", -0.7, "Right"),
    )
}

/// Both rails drop by Δ = 50 mm at t = 1 s (the wheels are at x = 0 and the
/// run is at 1 m/s from 0).
fn drop_text(duration: f64) -> String {
    format!(
        "Scenario(name: \"drop\", speed: 1.0, start: 0.0, duration: {duration}, step: 0.001, track: (left: [Step(at: {DROP_TIME}, height: -{DROP})], right: [Step(at: {DROP_TIME}, height: -{DROP})]))"
    )
}

fn plate(damping: f64, duration: f64) -> Setup {
    Setup::new(&plate_text(damping), &drop_text(duration))
}

/// The bouncing plate's lift-offs and touchdowns up to `until`, in closed
/// form.
///
/// On undamped springs each wheel carries `F = N₀ − k (q − h)` with
/// `N₀ = k s`, `s = m g/(4k)`. When the rails drop by Δ > s at t₀ the
/// force would be `k (s − Δ) < 0`: every wheel lifts (a massless wheel
/// under an undamped spring sits at the spring's free length, δ = s), and
/// the plate falls freely from rest, `q = −g τ²/2`. A wheel's rise is
/// `q − h − s = Δ − s − g τ²/2`, zero after `t₁ = √(2(Δ − s)/g)`: the
/// first touchdown, at velocity `−g t₁`. In contact the plate moves on
/// `m q'' = −4k (q + Δ)` (its equilibrium on the lowered rails is −Δ), so
/// `x = q + Δ` is harmonic with `ω = √(4k/m)`, starting from `x₀ = s` with
/// `x₀' = −g t₁`: `x = A cos(ωτ + φ)` with `A cos φ = s`, `A sin φ = g t₁/ω`.
/// The force `k (s − x)` returns to zero when x returns to s, at
/// `ωτ + φ = 2π − φ`: after `τ_c = 2(π − φ)/ω`, rising at `+g t₁`. The
/// flight that follows (no force, free fall) returns the plate to the
/// touchdown height at `−g t₁` after `2 t₁`, and so on: energy is
/// conserved, so every bounce is the same, period `τ_c + 2 t₁`.
fn bounce_events(until: f64) -> Vec<(f64, EventKind)> {
    let s = compression();
    let omega = (4.0 * STIFFNESS / MASS).sqrt();
    let flight = (2.0 * (DROP - s) / GRAVITY).sqrt();
    let phase = (GRAVITY * flight / omega).atan2(s);
    let contact = 2.0 * (std::f64::consts::PI - phase) / omega;
    let mut list = vec![(DROP_TIME, EventKind::Lift)];
    let mut t = DROP_TIME + flight;
    while t <= until {
        list.push((t, EventKind::Touchdown));
        t += contact;
        if t > until {
            break;
        }
        list.push((t, EventKind::Lift));
        t += 2.0 * flight;
    }
    list
}

/// The length of one contact phase of the bouncing plate, `τ_c`.
fn contact_duration() -> f64 {
    let s = compression();
    let omega = (4.0 * STIFFNESS / MASS).sqrt();
    let flight = (2.0 * (DROP - s) / GRAVITY).sqrt();
    2.0 * (std::f64::consts::PI - (GRAVITY * flight / omega).atan2(s)) / omega
}

/// Each wheel's events against the expected list: same kinds in the same
/// order; the largest time difference, and each event's.
fn event_errors(events: &[ContactEvent], wheel: usize, expected: &[(f64, EventKind)]) -> Vec<f64> {
    let own: Vec<&ContactEvent> = events.iter().filter(|event| event.wheel == wheel).collect();
    assert_eq!(own.len(), expected.len(), "wheel {wheel}: events {own:?}, expected {expected:?}");
    own.iter()
        .zip(expected)
        .map(|(event, (time, kind))| {
            assert_eq!(event.kind, *kind, "wheel {wheel}: {event:?} vs {time} {kind:?}");
            assert_eq!(event.at_jump, event.time == DROP_TIME, "{event:?}");
            (event.time - time).abs()
        })
        .collect()
}

/// The plate's total energy at every sample: kinetic, gravity's potential
/// and the springs' (from each link's deflection channel: the spring's
/// own, so zero compression in flight), `½ m v² + m g q + Σ ½ k (s − δ)²`.
/// It is 0 at every instant after the drop (at touchdown `½ m g² t₁² +
/// m g (s − Δ) = 0`).
fn energy(setup: &Setup, stepped: &Stepped) -> Vec<f64> {
    let s = compression();
    let q = stepped.response.channel(setup.channel(Measure::Displacement, Subject::Dof(0)));
    let v = stepped.response.channel(setup.channel(Measure::Velocity, Subject::Dof(0)));
    let deflections: Vec<&[f64]> = setup
        .links()
        .iter()
        .map(|&link| stepped.response.channel(setup.channel(Measure::Deflection, Subject::Link(link))))
        .collect();
    (0..setup.times.len())
        .map(|i| {
            let springs: f64 =
                deflections.iter().map(|delta| 0.5 * STIFFNESS * (s - delta[i]) * (s - delta[i])).sum();
            0.5 * MASS * v[i] * v[i] + MASS * GRAVITY * q[i] + springs
        })
        .collect()
}

/// The largest |energy| after the drop, relative to m g Δ.
fn energy_drift(setup: &Setup, stepped: &Stepped) -> f64 {
    let scale = MASS * GRAVITY * DROP;
    energy(setup, stepped)
        .iter()
        .zip(&setup.times)
        .filter(|(_, t)| **t >= DROP_TIME)
        .map(|(e, _)| e.abs() / scale)
        .fold(0.0, f64::max)
}

/// The bouncing plate (undamped): RK45 at tolerance 10⁻¹⁰ meets every
/// lift-off and touchdown of the closed form (12 touchdowns, 12 lift-offs
/// in 5.4 s) to 10⁻⁸ s, and conserves the energy after the drop; the force
/// is zero and the rise positive in flight.
#[test]
fn rk45_bounces_as_the_closed_form() {
    let until = 5.4;
    let setup = plate(0.0, until);
    let stepped = setup.run(RK45, ContactMode::OneSided).expect("integrates");
    let expected = bounce_events(until);
    assert!(expected.iter().filter(|(_, kind)| *kind == EventKind::Touchdown).count() >= 10);
    let mut largest = 0.0f64;
    for wheel in 0..4 {
        largest = event_errors(&stepped.events, wheel, &expected).into_iter().fold(largest, f64::max);
    }
    eprintln!("RK45: {} events, largest event time error {largest:e} s", stepped.events.len());
    assert!(largest <= 1e-8, "largest event time error {largest:e} s");
    assert!(stepped.events.windows(2).all(|pair| pair[0].time <= pair[1].time), "events in time order");
    let drift = energy_drift(&setup, &stepped);
    eprintln!("RK45: energy drift {drift:e} of m g Δ");
    assert!(drift <= 1e-8, "energy drift {drift:e}");
    // Before the drop the springs hold 2 k s².
    let before = energy(&setup, &stepped)[0];
    assert!((before - 2.0 * STIFFNESS * compression().powi(2)).abs() <= 1e-9 * before);
    check_flight_channels(&setup, &stepped);
}

/// In flight (between a wheel's lift-off and touchdown) its force channel
/// is exactly zero and its rise positive; in contact its rise is zero and
/// its force not negative; the acceleration in flight is −g.
fn check_flight_channels(setup: &Setup, stepped: &Stepped) {
    let acceleration = stepped.response.channel(setup.channel(Measure::Acceleration, Subject::Dof(0)));
    for (w, &link) in setup.links().iter().enumerate() {
        let force = stepped.response.channel(setup.channel(Measure::Force, Subject::Link(link)));
        let rise = stepped.response.channel(setup.channel(Measure::Rise, Subject::Link(link)));
        let own: Vec<&ContactEvent> = stepped.events.iter().filter(|event| event.wheel == w).collect();
        for (i, &t) in setup.times.iter().enumerate() {
            let flying =
                own.iter().rfind(|event| event.time <= t).is_some_and(|event| event.kind == EventKind::Lift);
            assert!(force[i] >= -1e-6, "t = {t}: force {}", force[i]);
            assert!(rise[i] >= 0.0, "t = {t}: rise {} below the rail", rise[i]);
            if flying {
                assert_eq!(force[i], 0.0, "t = {t}: flying");
                if own.iter().all(|event| (event.time - t).abs() > 1e-6) {
                    assert!(rise[i] > 0.0, "t = {t}: flying with rise {}", rise[i]);
                }
                if setup.wheels[w].damping == 0.0 {
                    assert!((acceleration[i] + GRAVITY).abs() <= 1e-9, "t = {t}: {}", acceleration[i]);
                }
            } else {
                assert_eq!(rise[i], 0.0, "t = {t}: in contact");
            }
        }
    }
}

/// Newmark average acceleration with Δt = 0.1 ms on the bouncing plate.
/// In flight (constant acceleration) the scheme is exact and so is the
/// Hermite interpolant the events are located on; in contact it is the
/// exact motion of an oscillator whose frequency is `(2/Δt) atan(ωΔt/2) ≈
/// ω (1 − (ωΔt)²/12)`, and it conserves the oscillator's energy exactly,
/// so each contact phase lasts `τ_c (ωΔt)²/12` too long to leading order
/// and nothing else is in error: the k-th event is late by at most the
/// number of contact phases before it times that (7.3·10⁻⁸ s a phase at
/// Δt = 0.1 ms: 0.9 µs after 12 bounces). Halving the
/// step quarters the error (order 2), and the energy is conserved.
#[test]
fn newmark_bounces_as_the_closed_form_at_second_order() {
    let until = 5.4;
    let setup = plate(0.0, until);
    let expected = bounce_events(until);
    let omega = (4.0 * STIFFNESS / MASS).sqrt();
    let mut largest_errors = Vec::new();
    for step in [2e-4, 1e-4] {
        let stepped = setup.run(Method::Newmark { step }, ContactMode::OneSided).expect("integrates");
        let delay = contact_duration() * (omega * step).powi(2) / 12.0;
        let mut largest = 0.0f64;
        for wheel in 0..4 {
            let errors = event_errors(&stepped.events, wheel, &expected);
            let mut contacts = 0;
            for (k, (error, (time, kind))) in errors.iter().zip(&expected).enumerate() {
                if k > 0 && *kind == EventKind::Lift {
                    contacts += 1;
                }
                let bound = 1.05 * contacts as f64 * delay + 1e-10;
                assert!(*error <= bound, "Δt = {step}: event at {time} off by {error:e} s > {bound:e} s");
            }
            largest = errors.into_iter().fold(largest, f64::max);
        }
        let drift = energy_drift(&setup, &stepped);
        eprintln!("Newmark Δt = {step}: largest event time error {largest:e} s, energy drift {drift:e}");
        assert!(drift <= 1e-8, "Δt = {step}: energy drift {drift:e}");
        check_flight_channels(&setup, &stepped);
        largest_errors.push(largest);
    }
    let order = (largest_errors[0] / largest_errors[1]).log2();
    eprintln!("Newmark: observed order {order}");
    assert!((order - 2.0).abs() < 0.1, "errors {largest_errors:?}, order {order}");
}

/// The rise of the damped plate's wheels after the drop, τ = t − t₀:
/// the plate falls freely, `q = −g τ²/2`; a damper cannot pull, so the
/// wheels stay where they were and their springs relax by `b δ' = N₀ − k δ`
/// from δ = 0 towards s: `δ = s (1 − e^{−kτ/b})`, and the rise is
/// `q − h − δ = Δ − g τ²/2 − s (1 − e^{−kτ/b})`.
fn damped_rise(damping: f64, tau: f64) -> (f64, f64) {
    let s = compression();
    let deflection = s * (1.0 - (-STIFFNESS * tau / damping).exp());
    (DROP - 0.5 * GRAVITY * tau * tau - deflection, deflection)
}

/// The damped plate's touchdown after the drop: the root of
/// [`damped_rise`], by bisection (it is positive at 0 and falls).
fn damped_touchdown(damping: f64) -> f64 {
    let (mut low, mut high) = (0.0, 1.0);
    while high - low > 1e-16 {
        let middle = 0.5 * (low + high);
        if damped_rise(damping, middle).0 > 0.0 {
            low = middle;
        } else {
            high = middle;
        }
    }
    DROP_TIME + 0.5 * (low + high)
}

/// With dampers (b = 2000 N·s/m a link) the wheels do not follow the rails
/// down at the drop: they lift at the jump and land when the rise of
/// [`damped_rise`] reaches zero. RK45 meets that instant to 10⁻⁸ s (and
/// Newmark, exact in this flight, to 10⁻⁹ s); in flight the force is 0, the
/// rise and the deflection are the formula's; the force is never negative
/// and the rise never below the rail.
#[test]
fn damped_wheels_hang_after_the_drop() {
    let damping = 2000.0;
    let setup = plate(damping, 2.0);
    let touchdown = damped_touchdown(damping);
    for method in [RK45, Method::Newmark { step: 1e-4 }] {
        let stepped = setup.run(method, ContactMode::OneSided).expect("integrates");
        for wheel in 0..4 {
            let own: Vec<&ContactEvent> =
                stepped.events.iter().filter(|event| event.wheel == wheel).collect();
            assert!(own.len() >= 2, "{method:?}: {own:?}");
            assert_eq!((own[0].time, own[0].kind, own[0].at_jump), (DROP_TIME, EventKind::Lift, true));
            assert_eq!((own[1].kind, own[1].at_jump), (EventKind::Touchdown, false));
            let error = (own[1].time - touchdown).abs();
            eprintln!("{method:?}: touchdown at {} s, error {error:e} s", own[1].time);
            let bound = if matches!(method, Method::Rk45 { .. }) { 1e-8 } else { 1e-9 };
            assert!(error <= bound, "{method:?}: touchdown {} vs {touchdown}", own[1].time);
        }
        let mut largest = 0.0f64;
        for &link in &setup.links() {
            let rise = stepped.response.channel(setup.channel(Measure::Rise, Subject::Link(link)));
            let deflection =
                stepped.response.channel(setup.channel(Measure::Deflection, Subject::Link(link)));
            for (i, &t) in setup.times.iter().enumerate() {
                if t >= DROP_TIME && t < touchdown {
                    let (expected_rise, expected_deflection) = damped_rise(damping, t - DROP_TIME);
                    largest = largest
                        .max((rise[i] - expected_rise).abs())
                        .max((deflection[i] - expected_deflection).abs());
                }
            }
        }
        eprintln!("{method:?}: rise and deflection in flight within {largest:e} m");
        assert!(largest <= 1e-9, "{method:?}: {largest:e}");
        check_flight_channels(&setup, &stepped);
    }
}

/// Models on which no wheel lifts (a plate over a ramp; the damped wagon
/// stepping up 5 mm and over a ramp; the undamped wagon over 5 mm wedges,
/// whose drops are far below its primary springs' static compression): the
/// one-sided response is the linear one to rounding, without events.
#[test]
fn without_lift_off_one_sided_is_linear() {
    let cases = [
        (
            catalogue_text("quarter"),
            "Scenario(name: \"ramp\", speed: 0.5, start: -0.5, duration: 3.0, step: 0.001, track: (left: [Ramp(start: 0.0, length: 0.2, height: 0.01)]))",
        ),
        (
            catalogue_text("wagon-damped"),
            "Scenario(name: \"step up\", speed: 10.0, start: -6.35, duration: 3.0, step: 0.001, track: (left: [Step(at: 0.0, height: 0.005)], right: [Ramp(start: 2.0, length: 5.0, height: 0.008)]))",
        ),
        (
            catalogue_text("wagon"),
            "Scenario(name: \"small wedges\", speed: 10.0, start: -6.35, duration: 3.0, step: 0.001, track: (left: [Wedge(start: 0.0, length: 0.5, height: 0.005)], right: [Wedge(start: 3.0, length: 0.5, height: 0.004)]))",
        ),
    ];
    for (model, scenario) in &cases {
        let setup = Setup::new(model, scenario);
        for method in [RK45, Method::Newmark { step: 1e-4 }] {
            let linear = setup.linear(method);
            let one_sided = setup.run(method, ContactMode::OneSided).expect("integrates");
            assert!(one_sided.events.is_empty(), "{}: {:?}", setup.model.name, one_sided.events);
            let mut largest = 0.0f64;
            for c in 0..setup.channels.len() {
                let (a, b) = (linear.response.channel(c), one_sided.response.channel(c));
                let peak = a.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
                let difference = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                largest = largest.max(difference / peak);
            }
            eprintln!("{} {method:?}: largest relative difference {largest:e}", setup.model.name);
            assert!(largest <= 1e-12, "{} {method:?}: {largest:e}", setup.model.name);
        }
    }
}

fn catalogue_text(stem: &str) -> String {
    railmodal_catalogue::model_text(stem)
}

/// `ContactMode::Linear` is `integrate`: the same numbers to the bit, no
/// events — even where the one-sided model bounces.
#[test]
fn linear_mode_is_integrate() {
    for damping in [0.0, 2000.0] {
        let setup = plate(damping, 2.0);
        for method in [RK45, Method::Newmark { step: 1e-4 }] {
            let linear = setup.linear(method);
            let mode = setup.run(method, ContactMode::Linear).expect("integrates");
            assert!(mode.events.is_empty() && linear.events.is_empty());
            assert_eq!(mode.statistics, linear.statistics);
            for c in 0..setup.channels.len() {
                assert_eq!(
                    mode.response.channel(c),
                    linear.response.channel(c),
                    "{}",
                    setup.channels[c].name
                );
            }
            // The linear plate rides the drop with tensile forces and no rise.
            let force = linear.response.channel(setup.channel(Measure::Force, Subject::Link(0)));
            assert!(force.iter().any(|&f| f < 0.0));
            let rise = linear.response.channel(setup.channel(Measure::Rise, Subject::Link(0)));
            assert!(rise.iter().all(|&r| r == 0.0));
            let one_sided = setup.run(method, ContactMode::OneSided).expect("integrates");
            assert!(!one_sided.events.is_empty());
        }
    }
}

/// A plate whose left rail stands 60 mm high from the start rests, in the
/// linear static state `K q = Ke h(0)`, at q = 30 mm: the right springs are
/// stretched by 30 mm, more than their 24.5 mm compression, so the right
/// wheels would pull, `N₀ − k·0.03 = −547.5 N`. The one-sided run refuses
/// it, naming the first such wheel; the linear run proceeds.
#[test]
fn a_wheel_in_tension_at_the_start_is_refused() {
    let scenario = "Scenario(name: \"raised\", speed: 1.0, start: 0.0, duration: 1.0, step: 0.01, track: (left: [Step(at: -1.0, height: 0.06)]))";
    let setup = Setup::new(&plate_text(100.0), scenario);
    for method in [RK45, Method::Newmark { step: 1e-3 }] {
        match setup.run(method, ContactMode::OneSided) {
            Err(TimestepError::TensileStaticForce { wheel, index, force }) => {
                assert_eq!((wheel.as_str(), index), ("right-1", 2));
                let expected = MASS * GRAVITY / 4.0 - STIFFNESS * 0.03;
                assert!((force - expected).abs() <= 1e-9 * expected.abs(), "{force} vs {expected}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        assert!(setup.run(method, ContactMode::Linear).is_ok());
    }
    let message =
        TimestepError::TensileStaticForce { wheel: "right-1".into(), index: 2, force: -547.5 }.to_string();
    assert!(message.contains("right-1") && message.contains("-5.475e2"), "{message}");
}
