//! Every file type rejects a field it does not have, with the closest real
//! field as a suggestion, the list of real fields, and the location of the
//! misspelt name: one misspelling per type, each in a catalogue fixture.

use std::collections::BTreeSet;

use railmodal_catalogue as catalogue;
use railmodal_model::{Location, Model, ModelErrors, ModelFile, Problem, Scenario, ScenarioFile};

/// One misspelling.
struct Case {
    /// The fixture it edits: `models/<stem>` or `scenarios/<stem>`.
    fixture: &'static str,
    /// Text of the fixture (its first occurrence is edited)…
    find: &'static str,
    /// …and what it becomes; it contains `field`.
    replace: &'static str,
    /// The unknown field as written.
    field: &'static str,
    /// The type it is written in, as the message names it.
    container: &'static str,
    /// The fields that type has.
    expected: &'static [&'static str],
    /// The whole message.
    message: &'static str,
}

const BODY: &[&str] = &["name", "dofs", "mass", "centre_of_mass", "inertia", "loads"];
const WEDGE: &[&str] = &["start", "length", "height"];

const CASES: &[Case] = &[
    Case {
        fixture: "models/wagon-A",
        find: "Model(\n    name:",
        replace: "Model(\n    nmae:",
        field: "nmae",
        container: "Model",
        expected: &["name", "gravity", "parameters", "bodies", "links", "sensors"],
        message: "unknown field `nmae`, did you mean `name`?",
    },
    Case {
        fixture: "models/wagon-A",
        find: "links: [",
        replace: "link: [",
        field: "link",
        container: "Model",
        expected: &["name", "gravity", "parameters", "bodies", "links", "sensors"],
        message: "unknown field `link`, did you mean `links`?",
    },
    Case {
        fixture: "models/wagon-A",
        find: "centre_of_mass: (0.0, 0.0, 1.0)",
        replace: "centre_of_mas: (0.0, 0.0, 1.0)",
        field: "centre_of_mas",
        container: "Body",
        expected: BODY,
        message: "unknown field `centre_of_mas`, did you mean `centre_of_mass`?",
    },
    Case {
        fixture: "models/wagon",
        find: "dofs: [",
        replace: "colour: \"red\", dofs: [",
        field: "colour",
        container: "Body",
        expected: BODY,
        message: "unknown field `colour` in `Body`",
    },
    Case {
        fixture: "models/wagon-A",
        find: "inertia: (jx: 6600.0",
        replace: "inertia: (Jx: 6600.0",
        field: "Jx",
        container: "Inertia",
        expected: &["jx", "jy", "dxy"],
        message: "unknown field `Jx`, did you mean `jx`?",
    },
    Case {
        fixture: "models/wagon-A",
        find: "position: (2.6",
        replace: "positon: (2.6",
        field: "positon",
        container: "Load",
        expected: &["name", "mass", "position", "size"],
        message: "unknown field `positon`, did you mean `position`?",
    },
    Case {
        fixture: "models/wagon-A",
        find: "lower: Rail(Left), stiffness:",
        replace: "lower: Rail(Left), stifness:",
        field: "stifness",
        container: "Link",
        expected: &["name", "at", "upper", "lower", "stiffness", "damping"],
        message: "unknown field `stifness`, did you mean `stiffness`?",
    },
    Case {
        fixture: "models/wagon-A",
        find: "at: (0.0, 1.2)",
        replace: "at: (0.0, 1.2), z: 2.0",
        field: "z",
        container: "Point",
        expected: &["name", "body", "at"],
        message: "unknown field `z` in `Point`",
    },
    Case {
        fixture: "scenarios/wedges-I",
        find: "duration:",
        replace: "durration:",
        field: "durration",
        container: "Scenario",
        expected: &["name", "parameters", "speed", "start", "duration", "step", "track"],
        message: "unknown field `durration`, did you mean `duration`?",
    },
    Case {
        fixture: "scenarios/wedges-I",
        find: "right: [",
        replace: "rigth: [",
        field: "rigth",
        container: "Track",
        expected: &["left", "right"],
        message: "unknown field `rigth`, did you mean `right`?",
    },
    Case {
        fixture: "scenarios/wedges-I",
        find: "height: 0.03",
        replace: "heigth: 0.03",
        field: "heigth",
        container: "Wedge",
        expected: WEDGE,
        message: "unknown field `heigth`, did you mean `height`?",
    },
    Case {
        fixture: "scenarios/wedges-I",
        find: "height: 0.03",
        replace: "height: 0.03, heigth: 0.05",
        field: "heigth",
        container: "Wedge",
        expected: WEDGE,
        message: "unknown field `heigth`, did you mean `height`?",
    },
    Case {
        fixture: "scenarios/plate-wedge",
        find: "Wedge(start: 0.0, length: 0.2, height: 0.01)",
        replace: "Ramp(strat: 0.0, length: 0.2, height: 0.01)",
        field: "strat",
        container: "Ramp",
        expected: WEDGE,
        message: "unknown field `strat`, did you mean `start`?",
    },
    Case {
        fixture: "scenarios/plate-wedge",
        find: "Wedge(start: 0.0, length: 0.2, height: 0.01)",
        replace: "Step(at: 0.0, height: 0.01, lenght: 3.0)",
        field: "lenght",
        container: "Step",
        expected: &["at", "height"],
        // Two edits from `height`: close enough to suggest, and the help
        // says a Step has no length.
        message: "unknown field `lenght`, did you mean `height`?",
    },
];

