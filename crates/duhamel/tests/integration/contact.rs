//! One-sided wheel–rail contact against solutions written out here: the
//! bouncing plate (undamped: free fall and half-oscillations, periodic for
//! ever; damped: the wheels float down by the first-order relaxation of
//! their spring–damper pairs), and the linear response where nothing lifts.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue as catalogue;
use railmodal_duhamel::{ContactEventKind, Grid, Instant, ModalBasis, Trajectory};
use railmodal_model::{Model, Scenario};
use railmodal_response::{Channel, ContactMode, Wheel, channels, wheels};

const MASS: f64 = 1000.0;
const STIFFNESS: f64 = 1e5;
const GRAVITY: f64 = 9.81;
/// The rails' drop, more than the static compression s = m g / (4k) = 24.5 mm.
const DROP: f64 = 0.05;

/// A plate on four rail links under its centre (bounce only), so that every
/// wheel meets the step at once.
fn plate(damping: f64) -> Model {
    let link = |name: &str, y: f64, rail: &str| {
        format!(
            "Link(name: \"{name}\", at: (0.0, {y}), upper: \"plate\", lower: Rail({rail}), stiffness: {STIFFNESS}, damping: {damping})"
        )
    };
    let text = format!(
        "Model(name: \"plate\", bodies: [Body(name: \"plate\", dofs: [Bounce], mass: {MASS}, centre_of_mass: (0.0, 0.0, 0.0))],
         links: [{}, {}, {}, {}])",
        link("w1", 0.2, "Left"),
        link("w2", 0.3, "Left"),
        link("w3", -0.2, "Right"),
        link("w4", -0.3, "Right")
    );
    Model::from_ron("plate.ron", &text).expect("valid model").0
}

fn drop_scenario(model: &Model, duration: f64) -> Scenario {
    let text = format!(
        "Scenario(name: \"drop\", speed: 1.0, duration: {duration}, step: 0.001,
         track: (left: [Step(at: 1.0, height: -{DROP})], right: [Step(at: 1.0, height: -{DROP})]))"
    );
    Scenario::from_ron("drop.ron", &text, model).expect("valid scenario").0
}

struct Case {
    model: Model,
    system: System,
    wheels: Vec<Wheel>,
    channels: Vec<Channel>,
    basis: ModalBasis,
}

fn case(model: Model) -> Case {
    let system = System::new(&model);
    let statics = static_equilibrium(&model, &system).expect("statics");
    let channels = channels(&model, &statics);
    let wheels = wheels(&model, &statics);
    let basis = ModalBasis::new(&system).expect("basis");
    Case { model, system, wheels, channels, basis }
}

fn channel<'c>(case: &'c Case, name: &str) -> &'c Channel {
    case.channels.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no channel {name}"))
}

