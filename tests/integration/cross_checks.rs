//! The closed form against the independent stepper on random asymmetric
//! models and random piecewise-linear profiles with jumps: agreement,
//! Newmark's order, energy conservation, and that a corrupted system is
//! caught. The generators are the catalogue's (`railmodal_catalogue::random`).

use proptest::prelude::*;
use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue::{self as catalogue, random};
use railmodal_duhamel::{Grid, ModalBasis, Trajectory};
use railmodal_model::{Model, ProfileElement, RailProfile, Scenario, Signal};
use railmodal_response::{Channel, Measure, Response, Subject, channels};
use railmodal_timestep::{Method, integrate};

use crate::support::{json, model_fixture, railmodal, scenario_fixture};

/// A model and its RON text (printed when a case fails, to rerun it with
/// `railmodal verify`).
fn parse(file: &railmodal_model::ModelFile) -> (String, Model) {
    let text = railmodal_model::to_ron(file);
    let model = Model::from_ron("random model", &text)
        .unwrap_or_else(|e| panic!("generated an invalid model: {e}"))
        .0;
    (text, model)
}

/// A run in which every wheel crosses the whole of the profiles' span
/// (−2 … 2 m, the generator's), starting 0.2 m before it, at 8 m/s or
/// faster: fast enough that the run lasts at most 200 rad of the fastest
/// oscillation (`omega`, rad/s; an overdamped root has no phase to lose). A stepper's phase error grows as its tolerance ×
/// ω·T, so this keeps "RK45 at 10⁻¹⁰ agrees to 10⁻⁷" a statement about the
/// two routes, not about how many periods a random stiff model packs in.
fn scenario_at(model: &Model, left: Vec<ProfileElement>, right: Vec<ProfileElement>, omega: f64) -> Scenario {
    let xs: Vec<f64> = model.rail_links().iter().map(|&l| model.links[l].at[0].value).collect();
    let (front, back) = xs.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(f, b), &x| (f.max(x), b.min(x)));
    let distance = 4.4 + front - back;
    let speed = (distance * omega / 200.0).max(8.0);
    let duration = distance / speed;
    Scenario {
        name: "random".to_owned(),
        speed,
        start: -2.2 - front,
        duration,
        step: duration / 200.0,
        left: RailProfile::new(left),
        right: RailProfile::new(right),
        parameters: Vec::new(),
    }
}

fn every_channel(model: &Model, system: &System) -> Option<Vec<Channel>> {
    static_equilibrium(model, system).ok().map(|statics| channels(model, &statics))
}

fn closed_form(
    system: &System,
    signals: &[Signal],
    grid: Grid,
    chosen: &[Channel],
) -> Option<(Response, f64)> {
    let basis = ModalBasis::new(system).ok()?;
    let response = Trajectory::new(&basis, signals, grid.end()).sample(grid, chosen);
    Some((response, basis.eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max)))
}

fn worst(reference: &Response, other: &Response) -> f64 {
    reference.compare(other).iter().map(|d| d.max_relative).fold(0.0, f64::max)
}

/// The same with the fastest oscillation of the model's modal basis.
fn scenario(model: &Model, left: Vec<ProfileElement>, right: Vec<ProfileElement>) -> Scenario {
    let omega = ModalBasis::new(&System::new(model))
        .map_or(0.0, |b| b.eigenvalues.iter().map(|l| l.im.abs()).fold(0.0, f64::max));
    scenario_at(model, left, right, omega)
}

/// A random model over random profiles with its closed-form response on
/// the run's grid: what the comparisons below start from.
struct Case {
    text: String,
    system: System,
    chosen: Vec<Channel>,
    run: Scenario,
    signals: Vec<Signal>,
    closed: Response,
    /// The largest |λ| of the modal basis.
    fastest: f64,
}

/// The case, or a rejection when the model has no static equilibrium or
/// the closed form refuses it (a nearly defective damped system).
fn case(
    file: &railmodal_model::ModelFile,
    left: Vec<ProfileElement>,
    right: Vec<ProfileElement>,
) -> Result<Case, TestCaseError> {
    let (text, model) = parse(file);
    let system = System::new(&model);
    let chosen = every_channel(&model, &system).ok_or_else(|| TestCaseError::reject("no statics"))?;
    let run = scenario(&model, left, right);
    let signals = run.signals(&model);
    let grid = Grid { step: run.step, count: run.sample_count() };
    let (closed, fastest) =
        closed_form(&system, &signals, grid, &chosen).ok_or_else(|| TestCaseError::reject("refused"))?;
    Ok(Case { text, system, chosen, run, signals, closed, fastest })
}

