//! The size limits (docs/format.md, "Limits") are judged on the parsed file,
//! before anything of the model's size is built, and name the list that is
//! too long.

use railmodal_model::{
    MAX_BODIES, MAX_DOFS, MAX_LINKS, MAX_OUTPUT_COEFFICIENTS, MAX_RAIL_LINKS, MAX_SENSORS, Model, Problem,
};

/// A row of `bodies` plates (`dofs` per body: "Bounce" or "Bounce, Roll,
/// Pitch"), each on one rail spring, then `extra` springs between the first
/// two plates and `sensors` point sensors on the first.
fn model(bodies: usize, dofs: &str, extra: usize, sensors: usize) -> String {
    let mut text = String::from("Model(name: \"row\", bodies: [");
    for i in 0..bodies {
        text.push_str(&format!(
            "Body(name: \"b{i}\", dofs: [{dofs}], mass: 10.0, centre_of_mass: ({i}.0, 0.0, 0.0), inertia: (jx: 1.0, jy: 1.0)),"
        ));
    }
    text.push_str("], links: [");
    for i in 0..bodies {
        text.push_str(&format!(
            "Link(name: \"r{i}\", at: ({i}.0, 0.5), upper: \"b{i}\", lower: Rail(Left), stiffness: 1000.0),"
        ));
    }
    for i in 0..extra {
        text.push_str(&format!(
            "Link(name: \"c{i}\", at: (0.5, 0.0), upper: \"b1\", lower: Body(\"b0\"), stiffness: 10.0),"
        ));
    }
    text.push_str("], sensors: [");
    for i in 0..sensors {
        text.push_str(&format!("Point(name: \"s{i}\", body: \"b0\", at: (0.1, 0.1)),"));
    }
    text.push_str("])");
    text
}

fn too_large(text: &str) -> Vec<(&'static str, usize, usize, usize)> {
    let errors = Model::from_ron("row.ron", text).expect_err("refused");
    errors
        .0
        .iter()
        .map(|error| match error.problem {
            Problem::TooLarge { what, count, limit } => (what, count, limit, error.location.line),
            ref other => panic!("not a size limit: {other:?}"),
        })
        .collect()
}

#[test]
fn a_model_at_its_limits_is_taken() {
    // 1000 one-DOF plates on 1000 rail springs: every limit reached, none
    // passed ((1000 + 0 + 1000) × (1000 + 1000) = 4·10⁶ coefficients).
    let (model, _) = Model::from_ron("row.ron", &model(MAX_BODIES, "Bounce", 0, 0)).expect("at the limits");
    assert_eq!(model.dofs.len(), MAX_DOFS);
    assert_eq!(model.inputs.len(), MAX_RAIL_LINKS);
}

#[test]
fn bodies_dofs_and_rail_links_beyond_their_limits_are_refused_together() {
    let found = too_large(&model(MAX_BODIES + 1, "Bounce", 0, 0));
    let whats: Vec<&str> = found.iter().map(|f| f.0).collect();
    assert_eq!(whats, ["bodies", "DOFs", "links on a rail"]);
    assert!(found.iter().all(|f| f.1 == MAX_BODIES + 1 && f.2 == MAX_BODIES));
    // Located at the list (line 1 of the one-line file), not at an element.
    assert!(found.iter().all(|f| f.3 == 1));
    // Three DOFs a body: 334 bodies pass the body limit, not the DOF limit.
    let found = too_large(&model(334, "Bounce, Roll, Pitch", 0, 0));
    assert_eq!(found, [("DOFs", 1002, MAX_DOFS, 1)]);
}

#[test]
fn links_and_sensors_beyond_their_limits_are_refused() {
    let found = too_large(&model(2, "Bounce", MAX_LINKS - 1, 0));
    assert_eq!(found, [("links", MAX_LINKS + 1, MAX_LINKS, 1)]);
    let found = too_large(&model(2, "Bounce", 0, MAX_SENSORS + 1));
    assert_eq!(found, [("sensors", MAX_SENSORS + 1, MAX_SENSORS, 1)]);
}

#[test]
fn the_output_rows_are_bounded_as_a_whole() {
    // 900 plates of one DOF and 9000 springs between two of them: each
    // count within its limit, but (900 + 9900) × (900 + 900) coefficients.
    let found = too_large(&model(900, "Bounce", 9000, 0));
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].0.starts_with("output-row coefficients"), "{found:?}");
    assert_eq!(found[0].1, (900 + 9900) * 1800);
    assert_eq!(found[0].2, MAX_OUTPUT_COEFFICIENTS);
}
