//! The closed form against an independent augmented-matrix exponential
//! (`reference`), on the damped models where an eigenvector route is
//! hardest: heavily overdamped plates whose slow roots crowd together,
//! proportional damping whose slow roots all sit near −1, and the light
//! damping of the fixtures. Every displacement agrees to 10⁻⁹ of the
//! motion's peak (issue 25's goal); the reference works in double-double
//! and is good to far below that (see its module), so a failure is
//! railmodal's. (An f64 reference was not: on stiff, heavily damped random
//! models it was up to 10⁻⁸ of the peak off where 45-digit mpmath put the
//! closed form within 4·10⁻¹⁵, and the proportional-damping property test
//! failed on such draws by chance.)

use crate::reference;

use proptest::prelude::*;
use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue::{self as catalogue, random};
use railmodal_duhamel::{DuhamelError, Instant, ModalBasis, Trajectory};
use railmodal_model::{Model, ProfileElement, RailProfile, Scenario};
use railmodal_response::{Channel, Measure, Subject, channels};

/// The plate of the source's quarter model with bounce, roll and pitch on
/// four corner links: stiffness and damping per corner.
fn plate(corners: [(f64, f64); 4]) -> Model {
    let at = [(0.35, 0.2, "Left"), (-0.35, 0.2, "Left"), (-0.35, -0.2, "Right"), (0.35, -0.2, "Right")];
    let links: Vec<String> = at
        .iter()
        .zip(corners)
        .enumerate()
        .map(|(index, (&(x, y, rail), (k, b)))| {
            format!(
                "Link(name: \"k{}\", at: ({x}, {y}), upper: \"plate\", lower: Rail({rail}), stiffness: {k:e}, damping: {b:e})",
                index + 1
            )
        })
        .collect();
    let text = format!(
        "Model(name: \"plate\", bodies: [Body(name: \"plate\", dofs: [Bounce, Roll, Pitch], mass: 20.0, \
         centre_of_mass: (0.02, -0.01, 0.1), inertia: (jx: 0.417, jy: 1.067))], links: [{}])",
        links.join(", ")
    );
    Model::from_ron("plate.ron", &text).expect("a valid plate").0
}

/// A drop of both diagonals: the front-left and rear-right corners meet a
/// 10 mm step down at different instants, then a ramp back up.
fn diagonals(model: &Model) -> Scenario {
    let text = "Scenario(name: \"diagonals\", speed: 1.0, start: -0.5, duration: 3.0, step: 0.001, track: (\
                left: [Step(at: 0.0, height: -0.01), Ramp(start: 1.2, length: 0.3, height: 0.01)], \
                right: [Step(at: 0.4, height: -0.01), Ramp(start: 1.9, length: 0.3, height: 0.01)]))";
    Scenario::from_ron("diagonals.ron", text, model).expect("a valid scenario").0
}

fn displacement_channels(model: &Model, system: &System) -> Vec<Channel> {
    let all = channels(model, &static_equilibrium(model, system).expect("statics"));
    (0..system.len())
        .map(|dof| {
            all.iter()
                .find(|channel| {
                    channel.subject == Subject::Dof(dof) && channel.measure == Measure::Displacement
                })
                .expect("a displacement channel per DOF")
                .clone()
        })
        .collect()
}

/// The largest difference between the closed form and the reference over
/// `samples` instants, relative to the motion's peak (the largest |q|
/// over every DOF).
fn worst_difference(model: &Model, scenario: &Scenario, samples: usize) -> (f64, ModalBasis) {
    try_worst_difference(model, scenario, samples).expect("a basis")
}

