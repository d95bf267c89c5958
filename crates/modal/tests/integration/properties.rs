//! Modal invariants on random asymmetric models (generators in
//! `railmodal_catalogue::random`).

use faer::Mat;
use proptest::prelude::*;
use railmodal_assembly::System;
use railmodal_catalogue::random::{self, Damping};
use railmodal_modal::{damped_modes, frequency_polynomial, summarise, undamped_modes};

fn config() -> ProptestConfig {
    let mut config = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = 64;
    }
    config
}

fn max_abs(matrix: &Mat<f64>) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..matrix.nrows() {
        for j in 0..matrix.ncols() {
            worst = worst.max(matrix[(i, j)].abs());
        }
    }
    worst
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn modes_of_random_models_satisfy_the_invariants(model in random::model(Damping::Either)) {
        let system = System::new(&model);
        let n = system.len();
        let modes = undamped_modes(&system).expect("modes");
        let phi = &modes.shapes;
        // ΦᵀMΦ = I to 10⁴·n·ε: the random masses and inertias span 10⁻¹…10³,
        // so κ(M) reaches 10⁴ and the reduction through L loses that much.
        let tolerance = 1e4 * n as f64 * f64::EPSILON;
        let pmp = phi.transpose() * &system.mass * phi - Mat::<f64>::identity(n, n);
        prop_assert!(max_abs(&pmp) < tolerance, "ΦᵀMΦ − I = {}", max_abs(&pmp));
        let diagonal = Mat::from_fn(n, n, |i, j| if i == j { modes.omega_squared[i] } else { 0.0 });
        let pkp = phi.transpose() * &system.stiffness * phi - diagonal;
        prop_assert!(max_abs(&pkp) < tolerance * modes.omega_squared[n - 1]);

        // Σ ω² = tr(M⁻¹K).
        let mk = faer::linalg::solvers::Solve::solve(&system.mass.partial_piv_lu(), &system.stiffness);
        let trace: f64 = (0..n).map(|i| mk[(i, i)]).sum();
        let sum: f64 = modes.omega_squared.iter().sum();
        prop_assert!((trace - sum).abs() <= 1e-10 * trace, "{} vs {}", trace, sum);

        // Both polynomial routes agree coefficient by coefficient, to a
        // tolerance that grows with n and with the spread of ω².
        let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
        let spread = modes.omega_squared[n - 1] / modes.omega_squared[0];
        prop_assert!(polynomial.worst_route_difference() < 1e3 * (n * n) as f64 * f64::EPSILON * spread.max(1.0),
            "{:?} (spread {})", polynomial.route_differences, spread);

        for summary in summarise(&model, &system, &modes) {
            prop_assert!((summary.dof_shares.iter().sum::<f64>() - 1.0).abs() < 1e-10);
            prop_assert!((summary.body_shares.iter().sum::<f64>() - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn energy_shares_of_random_models_are_a_split_of_the_kinetic_energy(model in random::model(Damping::None)) {
        let system = System::new(&model);
        let n = system.len();
        let modes = undamped_modes(&system).expect("modes");
        let energy = |phi: &[f64], i: usize, j: usize| phi[i] * system.mass[(i, j)] * phi[j];
        for (k, summary) in summarise(&model, &system, &modes).iter().enumerate() {
            let phi = modes.shape(k);
            let total: f64 = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| energy(&phi, i, j)).sum();
            prop_assert!(summary.dof_shares.iter().all(|&share| (0.0..=1.0).contains(&share)), "mode {}: {:?}", k, summary.dof_shares);
            prop_assert!((summary.dof_shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            prop_assert!((summary.body_shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            for i in 0..n {
                // A DOF without inertial coupling keeps its diagonal share.
                if (0..n).all(|j| j == i || system.mass[(i, j)] == 0.0) {
                    let diagonal = energy(&phi, i, i) / total;
                    prop_assert!((summary.dof_shares[i] - diagonal).abs() < 1e-12, "mode {} DOF {}", k, i);
                }
            }
            for (body, &share) in summary.body_shares.iter().enumerate() {
                let dofs: Vec<usize> = (0..n).filter(|&i| model.dofs[i].body == body).collect();
                let own: f64 = dofs.iter().flat_map(|&i| dofs.iter().map(move |&j| (i, j))).map(|(i, j)| energy(&phi, i, j)).sum();
                prop_assert!((share - own / total).abs() < 1e-12, "mode {} body {}: {} vs {}", k, body, share, own / total);
            }
        }

        // With the inertial coupling removed (M diagonal), the shares are the
        // old `M_ii φ_i² / φᵀ M φ` exactly.
        let mut diagonal = system.clone();
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    diagonal.mass[(i, j)] = 0.0;
                }
            }
        }
        let modes = undamped_modes(&diagonal).expect("modes");
        for (k, summary) in summarise(&model, &diagonal, &modes).iter().enumerate() {
            let phi = modes.shape(k);
            let m_phi: Vec<f64> = (0..n).map(|i| diagonal.mass[(i, i)] * phi[i]).collect();
            let norm: f64 = phi.iter().zip(&m_phi).map(|(a, b)| a * b).sum();
            for i in 0..n {
                let old = phi[i] * m_phi[i] / norm;
                prop_assert!((summary.dof_shares[i] - old).abs() < 1e-14, "mode {} DOF {}: {} vs {}", k, i, summary.dof_shares[i], old);
            }
        }
    }

    #[test]
    fn proportional_damping_keeps_the_frequencies(model in random::model(Damping::None), alpha in 0.0..0.5f64, beta in 0.0..1e-4f64) {
        let mut system = System::new(&model);
        let modes = undamped_modes(&system).expect("modes");
        system.damping = &system.mass * faer::Scale(alpha) + &system.stiffness * faer::Scale(beta);
        let damped = damped_modes(&system).expect("damped");
        let oscillating: Vec<_> = damped.iter().filter(|m| !m.real).collect();
        for (k, &omega) in modes.omega.iter().enumerate() {
            let zeta = (alpha / omega + beta * omega) / 2.0;
            if zeta >= 0.99 {
                continue; // overdamped or nearly: real roots, tested elsewhere
            }
            let closest = oscillating
                .iter()
                .min_by(|a, b| (a.natural_omega - omega).abs().total_cmp(&(b.natural_omega - omega).abs()))
                .expect("an oscillating mode");
            prop_assert!((closest.natural_omega - omega).abs() < 1e-7 * omega, "mode {}: {} vs {}", k, closest.natural_omega, omega);
            prop_assert!((closest.damping_ratio - zeta).abs() < 1e-7, "mode {}: ζ {} vs {}", k, closest.damping_ratio, zeta);
        }
    }
}
