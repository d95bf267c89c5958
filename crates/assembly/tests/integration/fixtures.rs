//! Invariants of the assembled equations on every fixture of the catalogue.

use faer::Side;
use railmodal_assembly::{
    Numeric, System, assemble, link_deflection_row, normalise, point_row, static_equilibrium,
};
use railmodal_catalogue as catalogue;
use railmodal_model::{DofKind, LinkEnd, Model};

/// Relative tolerance of a sum of a few dozen products of O(1) geometry and
/// O(10⁶) stiffnesses: cancellation can cost a few digits of ε, so 10⁻¹²
/// relative to the largest entry is tight but safe.
const RELATIVE: f64 = 1e-12;

fn max_abs(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().map(f64::abs).fold(0.0, f64::max)
}

fn all_models() -> Vec<(&'static str, Model)> {
    catalogue::MODELS.iter().map(|&stem| (stem, catalogue::model(stem))).collect()
}

#[test]
fn mass_and_stiffness_are_symmetric_and_mass_is_positive_definite() {
    for (stem, model) in all_models() {
        let system = System::new(&model);
        assert!(system.assembled.mass.is_symmetric(), "{stem}: M not symmetric");
        assert!(system.assembled.stiffness.is_symmetric(), "{stem}: K not symmetric");
        assert!(system.assembled.damping.is_symmetric(), "{stem}: B not symmetric");
        assert!(system.mass.llt(Side::Lower).is_ok(), "{stem}: M not positive definite");
        assert!(system.stiffness.llt(Side::Lower).is_ok(), "{stem}: K not positive definite");
    }
}

/// The DOF vector of a rigid motion of the whole vehicle, rails included:
/// every point moves by `lift + θx·y − θy·x`, so each body's centre of mass
/// moves by `lift + θx·Y − θy·X` and it turns by θx, θy.
fn rigid_motion(model: &Model, lift: f64, roll: f64, pitch: f64) -> (Vec<f64>, Vec<f64>) {
    let q = model
        .dofs
        .iter()
        .map(|dof| {
            let centre = model.bodies[dof.body].mass_properties.centre_of_mass;
            match dof.kind {
                DofKind::Bounce => lift + roll * centre[1] - pitch * centre[0],
                DofKind::Roll => roll,
                DofKind::Pitch => pitch,
            }
        })
        .collect();
    let h = model
        .rail_links()
        .into_iter()
        .map(|index| {
            let [x, y] = [0, 1].map(|axis| model.links[index].at[axis].value);
            lift + roll * y - pitch * x
        })
        .collect();
    (q, h)
}

#[test]
fn a_rigid_motion_of_vehicle_and_track_deflects_no_spring() {
    for (stem, model) in all_models() {
        let system = System::new(&model);
        let quantities = Numeric::new(&model);
        for (lift, roll, pitch) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.3, -0.2, 0.1)] {
            let (q, h) = rigid_motion(&model, lift, roll, pitch);
            // A body held in roll (the planar model) cannot follow a rigid roll.
            let can_follow = model.bodies.iter().all(|body| {
                body.dofs.bounce && (roll == 0.0 || body.dofs.roll) && (pitch == 0.0 || body.dofs.pitch)
            });
            if !can_follow {
                continue;
            }
            for link in 0..model.links.len() {
                let row = link_deflection_row(&model, &quantities, link);
                let deflection: f64 = row.dofs.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>()
                    + row.inputs.iter().zip(&h).map(|(a, b)| a * b).sum::<f64>();
                assert!(
                    deflection.abs() < 1e-12,
                    "{stem}: link {} deflects by {deflection}",
                    model.links[link].name
                );
            }
            // K q = Ke h: the spring forces of the rigid motion balance.
            let k = &system.stiffness;
            let ke = &system.input_stiffness;
            let scale = max_abs((0..k.nrows()).flat_map(|i| (0..k.ncols()).map(move |j| k[(i, j)])));
            for i in 0..model.dofs.len() {
                let kq: f64 = (0..q.len()).map(|j| k[(i, j)] * q[j]).sum();
                let keh: f64 = (0..h.len()).map(|j| ke[(i, j)] * h[j]).sum();
                assert!((kq - keh).abs() <= RELATIVE * scale, "{stem}: row {i}: K q = {kq}, Ke h = {keh}");
            }
        }
    }
}