/// [`worst_difference`], or the basis's refusal.
fn try_worst_difference(
    model: &Model,
    scenario: &Scenario,
    samples: usize,
) -> Result<(f64, ModalBasis), DuhamelError> {
    let system = System::new(model);
    let basis = ModalBasis::new(&system)?;
    let signals = scenario.signals(model);
    let end = scenario.duration;
    let times: Vec<f64> = (0..samples).map(|s| end * s as f64 / (samples - 1) as f64).collect();
    let chosen = displacement_channels(model, &system);
    let trajectory = Trajectory::new(&basis, &signals, end);
    let instants: Vec<Instant> = times.iter().map(|&t| Instant::at(t)).collect();
    let closed = trajectory.evaluate(&instants, &chosen);
    let exact = reference::displacements(&system, &signals, &times);
    // The motion's peak: every DOF's, a radian counted as a metre (the
    // bodies are metres across, so a rotation's rounding is a length's
    // over the lever arm). A track that reaches no wheel leaves no motion:
    // then the closed form must be zero to a picometre (or picoradian).
    let peak = exact.iter().flatten().fold(0.0f64, |most, value| most.max(value.abs())).max(1e-12);
    let mut worst: f64 = 0.0;
    for (dof, channel) in chosen.iter().enumerate() {
        for (row, values) in exact.iter().enumerate() {
            let difference = (closed.values[(row, dof)] - values[dof]).abs() / peak;
            assert!(difference.is_finite(), "{} at t = {}", channel.name, times[row]);
            worst = worst.max(difference);
        }
    }
    Ok((worst, basis))
}

/// Issue 25: a heavily overdamped plate (b = 3·10⁴ N·s/m on k = 2000 N/m)
/// has three slow real roots within 4·10⁻⁷ of each other; the closed form
/// merged them into one triple root and was off by 3.6·10⁻⁷ of the peak.
/// Equal corners make the damping proportional (B = 15 K): classical.
#[test]
fn a_heavily_overdamped_plate_is_exact() {
    for damping in [3e4, 1e4] {
        let model = plate([(2000.0, damping); 4]);
        let (worst, basis) = worst_difference(&model, &diagonals(&model), 301);
        assert!(basis.classical, "b = {damping}: proportional damping is classical");
        assert!(worst <= 1e-9, "b = {damping}: {worst:e} of the peak");
    }
}

/// The same plate with unequal corners: non-proportional, still heavily
/// overdamped. With corners that differ by 10⁻⁴ the three slow roots lie
/// within 10⁻⁵ of each other (of 10⁻⁸ of the fast roots' size), which the
/// general route merged into one triple root (3·10⁻⁷ of the peak off);
/// their eigenvectors are well conditioned, so they must stay apart.
#[test]
fn an_overdamped_plate_with_unequal_corners_is_exact() {
    for corners in [
        [(2000.0, 3e4), (2100.0, 2.9e4), (1900.0, 3.1e4), (2050.0, 3.05e4)],
        [(2000.0, 3e4), (2000.0, 3.0003e4), (2000.0, 2.9997e4), (2000.0, 3.00015e4)],
    ] {
        let model = plate(corners);
        let (worst, basis) = worst_difference(&model, &diagonals(&model), 301);
        assert!(!basis.classical, "unequal corners couple the modes");
        assert_eq!(basis.merged_spread, 0.0, "distinct roots stay distinct");
        assert!(worst <= 1e-9, "{corners:?}: {worst:e} of the peak");
    }
}

/// The wagon with B = 1.0·K (every link's damping equal to its stiffness):
/// proportional damping, refused before as "defective, condition number
/// inf"; now classical and exact.
#[test]
fn the_wagon_with_proportional_damping_is_exact() {
    let text = catalogue::model_text("wagon");
    let text = text
        .replace("stiffness: \"k_s\"", "stiffness: \"k_s\", damping: \"k_s\"")
        .replace("stiffness: \"k_p\"", "stiffness: \"k_p\", damping: \"k_p\"");
    let model = Model::from_ron("proportional.ron", &text).expect("valid").0;
    assert!(System::new(&model).is_damped());
    let scenario = catalogue::scenario("wedges-III", &model);
    let shortened = Scenario { duration: 3.0, ..scenario };
    let (worst, basis) = worst_difference(&model, &shortened, 601);
    assert!(basis.classical);
    assert!(worst <= 1e-9, "{worst:e} of the peak");
}

