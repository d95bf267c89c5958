//! Numbers far from 1 are refused where they would overflow or vanish in
//! products, but a coordinate that is zero with rounding is taken.

use railmodal_catalogue as catalogue;
use railmodal_model::{Model, Problem};

#[test]
fn a_coordinate_that_is_zero_with_rounding_is_taken_as_written() {
    // 0.1 + 0.2 − 0.3 − 0.1 + … : a generated file's −5.55·10⁻¹⁷ m.
    let text = catalogue::model_text("wagon")
        .replace("centre_of_mass: (0.0, 0.0, 1.0)", "centre_of_mass: (-5.551115123125783e-17, 0.0, 1.0)")
        .replacen("at: (5.6, 1.0)", "at: (5.6, 1e-300)", 1);
    let (model, _) = Model::from_ron("generated.ron", &text).expect("valid");
    assert_eq!(model.bodies[0].base.centre_of_mass[0].value, -5.551115123125783e-17);
}

#[test]
fn a_tiny_stiffness_is_still_refused() {
    let text = catalogue::model_text("quarter").replace("\"k\": 2000.0", "\"k\": 1e-20");
    let errors = Model::from_ron("tiny.ron", &text).expect_err("refused");
    assert!(
        errors.0.iter().any(|e| matches!(e.problem, Problem::OutOfRange { value, .. } if value == 1e-20)),
        "{errors}"
    );
}