#[test]
fn the_quarter_model_has_the_textbook_matrices() {
    let model = catalogue::model("quarter");
    let system = System::new(&model);
    let (m, k, b) = (20.0, 2000.0, 15.0);
    assert_eq!(system.assembled.mass[(0, 0)], m);
    assert_eq!(system.assembled.stiffness[(0, 0)], 4.0 * k);
    assert_eq!(system.assembled.damping[(0, 0)], 4.0 * b);
    assert_eq!(system.assembled.input_stiffness.row(0), &[k; 4]);
    assert_eq!(system.assembled.input_damping.row(0), &[b; 4]);
    assert_eq!(system.gravity, vec![-m * 9.81]);
    // The source's normalised form: a11 = 4k/m, b11 = 4b/m.
    let normalised = system.normalised();
    assert_eq!(normalised.stiffness[(0, 0)], 4.0 * k / m);
    assert_eq!(normalised.damping[(0, 0)], 4.0 * b / m);
}

#[test]
fn the_planar_model_matches_the_source_formulas() {
    // Source §2.1.2, with its lx measured from the geometric centre and ex
    // the eccentricity of the centre of gravity: a11 = 2(k1 + k2)/m and
    // a13 = 2(k1 lx1 − k2 lx2)/m − ex a11. railmodal's pitch is
    // right-handed about +y (the front goes down), the source's the other
    // way, so its a13 appears here with the opposite sign.
    let model = catalogue::model("planar");
    let normalised = System::new(&model).normalised();
    let (m, jy, k1, k2, lx, ex): (f64, f64, f64, f64, f64, f64) = (20.0, 1.067, 2200.0, 1800.0, 0.35, 0.04);
    let a11 = 2.0 * (k1 + k2) / m;
    let a13 = 2.0 * (k1 * lx - k2 * lx) / m - ex * a11;
    let a33 = (2.0 * (k1 * lx * lx + k2 * lx * lx) + ex * ex * a11 * m) / jy;
    // a33 as written in the source, with squared distances from the centre
    // of gravity: Σ k (lx ∓ ex)².
    let a33_direct = 2.0 * (k1 * (lx - ex).powi(2) + k2 * (lx + ex).powi(2)) / jy;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(normalised.stiffness[(0, 0)], a11));
    assert!(close(normalised.stiffness[(0, 1)], -a13));
    assert!(close(normalised.stiffness[(1, 0)], -a13 * m / jy));
    assert!(close(normalised.stiffness[(1, 1)], a33_direct));
    // The source's a33 drops the cross term −2 ex Σ±k lx; it agrees only
    // when k1 = k2. Document the difference rather than paper over it.
    assert!(!close(a33, a33_direct));
}

#[test]
fn the_spatial_model_couples_roll_and_pitch_through_dxy() {
    let model = catalogue::model("spatial");
    let body = &model.bodies[0].mass_properties;
    assert!(body.dxy != 0.0 && body.centre_of_mass[0] != 0.0 && body.centre_of_mass[1] != 0.0);
    let assembled = assemble(&model, &Numeric::new(&model));
    assert_eq!(assembled.mass[(1, 2)], -body.dxy);
    let normalised = normalise(&assembled);
    // E + S: s12 = −Dxy/Jx, s21 = −Dxy/Jy with M's −Dxy coupling.
    assert_eq!(normalised.mass[(1, 2)], -body.dxy / body.jx);
    assert_eq!(normalised.mass[(2, 1)], -body.dxy / body.jy);
    assert_eq!(normalised.mass[(1, 1)], 1.0);
}

