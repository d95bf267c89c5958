//! Property tests over random asymmetric models (generators in
//! `railmodal_catalogue::random`): the assembled matrices against energies
//! written out independently here, and Newton's law for every body at static
//! equilibrium.

use faer::Side;
use proptest::prelude::*;
use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue::random::{self, Damping};
use railmodal_model::{DofKind, LinkEnd, Model};

/// 64 cases by default (the suite must stay CI-friendly); `PROPTEST_CASES`
/// raises it.
fn config() -> ProptestConfig {
    let mut config = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = 64;
    }
    config
}

/// The value of DOF `kind` of body `body` in `q`, 0 where the body lacks it.
fn dof(model: &Model, q: &[f64], body: usize, kind: DofKind) -> f64 {
    model.dofs.iter().position(|d| d.body == body && d.kind == kind).map_or(0.0, |i| q[i])
}

/// Vertical displacement of plan point (x, y) of `body`, written out from
/// docs/format.md ("Conventions") without the assembly's rows.
fn displacement(model: &Model, q: &[f64], body: usize, x: f64, y: f64) -> f64 {
    let [cx, cy, _] = model.bodies[body].mass_properties.centre_of_mass;
    dof(model, q, body, DofKind::Bounce) + (y - cy) * dof(model, q, body, DofKind::Roll)
        - (x - cx) * dof(model, q, body, DofKind::Pitch)
}

/// Link deflections for DOFs `q` and rail heights `h`.
fn deflections(model: &Model, q: &[f64], h: &[f64]) -> Vec<f64> {
    let rails = model.rail_links();
    model
        .links
        .iter()
        .enumerate()
        .map(|(index, link)| {
            let [x, y] = [link.at[0].value, link.at[1].value];
            let lower = match link.lower {
                LinkEnd::Body(body) => displacement(model, q, body, x, y),
                LinkEnd::Rail(_) => h[rails.iter().position(|&r| r == index).expect("rail link")],
            };
            displacement(model, q, link.upper, x, y) - lower
        })
        .collect()
}

fn quadratic(matrix: &faer::Mat<f64>, left: &[f64], right: &[f64]) -> f64 {
    (0..left.len()).map(|i| (0..right.len()).map(|j| left[i] * matrix[(i, j)] * right[j]).sum::<f64>()).sum()
}

/// A random model with a random state (q, h) and rate (q', h').
fn model_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
    random::model(Damping::Either).prop_flat_map(|model| {
        let n = model.dofs.len();
        let r = model.rail_links().len();
        let vector = |len| proptest::collection::vec(-1.0..1.0f64, len);
        (Just(model), vector(n), vector(r), vector(n), vector(r))
    })
}