/// The undamped plate bounces for ever: it falls freely from the drop
/// (q = −g τ²/2, every wheel off the rail: the whole vehicle in the air)
/// until its wheels reach the rail after t₁ = √(2(Δ − s)/g), then moves
/// harmonically about the new equilibrium q = −Δ with ω = √(4k/m), from
/// x = s above it at the speed −V = −g t₁, until x = s again with +V:
/// a contact of τ_c = (2π − 2φ)/ω with tan φ = V/(ω s); then a flight of
/// 2 t₁, and so on. Every event instant is checked to 10⁻¹⁰ s over 20
/// bounces, and the energy (kinetic + springs + gravity) is conserved.
#[test]
fn the_undamped_plate_bounces_for_ever() {
    let case = case(plate(0.0));
    let scenario = drop_scenario(&case.model, 8.0);
    let trajectory =
        Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &scenario.signals(&case.model), 8.0)
            .expect("one-sided run");
    let s = MASS * GRAVITY / (4.0 * STIFFNESS);
    let omega = (4.0 * STIFFNESS / MASS).sqrt();
    let t1 = (2.0 * (DROP - s) / GRAVITY).sqrt();
    let speed = GRAVITY * t1;
    let phi = (speed / (omega * s)).atan();
    let contact = (2.0 * std::f64::consts::PI - 2.0 * phi) / omega;
    let mut expected = vec![(1.0, ContactEventKind::LiftOff)];
    let mut time = 1.0;
    while expected.len() < 40 {
        time += if expected.len() == 1 { t1 } else { 2.0 * t1 };
        expected.push((time, ContactEventKind::Touchdown));
        time += contact;
        expected.push((time, ContactEventKind::LiftOff));
    }
    // The four wheels switch together: one event each.
    let events = trajectory.events();
    for (index, &(time, kind)) in expected.iter().enumerate().take_while(|(_, (t, _))| *t < 8.0) {
        for wheel in 0..4 {
            let event = events[4 * index + wheel];
            assert_eq!(event.kind, kind, "event {index}");
            assert!(
                (event.time - time).abs() <= 1e-10,
                "event {index} of wheel {wheel}: {} vs {time} (off by {:e} s)",
                event.time,
                event.time - time
            );
        }
    }
    assert!(events.len() >= 4 * 30, "only {} events", events.len());
    assert!(events[0].at_jump && !events[4].at_jump);

    // Energy: ½ m v² + Σ N²/(2k) + m g q, the springs' energy from their
    // total force N = k c (c the compression from the free length),
    // conserved through every lift-off and touchdown.
    let picked = [
        channel(&case, "plate.bounce").clone(),
        channel(&case, "plate.bounce:velocity").clone(),
        channel(&case, "w1:force").clone(),
        channel(&case, "w1:rise").clone(),
    ];
    let grid = Grid { step: 0.001, count: 8001 };
    let response = trajectory.sample(grid, &picked);
    let energy = |s: usize| {
        let (q, v, force) = (response.channel(0)[s], response.channel(1)[s], response.channel(2)[s]);
        0.5 * MASS * v * v + 4.0 * force * force / (2.0 * STIFFNESS) + MASS * GRAVITY * q
    };
    // The drop itself takes the springs' energy away (the rail falls from
    // under the massless wheels): conserved from then on.
    let start = energy(1001);
    for s in 0..grid.count {
        assert!(
            s <= 1000 || (energy(s) - start).abs() <= 1e-9 * MASS * GRAVITY * DROP,
            "energy at t = {}",
            s as f64 * 0.001
        );
        assert!(response.channel(2)[s] >= 0.0, "a wheel force is never negative");
        assert!(response.channel(3)[s] >= -1e-15, "a rise is never negative");
    }
    // In flight the rise is the fall's distance from the rail: at the top of
    // the first flight after the touchdown (half-way through 2 t₁) the plate
    // is as high as it was at the drop: q = 0, and the wheels hang s below,
    // Δ − s above the dropped rail.
    let apex = expected[2].0 + t1;
    let values = trajectory.evaluate(&[Instant::at(apex)], &picked);
    assert!(values.values[(0, 0)].abs() <= 1e-9, "apex height {}", values.values[(0, 0)]);
    assert!((values.values[(0, 3)] - (DROP - s)).abs() <= 1e-9, "apex rise {}", values.values[(0, 3)]);
}

/// With dampers the wheels cannot follow the dropping rail: each spring–
/// damper pair relaxes from its static compression towards its free length
/// (b δ' = N₀ − k δ, δ from 0 towards s = N₀/k) while the plate falls
/// freely, so the rise is `Δ − g τ²/2 − s (1 − e^{−kτ/b})` and the wheels
/// land at its root (solved here by bisection). In flight the force is
/// zero; afterwards positive.
#[test]
fn damped_wheels_float_down_and_land_where_the_relaxation_says() {
    let damping = 2000.0;
    let case = case(plate(damping));
    let scenario = drop_scenario(&case.model, 3.0);
    let trajectory =
        Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &scenario.signals(&case.model), 3.0)
            .expect("one-sided run");
    let s = MASS * GRAVITY / (4.0 * STIFFNESS);
    let rate = STIFFNESS / damping;
    let rise = |tau: f64| DROP - 0.5 * GRAVITY * tau * tau - s * (1.0 - (-rate * tau).exp());
    let (mut low, mut high) = (0.0, 1.0);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if rise(middle) > 0.0 { low = middle } else { high = middle }
    }
    let events = trajectory.events();
    assert_eq!(events[0].kind, ContactEventKind::LiftOff);
    assert!(events[0].at_jump && events[0].time == 1.0);
    let landing = events.iter().find(|e| e.kind == ContactEventKind::Touchdown).expect("a touchdown");
    assert!((landing.time - (1.0 + low)).abs() <= 1e-10, "touchdown {} vs {}", landing.time, 1.0 + low);

    let picked = [
        channel(&case, "w3:rise").clone(),
        channel(&case, "w3:force").clone(),
        channel(&case, "w3:deflection").clone(),
    ];
    let tau = 0.6 * low;
    let values = trajectory.evaluate(&[Instant::at(1.0 + tau)], &picked);
    assert!(
        (values.values[(0, 0)] - rise(tau)).abs() <= 1e-12,
        "rise {} vs {}",
        values.values[(0, 0)],
        rise(tau)
    );
    assert_eq!(values.values[(0, 1)], 0.0, "no force in flight");
    // The spring's deflection from static equilibrium: s (1 − e^{−kτ/b}).
    let deflection = s * (1.0 - (-rate * tau).exp());
    assert!((values.values[(0, 2)] - deflection).abs() <= 1e-12);
    let response = trajectory.sample(Grid { step: 0.0005, count: 6001 }, &picked);
    for (index, (&r, &f)) in response.channel(0).iter().zip(response.channel(1)).enumerate() {
        assert!(r >= -1e-15 && f >= 0.0, "t = {}: rise {r}, force {f}", index as f64 * 0.0005);
    }
}