#[test]
fn static_rail_forces_carry_the_weight_and_its_moments() {
    for (stem, model) in all_models() {
        let system = System::new(&model);
        let equilibrium = static_equilibrium(&model, &system).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let g = model.gravity;
        let weight = model.total_mass() * g;
        // Moments of the weights about the x and y axes through the origin.
        let weight_moment_x: f64 = model
            .bodies
            .iter()
            .map(|b| b.mass_properties.mass * g * b.mass_properties.centre_of_mass[1])
            .sum();
        let weight_moment_y: f64 = model
            .bodies
            .iter()
            .map(|b| b.mass_properties.mass * g * b.mass_properties.centre_of_mass[0])
            .sum();
        let (mut force, mut moment_x, mut moment_y) = (0.0, 0.0, 0.0);
        for (link, load) in model.links.iter().zip(&equilibrium.links) {
            if let LinkEnd::Rail(_) = link.lower {
                force += load.force;
                moment_x += load.force * link.at[1].value;
                moment_y += load.force * link.at[0].value;
            }
        }
        let tolerance = 1e-10 * weight;
        assert!((force - weight).abs() < tolerance, "{stem}: rail forces {force} N, weight {weight} N");
        assert!(
            (moment_x - weight_moment_x).abs() < tolerance,
            "{stem}: moment about x {moment_x} vs {weight_moment_x}"
        );
        assert!(
            (moment_y - weight_moment_y).abs() < tolerance,
            "{stem}: moment about y {moment_y} vs {weight_moment_y}"
        );
        // Every spring is compressed under gravity.
        assert!(equilibrium.links.iter().all(|load| load.force > 0.0), "{stem}: a link in tension");
    }
}

#[test]
fn each_body_is_in_equilibrium_of_its_own_weight_and_link_forces() {
    // Newton for every body separately: the forces of the links above it
    // push it down, those below push it up.
    for (stem, model) in all_models() {
        let equilibrium = static_equilibrium(&model, &System::new(&model)).expect("solvable");
        for (index, body) in model.bodies.iter().enumerate() {
            let mut net = -body.mass_properties.mass * model.gravity;
            for (link, load) in model.links.iter().zip(&equilibrium.links) {
                if link.upper == index {
                    net += load.force;
                }
                if link.lower == LinkEnd::Body(index) {
                    net -= load.force;
                }
            }
            assert!(
                net.abs() < 1e-9 * model.total_mass() * model.gravity,
                "{stem}: body {} net force {net}",
                body.name
            );
        }
    }
}

#[test]
fn load_b_on_the_right_loads_the_right_wheels_more() {
    for stem in ["wagon-B", "wagon-B-damped"] {
        let model = catalogue::model(stem);
        let equilibrium = static_equilibrium(&model, &System::new(&model)).expect("solvable");
        let force = |name: &str| {
            let index = model.links.iter().position(|link| link.name == name).expect("link");
            equilibrium.links[index].force
        };
        for wheel in ["11", "12", "21", "22"] {
            let (left, right) = (force(&format!("primary-{wheel}L")), force(&format!("primary-{wheel}R")));
            assert!(right > left * 1.2, "{stem}: wheel {wheel}: right {right} N, left {left} N");
        }
    }
    // Load A is symmetric: left and right carry the same.
    let model = catalogue::model("wagon-A");
    let equilibrium = static_equilibrium(&model, &System::new(&model)).expect("solvable");
    let left = equilibrium.links.iter().find(|l| l.name == "primary-11L").expect("link").force;
    let right = equilibrium.links.iter().find(|l| l.name == "primary-11R").expect("link").force;
    assert!((left - right).abs() < 1e-9 * left);
}

#[test]
fn the_quarter_model_sinks_by_its_weight_over_its_stiffness() {
    let model = catalogue::model("quarter");
    let equilibrium = static_equilibrium(&model, &System::new(&model)).expect("solvable");
    let expected = -20.0 * 9.81 / (4.0 * 2000.0);
    assert!((equilibrium.displacement[0] - expected).abs() < 1e-15);
    assert!((equilibrium.links[0].force - 20.0 * 9.81 / 4.0).abs() < 1e-12);
}