fn fixture_text(fixture: &str) -> String {
    let path = catalogue::fixtures_dir().join(format!("{fixture}.ron"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Reads the edited text the way its command would, through every entry
/// point of its kind, and checks they agree.
fn errors(case: &Case, text: &str) -> ModelErrors {
    if case.fixture.starts_with("models/") {
        let parsed = ModelFile::from_ron("edited", text).expect_err("an unknown field");
        let validated = Model::from_ron("edited", text).expect_err("an unknown field");
        assert_eq!(parsed, validated, "{}", case.field);
        validated
    } else {
        let model = catalogue::model("wagon");
        let parsed = ScenarioFile::from_ron("edited", text).expect_err("an unknown field");
        let validated = Scenario::from_ron("edited", text, &model).expect_err("an unknown field");
        assert_eq!(parsed, validated, "{}", case.field);
        validated
    }
}

#[test]
fn every_file_type_rejects_an_unknown_field_at_the_field() {
    for case in CASES {
        let original = fixture_text(case.fixture);
        let at =
            original.find(case.find).unwrap_or_else(|| panic!("{:?} not in {}", case.find, case.fixture));
        let text = original.replacen(case.find, case.replace, 1);
        let errors = errors(case, &text);
        assert_eq!(errors.0.len(), 1, "{}: {errors}", case.field);
        let error = &errors.0[0];
        assert_eq!(
            error.problem,
            Problem::UnknownField {
                field: case.field.to_owned(),
                container: Some(case.container.to_owned()),
                expected: case.expected,
            },
            "{}",
            case.field
        );
        assert_eq!(error.problem.to_string(), case.message);
        // The help names the type and lists its fields.
        let help = error.problem.help().expect("a help line");
        assert!(help.starts_with(&format!("`{}` takes ", case.container)), "{help}");
        for field in case.expected {
            assert!(help.contains(&format!("`{field}`")), "{help} lacks {field}");
        }
        // Located at the misspelt name, underlining all of it.
        let start = at + case.replace.find(case.field).expect("the field is in the replacement");
        assert_eq!(
            error.location,
            Location::from_span(&text, start..start + case.field.len()),
            "{}",
            case.field
        );
        assert_eq!(&text[error.location.span.clone()], case.field);
        assert_eq!(error.file, "edited");
    }
}

#[test]
fn the_cases_cover_every_type_with_fields() {
    let covered: BTreeSet<&str> = CASES.iter().map(|case| case.container).collect();
    let every: BTreeSet<&str> =
        ["Model", "Body", "Inertia", "Load", "Link", "Point", "Scenario", "Track", "Wedge", "Ramp", "Step"]
            .into_iter()
            .collect();
    assert_eq!(covered, every);
}

#[test]
fn a_misspelt_field_is_reported_as_unknown_not_as_the_missing_one() {
    // `heigth` instead of the required `height`: before the files were
    // strict, the struct variant ignored `heigth` and ron reported `height`
    // as missing, at the end of the Wedge.
    let text = fixture_text("scenarios/wedges-I").replacen("height: 0.03", "heigth: 0.03", 1);
    let errors = ScenarioFile::from_ron("edited", &text).expect_err("an unknown field");
    let message = errors.to_string();
    assert!(message.contains("unknown field `heigth`"), "{message}");
    assert!(!message.contains("missing"), "{message}");
}