/// Where no wheel lifts, the one-sided run is the linear run, value for
/// value: the same basis, the same anchors, the same fast path. (The track
/// has no drops: under a damped wheel any drop lifts it, since a damper
/// cannot pull the wheel down after the rail.)
#[test]
fn a_run_on_which_nothing_lifts_is_the_linear_run() {
    for stem in ["wagon-B", "wagon-D-damped"] {
        let case = case(catalogue::model(stem));
        let text = "Scenario(name: \"bumps\", speed: 1.0, start: -6.35, duration: 20.0, step: 0.01,
            track: (left: [Profile([(0.0, 0.0), (0.5, 0.004), (1.0, 0.0)])], right: [Profile([(0.9, 0.0), (1.4, 0.004), (1.9, 0.0)])]))";
        let scenario = Scenario::from_ron("bumps.ron", text, &case.model).expect("valid scenario").0;
        let signals = scenario.signals(&case.model);
        let grid = Grid { step: 0.01, count: 2001 };
        let linear = Trajectory::new(&case.basis, &signals, grid.end());
        let one_sided = Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &signals, grid.end())
            .expect("run");
        assert!(one_sided.events().is_empty(), "{stem}: {:?}", one_sided.events().first());
        assert_eq!(one_sided.contact(), ContactMode::OneSided);
        let a = linear.sample(grid, &case.channels);
        let b = one_sided.sample(grid, &case.channels);
        for c in 0..case.channels.len() {
            assert_eq!(a.channel(c), b.channel(c), "{stem} {}", case.channels[c].name);
        }
    }
}

/// A whole vehicle in the air: the damped wagon launched off the end of a
/// 0.15 m ramp at 15 m/s. While every wheel flies, the bodies still pull on
/// each other through the secondary suspension, but nothing else acts: the
/// vehicle's centre of mass falls freely, `Σ m a = −Σ m g` (to 10⁻⁹ of the
/// weight), in a regime with five rigid coordinates. The wagon lands again
/// afterwards.
#[test]
fn a_whole_vehicle_in_the_air_falls_freely_and_lands() {
    let case = case(catalogue::model("wagon-damped"));
    let text = "Scenario(name: \"launch\", speed: 15.0, start: -6.0, duration: 3.0, step: 0.0005,
        track: (left: [Wedge(start: 0.0, length: 1.0, height: 0.15)], right: [Wedge(start: 0.0, length: 1.0, height: 0.15)]))";
    let scenario = Scenario::from_ron("launch.ron", text, &case.model).expect("scenario").0;
    let trajectory =
        Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &scenario.signals(&case.model), 3.0)
            .expect("one-sided run");
    let airborne = trajectory
        .regimes()
        .iter()
        .position(|regime| regime.flying.iter().all(|&flying| flying))
        .expect("a regime with every wheel in the air");
    // Bounce, roll and pitch of the whole, and each bogie's pitch about the
    // line through its two secondary springs, which only the primary
    // suspension holds.
    assert_eq!(trajectory.regime_basis(airborne).rigid_len(), 5);
    // The instants at which the run enters and leaves that regime.
    let events = trajectory.events();
    let mut flying = vec![false; case.wheels.len()];
    let mut window = None;
    for (index, event) in events.iter().enumerate() {
        flying[event.wheel] = event.kind == ContactEventKind::LiftOff;
        if flying.iter().all(|&f| f) && window.is_none() {
            window = Some((event.time, events[index + 1].time));
        }
    }
    let (start, end) = window.expect("every wheel in the air at some time");
    assert!(end > start, "a flight of the whole vehicle, {start} … {end}");
    let bounces: Vec<Channel> =
        case.channels.iter().filter(|c| c.name.ends_with(".bounce:acceleration")).cloned().collect();
    let masses: Vec<f64> = case.model.bodies.iter().map(|body| body.mass_properties.mass).collect();
    assert_eq!(bounces.len(), masses.len());
    let weight: f64 = masses.iter().sum::<f64>() * case.model.gravity;
    let instants: Vec<Instant> =
        (1..10).map(|k| Instant::at(start + (end - start) * k as f64 / 10.0)).collect();
    let response = trajectory.evaluate(&instants, &bounces);
    for row in 0..instants.len() {
        let momentum_rate: f64 = (0..masses.len()).map(|b| masses[b] * response.values[(row, b)]).sum();
        assert!(
            (momentum_rate + weight).abs() <= 1e-9 * weight,
            "t = {}: Σ m a = {momentum_rate} against −{weight}",
            instants[row].time
        );
        // The bodies do not each fall freely: the suspension works between them.
        assert!((response.values[(row, 0)] + case.model.gravity).abs() > 1e-3);
    }
    assert!(
        events.iter().any(|e| e.time > end && e.kind == ContactEventKind::Touchdown),
        "the wagon lands again"
    );
}

