//! Modal analysis on the catalogue's fixtures: published values, closed
//! forms, and invariants.

use faer::Mat;
use railmodal_assembly::System;
use railmodal_catalogue as catalogue;
use railmodal_modal::{damped_modes, frequency_polynomial, summarise, undamped_modes};
use railmodal_model::Model;

fn solve(stem: &str) -> (Model, System, railmodal_modal::Modes) {
    let model = catalogue::model(stem);
    let system = System::new(&model);
    let modes = undamped_modes(&system).unwrap_or_else(|e| panic!("{stem}: {e}"));
    (model, system, modes)
}

fn product(a: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    a * b
}

#[test]
fn the_barton_fieldhouse_quarter_car_has_its_published_frequencies_and_polynomial() {
    let (_, system, modes) = solve("published/barton-fieldhouse-quarter-car");
    // Published to 3 significant figures, cut rather than rounded
    // (7.8786 appears as 7.87): within one unit of the last digit.
    assert!((modes.omega[0] - 7.87).abs() < 0.01, "{}", modes.omega[0]);
    assert!((modes.omega[1] - 68.7).abs() < 0.1, "{}", modes.omega[1]);
    // ω⁴ − 4783 ω² + 2.93·10⁵: in λ = −ω², λ² + 4783 λ + 2.93·10⁵. The
    // exact values are tr(M⁻¹K) = k_s/m_s + (k_s + k_t)/m_u and
    // det K / det M = k_s k_t / (m_s m_u).
    let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
    let (m_s, m_u, k_s, k_t) = (317.5, 45.4, 22000.0, 192000.0);
    let trace = k_s / m_s + (k_s + k_t) / m_u;
    let determinant = k_s * k_t / (m_s * m_u);
    assert!((polynomial.monic[1] - trace).abs() < 1e-12 * trace);
    assert!((polynomial.monic[0] - determinant).abs() < 1e-12 * determinant);
    assert!((polynomial.monic[1] - 4783.0).abs() < 0.5 && (polynomial.monic[0] - 2.93e5).abs() < 0.005e5);
    assert_eq!(polynomial.monic[2], 1.0);
}

#[test]
fn the_edwards_penney_car_has_its_published_frequencies() {
    let (_, _, modes) = solve("published/edwards-penney-two-axle-car");
    // Published: 6.13 and 10.31 rad/s. Closed form: M⁻¹K = [[40, −40], [−4, 104]],
    // ω² = 72 ∓ √1184.
    let closed = [72.0 - 1184.0f64.sqrt(), 72.0 + 1184.0f64.sqrt()];
    for k in 0..2 {
        assert!((modes.omega_squared[k] - closed[k]).abs() < 1e-12 * closed[k]);
    }
    // Published to 2 decimals, cut (10.3155 appears as 10.31).
    assert!((modes.omega[0] - 6.13).abs() < 0.01 && (modes.omega[1] - 10.31).abs() < 0.01);
}

#[test]
fn the_quarter_model_bounces_at_root_four_k_over_m() {
    let (_, _, modes) = solve("quarter");
    assert!((modes.omega[0] - (4.0f64 * 2000.0 / 20.0).sqrt()).abs() < 1e-12 * 20.0);
}

/// ‖A − B‖ max-entry, relative to `scale`.
fn max_difference(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            worst = worst.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    worst
}