fn profiles() -> impl Strategy<Value = (Vec<ProfileElement>, Vec<ProfileElement>)> {
    (
        proptest::collection::vec(random::profile_element(), 1..3),
        proptest::collection::vec(random::profile_element(), 0..3),
    )
}

proptest! {
    #![proptest_config(random::config(24))]

    /// RK45 at tolerance 10⁻¹⁰ and the closed form agree on every channel to
    /// 10⁻⁷ of its peak, damped or not, through ramps, steps and wedges.
    #[test]
    fn closed_form_and_rk45_agree(file in random::model_file(random::Damping::Either), (left, right) in profiles()) {
        let Case { text, system, chosen, run, signals, closed, .. } = case(&file, left, right)?;
        let stepped = integrate(&system, &signals, &closed.times, &chosen, Method::Rk45 { tolerance: 1e-10 }).expect("integrates");
        let difference = worst(&closed, &stepped.response);
        prop_assert!(difference <= 1e-7, "largest relative difference {difference:e} for {run:?}\n{text}");
    }

    /// Newmark's observed order is 2 ± 0.2 on the DOF displacements (what
    /// the scheme integrates; the rates add interpolation terms of their
    /// own) with steps that resolve the fastest root (|λ|Δt ≤ 0.02, 0.01,
    /// 0.005: over the run's 200 rad the phase error stays below 0.01 rad,
    /// so the error is asymptotic), and far above rounding.
    #[test]
    fn newmark_is_second_order(file in random::model_file(random::Damping::Either), (left, right) in profiles()) {
        let Case { text, system, chosen, run, signals, closed, fastest } = case(&file, left, right)?;
        // A root a hundred thousand times faster than the run (a stiff
        // decay) would need millions of steps to be resolved: not here.
        prop_assume!(fastest * run.duration <= 1e4);
        let n = system.len();
        let error = |step: f64| {
            let stepped = integrate(&system, &signals, &closed.times, &chosen, Method::Newmark { step }).expect("integrates");
            closed.compare(&stepped.response)[..n].iter().map(|d| d.max_relative).fold(0.0, f64::max)
        };
        let coarse = (0.02 / fastest).min(run.step);
        let errors = [error(coarse), error(coarse / 2.0), error(coarse / 4.0)];
        prop_assume!(errors[2] > 1e-9);
        let order = (errors[1] / errors[2]).log2();
        prop_assert!((order - 2.0).abs() <= 0.2, "errors {errors:?}: observed order {order} for {run:?}\n{text}");
    }

    /// Undamped free vibration after a step conserves
    /// `E = ½ q'ᵀ M q' + ½ (q − q_s)ᵀ K (q − q_s)`: exactly (to rounding) in
    /// the closed form at any instant, and in Newmark at its step ends (the
    /// trapezoidal rule conserves the quadratic invariant of a linear system).
    #[test]
    fn undamped_free_vibration_conserves_energy(file in random::model_file(random::Damping::None), height in 0.001..0.05f64) {
        let (text, model) = parse(&file);
        let system = System::new(&model);
        let Some(every) = every_channel(&model, &system) else { return Err(TestCaseError::reject("no statics")) };
        let chosen: Vec<Channel> = every
            .into_iter()
            .filter(|c| matches!(c.subject, Subject::Dof(_)) && matches!(c.measure, Measure::Displacement | Measure::Velocity))
            .collect();
        let n = system.len();
        // One step on the left rail: every left wheel is past it after t₁.
        // Both rails step up at s = 0: every wheel is past it by `last`.
        let run = scenario(&model, vec![ProfileElement::Step { at: 0.0, height }], vec![ProfileElement::Step { at: 0.0, height }]);
        let signals = run.signals(&model);
        let last = signals.iter().flat_map(|s| s.knots().iter().map(|k| k.at)).fold(0.0, f64::max);
        prop_assert!(last > 0.0);
        let settled: Vec<f64> = signals.iter().map(|s| s.value(last)).collect();
        let rest = {
            let rhs = faer::Mat::from_fn(n, 1, |i, _| (0..settled.len()).map(|r| system.input_stiffness[(i, r)] * settled[r]).sum());
            let factor = system.stiffness.llt(faer::Side::Lower).expect("K > 0");
            faer::linalg::solvers::Solve::solve(&factor, &rhs)
        };
        let energy = |q: &[f64], v: &[f64]| {
            let quadratic = |m: &faer::Mat<f64>, x: &dyn Fn(usize) -> f64| {
                (0..n).map(|i| (0..n).map(|j| x(i) * m[(i, j)] * x(j)).sum::<f64>()).sum::<f64>()
            };
            0.5 * quadratic(&system.mass, &|i| v[i]) + 0.5 * quadratic(&system.stiffness, &|i| q[i] - rest[(i, 0)])
        };
        let times: Vec<f64> = (0..=200).map(|k| last + k as f64 * 0.005).collect();
        let basis = ModalBasis::new(&system).expect("undamped basis");
        let instants: Vec<_> = times.iter().map(|&t| railmodal_duhamel::Instant::at(t)).collect();
        let closed = Trajectory::new(&basis, &signals, *times.last().unwrap_or(&last)).evaluate(&instants, &chosen);
        let state = |response: &Response, row: usize| {
            let q: Vec<f64> = (0..n).map(|c| response.values[(row, c)]).collect();
            let v: Vec<f64> = (0..n).map(|c| response.values[(row, n + c)]).collect();
            energy(&q, &v)
        };
        let initial = state(&closed, 0);
        prop_assume!(initial > 0.0);
        for row in 0..times.len() {
            prop_assert!((state(&closed, row) - initial).abs() <= 1e-10 * initial, "closed form at t = {}", times[row]);
        }
        // Newmark: every sample is a step end (the last interval, from the
        // last breakpoint to the end, is cut into steps of 0.005/8).
        // Newmark's own energy after the last breakpoint (its transient
        // before it has its own truncation error) must stay put.
        let stepped = integrate(&system, &signals, &times, &chosen, Method::Newmark { step: 0.005 / 8.0 }).expect("integrates");
        let initial = state(&stepped.response, 0);
        for row in 0..times.len() {
            let value = state(&stepped.response, row);
            prop_assert!((value - initial).abs() <= 1e-9 * initial, "Newmark at t = {}: {value:e} vs {initial:e}\n{text}\n{run:?}", times[row]);
        }
    }

    /// A system with one stiffness entry perturbed by 1 % of its row and
    /// column's scale, `0.01 √(K_ii K_jj)`, is caught: its stepped response
    /// differs from the closed form of the true system by more than
    /// `verify`'s default tolerance (10⁻⁶ of a peak). (1 % of a coupling
    /// entry that is itself tiny would be no corruption at all.)
    #[test]
    fn a_corrupted_stiffness_entry_is_detected(file in random::model_file(random::Damping::Either), (left, right) in profiles(), pick in 0..1000usize) {
        let Case { system, chosen, signals, closed, .. } = case(&file, left, right)?;
        // Corrupt the coupling of two DOFs the track moves (a DOF it leaves at
        // rest cannot show anything wrong with it).
        let n = system.len();
        let peaks: Vec<f64> = (0..n).map(|c| closed.channel(c).iter().fold(0.0f64, |m, v| m.max(v.abs()))).collect();
        let moved: Vec<usize> = (0..n).filter(|&c| peaks[c] > 1e-9 && peaks[c] >= 0.1 * peaks.iter().fold(0.0f64, |m, &p| m.max(p))).collect();
        prop_assume!(!moved.is_empty());
        let (i, j) = (moved[pick % moved.len()], moved[(pick / moved.len()) % moved.len()]);
        let mut corrupted = system.clone();
        corrupted.stiffness[(i, j)] += 0.01 * (system.stiffness[(i, i)] * system.stiffness[(j, j)]).sqrt();
        // A corruption that leaves K without a Cholesky factor is caught
        // before a step is taken (the stepper finds no rest state): also
        // noticed, not missed.
        let Ok(stepped) = integrate(&corrupted, &signals, &closed.times, &chosen, Method::Rk45 { tolerance: 1e-10 }) else {
            return Ok(());
        };
        let difference = worst(&closed, &stepped.response);
        prop_assert!(difference > 1e-6, "K[{i}][{j}] + 1 % went unnoticed: {difference:e}");
    }
}