proptest::proptest! {
    #![proptest_config(catalogue::random::config(24))]

    /// On random asymmetric models over gentle ramps (no jump, heights a
    /// hundredth of the smallest static spring compression), no wheel
    /// lifts, and the one-sided run is the linear run value for value.
    #[test]
    fn where_no_wheel_lifts_one_sided_is_linear(
        file in catalogue::random::model_file(catalogue::random::Damping::Either),
        ramps in proptest::collection::vec((-2.0..2.0f64, 0.1..1.0f64, -1.0..1.0f64, proptest::bool::ANY), 1..4),
    ) {
        let text = railmodal_model::to_ron(&file);
        let Ok((model, _)) = Model::from_ron("random.ron", &text) else {
            return Err(proptest::test_runner::TestCaseError::reject("invalid"));
        };
        let system = System::new(&model);
        let Ok(statics) = static_equilibrium(&model, &system) else {
            return Err(proptest::test_runner::TestCaseError::reject("no statics"));
        };
        let Ok(basis) = ModalBasis::new(&system) else {
            return Err(proptest::test_runner::TestCaseError::reject("refused"));
        };
        let chosen = channels(&model, &statics);
        let wheels = wheels(&model, &statics);
        // A wheel in tension on level track already (an off-centre load
        // tipping a body) has no one-sided static state to start from.
        proptest::prop_assume!(wheels.iter().all(|w| w.static_force > 0.0));
        let smallest = wheels.iter().map(|w| w.free_deflection()).fold(f64::INFINITY, f64::min);
        let scale = 0.01 * smallest;
        let element = |&(start, length, height, _): &(f64, f64, f64, bool)| {
            format!("Ramp(start: {start}, length: {length}, height: {})", height * scale)
        };
        let (left, right): (Vec<_>, Vec<_>) = ramps.iter().partition(|r| r.3);
        let list = |side: Vec<&(f64, f64, f64, bool)>| side.into_iter().map(element).collect::<Vec<_>>().join(", ");
        let scenario_text = format!(
            "Scenario(name: \"ramps\", speed: 5.0, start: -3.0, duration: 2.0, step: 0.002, track: (left: [{}], right: [{}]))",
            list(left),
            list(right)
        );
        let scenario = Scenario::from_ron("ramps.ron", &scenario_text, &model).expect("valid scenario").0;
        let signals = scenario.signals(&model);
        let grid = Grid { step: scenario.step, count: scenario.sample_count() };
        let one_sided = Trajectory::one_sided(&basis, &system, &wheels, &signals, grid.end()).expect("run");
        proptest::prop_assert!(one_sided.events().is_empty(), "{:?}\n{}", one_sided.events().first(), text);
        let linear = Trajectory::new(&basis, &signals, grid.end()).sample(grid, &chosen);
        let ours = one_sided.sample(grid, &chosen);
        for c in 0..chosen.len() {
            proptest::prop_assert_eq!(linear.channel(c), ours.channel(c), "{}", chosen[c].name);
        }
    }
}

