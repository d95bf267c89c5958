//! The closed form on the catalogue's fixtures and on random models:
//! grid independence, Newton's law for the whole vehicle, superposition,
//! time shift, and the physics of the source's measured cases.

use proptest::prelude::*;
use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue::{self as catalogue, random};
use railmodal_duhamel::{Grid, Instant, ModalBasis, Trajectory, wheel_contact};
use railmodal_model::{Model, Rail, RailProfile, Scenario};
use railmodal_response::{Channel, Measure, Subject, channels};

fn all_channels(model: &Model, system: &System) -> Vec<Channel> {
    channels(model, &static_equilibrium(model, system).expect("statics"))
}

fn largest(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// A value does not depend on how it was reached: on a 10 ms grid, on a
/// 1 ms grid (every tenth sample) and alone at its instant, every channel of
/// the damped and the undamped wagon crossing wedges agrees to 10⁻¹² of the
/// channel's peak (each path is a few roundings from the same exact formula).
#[test]
fn values_do_not_depend_on_the_grid_that_reaches_them() {
    for stem in ["wagon-B", "wagon-D-damped"] {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario("wedges-III", &model);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let chosen = all_channels(&model, &system);
        let fine = Grid { step: 0.001, count: 20_001 };
        let coarse = Grid { step: 0.01, count: 2_001 };
        let trajectory = Trajectory::new(&basis, &scenario.signals(&model), fine.end());
        let fine_response = trajectory.sample(fine, &chosen);
        let coarse_response = trajectory.sample(coarse, &chosen);
        let picked: Vec<usize> = (0..coarse.count).step_by(37).collect();
        let instants: Vec<Instant> = picked.iter().map(|&s| Instant::at(coarse_response.times[s])).collect();
        let alone = trajectory.evaluate(&instants, &chosen);
        for c in 0..chosen.len() {
            let peak = largest(fine_response.channel(c)).max(f64::MIN_POSITIVE);
            for s in 0..coarse.count {
                let (a, b) = (coarse_response.channel(c)[s], fine_response.channel(c)[10 * s]);
                assert!(
                    (a - b).abs() <= 1e-12 * peak,
                    "{stem} {} at t = {}: {a} vs {b}",
                    chosen[c].name,
                    s as f64 * 0.01
                );
            }
            for (row, &s) in picked.iter().enumerate() {
                let (a, b) = (alone.values[(row, c)], coarse_response.channel(c)[s]);
                assert!(
                    (a - b).abs() <= 1e-12 * peak,
                    "{stem} {} alone at t = {}: {a} vs {b}",
                    chosen[c].name,
                    s as f64 * 0.01
                );
            }
        }
    }
}

/// Newton's second law for the whole vehicle: the wheel forces (static +
/// dynamic, positive in compression) minus the weight equal Σ m ẅ over the
/// bodies, at every sample, to 10⁻¹⁰ of the weight (the forces are sums of
/// terms as large as k·h ≈ 0.3 of the weight; the acceleration route and the
/// force route share only the modal state).
#[test]
fn wheel_forces_balance_weight_and_inertia() {
    for stem in ["wagon-B", "wagon-D-damped", "spatial"] {
        let model = catalogue::model(stem);
        let scenario_stem = if stem == "spatial" { "plate-wedge" } else { "wedges-IV" };
        let scenario = catalogue::scenario(scenario_stem, &model);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let all = all_channels(&model, &system);
        let grid = Grid { step: scenario.step * 7.0, count: scenario.sample_count() / 7 };
        let trajectory = Trajectory::new(&basis, &scenario.signals(&model), grid.end());
        let response = trajectory.sample(grid, &all);
        let weight = model.total_mass() * model.gravity;
        let bounce_channels: Vec<(usize, f64)> = all
            .iter()
            .enumerate()
            .filter_map(|(c, channel)| match (channel.measure, channel.subject) {
                (Measure::Acceleration, Subject::Dof(dof))
                    if channel.name.ends_with(".bounce:acceleration") =>
                {
                    Some((c, model.bodies[model.dofs[dof].body].mass_properties.mass))
                }
                _ => None,
            })
            .collect();
        assert_eq!(bounce_channels.len(), model.bodies.len(), "{stem}: every body bounces");
        let wheel_forces: Vec<usize> = all
            .iter()
            .enumerate()
            .filter(|(_, channel)| {
                channel.measure == Measure::Force
                    && matches!(channel.subject, Subject::Link(link) if model.links[link].rail().is_some())
            })
            .map(|(c, _)| c)
            .collect();
        for s in 0..grid.count {
            let forces: f64 = wheel_forces.iter().map(|&c| response.channel(c)[s]).sum();
            let inertia: f64 = bounce_channels.iter().map(|&(c, mass)| mass * response.channel(c)[s]).sum();
            assert!(
                (forces - weight - inertia).abs() <= 1e-10 * weight,
                "{stem} at t = {}: Σ Q − W = {} but Σ m ẅ = {inertia}",
                response.times[s],
                forces - weight
            );
        }
    }
}

fn scenario_from(
    left: Vec<railmodal_model::ProfileElement>,
    right: Vec<railmodal_model::ProfileElement>,
    start: f64,
) -> Scenario {
    Scenario {
        name: "random".to_owned(),
        speed: 2.0,
        start,
        duration: 6.0,
        step: 0.01,
        left: RailProfile::new(left),
        right: RailProfile::new(right),
        parameters: Vec::new(),
    }
}

/// Channels without their constants (a force's preload), so that the
/// response is linear in the inputs.
fn linear_channels(model: &Model, system: &System) -> Vec<Channel> {
    all_channels(model, system)
        .into_iter()
        .map(|mut channel| {
            channel.row.constant = 0.0;
            channel
        })
        .collect()
}

fn elements() -> impl Strategy<Value = Vec<railmodal_model::ProfileElement>> {
    proptest::collection::vec(random::profile_element(), 0..3)
}

proptest! {
    #![proptest_config(random::config(48))]

    /// The response to two profiles added is the sum of the responses, to
    /// 10⁻¹¹·κ of the channel's peak (κ: the modal basis's condition number,
    /// which multiplies the rounding of the modal state), and 10⁻¹² of its
    /// row applied to the motion's scale (for channels zero but for rounding).
    #[test]
    fn responses_superpose(
        model in random::model(random::Damping::Either),
        first in (elements(), elements()),
        second in (elements(), elements()),
    ) {
        let system = System::new(&model);
        let basis = match ModalBasis::new(&system) { Ok(basis) => basis, Err(_) => return Err(TestCaseError::reject("refused")) };
        let chosen = linear_channels(&model, &system);
        let both = scenario_from(
            first.0.iter().chain(&second.0).cloned().collect(),
            first.1.iter().chain(&second.1).cloned().collect(),
            -3.0,
        );
        let one = scenario_from(first.0.clone(), first.1.clone(), -3.0);
        let other = scenario_from(second.0.clone(), second.1.clone(), -3.0);
        let grid = Grid { step: both.step, count: both.sample_count() };
        let respond = |scenario: &Scenario| Trajectory::new(&basis, &scenario.signals(&model), grid.end()).sample(grid, &chosen);
        let (sum, a, b) = (respond(&both), respond(&one), respond(&other));
        let peak_of = |c: usize| largest(sum.channel(c)).max(largest(a.channel(c))).max(largest(b.channel(c)));
        let heights = [&both, &one, &other]
            .iter()
            .flat_map(|scenario| scenario.signals(&model))
            .flat_map(|signal| signal.knots().iter().flat_map(|k| [k.before.abs(), k.after.abs()]).collect::<Vec<_>>())
            .fold(0.0f64, f64::max);
        let motion = (0..chosen.len())
            .filter(|&c| chosen[c].measure == Measure::Displacement && matches!(chosen[c].subject, Subject::Dof(_)))
            .map(peak_of)
            .fold(heights, f64::max);
        let fastest = basis.eigenvalues.iter().map(|l| l.norm()).fold(0.0f64, f64::max);
        for c in 0..chosen.len() {
            // A channel far smaller than the others of its measure (or zero
            // by the model's structure) holds rounding of the whole
            // response: judged with `Response::compare`'s floors.
            let family = |same_unit: bool| {
                (0..chosen.len())
                    .filter(|&o| chosen[o].measure == chosen[c].measure && (!same_unit || chosen[o].unit == chosen[c].unit))
                    .map(peak_of)
                    .fold(0.0f64, f64::max)
            };
            let peak = peak_of(c)
                .max(railmodal_response::PEAK_FLOOR * family(true))
                .max(railmodal_response::MEASURE_FLOOR * family(false));
            // Besides: the rounding a channel holds when it is zero by
            // structure or by the run (a vehicle left at rest on a step it
            // met before t = 0 has velocities of pure rounding), 10⁻¹² of
            // its row applied to the motion's scale S (the largest DOF
            // displacement or rail height) and rates ωS, ω²S (ω the fastest
            // root); a modal expansion rounds to about 10⁻¹⁴ of that.
            // Regressions: a roll of 4·10⁻¹⁷ rad beside rolls of 5·10⁻⁴ rad
            // differed by 2·10⁻¹⁷, and a bounce velocity of 2·10⁻¹⁶ m/s by
            // 3·10⁻¹⁷, both far over 10⁻¹¹ of their floors.
            let row = &chosen[c].row;
            let weight = |coefficients: &[f64], scale: f64| coefficients.iter().map(|a| a.abs()).sum::<f64>() * scale;
            let rounding = 1e-12
                * (weight(&row.displacement, motion)
                    + weight(&row.velocity, fastest * motion)
                    + weight(&row.acceleration, fastest * fastest * motion)
                    + weight(&row.input, motion)
                    + weight(&row.input_rate, fastest * motion));
            for s in 0..grid.count {
                let difference = sum.channel(c)[s] - a.channel(c)[s] - b.channel(c)[s];
                prop_assert!(
                    difference.abs() <= 1e-11 * basis.condition.max(1.0) * peak + rounding,
                    "{} at t = {}: difference {difference:e}, peak {peak:e} (own {:e}, κ {})", chosen[c].name, sum.times[s], peak_of(c), basis.condition
                );
            }
        }
    }

    /// Delaying the track (the vehicle starting further back) delays the
    /// response: r_delayed(t + d) = r(t), with every breakpoint after t = 0.
    #[test]
    fn delaying_the_track_delays_the_response(
        model in random::model(random::Damping::Either),
        profile in (elements(), elements()),
        delay in 0.05..1.5f64,
    ) {
        let system = System::new(&model);
        let basis = match ModalBasis::new(&system) { Ok(basis) => basis, Err(_) => return Err(TestCaseError::reject("refused")) };
        let chosen = linear_channels(&model, &system);
        // Wheels stand within ±6 m of the origin and profiles start after
        // s = −2: starting at −9 puts every breakpoint after t = 0.
        let original = scenario_from(profile.0.clone(), profile.1.clone(), -9.0);
        let delayed = scenario_from(profile.0.clone(), profile.1.clone(), -9.0 - original.speed * delay);
        let times: Vec<f64> = (0..120).map(|i| i as f64 * 0.04).collect();
        let end = 5.0 + delay;
        let first = Trajectory::new(&basis, &original.signals(&model), end)
            .evaluate(&times.iter().map(|&t| Instant::at(t)).collect::<Vec<_>>(), &chosen);
        let second = Trajectory::new(&basis, &delayed.signals(&model), end)
            .evaluate(&times.iter().map(|&t| Instant::at(t + delay)).collect::<Vec<_>>(), &chosen);
        for c in 0..chosen.len() {
            let column: Vec<f64> = (0..times.len()).map(|row| first.values[(row, c)]).collect();
            let peak = largest(&column);
            for row in 0..times.len() {
                let (a, b) = (first.values[(row, c)], second.values[(row, c)]);
                // The shifted times and breakpoints differ by rounding (ε·t),
                // which a channel's rate turns into a difference: allow
                // 10⁻⁹ of the peak (ω up to 10⁴ rad/s in random models).
                prop_assert!((a - b).abs() <= 1e-9 * basis.condition.max(1.0) * peak + 1e-300,
                    "{} at t = {}: {a:e} vs {b:e}", chosen[c].name, times[row]);
            }
        }
    }
}

fn forces_of_wheels(model: &Model, system: &System) -> Vec<Channel> {
    all_channels(model, system)
        .into_iter()
        .filter(|c| {
            c.measure == Measure::Force
                && matches!(c.subject, Subject::Link(l) if model.links[l].rail().is_some())
        })
        .collect()
}

/// The source's measured cases A-I, A-IV, B-III, D-I, D-IV give plausible
/// physics: every wheel is unloaded by the wedges and loses contact exactly
/// when its force goes below zero; load B (both units on the right) leaves
/// the left wheels less loaded, and they unload relatively more and lose
/// contact first. (The drop itself: see the next test.)
#[test]
fn the_measured_cases_behave_like_the_wagon() {
    for (stem, scenario_stem) in [
        ("wagon-A", "wedges-I"),
        ("wagon-A", "wedges-IV"),
        ("wagon-B", "wedges-III"),
        ("wagon-D", "wedges-I"),
        ("wagon-D", "wedges-IV"),
    ] {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario(scenario_stem, &model);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let grid = Grid { step: scenario.step, count: scenario.sample_count() };
        let trajectory = Trajectory::new(&basis, &scenario.signals(&model), grid.end());
        let forces = forces_of_wheels(&model, &system);
        let contact = wheel_contact(&trajectory, grid, &forces);
        assert_eq!(contact.len(), 8, "{stem}");
        for (wheel, force) in contact.iter().zip(&forces) {
            // Each summary names its rail link by index, in the order given.
            assert_eq!(Subject::Link(wheel.link), force.subject, "{stem}: {}", wheel.channel);
            assert_eq!(wheel.channel, format!("{}:force", model.links[wheel.link].name));
            assert!(
                wheel.static_force > 0.0 && wheel.minimum_force < wheel.static_force,
                "{stem}: {wheel:?}"
            );
            let ratio = wheel.unloading_ratio.expect("loaded wheel");
            assert!(ratio > 0.0, "{stem} {scenario_stem} {}: the wedge must unload the wheel", wheel.channel);
            assert_eq!(
                wheel.losses.is_empty(),
                ratio < 1.0,
                "{stem} {}: losses iff ΔQ/Q₀ ≥ 1",
                wheel.channel
            );
        }
        if stem == "wagon-B" {
            // Left wheels carry less and unload relatively more.
            let side = |rail: Rail| {
                contact.iter().filter(|w| model.links[w.link].rail() == Some(rail)).collect::<Vec<_>>()
            };
            let (left, right) = (side(Rail::Left), side(Rail::Right));
            assert_eq!((left.len(), right.len()), (4, 4), "four wheels on each rail");
            let left_ratio = left.iter().map(|w| w.unloading_ratio.unwrap_or(0.0)).fold(0.0, f64::max);
            let right_ratio = right.iter().map(|w| w.unloading_ratio.unwrap_or(0.0)).fold(0.0, f64::max);
            assert!(
                left.iter().zip(&right).all(|(l, r)| l.static_force < r.static_force),
                "B loads the right wheels"
            );
            assert!(left_ratio > right_ratio, "B-III: left ΔQ/Q₀ {left_ratio} ≤ right {right_ratio}");
            let first_loss = |wheels: &[&railmodal_duhamel::WheelContact]| {
                wheels
                    .iter()
                    .flat_map(|w| w.losses.first().map(|loss| loss.start))
                    .fold(f64::INFINITY, f64::min)
            };
            assert!(first_loss(&left) < first_loss(&right), "B-III: the left wheels lose contact first");
        }
    }
}

/// The wedge's drop is visible as it should be: undamped, the velocity is
/// continuous and only its slope (the acceleration) jumps; damped, the
/// velocity itself jumps (the dampers' impulse). Case A-I, the leading
/// wheelset's drop at t = 1.5 s, on the leading bogie's bounce.
#[test]
fn the_wedge_drop_changes_the_slope_undamped_and_the_velocity_damped() {
    for (stem, damped) in [("wagon-A", false), ("wagon-A-damped", true)] {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario("wedges-I", &model);
        let system = System::new(&model);
        let basis = ModalBasis::new(&system).expect("basis");
        let chosen: Vec<Channel> = all_channels(&model, &system)
            .into_iter()
            .filter(|c| c.name.starts_with("bogie-1.bounce"))
            .collect();
        assert_eq!(chosen.len(), 3, "displacement, velocity, acceleration");
        let trajectory = Trajectory::new(&basis, &scenario.signals(&model), 3.0);
        let limits = trajectory.evaluate(&[Instant::before(1.5), Instant::at(1.5)], &chosen);
        let jump = |c: usize| limits.values[(1, c)] - limits.values[(0, c)];
        let scale = |c: usize| limits.values[(0, c)].abs().max(limits.values[(1, c)].abs());
        assert!(jump(0).abs() <= 1e-14, "{stem}: the displacement is continuous");
        if damped {
            // 2 wheels × 5 kN·s/m × 0.03 m into the 2200 kg bogie.
            let expected = -2.0 * 5000.0 * 0.03
                / model.bodies[model.body_index("bogie-1").expect("bogie")].mass_properties.mass;
            assert!(
                (jump(1) - expected).abs() <= 1e-12 * expected.abs(),
                "{stem}: velocity jump {}",
                jump(1)
            );
        } else {
            assert!(jump(1).abs() <= 1e-12 * scale(1).max(1e-3), "{stem}: velocity jumps by {}", jump(1));
            // M⁻¹ Ke Δh: the two primary springs (0.9 MN/m) lose 0.03 m each.
            let expected = -2.0 * 0.9e6 * 0.03
                / model.bodies[model.body_index("bogie-1").expect("bogie")].mass_properties.mass;
            assert!(
                (jump(2) - expected).abs() <= 1e-9 * expected.abs(),
                "{stem}: acceleration jump {} ≠ {expected}",
                jump(2)
            );
        }
    }
}

/// The wheels' contact summary does not depend on the grid: on a 10 ms grid
/// (seven samples per period of the fastest mode) the smallest force, when
/// it occurs, and every interval of lost contact are those of the 1 ms grid,
/// because each sampled minimum is refined on the exact response.
#[test]
fn wheel_contact_is_found_between_samples() {
    let model = catalogue::model("wagon-B");
    let scenario = catalogue::scenario("wedges-III", &model);
    let system = System::new(&model);
    let basis = ModalBasis::new(&system).expect("basis");
    let forces = forces_of_wheels(&model, &system);
    let trajectory = Trajectory::new(&basis, &scenario.signals(&model), 10.0);
    let fine = wheel_contact(&trajectory, Grid { step: 0.001, count: 10_001 }, &forces);
    let coarse = wheel_contact(&trajectory, Grid { step: 0.01, count: 1_001 }, &forces);
    for (f, c) in fine.iter().zip(&coarse) {
        let scale = f.static_force;
        assert!(
            (f.minimum_force - c.minimum_force).abs() <= 1e-9 * scale,
            "{}: {} vs {}",
            f.channel,
            f.minimum_force,
            c.minimum_force
        );
        assert!(
            (f.time_of_minimum - c.time_of_minimum).abs() <= 1e-6,
            "{}: at {} vs {}",
            f.channel,
            f.time_of_minimum,
            c.time_of_minimum
        );
        assert_eq!(f.losses.len(), c.losses.len(), "{}: {:?} vs {:?}", f.channel, f.losses, c.losses);
        for (a, b) in f.losses.iter().zip(&c.losses) {
            assert!(
                (a.start - b.start).abs() <= 1e-9 && (a.end - b.end).abs() <= 1e-9,
                "{}: {a:?} vs {b:?}",
                f.channel
            );
        }
    }
    assert!(fine.iter().any(|w| w.losses.len() > 1), "B-III loses contact repeatedly");
}
