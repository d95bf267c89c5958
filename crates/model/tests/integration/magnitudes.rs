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

/// One rule for a profile's numbers, inline or from a `ProfileFile`:
/// finite, no larger than 10¹⁵, and no segment steeper than that.
/// Regression: a `ProfileFile` of 1e308 values panicked ("non-finite
/// knot"), and one of 1e300 m was taken (bounce 4.5e300 m printed).
#[test]
fn a_profile_file_has_the_magnitude_rules_of_an_inline_profile() {
    use railmodal_model::Scenario;
    let model = Model::from_ron("quarter.ron", &catalogue::model_text("quarter")).expect("valid").0;
    let from_file = |csv: &'static str| {
        let text = "Scenario(name: \"p\", speed: 1.0, duration: 1.0, step: 0.01,\n    track: (left: [ProfileFile(path: \"p.csv\")], right: []))\n";
        Scenario::from_ron_reading("p.ron", text, &model, &mut |_| {
            Ok(("p.csv".to_owned(), std::sync::Arc::new(csv.to_owned())))
        })
    };
    let inline = |points: &str| {
        let text = format!(
            "Scenario(name: \"p\", speed: 1.0, duration: 1.0, step: 0.01,\n    track: (left: [Profile([{points}])], right: []))\n"
        );
        Scenario::from_ron("p.ron", &text, &model)
    };
    for (csv, points, what) in [
        ("0,0\n1,1e308\n", "(0.0, 0.0), (1.0, 1e308)", "out of range"),
        ("0,0\n1,1e300\n", "(0.0, 0.0), (1.0, 1e300)", "out of range"),
        ("0,0\n1e-16,1.0\n", "(0.0, 0.0), (1e-16, 1.0)", "steep"),
    ] {
        let file_errors = from_file(csv).expect_err(what);
        let inline_errors = inline(points).expect_err(what);
        for errors in [&file_errors, &inline_errors] {
            assert_eq!(errors.0.len(), 1, "{what}: {errors}");
            let found = match what {
                "steep" => matches!(errors.0[0].problem, Problem::SteepProfile { .. }),
                _ => matches!(errors.0[0].problem, Problem::OutOfRange { .. }),
            };
            assert!(found, "{what}: {errors}");
        }
        assert_eq!(file_errors.0[0].file, "p.csv", "located in the CSV");
    }
    // A measured profile's rounding-level height is taken in both.
    assert!(from_file("0,0\n1,1e-14\n2,0\n").is_ok());
    assert!(inline("(0.0, 0.0), (1.0, 1e-14), (2.0, 0.0)").is_ok());
}