/// |a − b| within 10⁻¹⁰ of the sum of the magnitudes of the terms: the
/// quadratic forms add a few hundred products, each with a rounding error
/// of about ε relative to its own size.
fn agree(a: f64, b: f64, magnitude: f64) -> bool {
    (a - b).abs() <= 1e-10 * magnitude.max(f64::MIN_POSITIVE)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn the_matrices_reproduce_the_energies((model, q, h, qd, hd) in model_and_state()) {
        let system = System::new(&model);
        prop_assert!(system.assembled.mass.is_symmetric());
        prop_assert!(system.assembled.stiffness.is_symmetric());
        prop_assert!(system.assembled.damping.is_symmetric());
        prop_assert!(system.mass.llt(Side::Lower).is_ok(), "M not positive definite");

        // Kinetic energy, docs/format.md ("Conventions").
        let mut kinetic = 0.0;
        let mut kinetic_size = 0.0;
        for (index, body) in model.bodies.iter().enumerate() {
            let p = &body.mass_properties;
            let [w, rx, ry] = [DofKind::Bounce, DofKind::Roll, DofKind::Pitch].map(|kind| dof(&model, &qd, index, kind));
            let terms = [p.mass * w * w, p.jx * rx * rx, p.jy * ry * ry, -2.0 * p.dxy * rx * ry];
            kinetic += 0.5 * terms.iter().sum::<f64>();
            kinetic_size += terms.iter().map(|t| t.abs()).sum::<f64>();
        }
        prop_assert!(agree(kinetic, 0.5 * quadratic(&system.mass, &qd, &qd), kinetic_size));

        // Potential energy ½ Σ k δ² = ½ qᵀKq − qᵀ Ke h + ½ Σ k h², and the
        // dissipation function likewise with b, δ', B and Be.
        let delta = deflections(&model, &q, &h);
        let delta_rate = deflections(&model, &qd, &hd);
        let rails = model.rail_links();
        for (coefficient, matrix, input, d, x, u) in [
            (0, &system.stiffness, &system.input_stiffness, &delta, &q, &h),
            (1, &system.damping, &system.input_damping, &delta_rate, &qd, &hd),
        ] {
            let value = |link: usize| {
                let l = &model.links[link];
                if coefficient == 0 { l.stiffness.value } else { l.damping.value }
            };
            let energy: f64 = (0..model.links.len()).map(|i| 0.5 * value(i) * d[i] * d[i]).sum();
            let size: f64 = (0..model.links.len()).map(|i| value(i) * (d[i].abs() + 1.0).powi(2)).sum();
            let input_energy: f64 = rails.iter().zip(u.iter()).map(|(&i, h)| 0.5 * value(i) * h * h).sum();
            let from_matrices = 0.5 * quadratic(matrix, x, x) - quadratic(input, x, u) + input_energy;
            prop_assert!(agree(energy, from_matrices, size), "{} vs {}", energy, from_matrices);
        }
    }

    #[test]
    fn every_body_is_in_static_equilibrium((model, _, _, _, _) in model_and_state()) {
        let system = System::new(&model);
        let equilibrium = static_equilibrium(&model, &system).expect("three supports per body hold it");
        let g = model.gravity;
        for (index, body) in model.bodies.iter().enumerate() {
            let p = &body.mass_properties;
            let [cx, cy, _] = p.centre_of_mass;
            // Vertical forces on the body and their moments about its centre of mass.
            let (mut force, mut roll, mut pitch, mut size) = (-p.mass * g, 0.0, 0.0, p.mass * g);
            for (link, load) in model.links.iter().zip(&equilibrium.links) {
                let on_body = if link.upper == index {
                    load.force
                } else if link.lower == LinkEnd::Body(index) {
                    -load.force
                } else {
                    continue;
                };
                let [x, y] = [link.at[0].value, link.at[1].value];
                force += on_body;
                roll += (y - cy) * on_body;
                pitch -= (x - cx) * on_body;
                size += load.force.abs() * (1.0 + (x - cx).abs() + (y - cy).abs());
            }
            // The balance is 1e-8 of the forces involved: the solve loses
            // up to log10(condition) digits, and these models' scaled
            // condition numbers stay below 10⁶.
            let tolerance = 1e-8 * size;
            if body.dofs.bounce { prop_assert!(force.abs() <= tolerance, "{}: net force {}", body.name, force); }
            if body.dofs.roll { prop_assert!(roll.abs() <= tolerance, "{}: net roll moment {}", body.name, roll); }
            if body.dofs.pitch { prop_assert!(pitch.abs() <= tolerance, "{}: net pitch moment {}", body.name, pitch); }
        }
    }

    #[test]
    fn the_rails_carry_the_whole_weight_when_every_body_bounces(model in random::model(Damping::None)) {
        prop_assume!(model.bodies.iter().all(|body| body.dofs.bounce));
        let equilibrium = static_equilibrium(&model, &System::new(&model)).expect("solvable");
        let carried: f64 = model.links.iter().zip(&equilibrium.links)
            .filter(|(link, _)| link.rail().is_some())
            .map(|(_, load)| load.force)
            .sum();
        let weight = model.total_mass() * model.gravity;
        let size: f64 = equilibrium.links.iter().map(|load| load.force.abs()).sum::<f64>() + weight;
        prop_assert!((carried - weight).abs() <= 1e-8 * size, "{} vs {}", carried, weight);
    }
}