/// `verify` passes every wagon fixture with its defaults and fails (exit
/// status 1, the same JSON) when asked for more than the stepper can give.
#[test]
fn verify_passes_the_fixtures_and_exits_1_above_its_tolerance() {
    for (model, scenario) in
        [("wagon-C", "wedges-III"), ("wagon-D-damped", "wedges-IV"), ("spatial", "plate-wedge")]
    {
        let run =
            railmodal(["verify", &model_fixture(model), &scenario_fixture(scenario), "--format", "json"]);
        let value = json(&run);
        assert_eq!(value["passed"], true, "{model}: {}", run.stdout);
        let relative = value["max_relative_difference"].as_f64().expect("contract key");
        assert!(relative < 1e-7, "{model}: {relative:e}: the default tolerance keeps a margin of ten");
        assert!(value["max_abs_difference"].as_f64().expect("contract key") > 0.0);
        assert!(value["statistics"]["accepted_steps"].as_u64().expect("steps") > 100);
    }
    let strict = railmodal([
        "verify",
        &model_fixture("wagon-C"),
        &scenario_fixture("wedges-III"),
        "--tolerance",
        "1e-15",
    ]);
    assert_eq!(strict.status, Some(1), "{}", strict.stderr);
    assert!(strict.stdout.contains("ABOVE the tolerance"), "{}", strict.stdout);
    let newmark = railmodal([
        "verify",
        &model_fixture("quarter"),
        &scenario_fixture("plate-wedge"),
        "--method",
        "newmark",
        "--tolerance",
        "1e-3",
    ]);
    assert_eq!(newmark.status, Some(0), "{}", newmark.stdout);
    assert!(newmark.stdout.contains("newmark (average acceleration"), "{}", newmark.stdout);
}