/// Streaming output block by block gives the samples the whole-matrix path
/// gives, bit for bit, in order, every row once, on a one-sided run whose
/// regimes change between blocks (the damped wagon's wheels fly over the
/// wedges of case III).
#[test]
fn samples_streamed_block_by_block_are_the_whole_record() {
    for stem in ["wagon-B", "wagon-B-damped"] {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario("wedges-III", &model);
        let system = System::new(&model);
        let statics = static_equilibrium(&model, &system).expect("statics");
        let basis = ModalBasis::new(&system).expect("basis");
        let chosen = channels(&model, &statics);
        let grid = Grid { step: scenario.step, count: scenario.sample_count() };
        let trajectory = Trajectory::one_sided(
            &basis,
            &system,
            &wheels(&model, &statics),
            &scenario.signals(&model),
            grid.end(),
        )
        .expect("one-sided run");
        assert!(!trajectory.events().is_empty(), "{stem}: the case must make wheels fly");
        let whole = trajectory.sample(grid, &chosen);
        let mut next = 0;
        let streamed: Result<(), ()> = trajectory.sample_by_blocks(grid, &chosen, |start, rows| {
            assert_eq!(start, next, "{stem}: blocks in order");
            for r in 0..rows.nrows() {
                for c in 0..rows.ncols() {
                    assert_eq!(rows[(r, c)].to_bits(), whole.values[(start + r, c)].to_bits(), "{stem}");
                }
            }
            next += rows.nrows();
            Ok(())
        });
        assert_eq!(streamed, Ok(()));
        assert_eq!(next, grid.count, "{stem}: every sample once");
        // An error stops the stream at once.
        let mut calls = 0;
        let stopped = trajectory.sample_by_blocks(grid, &chosen, |_, _| {
            calls += 1;
            Err("full")
        });
        assert_eq!((stopped, calls), (Err("full"), 1));
    }
}

/// The planar plate with its front springs 10⁹ times its rear ones: when
/// the front wheels fly, the regime's stiffness was K minus their k a aᵀ,
/// which cancelled the 10¹² N/m terms to rounding and left the free pitch
/// about the rear wheels with ω² = −6·10⁻⁷ rad²/s², refused as "the stiffness
/// matrix is indefinite". Built up from the links between bodies and the
/// wheels still on the rail, every regime has its free motion at ω² = 0
/// to rounding and the run completes; the front wheels bounce while the
/// rear ones stay down through most of it.
#[test]
fn a_stiff_wheel_that_flies_leaves_no_rounding_in_the_regime() {
    let text = catalogue::model_text("planar").replace("\"k_front\": 2200.0", "\"k_front\": 2.2e12");
    let model = Model::from_ron("stiff front", &text).expect("valid").0;
    let case = case(model);
    let scenario = catalogue::scenario("plate-wedge", &case.model);
    let signals = scenario.signals(&case.model);
    let grid = Grid { step: scenario.step, count: scenario.sample_count() };
    let trajectory = Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &signals, grid.end())
        .expect("every regime of the stiff plate has a modal basis");
    assert!(trajectory.events().len() > 10, "the stiff front wheels bounce");
    // The whole record is finite: no regime's basis is made of rounding.
    let response = trajectory.sample(grid, &case.channels);
    assert!(response.values.col_iter().all(|column| column.iter().all(|v| v.is_finite())));
}

/// A wheel's rise is never below its rail. Regression: evaluated just
/// before its touchdown (in the flying regime, where the rise is a
/// difference of two nearly equal heights) it came out as a rounding of
/// −10⁻¹⁶ m; now rounding is written as the 0 it is, and the rise in flight
/// is still the formula's.
#[test]
fn a_rise_just_before_touchdown_is_not_below_the_rail() {
    for damping in [0.0, 2000.0] {
        let case = case(plate(damping));
        let scenario = drop_scenario(&case.model, 4.0);
        let trajectory = Trajectory::one_sided(
            &case.basis,
            &case.system,
            &case.wheels,
            &scenario.signals(&case.model),
            4.0,
        )
        .expect("one-sided run");
        let touchdowns: Vec<f64> = trajectory
            .events()
            .iter()
            .filter(|event| event.kind == ContactEventKind::Touchdown)
            .map(|event| event.time)
            .collect();
        assert!(!touchdowns.is_empty(), "b = {damping}: the plate lands");
        let rises: Vec<Channel> =
            ["w1:rise", "w2:rise", "w3:rise", "w4:rise"].map(|name| channel(&case, name).clone()).to_vec();
        let mut instants: Vec<Instant> = Vec::new();
        for &time in &touchdowns {
            for offset in [0.0, 1e-15, 1e-12, 1e-9] {
                instants.push(Instant::before(time - offset * time));
            }
            instants.push(Instant::at(time));
        }
        let response = trajectory.evaluate(&instants, &rises);
        for (row, instant) in instants.iter().enumerate() {
            for (column, rise) in rises.iter().enumerate() {
                let value = response.values[(row, column)];
                assert!(
                    value >= 0.0 && value.is_sign_positive(),
                    "b = {damping}: {} at {instant:?} is {value:e}",
                    rise.name
                );
            }
        }
    }
}
