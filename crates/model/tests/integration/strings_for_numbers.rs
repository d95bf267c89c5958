//! A string where a number goes is named for what it is — a quoted number,
//! or a name where no name is allowed — at the string, instead of ron's
//! bare "Expected float".

use railmodal_model::{Model, Problem};

fn problem(parameters: &str, gravity: &str) -> (Problem, usize, usize) {
    let text = format!(
        "Model(\n    name: \"m\",\n{gravity}    parameters: {{ {parameters} }},\n    bodies: [Body(name: \"plate\", dofs: [Bounce], mass: \"m\", centre_of_mass: (0.0, 0.0, 0.0))],\n    links: [Link(name: \"s\", at: (0.0, 0.0), upper: \"plate\", lower: Rail(Left), stiffness: 1000.0)],\n)\n"
    );
    let errors = Model::from_ron("m.ron", &text).expect_err("refused");
    assert_eq!(errors.0.len(), 1, "{errors}");
    let error = &errors.0[0];
    (error.problem.clone(), error.location.line, error.location.column)
}

#[test]
fn a_quoted_number_is_named_as_one() {
    let (found, line, column) = problem("\"m\": \"20.0\"", "");
    assert_eq!(found, Problem::QuotedNumber { text: "20.0".to_owned() });
    // At the opening quote: `    parameters: { "m": "20.0"`.
    assert_eq!((line, column), (3, 24));
    assert_eq!(found.help().as_deref(), Some("write it without the quotes: 20.0"));
}

#[test]
fn a_name_where_only_numbers_go_says_whose_value_it_is() {
    let (found, line, _) = problem("\"m\": 20.0, \"k\": \"m\"", "");
    assert_eq!(found, Problem::NameWhereNumber { name: "m".to_owned(), key: Some("\"k\"".to_owned()) });
    assert_eq!(line, 3);
    assert!(found.to_string().contains("a parameter's value is a number, not another parameter"), "{found}");
    let (found, line, column) = problem("\"m\": 20.0", "    gravity: \"g\",\n");
    assert_eq!(found, Problem::NameWhereNumber { name: "g".to_owned(), key: Some("gravity".to_owned()) });
    assert_eq!((line, column), (3, 14));
    assert_eq!(found.to_string(), "`gravity` takes a number, not the name `g`");
}