/// A wrong sign in one entry of K is caught by the comparison `verify` makes.
#[test]
fn a_wrong_sign_in_one_matrix_entry_fails_verification() {
    let model = catalogue::model("wagon-D-damped");
    let run = catalogue::scenario("wedges-III", &model);
    let system = System::new(&model);
    let chosen = every_channel(&model, &system).expect("statics");
    let signals = run.signals(&model);
    let grid = Grid { step: run.step * 10.0, count: run.sample_count() / 10 };
    let (closed, _) = closed_form(&system, &signals, grid, &chosen).expect("basis");
    // body.bounce–body.pitch coupling (the load is off-centre).
    let (i, j) = (0, 2);
    assert!(system.stiffness[(i, j)] != 0.0);
    let mut wrong = system.clone();
    wrong.stiffness[(i, j)] = -wrong.stiffness[(i, j)];
    let stepped = integrate(&wrong, &signals, &closed.times, &chosen, Method::Rk45 { tolerance: 1e-11 })
        .expect("integrates");
    assert!(worst(&closed, &stepped.response) > 1e-3);
    let honest = integrate(&system, &signals, &closed.times, &chosen, Method::Rk45 { tolerance: 1e-11 })
        .expect("integrates");
    assert!(worst(&closed, &honest.response) < 1e-7);
}

/// `converge` shows Newmark's second order on the damped wagon.
#[test]
fn converge_shows_newmarks_order() {
    let run = railmodal([
        "converge",
        &model_fixture("quarter"),
        &scenario_fixture("plate-wedge"),
        "--format",
        "json",
        "--levels",
        "3",
    ]);
    let value = json(&run);
    let levels = value["levels"].as_array().expect("levels");
    assert_eq!(levels.len(), 3);
    for level in &levels[1..] {
        let order = level["observed_order"].as_f64().expect("order");
        assert!((order - 2.0).abs() < 0.1, "{order}");
    }
}