#[test]
fn modes_are_mass_orthonormal_and_diagonalise_the_stiffness() {
    for &stem in catalogue::MODELS {
        let (model, system, modes) = solve(stem);
        let n = system.len();
        let phi = &modes.shapes;
        let identity = Mat::<f64>::identity(n, n);
        let pmp = product(&product(&phi.transpose().to_owned(), &system.mass), phi);
        // A backward-stable solve gives ΦᵀMΦ = I to O(n ε κ(M)) at worst;
        // 10³·n·ε is a generous multiple for these well-scaled masses.
        let tolerance = 1e3 * n as f64 * f64::EPSILON;
        assert!(
            max_difference(&pmp, &identity) < tolerance,
            "{stem}: ΦᵀMΦ off by {}",
            max_difference(&pmp, &identity)
        );
        let pkp = product(&product(&phi.transpose().to_owned(), &system.stiffness), phi);
        let diagonal = Mat::from_fn(n, n, |i, j| if i == j { modes.omega_squared[i] } else { 0.0 });
        let largest = modes.omega_squared[n - 1];
        assert!(max_difference(&pkp, &diagonal) < tolerance * largest, "{stem}: ΦᵀKΦ off");
        // Ascending, and the sign rule: the largest component is positive.
        assert!(modes.omega.windows(2).all(|w| w[0] <= w[1]), "{stem}");
        for k in 0..n {
            let shape = modes.shape(k);
            let peak = shape.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let first = shape.iter().find(|v| v.abs() >= peak * (1.0 - 1e-9)).expect("peak");
            assert!(*first > 0.0, "{stem}: mode {k} sign");
        }
        // Energy shares sum to 1 per mode; effective vertical masses sum to
        // the total mass (every fixture body bounces).
        let summaries = summarise(&model, &system, &modes);
        let mut effective = 0.0;
        for summary in &summaries {
            assert!((summary.dof_shares.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{stem}");
            assert!((summary.body_shares.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{stem}");
            assert!(summary.dof_shares.iter().all(|&s| (0.0..=1.0).contains(&s)), "{stem}");
            assert!(summary.body_shares.iter().all(|&s| (0.0..=1.0 + 1e-15).contains(&s)), "{stem}");
            effective += summary.effective_vertical_mass;
        }
        assert!((effective - model.total_mass()).abs() < 1e-9 * model.total_mass(), "{stem}: {effective}");
    }
}

#[test]
fn trace_and_determinant_match_sums_and_products_of_omega_squared() {
    for &stem in catalogue::MODELS {
        let (_, system, modes) = solve(stem);
        let n = system.len();
        let lu = system.mass.partial_piv_lu();
        let mk = faer::linalg::solvers::Solve::solve(&lu, &system.stiffness);
        let trace: f64 = (0..n).map(|i| mk[(i, i)]).sum();
        let sum: f64 = modes.omega_squared.iter().sum();
        assert!((trace - sum).abs() < 1e-12 * n as f64 * trace, "{stem}: tr M⁻¹K = {trace}, Σω² = {sum}");
        let ratio = system.stiffness.determinant() / system.mass.determinant();
        let product: f64 = modes.omega_squared.iter().product();
        assert!((ratio - product).abs() < 1e-10 * n as f64 * ratio, "{stem}: {ratio} vs {product}");
    }
}

#[test]
fn both_polynomial_routes_agree_and_the_roots_reproduce_the_eigenvalues() {
    for &stem in catalogue::MODELS {
        let (_, system, modes) = solve(stem);
        let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
        // Coefficient k of a degree-9 polynomial sums up to C(9, k) products
        // of eigenvalues spread over ~3 decades; both routes are backward
        // stable, so they agree to ~n² ε relative.
        let n = system.len() as f64;
        assert!(
            polynomial.worst_route_difference() < 1e3 * n * n * f64::EPSILON,
            "{stem}: {:?}",
            polynomial.route_differences
        );
        // The roots: a simple root of a polynomial whose coefficients are
        // good to δ ≈ 10⁻¹³ is found to about κ·δ; a double root (the
        // symmetric wagon's two bogie pitches) only to about √δ ≈ 10⁻⁶·κ,
        // which is why the source calls root-finding the hardest step.
        let w2 = &modes.omega_squared;
        for (k, error) in polynomial.root_errors.iter().enumerate() {
            let gap = |j: usize| (w2[j] - w2[k]).abs() / w2[k];
            let repeated = (k > 0 && gap(k - 1) < 1e-6) || (k + 1 < w2.len() && gap(k + 1) < 1e-6);
            let bound = if repeated { 1e-4 } else { 1e-9 };
            assert!(*error < bound, "{stem}: root {k} off by {error} (repeated: {repeated})");
        }
        assert_eq!(*polynomial.monic.last().expect("coefficients"), 1.0);
    }
}

#[test]
fn the_symmetric_wagon_pitches_its_bogies_alone_at_the_closed_form_frequency() {
    // Source §2.2: with full symmetry the bogie pitches separate,
    // q̈7 + a77 q7 = F7: ω² = 4 k_p a² / Jy, a = 0.9 m the half wheelbase.
    let expected = 4.0 * 9.0e5 * 0.81 / 1300.0;
    for stem in ["wagon", "wagon-A", "wagon-B", "wagon-D", "wagon-damped"] {
        let (model, system, modes) = solve(stem);
        let summaries = summarise(&model, &system, &modes);
        for bogie in ["bogie-1", "bogie-2"] {
            let dof =
                model.dof_names().iter().position(|name| name == &format!("{bogie}.pitch")).expect("dof");
            let mode = (0..modes.len())
                .find(|&k| summaries[k].dof_shares[dof] > 1.0 - 1e-9)
                .unwrap_or_else(|| panic!("{stem}: no pure {bogie} pitch mode"));
            assert!((modes.omega_squared[mode] - expected).abs() < 1e-9 * expected, "{stem}");
            assert_eq!(summaries[mode].description, format!("{bogie} pitch"));
        }
    }
}

#[test]
fn an_asymmetric_load_couples_the_body_roll_with_its_bounce() {
    // Load A is symmetric: the body's roll is a mode of its own (bounce and
    // pitch carry none of it). Load B (both units on the right) and D couple
    // roll with bounce, as the source's asymmetry argument says.
    let roll_purity = |stem: &str| {
        let (model, system, modes) = solve(stem);
        let summaries = summarise(&model, &system, &modes);
        let names = model.dof_names();
        let roll = names.iter().position(|n| n == "body.roll").expect("dof");
        let bounce = names.iter().position(|n| n == "body.bounce").expect("dof");
        let mode = (0..modes.len())
            .max_by(|&a, &b| summaries[a].dof_shares[roll].total_cmp(&summaries[b].dof_shares[roll]))
            .expect("modes");
        summaries[mode].dof_shares[bounce].abs()
    };
    assert!(roll_purity("wagon-A") < 1e-12);
    assert!(roll_purity("wagon-B") > 1e-3);
    assert!(roll_purity("wagon-D") > 1e-3);
}

#[test]
fn an_asymmetric_bogie_couples_its_pitch() {
    // Breaking the bogie's own symmetry (one primary spring 20 % stiffer)
    // couples its pitch with its bounce and roll: no pure pitch mode is left.
    let text = catalogue::model_text("wagon-B").replacen(
        "Link(name: \"primary-11L\", at: (5.6, 1.0), upper: \"bogie-1\", lower: Rail(Left), stiffness: \"k_p\")",
        "Link(name: \"primary-11L\", at: (5.6, 1.0), upper: \"bogie-1\", lower: Rail(Left), stiffness: 1.08e6)",
        1,
    );
    let (model, _) = Model::from_ron("asymmetric bogie", &text).expect("valid");
    let system = System::new(&model);
    let modes = undamped_modes(&system).expect("modes");
    let summaries = summarise(&model, &system, &modes);
    let dof = model.dof_names().iter().position(|n| n == "bogie-1.pitch").expect("dof");
    let purest = summaries.iter().map(|s| s.dof_shares[dof]).fold(0.0, f64::max);
    assert!(purest < 0.999, "{purest}");
}

#[test]
fn repeated_frequencies_give_the_same_modes_every_time() {
    let (_, system, first) = solve("wagon");
    for _ in 0..5 {
        let again = undamped_modes(&system).expect("modes");
        assert_eq!(again.omega_squared, first.omega_squared);
        assert_eq!(max_difference(&again.shapes, &first.shapes), 0.0);
    }
}

#[test]
fn proportional_damping_gives_the_undamped_shapes_with_the_rayleigh_ratio() {
    // B = αM + βK: each mode keeps its undamped shape and ω, with
    // ζ = (α/ω + βω)/2 and λ = −ζω ± iω√(1 − ζ²).
    for stem in ["spatial", "wagon-D", "planar"] {
        let (_, mut system, modes) = solve(stem);
        let (alpha, beta) = (0.8, 2.0e-4);
        system.damping = &system.mass * faer::Scale(alpha) + &system.stiffness * faer::Scale(beta);
        let damped = damped_modes(&system).expect("damped modes");
        assert_eq!(damped.len(), modes.len(), "{stem}: all underdamped");
        for (k, mode) in damped.iter().enumerate() {
            let omega = modes.omega[k];
            let zeta = (alpha / omega + beta * omega) / 2.0;
            assert!((mode.natural_omega - omega).abs() < 1e-9 * omega, "{stem} mode {k}");
            assert!(
                (mode.damping_ratio - zeta).abs() < 1e-9,
                "{stem} mode {k}: {} vs {zeta}",
                mode.damping_ratio
            );
            assert!((mode.damped_omega - omega * (1.0 - zeta * zeta).sqrt()).abs() < 1e-9 * omega);
            // The shape is real: the undamped one, scaled. (Where two
            // frequencies coincide, any complex mix of the two shapes is a
            // mode too, so only separated modes are checked.)
            let separated = (k == 0 || modes.omega[k] - modes.omega[k - 1] > 1e-6 * omega)
                && (k + 1 == modes.len() || modes.omega[k + 1] - modes.omega[k] > 1e-6 * omega);
            if separated {
                assert!(mode.shape.iter().all(|z| z.im.abs() < 1e-8), "{stem} mode {k}: {:?}", mode.shape);
            }
        }
    }
}

#[test]
fn the_damped_quarter_model_has_the_textbook_damping_ratio() {
    // ζ = c / (2√(k m)) with c = 4b, k = 4k: 60 / (2·√(8000·20)) = 0.075.
    let (_, system, _) = solve("quarter");
    let damped = damped_modes(&system).expect("damped");
    assert_eq!(damped.len(), 1);
    assert!((damped[0].damping_ratio - 0.075).abs() < 1e-12);
    assert!((damped[0].natural_omega - 20.0).abs() < 1e-12);
}

#[test]
fn an_overdamped_plate_reports_real_roots() {
    // b = 300 N·s/m per corner: ζ = 1200 / 800 = 1.5, two real roots
    // λ = −ω(ζ ∓ √(ζ² − 1)).
    let text = catalogue::model_text("quarter").replace("\"b\": 15.0", "\"b\": 300.0");
    let (model, _) = Model::from_ron("overdamped", &text).expect("valid");
    let damped = damped_modes(&System::new(&model)).expect("damped");
    assert_eq!(damped.len(), 2);
    let (omega, zeta) = (20.0f64, 1.5f64);
    let slow = -omega * (zeta - (zeta * zeta - 1.0).sqrt());
    let fast = -omega * (zeta + (zeta * zeta - 1.0).sqrt());
    assert!(damped.iter().all(|m| m.real && m.damped_omega == 0.0));
    assert!((damped[0].eigenvalue.re - slow).abs() < 1e-10 * omega);
    assert!((damped[1].eigenvalue.re - fast).abs() < 1e-10 * omega);
}

#[test]
fn the_laplace_route_residues_match_the_modal_ones() {
    use railmodal_modal::residues;
    for &stem in catalogue::MODELS {
        let (_, system, modes) = solve(stem);
        let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
        let all = residues(&system, &modes, &polynomial);
        let mut compared = 0;
        for residue in &all {
            if let Some(difference) = residue.difference {
                // The adjugate at a root is a sum of (n−1)! products that
                // nearly cancel to a rank-one matrix; with the root good to
                // ~10⁻¹² the agreement is ~10⁻⁹ at worst on these fixtures.
                assert!(difference < 1e-7, "{stem} mode {}: {difference}", residue.mode);
                compared += 1;
            }
        }
        // Only the symmetric wagons' repeated bogie pitch roots are skipped.
        let skipped = all.len() - compared;
        assert!(skipped == 0 || stem.starts_with("wagon"), "{stem}: {skipped} skipped");
        assert!(skipped <= 2, "{stem}: {skipped} skipped");
    }
}

#[test]
fn the_quarter_model_frequency_response_is_the_textbook_transmissibility() {
    use railmodal_assembly::{Numeric, OutputRow, point_row};
    use railmodal_modal::frequency_response;
    // One plate on 4 × (k, b): excited through one corner, the bounce
    // responds with (k + iωb) / (4k − ω²m + 4iωb).
    let model = catalogue::model("quarter");
    let system = System::new(&model);
    let (m, k, b) = (20.0, 2000.0, 15.0);
    let row = point_row(&model, &Numeric::new(&model), 0, 0.0, 0.0);
    let output = OutputRow { dofs: row, inputs: vec![0.0; 4] };
    let omegas = [0.0, 5.0, 20.0, 100.0];
    let response = frequency_response(&system, 2, &output, &omegas);
    for (&omega, h) in omegas.iter().zip(&response) {
        let expected =
            faer::c64::new(k, omega * b) / faer::c64::new(4.0 * k - omega * omega * m, 4.0 * omega * b);
        assert!((h - expected).norm() < 1e-12 * expected.norm(), "ω = {omega}: {h} vs {expected}");
    }
    // At ω = 0 each corner carries a quarter: the static transmissibility.
    assert!((response[0].re - 0.25).abs() < 1e-15);
}

#[test]
fn a_static_lift_of_every_rail_lifts_every_point_and_deflects_no_link() {
    // At ω = 0 the responses to all inputs add up to a rigid lift of the
    // whole vehicle: 1 for every bounce DOF and point sensor, 0 for every
    // link and relative sensor (both its ends lift).
    use railmodal_assembly::{OutputKind, named_output, output_names};
    use railmodal_modal::frequency_response;
    for &stem in catalogue::MODELS {
        let (model, system, _) = solve(stem);
        for name in output_names(&model) {
            let output = named_output(&model, &name).expect("named output");
            let total: f64 = (0..system.inputs.len())
                .map(|input| frequency_response(&system, input, &output.row, &[0.0])[0].re)
                .sum();
            let expected = match output.kind {
                OutputKind::Dof if name.ends_with(".bounce") => 1.0,
                OutputKind::Dof | OutputKind::LinkDeflection => 0.0,
                OutputKind::Sensor => {
                    let sensor = model.sensors.iter().find(|s| s.name == name).expect("a sensor");
                    if sensor.lower.is_none() { 1.0 } else { 0.0 }
                }
            };
            assert!((total - expected).abs() < 1e-9, "{stem}: {name}: {total}");
        }
    }
}

#[test]
fn a_model_beyond_the_small_kernel_has_orthonormal_modes_too() {
    // Seven coupled plates, 21 DOFs: the faer path (n > 16).
    let mut bodies = String::new();
    let mut links = String::new();
    for b in 0..7 {
        let x = 3.0 * b as f64;
        bodies.push_str(&format!(
            "Body(name: \"p{b}\", dofs: [Bounce, Roll, Pitch], mass: {}, centre_of_mass: ({x}, 0.1, 0.5), inertia: (jx: {}, jy: {}, dxy: 0.3)),\n",
            100.0 + 10.0 * b as f64,
            20.0 + b as f64,
            40.0 - b as f64
        ));
        for (corner, (dx, dy)) in [(0.8, 0.5), (-0.8, 0.6), (0.1, -0.7)].into_iter().enumerate() {
            links.push_str(&format!(
                "Link(name: \"s{b}{corner}\", at: ({}, {dy}), upper: \"p{b}\", lower: Rail({}), stiffness: {}),\n",
                x + dx,
                if dy > 0.0 { "Left" } else { "Right" },
                1.0e5 * (1.0 + 0.1 * corner as f64 + 0.05 * b as f64)
            ));
        }
        if b > 0 {
            links.push_str(&format!(
                "Link(name: \"c{b}\", at: ({}, 0.2), upper: \"p{b}\", lower: Body(\"p{}\"), stiffness: 5.0e4),\n",
                x - 1.5,
                b - 1
            ));
        }
    }
    let text = format!("Model(name: \"chain\", bodies: [{bodies}], links: [{links}])");
    let (model, _) = Model::from_ron("chain", &text).expect("valid");
    let system = System::new(&model);
    assert_eq!(system.len(), 21);
    let modes = undamped_modes(&system).expect("modes");
    let n = 21;
    let pmp = modes.shapes.transpose() * &system.mass * &modes.shapes;
    assert!(max_difference(&pmp, &Mat::<f64>::identity(n, n)) < 1e3 * n as f64 * f64::EPSILON);
    let diagonal = Mat::from_fn(n, n, |i, j| if i == j { modes.omega_squared[i] } else { 0.0 });
    let pkp = modes.shapes.transpose() * &system.stiffness * &modes.shapes;
    assert!(
        max_difference(&pkp, &diagonal) < 1e3 * n as f64 * f64::EPSILON * modes.omega_squared[n - 1],
        "ΦᵀKΦ {}",
        max_difference(&pkp, &diagonal)
    );
    let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
    assert!(polynomial.worst_route_difference() < 1e-10, "{:?}", polynomial.route_differences);
    // 21 roots within a factor of 6 make Wilkinson's point: the roots are
    // far worse conditioned than the eigenvalues. Each root's error is
    // within its condition number times the coefficients' accuracy
    // (10⁻¹⁴ here, as the two routes show), where that bound is below 1.
    let mut ill_conditioned = 0;
    for (error, condition) in polynomial.root_errors.iter().zip(&polynomial.root_conditions) {
        let bound = condition * 1e-13;
        if bound < 1e-2 {
            assert!(*error <= bound, "error {error} above κ·δ = {bound}");
        } else {
            ill_conditioned += 1;
        }
    }
    assert!(
        ill_conditioned > 0,
        "expected some roots beyond double precision: {:?}",
        polynomial.root_conditions
    );
}

/// The shares as they were defined before: `φ_i (M φ)_i / φᵀ M φ`, which
/// splits the roll–pitch cross term of the kinetic energy equally.
fn split_cross_terms(system: &System, phi: &[f64]) -> Vec<f64> {
    let n = phi.len();
    let m_phi: Vec<f64> = (0..n).map(|i| (0..n).map(|j| system.mass[(i, j)] * phi[j]).sum()).collect();
    let norm: f64 = phi.iter().zip(&m_phi).map(|(a, b)| a * b).sum();
    (0..n).map(|i| phi[i] * m_phi[i] / norm).collect()
}

/// Whether DOF `i` has no inertial coupling (its row of M is diagonal).
fn uncoupled(system: &System, i: usize) -> bool {
    (0..system.len()).all(|j| j == i || system.mass[(i, j)] == 0.0)
}

#[test]
fn energy_shares_are_the_kinetic_energy_split_without_negative_parts() {
    for &stem in catalogue::MODELS {
        let (model, system, modes) = solve(stem);
        let n = system.len();
        for (k, summary) in summarise(&model, &system, &modes).iter().enumerate() {
            let phi = modes.shape(k);
            let old = split_cross_terms(&system, &phi);
            let norm: f64 = old.iter().sum::<f64>();
            assert!((norm - 1.0).abs() < 1e-12);
            for i in 0..n {
                let share = summary.dof_shares[i];
                assert!((0.0..=1.0).contains(&share), "{stem} mode {k} DOF {i}: {share}");
                // The mass-weighted shape is the signed root of the shares.
                let weighted = summary.mass_weighted[i];
                assert!((weighted * weighted - share).abs() < 1e-15, "{stem} mode {k} DOF {i}");
                // Without inertial coupling a DOF's share is the one it always had.
                if uncoupled(&system, i) {
                    assert!((share - old[i]).abs() < 1e-14, "{stem} mode {k} DOF {i}: {share} vs {}", old[i]);
                }
            }
            // A body's share is its own kinetic energy, exactly.
            for (body, &share) in summary.body_shares.iter().enumerate() {
                let dofs: Vec<usize> = (0..n).filter(|&i| model.dofs[i].body == body).collect();
                let energy: f64 = dofs
                    .iter()
                    .flat_map(|&i| dofs.iter().map(move |&j| (i, j)))
                    .map(|(i, j)| phi[i] * system.mass[(i, j)] * phi[j])
                    .sum();
                assert!(
                    (share - energy).abs() < 1e-13,
                    "{stem} mode {k} {}: {share} vs {energy}",
                    model.bodies[body].name
                );
            }
        }
    }
}

#[test]
fn a_product_of_inertia_no_longer_gives_a_negative_share() {
    // wagon-D's loads give the body a Dxy: splitting the cross term
    // −2 Dxy φx φy equally between roll and pitch gave one of them a
    // negative share.
    let (model, system, modes) = solve("wagon-D");
    let old = (0..modes.len())
        .flat_map(|k| split_cross_terms(&system, &modes.shape(k)))
        .fold(f64::INFINITY, f64::min);
    assert!(old < 0.0, "the old split is negative somewhere: {old}");
    for summary in summarise(&model, &system, &modes) {
        assert!(summary.dof_shares.iter().all(|&share| share >= 0.0), "{:?}", summary.dof_shares);
    }
}

#[test]
fn roll_and_pitch_share_by_the_closed_form_root_of_their_inertia_block() {
    // Independently of the library's eigendecomposition: a body's roll–pitch
    // block A = [[Jx, −Dxy], [−Dxy, Jy]] has the root (A + sI)/t with
    // s = √det A, t = √(tr A + 2s); bounce is uncoupled.
    for &stem in catalogue::MODELS {
        let (model, system, modes) = solve(stem);
        let n = system.len();
        let names = model.dof_names();
        for (k, summary) in summarise(&model, &system, &modes).iter().enumerate() {
            let phi = modes.shape(k);
            let energy: f64 = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| phi[i] * system.mass[(i, j)] * phi[j])
                .sum();
            let mut expected: Vec<f64> =
                (0..n).map(|i| system.mass[(i, i)] * phi[i] * phi[i] / energy).collect();
            for body in &model.bodies {
                let (Some(r), Some(p)) = (
                    names.iter().position(|name| name == &format!("{}.roll", body.name)),
                    names.iter().position(|name| name == &format!("{}.pitch", body.name)),
                ) else {
                    continue;
                };
                let (a, b, c) = (system.mass[(r, r)], system.mass[(r, p)], system.mass[(p, p)]);
                let s = (a * c - b * b).sqrt();
                let t = (a + c + 2.0 * s).sqrt();
                let roll = ((a + s) * phi[r] + b * phi[p]) / t;
                let pitch = (b * phi[r] + (c + s) * phi[p]) / t;
                expected[r] = roll * roll / energy;
                expected[p] = pitch * pitch / energy;
            }
            for i in 0..n {
                assert!(
                    (summary.dof_shares[i] - expected[i]).abs() < 1e-13,
                    "{stem} mode {k} {}: {} vs {}",
                    names[i],
                    summary.dof_shares[i],
                    expected[i]
                );
            }
        }
    }
}

#[test]
fn without_products_of_inertia_the_shares_are_the_diagonal_ones() {
    // Load A sits on the centre line: every body's M block is diagonal.
    for stem in ["wagon", "wagon-A", "planar", "quarter"] {
        let (model, system, modes) = solve(stem);
        let n = system.len();
        assert!((0..n).all(|i| uncoupled(&system, i)), "{stem}: M is diagonal");
        for (k, summary) in summarise(&model, &system, &modes).iter().enumerate() {
            let phi = modes.shape(k);
            let energy: f64 = (0..n).map(|i| system.mass[(i, i)] * phi[i] * phi[i]).sum();
            for i in 0..n {
                let expected = system.mass[(i, i)] * phi[i] * phi[i] / energy;
                assert!((summary.dof_shares[i] - expected).abs() < 1e-14, "{stem} mode {k} DOF {i}");
            }
        }
    }
}

#[test]
fn the_wagon_descriptions_tell_the_bogies_bouncing_together_from_against_each_other() {
    for stem in ["wagon", "wagon-A", "wagon-B", "wagon-D", "wagon-damped"] {
        let (model, system, modes) = solve(stem);
        let summaries = summarise(&model, &system, &modes);
        let names = model.dof_names();
        let dof = |name: &str| names.iter().position(|n| n == name).expect("dof");
        let (first, second) = (dof("bogie-1.bounce"), dof("bogie-2.bounce"));
        let mut seen = Vec::new();
        for (k, summary) in summaries.iter().enumerate() {
            let dominant: Vec<usize> = summary.dominant.iter().map(|&(i, _)| i).collect();
            if !(dominant.contains(&first) && dominant.contains(&second)) {
                continue;
            }
            let together = modes.shapes[(first, k)] * modes.shapes[(second, k)] > 0.0;
            let phase = if together { "in phase" } else { "antiphase" };
            assert!(
                summary.description.ends_with(&format!("bogie-1 + bogie-2 bounce ({phase})")),
                "{stem} mode {k}: {}",
                summary.description
            );
            seen.push(together);
        }
        seen.sort_unstable();
        assert_eq!(seen, [false, true], "{stem}: one mode of each");
        // And the rolls: the bogies roll together in one mode, against each
        // other in another.
        let rolls: Vec<&str> = summaries
            .iter()
            .filter(|s| s.description.starts_with("bogie-1 + bogie-2 roll"))
            .map(|s| s.description.as_str())
            .collect();
        assert_eq!(rolls.len(), 2, "{stem}: {rolls:?}");
        assert!(rolls.contains(&"bogie-1 + bogie-2 roll (in phase)"), "{stem}: {rolls:?}");
        assert!(rolls.contains(&"bogie-1 + bogie-2 roll (antiphase)"), "{stem}: {rolls:?}");
    }
}

#[test]
fn no_two_modes_of_a_vehicle_fixture_share_a_description() {
    // Coupled modes of one body (wagon-B's body bounce and roll, the spatial
    // plate's roll and pitch) differ in phase where their DOFs are the same.
    for stem in ["spatial", "wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"] {
        let (model, system, modes) = solve(stem);
        let descriptions: Vec<String> =
            summarise(&model, &system, &modes).into_iter().map(|summary| summary.description).collect();
        for (k, description) in descriptions.iter().enumerate() {
            assert_eq!(
                descriptions.iter().filter(|other| *other == description).count(),
                1,
                "{stem}: mode {k} `{description}` is not alone: {descriptions:?}"
            );
        }
    }
    let (model, system, modes) = solve("wagon-B");
    let summaries = summarise(&model, &system, &modes);
    let coupled: Vec<&str> = summaries
        .iter()
        .map(|s| s.description.as_str())
        .filter(|d| d.starts_with("body bounce + roll"))
        .collect();
    assert_eq!(coupled, ["body bounce + roll (antiphase)", "body bounce + roll (in phase)"]);
}

/// Regression: `modes` once took faer's eigenvectors of the damped state
/// matrix, which for the symmetric damped wagon's repeated bogie-pitch pair
/// were not eigenvectors at all (the closed form had replaced them; now
/// both use `state_eigen`). Every damped mode of every damped fixture
/// solves `(λ² M + λ B + K) v = 0` to 10⁻¹⁰ of
/// `(|λ|² ‖M‖ + |λ| ‖B‖ + ‖K‖)‖v‖`.
/// The classical route (B proportional to K: heavily overdamped with
/// B = K, lightly with B = 0.002 K) is held to the same residual, and its
/// roots are all 2n of the pencil's, a pair counted twice.
#[test]
fn every_damped_mode_solves_the_quadratic_eigenproblem() {
    use faer::c64;
    let mut systems: Vec<(String, System, bool)> = catalogue::MODELS
        .iter()
        .filter(|stem| stem.contains("damped") || **stem == "quarter")
        .map(|stem| ((*stem).to_owned(), System::new(&catalogue::model(stem)), false))
        .collect();
    let wagon = catalogue::model_text("wagon");
    assert!(wagon.contains("\"k_s\": 1.2e6, \"k_p\": 9.0e5"), "the fixture's stiffnesses moved");
    for beta in [1.0, 0.002] {
        let text = wagon
            .replace("stiffness: \"k_s\"", &format!("stiffness: \"k_s\", damping: {:e}", beta * 1.2e6))
            .replace("stiffness: \"k_p\"", &format!("stiffness: \"k_p\", damping: {:e}", beta * 9.0e5));
        let model = Model::from_ron("proportional", &text).expect("valid").0;
        systems.push((format!("wagon, B = {beta} K"), System::new(&model), true));
    }
    for (stem, system, proportional) in &systems {
        let n = system.len();
        if *proportional {
            let roots: usize = damped_modes(system)
                .expect("damped modes")
                .iter()
                .map(|mode| if mode.real { 1 } else { 2 })
                .sum();
            assert_eq!(roots, 2 * n, "{stem}: every root of the pencil");
        }
        let norm =
            |m: &Mat<f64>| (0..n).map(|i| (0..n).map(|j| m[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max);
        for mode in damped_modes(system).expect("damped modes") {
            let lambda = mode.eigenvalue;
            let size = mode.shape.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let scale = (lambda.norm_sqr() * norm(&system.mass)
                + lambda.norm() * norm(&system.damping)
                + norm(&system.stiffness))
                * size;
            for i in 0..n {
                let residual = (0..n).fold(c64::new(0.0, 0.0), |sum, j| {
                    sum + (lambda * lambda * system.mass[(i, j)]
                        + lambda * system.damping[(i, j)]
                        + system.stiffness[(i, j)])
                        * mode.shape[j]
                });
                assert!(
                    residual.norm() <= 1e-10 * scale,
                    "{stem} λ = {lambda}: row {i} residual {:e}",
                    residual.norm() / scale
                );
            }
        }
    }
}

/// `Modes::accuracy`: the symmetric wagon's two bogie-pitch modes share a
/// frequency (their shape condition is infinite: a canonical basis, not a
/// computed one); every other shape's condition is ω²_max over its gap, and
/// ω's error estimate is `n ε ω²_max / (2 ω²)`.
#[test]
fn the_accuracy_estimate_names_repeated_frequencies_and_scales_with_the_gap() {
    let (_, system, modes) = solve("wagon");
    let accuracy = modes.accuracy();
    let n = system.len();
    let repeated: Vec<usize> = (0..n).filter(|&k| accuracy.shape_condition[k].is_infinite()).collect();
    assert_eq!(repeated.len(), 2, "{:?}", accuracy.shape_condition);
    assert!((modes.omega[repeated[0]] - modes.omega[repeated[1]]).abs() <= 1e-9 * modes.omega[repeated[1]]);
    let largest = modes.omega_squared[n - 1];
    for k in 0..n {
        let expected = 0.5 * n as f64 * f64::EPSILON * largest / modes.omega_squared[k];
        assert!((accuracy.omega_relative_error[k] - expected).abs() <= 1e-12 * expected);
        if accuracy.shape_condition[k].is_finite() {
            let gap = (0..n)
                .filter(|&j| j != k)
                .map(|j| (modes.omega_squared[k] - modes.omega_squared[j]).abs())
                .fold(f64::INFINITY, f64::min);
            assert!((accuracy.shape_condition[k] - largest / gap).abs() <= 1e-12 * largest / gap);
        }
    }
}

/// Issue 25: the damped roots of the graded fixtures (contacts of 10¹³ and
/// 10¹⁵ N/m, ζ down to 10⁻⁷, a stiffness ratio of 10¹²) to 10⁻⁹ relative
/// against 60-digit roots of the very same doubles (mpmath:
/// `fixtures/reference/damped_roots.py`), and each within its own stated
/// a posteriori bound, which is itself no wider than 10⁻¹² relative. The
/// raw state matrix the damped table used before was 0.8 % off on the
/// 10¹⁵ plate (2·10⁻⁴ at 10¹³).
#[test]
fn graded_damped_roots_match_high_precision_roots_within_their_bounds() {
    for &stem in catalogue::GRADED {
        let system = System::new(&catalogue::model(stem));
        let damped = damped_modes(&system).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let reference = catalogue::damped_roots(stem);
        assert_eq!(damped.len(), reference.len(), "{stem}");
        for (mode, &(re, im)) in damped.iter().zip(&reference) {
            let exact = faer::c64::new(re, im);
            let error = (mode.eigenvalue - exact).norm();
            assert!(error <= 1e-9 * exact.norm(), "{stem}: λ {} against {exact}", mode.eigenvalue);
            // The reference's own rounding to 25 digits and to a double is
            // far below ε|λ|: the bound must cover the whole difference.
            assert!(
                error <= mode.eigenvalue_error,
                "{stem}: λ {} is {error:e} from {exact}, outside its bound {:e}",
                mode.eigenvalue,
                mode.eigenvalue_error
            );
            assert!(
                mode.eigenvalue_error <= 1e-12 * exact.norm(),
                "{stem}: bound {:e}",
                mode.eigenvalue_error
            );
            // The decay rate too, relative to its own size: ζ is right.
            assert!(
                (mode.eigenvalue.re - re).abs() <= 1e-9 * re.abs(),
                "{stem}: Re λ {} against {re}",
                mode.eigenvalue.re
            );
        }
    }
}