/// The light damping of the fixtures, on the general route.
#[test]
fn the_damped_fixtures_are_exact() {
    for (stem, scenario) in [("spatial", "plate-wedge"), ("wagon-D-damped", "wedges-I")] {
        let model = catalogue::model(stem);
        let scenario = catalogue::scenario(scenario, &model);
        let shortened = Scenario { duration: scenario.duration.min(4.0), ..scenario };
        let (worst, _) = worst_difference(&model, &shortened, 801);
        assert!(worst <= 1e-9, "{stem}: {worst:e} of the peak");
    }
}

/// A random scenario over `elements` per rail: 2 s at 1.3 m/s from −1 m.
fn random_scenario(left: Vec<ProfileElement>, right: Vec<ProfileElement>) -> Scenario {
    Scenario {
        name: "random".to_owned(),
        speed: 1.3,
        start: -1.0,
        duration: 2.0,
        step: 0.01,
        left: RailProfile::new(left),
        right: RailProfile::new(right),
        parameters: Vec::new(),
    }
}

proptest! {
    #![proptest_config(random::config(24))]

    /// Random asymmetric models, damped or not, over random tracks: the
    /// closed form agrees with the independent exponential to 10⁻⁹ of the
    /// motion's peak, or the basis is refused with its reason (a defective
    /// or too ill-conditioned damped basis) — never a wrong number.
    #[test]
    fn random_models_are_exact_or_refused(
        model in random::model(random::Damping::Either),
        left in proptest::collection::vec(random::profile_element(), 1..3),
        right in proptest::collection::vec(random::profile_element(), 0..3),
    ) {
        let scenario = random_scenario(left, right);
        match try_worst_difference(&model, &scenario, 101) {
            Ok((worst, _)) => prop_assert!(worst <= 1e-9, "{worst:e} of the peak"),
            Err(error) => prop_assert!(matches!(error, DuhamelError::Defective { .. }), "{error}"),
        }
    }

    /// The same models with every link's damping β times its stiffness, β
    /// from 10⁻⁶ to 10 (proportional, ζ = βω/2 from about 10⁻⁵ to
    /// thousands across the modes):
    /// classical, and exact to 10⁻⁹ of the peak.
    #[test]
    fn proportionally_damped_random_models_are_classical_and_exact(
        mut file in random::model_file(random::Damping::None),
        exponent in -6.0..1.0f64,
        left in proptest::collection::vec(random::profile_element(), 1..3),
    ) {
        let beta = 10f64.powf(exponent);
        for link in &mut file.links {
            if let railmodal_model::Num::Value(stiffness) = link.stiffness {
                link.damping = railmodal_model::Num::Value(beta * stiffness);
            }
        }
        let model = Model::from_ron("proportional", &railmodal_model::to_ron(&file)).expect("valid").0;
        let scenario = random_scenario(left, Vec::new());
        match try_worst_difference(&model, &scenario, 101) {
            Ok((worst, basis)) => {
                prop_assert!(basis.classical, "B = {beta:e} K is classical");
                prop_assert!(worst <= 1e-9, "β = {beta:e}: {worst:e} of the peak");
            }
            // A mode within rounding of critical damping: one eigenvector
            // for a double root, refused with the condition number.
            Err(error) => prop_assert!(matches!(error, DuhamelError::Defective { .. }), "{error}"),
        }
    }
}