/// `converge` writes CSV with the observed order and draws its plot; `verify`
/// writes one CSV row per channel.
#[test]
fn converge_csv_and_plot_and_verify_csv() {
    let directory = crate::support::fresh_directory("converge-verify");
    let plot = directory.join("order.svg");
    let run = railmodal([
        "converge",
        &model_fixture("planar"),
        &scenario_fixture("plate-wedge"),
        "--format",
        "csv",
        "--levels",
        "3",
        "--plot",
        plot.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(
        lines[0],
        "step_s,max_relative_difference,observed_order,accepted_steps,rejected_steps,evaluations"
    );
    assert_eq!(lines.len(), 4);
    let order: f64 = lines[3].split(',').nth(2).expect("order").parse().expect("number");
    assert!((order - 2.0).abs() < 0.1, "{order}");
    let svg = std::fs::read_to_string(&plot).expect("plot written");
    assert!(svg.contains("error of newmark against the closed form"), "the plot's title");
    let csv =
        railmodal(["verify", &model_fixture("quarter"), &scenario_fixture("plate-wedge"), "--format", "csv"]);
    assert_eq!(csv.status, Some(0), "{}", csv.stderr);
    let rows: Vec<&str> = csv.stdout.lines().collect();
    assert_eq!(rows[0], "channel,unit,peak,max_abs_difference,max_relative_difference,time");
    assert!(rows.iter().any(|row| row.starts_with("plate.bounce,m,")));
    let bad = railmodal([
        "verify",
        &model_fixture("quarter"),
        &scenario_fixture("plate-wedge"),
        "--tolerance",
        "-1",
    ]);
    assert_eq!(bad.status, Some(2));
    assert!(bad.stderr.contains("--tolerance -1 must be a positive number"), "{}", bad.stderr);
}

/// Out-of-range stepper arguments are errors with exit status 2, before
/// any output.
#[test]
fn stepper_arguments_are_checked() {
    let (model, scenario) = (model_fixture("quarter"), scenario_fixture("plate-wedge"));
    let zero = railmodal(["verify", &model, &scenario, "--rk45-tolerance", "0"]);
    assert_eq!(zero.status, Some(2), "{}", zero.stderr);
    assert!(zero.stderr.contains("the RK45 tolerance 0e0 must be in (0, 1)"), "{}", zero.stderr);
    assert!(zero.stdout.is_empty());
    let step = railmodal(["verify", &model, &scenario, "--method", "newmark", "--step", "-0.001"]);
    assert_eq!(step.status, Some(2), "{}", step.stderr);
    assert!(step.stderr.contains("the Newmark step -1e-3 s must be positive"), "{}", step.stderr);
    let levels = railmodal(["converge", &model, &scenario, "--levels", "1"]);
    assert_eq!(levels.status, Some(2), "{}", levels.stderr);
    assert!(levels.stderr.contains("--levels 1 is out of range"), "{}", levels.stderr);
    let long = crate::support::write_temp(
        "long",
        "Scenario(name: \"long\", speed: 1.0, duration: 30.0, step: 1e-5, track: (left: [], right: []))",
    );
    let refused = railmodal(["verify", &model, long.to_str().expect("utf-8")]);
    assert_eq!(refused.status, Some(2), "{}", refused.stderr);
    assert!(refused.stderr.contains("verify integrates at most 2000000"), "{}", refused.stderr);
}

/// `verify` in both contact modes: one-sided (the default) compares the
/// two routes' lift-offs and touchdowns as well as the channels, and says
/// which mode it used.
#[test]
fn verify_compares_contact_events_in_one_sided_mode() {
    let run = railmodal([
        "verify",
        &model_fixture("wagon-B-damped"),
        &scenario_fixture("wedges-III"),
        "--format",
        "json",
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let value = json(&run);
    assert_eq!(value["contact"], "one-sided");
    let events = &value["events"];
    assert!(events["closed_form"].as_u64().expect("count") > 0, "{events}");
    assert_eq!(events["closed_form"], events["stepper"]);
    assert_eq!(events["matched"], true);
    assert!(events["max_time_difference"].as_f64().expect("difference") <= 1e-8, "{events}");
    let linear = railmodal([
        "verify",
        &model_fixture("wagon-B-damped"),
        &scenario_fixture("wedges-III"),
        "--contact",
        "linear",
        "--format",
        "json",
    ]);
    assert_eq!(linear.status, Some(0), "{}", linear.stderr);
    let value = json(&linear);
    assert_eq!(value["contact"], "linear");
    assert_eq!(value["events"]["closed_form"], 0);
    assert!(
        value["channels"]
            .as_array()
            .expect("channels")
            .iter()
            .all(|c| !c["name"].as_str().unwrap_or("").ends_with(":rise"))
    );
}

/// Random profiles whose heights are scaled to the model's largest static
/// spring compression (three times it at the generator's largest height),
/// so that drops lift wheels and rises throw them.
fn lifting(elements: Vec<ProfileElement>, scale: f64) -> Vec<ProfileElement> {
    let scale = |h: f64| h * scale;
    elements
        .into_iter()
        .map(|element| match element {
            ProfileElement::Wedge { start, length, height } => {
                ProfileElement::Wedge { start, length, height: scale(height) }
            }
            ProfileElement::Ramp { start, length, height } => {
                ProfileElement::Ramp { start, length, height: scale(height) }
            }
            ProfileElement::Step { at, height } => ProfileElement::Step { at, height: scale(height) },
            ProfileElement::Profile(points) => {
                ProfileElement::Profile(points.into_iter().map(|(s, h)| (s, scale(h))).collect())
            }
            // The generator writes no files.
            file @ ProfileElement::ProfileFile { .. } => file,
        })
        .collect()
}

/// Contact events as (time, wheel, lift-off?) in time order, ties within
/// 10⁻⁹ s by wheel (the routes may list simultaneous switches in either
/// order).
fn ordered(mut events: Vec<(f64, usize, bool)>) -> Vec<(f64, usize, bool)> {
    events.sort_by(|a, b| if (a.0 - b.0).abs() <= 1e-9 { a.1.cmp(&b.1) } else { a.0.total_cmp(&b.0) });
    events
}

proptest! {
    // Two random models in three are rejected (a wheel without static load,
    // tension at the start, nothing lifting): allow for it in long runs.
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 16, ..random::config(24) })]

    /// One-sided contact on random asymmetric models over random tracks
    /// (ramps, steps, wedges, profiles with jumps) that make wheels lift:
    /// the closed form and RK45 with event location (they share nothing but
    /// the assembled matrices, the signals and the wheels' rows) list the
    /// same lift-offs and touchdowns, at instants within 10⁻⁸ s, agree on
    /// every channel to 10⁻⁷ of its peak, and no wheel force is negative.
    /// RK45 runs at 10⁻¹²: a run with a hundred impacts carries the
    /// stepper's local error from flight to flight (on the worst case found
    /// its event instants were 1.2·10⁻⁸ s off at 10⁻¹⁰, 1.2·10⁻⁹ s at
    /// 10⁻¹¹ and 1.2·10⁻¹⁰ s at 10⁻¹², converging to the closed form's).
    #[test]
    fn one_sided_closed_form_and_rk45_agree(file in random::model_file(random::Damping::Either), (left, right) in profiles()) {
        let (text, model) = parse(&file);
        let system = System::new(&model);
        let Ok(statics) = static_equilibrium(&model, &system) else { return Err(TestCaseError::reject("no statics")) };
        let chosen = channels(&model, &statics);
        let wheels = railmodal_response::wheels(&model, &statics);
        // A wheel that carries no static load rests on its rail with zero
        // force: whether it is on or off is then decided by rounding, on
        // both routes alike.
        let heaviest = wheels.iter().map(|w| w.static_force).fold(0.0, f64::max);
        prop_assume!(wheels.iter().all(|w| w.static_force > 1e-3 * heaviest));
        let compression = wheels.iter().map(|w| w.free_deflection()).fold(0.0, f64::max);
        let factor = 3.0 * compression / 0.05;
        let run = scenario(&model, lifting(left, factor), lifting(right, factor));
        let signals = run.signals(&model);
        let grid = Grid { step: run.step, count: run.sample_count() };
        let Ok(basis) = ModalBasis::new(&system) else { return Err(TestCaseError::reject("refused")) };
        let Ok(trajectory) = Trajectory::one_sided(&basis, &system, &wheels, &signals, grid.end()) else {
            return Err(TestCaseError::reject("tension at the start, or a refused regime"));
        };
        prop_assume!(!trajectory.events().is_empty());
        let closed = trajectory.sample(grid, &chosen);
        let stepped = railmodal_timestep::integrate_contact(
            &system,
            &wheels,
            &signals,
            &closed.times,
            &chosen,
            Method::Rk45 { tolerance: 1e-12 },
            railmodal_response::ContactMode::OneSided,
        )
        .expect("integrates");
        let ours = ordered(
            trajectory
                .events()
                .iter()
                .filter(|e| e.time <= grid.end())
                .map(|e| (e.time, e.wheel, e.kind == railmodal_duhamel::ContactEventKind::LiftOff))
                .collect(),
        );
        let theirs = ordered(
            stepped.events.iter().map(|e| (e.time, e.wheel, e.kind == railmodal_timestep::EventKind::Lift)).collect(),
        );
        prop_assert_eq!(ours.len(), theirs.len(), "event counts for {:?}\n{}", run, text);
        for (a, b) in ours.iter().zip(&theirs) {
            prop_assert!(
                a.1 == b.1 && a.2 == b.2 && (a.0 - b.0).abs() <= 1e-8,
                "events {:?} vs {:?} for {:?}\n{}", a, b, run, text
            );
        }
        let difference = worst(&closed, &stepped.response);
        prop_assert!(difference <= 1e-7, "largest relative difference {difference:e} for {run:?}\n{text}");
        for (c, channel) in chosen.iter().enumerate() {
            if channel.measure == Measure::Force && wheels.iter().any(|w| channel.subject == Subject::Link(w.link)) {
                prop_assert!(closed.channel(c).iter().all(|&f| f >= 0.0), "{} negative", channel.name);
            }
        }
    }
}

/// Regression: a rail stepping up into flying damped wheels compresses
/// their dampers at once, and the impulse can throw the plate up faster
/// than the rail, so that the wheels leave the rail again at the same
/// instant. The closed form once kept them on the rail with a tensile
/// force (−33 kN on a random model) because a wheel switched by a jump was
/// not tested again at that instant.
#[test]
fn a_damper_impulse_throws_a_landing_wheel_off_again() {
    let link = |name: &str, y: f64, rail: &str| {
        format!(
            "Link(name: \"{name}\", at: (0.0, {y}), upper: \"plate\", lower: Rail({rail}), stiffness: 1e5, damping: 2.2e4)"
        )
    };
    let text = format!(
        "Model(name: \"plate\", bodies: [Body(name: \"plate\", dofs: [Bounce], mass: 1000.0, centre_of_mass: (0.0, 0.0, 0.0))],
         links: [{}, {}, {}, {}])",
        link("w1", 0.2, "Left"),
        link("w2", 0.3, "Left"),
        link("w3", -0.2, "Right"),
        link("w4", -0.3, "Right")
    );
    let model = Model::from_ron("plate.ron", &text).expect("model").0;
    let track = "[Step(at: 1.0, height: -0.05), Step(at: 1.02, height: 0.15)]";
    let scenario = Scenario::from_ron(
        "throw.ron",
        &format!("Scenario(name: \"throw\", speed: 1.0, duration: 1.5, step: 0.0005, track: (left: {track}, right: {track}))"),
        &model,
    )
    .expect("scenario")
    .0;
    let system = System::new(&model);
    let statics = static_equilibrium(&model, &system).expect("statics");
    let chosen = channels(&model, &statics);
    let wheels = railmodal_response::wheels(&model, &statics);
    let signals = scenario.signals(&model);
    let grid = Grid { step: scenario.step, count: scenario.sample_count() };
    let basis = ModalBasis::new(&system).expect("basis");
    let trajectory = Trajectory::one_sided(&basis, &system, &wheels, &signals, grid.end()).expect("run");
    let at_step: Vec<_> = trajectory.events().iter().filter(|e| e.time == 1.02).collect();
    assert_eq!(at_step.len(), 8, "each wheel lands and lifts at the step: {at_step:?}");
    let closed = trajectory.sample(grid, &chosen);
    for (c, channel) in chosen.iter().enumerate() {
        if channel.name.ends_with(":force") {
            assert!(closed.channel(c).iter().all(|&f| f >= 0.0), "{} negative", channel.name);
        }
    }
    let stepped = railmodal_timestep::integrate_contact(
        &system,
        &wheels,
        &signals,
        &closed.times,
        &chosen,
        Method::Rk45 { tolerance: 1e-10 },
        railmodal_response::ContactMode::OneSided,
    )
    .expect("integrates");
    assert_eq!(trajectory.events().len(), stepped.events.len());
    for (a, b) in trajectory.events().iter().zip(&stepped.events) {
        assert!((a.time - b.time).abs() <= 1e-8, "{a:?} vs {b:?}");
    }
    assert!(worst(&closed, &stepped.response) <= 1e-7);
}

