//! The modal basis satisfies its defining equations on every fixture.

use faer::c64;
use railmodal_assembly::System;
use railmodal_catalogue as catalogue;
use railmodal_duhamel::ModalBasis;

/// Each mode solves the quadratic eigenproblem `(λ² M + λ B + K) v = 0`, to
/// 10⁻¹² of `(|λ|² ‖M‖ + |λ| ‖B‖ + ‖K‖)‖v‖` (backward stable).
#[test]
fn every_mode_solves_the_quadratic_eigenproblem() {
    for stem in catalogue::MODELS {
        let system = System::new(&catalogue::model(stem));
        let basis = ModalBasis::new(&system).expect("basis");
        let n = system.len();
        let norm = |m: &faer::Mat<f64>| {
            (0..n).map(|i| (0..n).map(|j| m[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
        };
        for k in 0..basis.len() {
            let lambda = basis.eigenvalues[k];
            let v: Vec<c64> = (0..n).map(|i| basis.shapes[(i, k)]).collect();
            let size = v.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let scale = (lambda.norm_sqr() * norm(&system.mass)
                + lambda.norm() * norm(&system.damping)
                + norm(&system.stiffness))
                * size;
            for i in 0..n {
                let residual = (0..n).fold(c64::new(0.0, 0.0), |sum, j| {
                    sum + (lambda * lambda * system.mass[(i, j)]
                        + lambda * system.damping[(i, j)]
                        + system.stiffness[(i, j)])
                        * v[j]
                });
                assert!(
                    residual.norm() <= 1e-12 * scale,
                    "{stem} mode {k} (λ = {lambda}): row {i} residual {:e} of {scale:e}",
                    residual.norm()
                );
            }
        }
    }
}

/// The inputs enter through the accelerations only: `Re Σ w v U = 0`,
/// `Re Σ w v λ U = M⁻¹ Ke` (and the same for U' and M⁻¹ Be): what
/// `W g = (0; M⁻¹ f)` says in physical coordinates.
#[test]
fn the_inputs_act_on_the_accelerations_only() {
    for stem in catalogue::MODELS {
        let system = System::new(&catalogue::model(stem));
        let basis = ModalBasis::new(&system).expect("basis");
        let n = system.len();
        for (input, direct) in
            [(&basis.input, &basis.mass_input), (&basis.input_rate, &basis.mass_input_rate)]
        {
            let scale = (0..n)
                .flat_map(|i| (0..system.inputs.len()).map(move |r| (i, r)))
                .map(|(i, r)| direct[(i, r)].abs())
                .fold(1e-300, f64::max);
            for r in 0..system.inputs.len() {
                for i in 0..n {
                    let (mut position, mut velocity) = (0.0, 0.0);
                    for k in 0..basis.len() {
                        let term = basis.shapes[(i, k)] * input[(k, r)] * basis.weights[k];
                        position += term.re;
                        velocity += (term * basis.eigenvalues[k]).re;
                    }
                    let omega = basis.eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
                    assert!(
                        position.abs() <= 1e-12 * scale / omega * 10.0,
                        "{stem}: input {r} moves q[{i}] by {position:e}"
                    );
                    assert!(
                        (velocity - direct[(i, r)]).abs() <= 1e-10 * scale,
                        "{stem}: input {r}, row {i}: {velocity:e} vs {:e}",
                        direct[(i, r)]
                    );
                }
            }
        }
    }
}
