//! What a name may be: the rules that keep every output (CSV columns,
//! LaTeX, terminals) unambiguous and harmless, each asserted as its
//! `Problem`, at the name.

use railmodal_model::{Model, NameKind, Problem, is_hidden_control};

/// A one-plate model with `name` as its free-text name, `body` as its body
/// and `link` as its link.
fn problems(name: &str, body: &str, link: &str) -> Vec<(Problem, usize)> {
    let text = format!(
        "Model(\n    name: {name:?},\n    parameters: {{ \"m\": 20.0 }},\n    bodies: [Body(name: {body:?}, dofs: [Bounce], mass: \"m\", centre_of_mass: (0.0, 0.0, 0.0))],\n    links: [Link(name: {link:?}, at: (0.0, 0.0), upper: {body:?}, lower: Rail(Left), stiffness: 1000.0)],\n)\n"
    );
    match Model::from_ron("m.ron", &text) {
        Ok(_) => Vec::new(),
        Err(errors) => errors.0.into_iter().map(|error| (error.problem, error.location.line)).collect(),
    }
}

#[test]
fn a_free_text_name_refuses_control_and_bidirectional_characters() {
    for (character, code) in [
        ('\n', 0x0A),
        ('\t', 0x09),
        ('\u{1b}', 0x1B),
        ('\u{9b}', 0x9B),
        ('\u{202e}', 0x202E),
        ('\u{2066}', 0x2066),
    ] {
        let found = problems(&format!("bench{character}x"), "plate", "spring");
        assert_eq!(
            found,
            [(Problem::ControlCharacter { what: "the model's name", code }, 2)],
            "U+{code:04X}"
        );
    }
    // Letters of any script, marks, LaTeX's specials and emoji are text.
    assert_eq!(problems("Wagen ψ é\u{301} 50% $x$ {\\input} 🚃", "plate", "spring"), []);
    assert!(!is_hidden_control('\u{200d}') && is_hidden_control('\u{7f}'));
}

#[test]
fn identifiers_hold_letters_digits_underscores_and_dashes_and_are_unique_and_not_t() {
    assert_eq!(problems("m", "plate-1_ψ", "spring"), []);
    let invalid = |name: &str| Problem::InvalidName {
        kind: NameKind::Body,
        name: name.to_owned(),
        reason: "may hold only letters, digits, `_` and `-`",
    };
    for name in ["a b", "a.b", "a:b", "a\u{1b}b", "é\u{301}", "🚃"] {
        let found = problems("m", name, "spring");
        assert!(found.contains(&(invalid(name), 4)), "{name:?}: {found:?}");
    }
    let found = problems("m", "t", "spring");
    assert!(
        found.contains(&(Problem::ReservedName { kind: NameKind::Body, name: "t".to_owned() }, 4)),
        "{found:?}"
    );
    let found = problems("m", "plate", "plate");
    assert!(
        found.contains(&(
            Problem::NameClash { kind: NameKind::Link, name: "plate".to_owned(), other: NameKind::Body },
            5
        )),
        "{found:?}"
    );
    let found = problems("m", "m", "spring");
    assert!(
        found.contains(&(
            Problem::NameClash { kind: NameKind::Body, name: "m".to_owned(), other: NameKind::Parameter },
            4
        )),
        "{found:?}"
    );
}