/// Two wheels reaching track features at the same instant compute it by
/// different roundings: 12L meets a wedge at s = 0 at 0 + 6.6 − 3.8 = 2.8 s,
/// 11R one at s = 1.8 at 1.8 + 6.6 − 5.6 = 2.8000000000000007 s. Kept
/// apart, the two breakpoints made RK45's step collapse to 10⁻¹⁴ s ("the
/// requested tolerance 1e-10 cannot be met"), so `verify` failed for the
/// wrong reason; merged into one instant, both routes agree.
#[test]
fn verify_serves_wheels_reaching_features_within_rounding_of_each_other() {
    let text = std::fs::read_to_string(scenario_fixture("wedges-I")).expect("fixture");
    let right = text.find("right: [").expect("right rail");
    let at = right + text[right..].find("Wedge(start: 0.0").expect("right wedge");
    let edited = format!("{}Wedge(start: 1.8{}", &text[..at], &text[at + "Wedge(start: 0.0".len()..]);
    let scenario = crate::support::write_temp("coinciding-breakpoints", &edited);
    let run = railmodal([
        "verify",
        &model_fixture("wagon-damped"),
        scenario.to_str().expect("utf-8"),
        "--format",
        "json",
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let value = json(&run);
    assert_eq!(value["passed"], true);
    assert!(value["max_relative_difference"].as_f64().expect("figure") < 1e-7);
}

/// `converge` estimates its work before doing any: twelve levels of
/// Newmark from a fifth of the output step would take 10⁸ steps (it ran
/// 107 s before refusing); refused at once, saying why.
#[test]
fn converge_refuses_work_beyond_its_budget_before_starting() {
    let run = railmodal([
        "converge",
        &model_fixture("spatial"),
        &scenario_fixture("plate-wedge"),
        "--levels",
        "12",
    ]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("would take 1.02e8 Newmark steps over the 5 s record"), "{}", run.stderr);
    assert!(run.stderr.contains("help: give fewer --levels or a larger --start step"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
}

/// Regression (issue 26, item 8): `verify` of a vehicle at rest on a
/// constant cant reported a relative difference of 7024 and exit 1: its
/// velocities and accelerations are rounding on both routes, and one was
/// divided by the other. They are judged at the motion's own scale too (the
/// largest displacement times the fastest |λ|, or its square).
#[test]
fn verify_of_a_vehicle_at_rest_on_a_cant_agrees() {
    let scenario = crate::support::write_temp(
        "cant",
        "Scenario(name: \"cant\", speed: 10.0, start: 0.0, duration: 2.0, step: 0.01, \
         track: (left: [Step(at: -1000.0, height: 0.05)], right: []))",
    );
    let run = crate::support::railmodal([
        "verify",
        &crate::support::model_fixture("wagon-B-damped"),
        scenario.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status, Some(0), "{}{}", run.stdout, run.stderr);
}

/// The wheelset wagons over the first drops of case III (1.6 s: the
/// leading wheelset lands and leaves its rails dozens of times through the
/// stiff contact): the closed form and the independent stepper agree, both
/// with and without dampers. (Over the whole 30 s the chattering contacts
/// are chaotic, thousands of events, and `verify` says the stepper's error
/// then carries from impact to impact.)
#[test]
fn closed_form_and_stepper_agree_on_the_wheelsets_first_impacts() {
    let directory = crate::support::fresh_directory("wheelset-verify");
    let text = std::fs::read_to_string(railmodal_catalogue::scenario_path("wedges-III")).expect("scenario");
    let scenario = directory.join("first-drops.ron");
    std::fs::write(&scenario, text.replace("duration: 30.0,", "duration: 1.6,")).expect("write");
    for &stem in railmodal_catalogue::WHEELSETS {
        // At RK45's default 10⁻¹⁰ the undamped wheelsets' 168 impacts carry
        // the stepper's error to 2.6·10⁻⁶ of a velocity's peak; at 10⁻¹² the
        // two agree to 5·10⁻⁸ (the closed form's error does not fall so).
        let run = railmodal([
            "verify",
            &model_fixture(stem),
            scenario.to_str().expect("utf-8"),
            "--rk45-tolerance",
            "1e-12",
        ]);
        assert_eq!(run.status, Some(0), "{stem}: {}{}", run.stdout, run.stderr);
        assert!(run.stdout.contains("the two routes agree"), "{stem}: {}", run.stdout);
    }
}