/// Bodies bouncing on their own rail links at x = 0, −0.7, −1.4, …, body i
/// with mass `m·(1 + δᵢ)`, stiffness `kᵢ` and damping ratio ζᵢ, and, when
/// `coupling` is not zero, a damped link of that stiffness (and of damping
/// `coupling` / 100 s) between the first two: the roots are chosen by
/// construction, each uncoupled body's the two of `mᵢλ² + bᵢλ + kᵢ = 0`.
fn bodies_by_construction(bodies: &[(f64, f64, f64)], coupling: f64) -> Model {
    let mut parts = Vec::new();
    let mut links = Vec::new();
    for (i, &(mass, stiffness, zeta)) in bodies.iter().enumerate() {
        let x = -0.7 * i as f64;
        let damping = 2.0 * zeta * (stiffness * mass).sqrt();
        parts.push(format!(
            "Body(name: \"b{i}\", dofs: [Bounce], mass: {mass:e}, centre_of_mass: ({x}, 0.0, 0.5))"
        ));
        links.push(format!(
            "Link(name: \"w{i}\", at: ({x}, 0.0), upper: \"b{i}\", lower: Rail(Left), stiffness: {stiffness:e}, damping: {damping:e})"
        ));
    }
    if coupling > 0.0 {
        links.push(format!(
            "Link(name: \"c\", at: (-0.35, 0.0), upper: \"b1\", lower: Body(\"b0\"), stiffness: {coupling:e}, damping: {:e})",
            coupling / 100.0
        ));
    }
    let text = format!(
        "Model(name: \"constructed\", bodies: [{}], links: [{}])",
        parts.join(", "),
        links.join(", ")
    );
    Model::from_ron("constructed.ron", &text).unwrap_or_else(|errors| panic!("{errors}\n{text}")).0
}

/// The closed form agrees with the reference to 10⁻⁹ of the motion's peak
/// or no worse than the accuracy the record states, or the basis is
/// refused with its reason: never a wrong number.
fn exact_within_stated_or_refused(model: &Model, scenario: &Scenario) -> Result<(), TestCaseError> {
    match try_worst_difference(model, scenario, 101) {
        Ok((worst, basis)) => {
            let stated = basis.phase_accuracy(scenario.duration);
            prop_assert!(worst <= stated.max(1e-9), "{worst:e} of the peak, phases to {stated:e}");
        }
        Err(error) => prop_assert!(matches!(error, DuhamelError::Defective { .. }), "{error}"),
    }
    Ok(())
}

/// A body's two roots of `m λ² + b λ + k`, written out: a pair (Im > 0
/// kept) or two real roots, the larger first and the smaller as their
/// product over it (no cancellation).
fn body_roots(mass: f64, stiffness: f64, zeta: f64) -> Vec<faer::c64> {
    let omega = (stiffness / mass).sqrt();
    if zeta < 1.0 {
        vec![faer::c64::new(-zeta * omega, omega * (1.0 - zeta * zeta).sqrt())]
    } else {
        let fast = -omega * (zeta + (zeta * zeta - 1.0).sqrt());
        vec![faer::c64::new(fast, 0.0), faer::c64::new(omega * omega / fast, 0.0)]
    }
}