#[test]
fn a_point_row_follows_the_sign_convention() {
    // u = w + (y − Y) φx − (x − X) φy: the left side rises with roll, the
    // front goes down with pitch.
    let model = catalogue::model("spatial");
    let quantities = Numeric::new(&model);
    let [cx, cy, _] = model.bodies[0].mass_properties.centre_of_mass;
    let row = point_row(&model, &quantities, 0, cx + 0.5, cy + 0.25);
    let expected = [1.0, 0.25, -0.5];
    assert!(row.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-15), "{row:?}");
}

#[test]
fn the_links_between_bodies_plus_every_rail_link_make_k_and_b() {
    // `System::body_links` is what the one-sided regimes build on: adding
    // each rail link's k a aᵀ (and b a aᵀ) must give K (and B) back.
    for (stem, model) in all_models() {
        let system = System::new(&model);
        let quantities = Numeric::new(&model);
        let (mut stiffness, mut damping) = system.body_links.clone();
        for index in model.rail_links() {
            let row = link_deflection_row(&model, &quantities, index).dofs;
            let (k, b) = (model.links[index].stiffness.value, model.links[index].damping.value);
            for i in 0..row.len() {
                for j in 0..row.len() {
                    stiffness[(i, j)] += k * row[i] * row[j];
                    damping[(i, j)] += b * row[i] * row[j];
                }
            }
        }
        let n = system.len();
        let entries =
            |m: &faer::Mat<f64>| (0..n).flat_map(move |i| (0..n).map(move |j| m[(i, j)])).collect::<Vec<_>>();
        let (k_scale, b_scale) = (max_abs(entries(&system.stiffness)), max_abs(entries(&system.damping)));
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (stiffness[(i, j)] - system.stiffness[(i, j)]).abs() <= RELATIVE * k_scale,
                    "{stem}: K[{i},{j}]"
                );
                assert!(
                    (damping[(i, j)] - system.damping[(i, j)]).abs()
                        <= RELATIVE * b_scale.max(f64::MIN_POSITIVE),
                    "{stem}: B[{i},{j}]"
                );
            }
        }
    }
}

#[test]
fn a_stiffness_ratio_near_the_limit_of_a_double_is_refused_as_ill_conditioned() {
    // A 400 kg body on a 1 kN/m spring carrying a 1 kg body on a 10¹⁵ N/m
    // one: every motion is held (the pair moves on the soft spring), but
    // the scaled eigenvalues are 10¹² apart. It was refused as a motion
    // that "deflects no spring", which is false; the true reason is the
    // conditioning. A motion that does deflect no spring is still named.
    let text = |hard: &str| {
        format!(
            "Model(name: \"ratio\", bodies: [\
             Body(name: \"a\", dofs: [Bounce], mass: 400.0, centre_of_mass: (0.0, 0.0, 0.0)),\
             Body(name: \"b\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0))], links: [\
             Link(name: \"soft\", at: (0.0, 0.0), upper: \"a\", lower: Rail(Left), stiffness: 1000.0),\
             Link(name: \"hard\", at: (0.0, 0.0), upper: \"b\", lower: Body(\"a\"), stiffness: {hard})])"
        )
    };
    let model = Model::from_ron("ratio.ron", &text("1e15")).expect("valid").0;
    let error = static_equilibrium(&model, &System::new(&model)).expect_err("refused");
    assert!(matches!(error, railmodal_assembly::AssemblyError::IllConditionedStiffness { .. }), "{error}");
    // 10⁹ apart is solved.
    let model = Model::from_ron("ratio.ron", &text("1e12")).expect("valid").0;
    let statics = static_equilibrium(&model, &System::new(&model)).expect("solved");
    let expected = -401.0 * model.gravity / 1000.0;
    assert!(
        (statics.displacement[0] - expected).abs() <= 1e-6 * expected.abs(),
        "{:?}",
        statics.displacement
    );
}
