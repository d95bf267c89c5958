//! A body's own inertia must be physical, whatever its loads add: loads can
//! make an impossible base (Dxy² > Jx·Jy) look positive definite.

use railmodal_catalogue as catalogue;
use railmodal_model::{Model, Problem};

const BASE: &str = "inertia: (jx: 6600.0, jy: 1.21e5),";

#[test]
fn an_impossible_base_under_its_loads_is_refused() {
    // jx = jy = 0.01, dxy = 0.5 kg·m²: Jx·Jy = 10⁻⁴ < Dxy² = 0.25. With
    // wagon B's two 4000 kg units the combination is positive definite.
    let text = catalogue::model_text("wagon-B").replace(BASE, "inertia: (jx: 0.01, jy: 0.01, dxy: 0.5),");
    let errors = Model::from_ron("base.ron", &text).expect_err("refused");
    assert_eq!(errors.0.len(), 1, "{errors}");
    match &errors.0[0].problem {
        Problem::InertiaNotPositiveDefinite { body, jx, jy, dxy, .. } => {
            assert_eq!((body.as_str(), *jx, *jy, *dxy), ("body", 0.01, 0.01, 0.5));
        }
        other => panic!("{other:?}"),
    }
    // Located at the body's inertia.
    let line = 1 + text.lines().position(|l| l.contains("dxy: 0.5")).expect("the edit");
    assert_eq!(errors.0[0].location.line, line);
}

#[test]
fn a_base_that_does_not_roll_needs_no_jx() {
    // Jx = 0 is no fault of a body without roll, base or combined.
    let text = catalogue::model_text("wagon-B")
        .replacen(
            "dofs: [Bounce, Roll, Pitch],\n            mass: \"m_b\"",
            "dofs: [Bounce, Pitch],\n            mass: \"m_b\"",
            1,
        )
        .replace(BASE, "inertia: (jx: 0.0, jy: 1.21e5),");
    let (model, _) = Model::from_ron("no-roll.ron", &text).expect("valid");
    assert_eq!(model.dofs.len(), 8);
}

#[test]
fn a_sweep_that_makes_the_base_impossible_is_refused() {
    let text = catalogue::model_text("wagon-B")
        .replace("\"k_p\": 9.0e5 }", "\"k_p\": 9.0e5, \"d\": 0.0 }")
        .replace(BASE, "inertia: (jx: 6600.0, jy: 1.21e5, dxy: \"d\"),");
    let (mut model, _) = Model::from_ron("sweep.ron", &text).expect("valid at d = 0");
    // d = 3·10⁴: Dxy² = 9·10⁸ > Jx·Jy = 7.99·10⁸ for the base alone, though
    // the loads' inertia would hide it.
    let problem = model.set_parameter("d", 3.0e4).expect_err("refused");
    assert!(matches!(problem, Problem::InertiaNotPositiveDefinite { jx, .. } if jx == 6600.0), "{problem:?}");
}