proptest! {
    #![proptest_config(random::config(48))]

    /// Issue 25, item 6: roots chosen by construction — bodies whose masses
    /// differ by 10⁻¹² to 10⁻³ (clustered and repeated roots, real and
    /// complex), ζ from 10⁻⁷ to 10³ (not within 10⁻³ of critical, where the
    /// double root's single eigenvector is the documented refusal), and
    /// stiffnesses 10³ to 10¹⁵ N/m (ratios to 10¹²): every damped root of
    /// `modes` is its body's, written out, within its stated bound and to
    /// 10⁻⁹ relative (its decay rate too).
    #[test]
    fn roots_chosen_by_construction_are_found_within_their_bounds(
        count in 2usize..5,
        spread in -12.0..-3.0f64,
        zeta_exponent in proptest::collection::vec(-7.0..3.0f64, 4),
        stiffness_exponent in proptest::collection::vec(3.0..15.0f64, 4),
        repeated in proptest::bool::ANY,
    ) {
        let bodies: Vec<(f64, f64, f64)> = (0..count)
            .map(|i| {
                // Repeated: one body copied; else each a spread apart.
                let (zeta, stiffness) = if repeated {
                    (10f64.powf(zeta_exponent[0]), 10f64.powf(stiffness_exponent[0]))
                } else {
                    (10f64.powf(zeta_exponent[i]), 10f64.powf(stiffness_exponent[i]))
                };
                (10.0 * (1.0 + i as f64 * 10f64.powf(spread)), stiffness, zeta)
            })
            .collect();
        prop_assume!(bodies.iter().all(|&(_, _, zeta)| (zeta - 1.0).abs() > 1e-3));
        let model = bodies_by_construction(&bodies, 0.0);
        let damped = railmodal_modal::damped_modes(&System::new(&model)).expect("damped modes");
        let mut expected: Vec<faer::c64> =
            bodies.iter().flat_map(|&(mass, stiffness, zeta)| body_roots(mass, stiffness, zeta)).collect();
        prop_assert_eq!(damped.len(), expected.len());
        for mode in &damped {
            let (index, error) = expected
                .iter()
                .enumerate()
                .map(|(index, root)| (index, (mode.eigenvalue - root).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a root left");
            let root = expected.remove(index);
            // The written-out root is itself a few roundings from exact.
            let own = 8.0 * f64::EPSILON * root.norm();
            prop_assert!(error <= 1e-9 * root.norm(), "λ {} for {root}", mode.eigenvalue);
            prop_assert!(error <= mode.eigenvalue_error + own, "λ {} for {root}: {error:e} > bound {:e}", mode.eigenvalue, mode.eigenvalue_error);
            prop_assert!((mode.eigenvalue.re - root.re).abs() <= 1e-9 * root.re.abs() + own, "Re λ {} for {root}", mode.eigenvalue.re);
        }
    }

    /// The same construction with the first two bodies coupled by a damped
    /// link (non-classical damping, the clustered roots no longer written
    /// out), every body on one stiffness, so that only the masses' spread
    /// and the coupling part their roots (10³ to 10¹⁵ N/m, ζ from 10⁻⁷ to
    /// 10³): the closed form agrees
    /// with it to 10⁻⁹ of the motion's peak, or the basis is refused with
    /// its reason.
    #[test]
    fn coupled_clustered_roots_are_exact_or_refused(
        count in 2usize..4,
        spread in -12.0..-3.0f64,
        zeta_exponent in -7.0..3.0f64,
        stiffness_exponent in 3.0..15.0f64,
        coupling_exponent in -9.0..0.0f64,
        left in proptest::collection::vec(random::profile_element(), 1..3),
    ) {
        let zeta = 10f64.powf(zeta_exponent);
        prop_assume!((zeta - 1.0).abs() > 1e-3);
        let bodies: Vec<(f64, f64, f64)> = (0..count)
            .map(|i| (10.0 * (1.0 + i as f64 * 10f64.powf(spread)), 10f64.powf(stiffness_exponent), zeta))
            .collect();
        let model = bodies_by_construction(&bodies, bodies[0].1 * 10f64.powf(coupling_exponent));
        let scenario = random_scenario(left, Vec::new());
        // (A coupling damper of 7·10¹² N·s/m between two 10 kg bodies
        // leaves the in-phase mode's modal damping known only to the
        // rounding of ΦᵀBΦ, 10⁻³/s: "phases to 1.9·10⁻⁴ rad", which
        // `respond` refuses past its 10⁻⁶.)
        exact_within_stated_or_refused(&model, &scenario)?;
    }
}

proptest! {
    #![proptest_config(random::config(48))]

    /// Issue 25, items 1 and 6: defective and nearly defective roots by
    /// construction — bodies at critical damping exactly (ζ = 1, a double
    /// root with one eigenvector) or a part in 10⁴ to 10¹⁶ either side of
    /// it, their masses repeated or 10⁻¹² to 10⁻³ apart (so that several
    /// such blocks share one root), on 10³ to 10¹² N/m: never refused, and
    /// exact to 10⁻⁹ of the motion's peak against the independent
    /// exponential. Before the Schur blocks these were refused as
    /// "defective" (within 10⁻³ of critical the property tests above
    /// exclude them).
    #[test]
    fn critically_damped_bodies_are_exact(
        count in 1usize..4,
        spread in -12.0..-3.0f64,
        repeated in proptest::bool::ANY,
        offset_exponent in -16.0..-4.0f64,
        offset_sign in -1i32..2,
        stiffness_exponent in 3.0..12.0f64,
        left in proptest::collection::vec(random::profile_element(), 1..3),
    ) {
        let zeta = 1.0 + offset_sign as f64 * 10f64.powf(offset_exponent);
        let stiffness = 10f64.powf(stiffness_exponent);
        let bodies: Vec<(f64, f64, f64)> = (0..count)
            .map(|i| {
                let mass = if repeated { 10.0 } else { 10.0 * (1.0 + i as f64 * 10f64.powf(spread)) };
                (mass, stiffness, zeta)
            })
            .collect();
        let model = bodies_by_construction(&bodies, 0.0);
        let scenario = random_scenario(left, Vec::new());
        let (worst, basis) = try_worst_difference(&model, &scenario, 101)
            .map_err(|error| TestCaseError::fail(format!("ζ = 1 {offset_sign:+} 1e{offset_exponent:.1}: refused: {error}")))?;
        prop_assert!(worst <= 1e-9, "ζ − 1 = {:e}: {worst:e} of the peak", zeta - 1.0);
        prop_assert!(basis.phase_accuracy(scenario.duration) <= 1e-6, "the record's bound");
    }

    /// The same bodies with the first two coupled by a damped link
    /// (non-classical: the general route's Schur blocks): exact to 10⁻⁹ of
    /// the peak or no worse than the record's stated accuracy, or refused
    /// with the reason.
    #[test]
    fn coupled_critically_damped_bodies_are_exact_or_refused(
        count in 2usize..4,
        spread in -12.0..-3.0f64,
        offset_exponent in -16.0..-4.0f64,
        offset_sign in -1i32..2,
        stiffness_exponent in 3.0..12.0f64,
        coupling_exponent in -9.0..-3.0f64,
        left in proptest::collection::vec(random::profile_element(), 1..3),
    ) {
        let zeta = 1.0 + offset_sign as f64 * 10f64.powf(offset_exponent);
        let stiffness = 10f64.powf(stiffness_exponent);
        let bodies: Vec<(f64, f64, f64)> = (0..count)
            .map(|i| (10.0 * (1.0 + i as f64 * 10f64.powf(spread)), stiffness, zeta))
            .collect();
        let model = bodies_by_construction(&bodies, stiffness * 10f64.powf(coupling_exponent));
        let scenario = random_scenario(left, Vec::new());
        exact_within_stated_or_refused(&model, &scenario)?;
    }
}

/// The model of `file` with every damper scaled by `scale`.
fn with_damping_scaled(file: &railmodal_model::ModelFile, scale: f64) -> Model {
    let mut file = file.clone();
    for link in &mut file.links {
        if let railmodal_model::Num::Value(damping) = link.damping {
            link.damping = railmodal_model::Num::Value(scale * damping);
        }
    }
    Model::from_ron("scaled", &railmodal_model::to_ron(&file)).expect("valid").0
}

/// How many damped roots of the model are real.
fn real_roots(model: &Model) -> Option<usize> {
    let modes = railmodal_modal::damped_modes(&System::new(model)).ok()?;
    Some(modes.iter().filter(|mode| mode.real).count())
}

proptest! {
    #![proptest_config(random::config(12))]

    /// Random asymmetric, non-proportionally damped models taken to an
    /// exceptional point by construction: the damping scaled up until
    /// some mode's complex pair turns into two real roots, and the scale
    /// bisected to a part in 10¹⁵ — there the pair is a nearly defective
    /// double root, its two eigenvectors parallel to about 10⁻⁸. Both
    /// sides of the transition are exact to 10⁻⁹ of the motion's peak (a
    /// Schur block) or refused with the reason.
    #[test]
    fn random_models_at_an_exceptional_point_are_exact_or_refused(
        file in random::model_file(random::Damping::All),
        left in proptest::collection::vec(random::profile_element(), 1..3),
    ) {
        let first = real_roots(&with_damping_scaled(&file, 1.0)).ok_or_else(|| TestCaseError::reject("no damped modes"))?;
        // Up by factors of 4 until a pair has turned real.
        let (mut low, mut high) = (1.0, 1.0);
        loop {
            high *= 4.0;
            prop_assume!(high < 1e12);
            match real_roots(&with_damping_scaled(&file, high)) {
                Some(count) if count > first => break,
                Some(_) => low = high,
                None => return Err(TestCaseError::reject("no damped modes")),
            }
        }
        while high - low > 1e-15 * high {
            let middle = 0.5 * (low + high);
            if middle <= low || middle >= high {
                break;
            }
            match real_roots(&with_damping_scaled(&file, middle)) {
                Some(count) if count > first => high = middle,
                Some(_) => low = middle,
                None => return Err(TestCaseError::reject("no damped modes")),
            }
        }
        let scenario = random_scenario(left, Vec::new());
        for scale in [low, high] {
            exact_within_stated_or_refused(&with_damping_scaled(&file, scale), &scenario)?;
        }
    }
}

/// Thirty light bodies in a row, each on its own rail link (alternately
/// left and right, masses and stiffnesses 1 % apart) and coupled to the
/// next: thirty lightly damped roots within 3 % of each other whose
/// vectors are nearly dependent only as a set (κ ≈ 1.1·10³). Joining them
/// into one Schur block of 24 gave a growth bound of 10²⁶ (Van Loan's sum
/// in ‖N‖ᵖ) and refused the record ("phases known to only 3.9·10²⁶ rad")
/// that the expansion on their own vectors answers.
fn many_bodies(count: usize) -> Model {
    let mut bodies = Vec::new();
    let mut links = Vec::new();
    for i in 0..count {
        let x = -0.37 * i as f64;
        let (rail, y) = if i % 2 == 0 { ("Left", 0.5) } else { ("Right", -0.5) };
        bodies.push(format!(
            "Body(name: \"b{i}\", dofs: [Bounce], mass: {:e}, centre_of_mass: ({x}, 0.0, 0.2))",
            1.0 + 0.01 * i as f64
        ));
        links.push(format!(
            "Link(name: \"k{i}\", at: ({x}, {y}), upper: \"b{i}\", lower: Rail({rail}), stiffness: {:e}, damping: 5.0)",
            2e4 * (1.0 + 0.003 * i as f64)
        ));
        if i > 0 {
            links.push(format!(
                "Link(name: \"c{i}\", at: ({}, 0.0), upper: \"b{i}\", lower: Body(\"b{}\"), stiffness: 500.0, damping: 2.0)",
                x + 0.18,
                i - 1
            ));
        }
    }
    let text =
        format!("Model(name: \"many\", bodies: [{}], links: [{}])", bodies.join(", "), links.join(", "));
    Model::from_ron("many.ron", &text).unwrap_or_else(|errors| panic!("{errors}\n{text}")).0
}

#[test]
fn many_lightly_damped_bodies_nearly_dependent_as_a_set_are_answered() {
    let model = many_bodies(30);
    let text = "Scenario(name: \"bumps\", speed: 20.0, start: 0.0, duration: 2.0, step: 0.001, track: (\
                left: [Wedge(start: 1.0, length: 0.1, height: 0.02), Step(at: 5.0, height: -0.01)], \
                right: [Wedge(start: 2.0, length: 0.1, height: 0.02), Step(at: 6.0, height: -0.01)]))";
    let scenario = Scenario::from_ron("bumps.ron", text, &model).expect("a valid scenario").0;
    let (worst, basis) = worst_difference(&model, &scenario, 201);
    let stated = basis.phase_accuracy(scenario.duration);
    assert!(stated <= 1e-6, "the record is kept to its end: phases to {stated:e} rad");
    assert!(worst <= 1e-9, "{worst:e} of the peak");
}
