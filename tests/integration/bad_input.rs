//! Every kind of bad input the foundation rejects: exit status 2, a message
//! that names the problem, and the line and column of the offending text.
//!
//! Each case edits one valid file in one place; the expected line is the
//! line of the edit (or of a named marker) in the edited text, so the test
//! checks the location without hard-coding line numbers.

use crate::support::{railmodal, write_temp};

const MODEL: &str = r#"// A two-body bench model: every feature of the format in a few lines.
Model(
    name: "test bench",
    parameters: { "m": 20.0, "k": 2000.0, "b": 15.0 },
    bodies: [
        Body(
            name: "plate",
            dofs: [Bounce, Roll, Pitch],
            mass: "m",
            centre_of_mass: (0.0, 0.0, 0.1),
            inertia: (jx: 0.5, jy: 1.0, dxy: 0.1),
            loads: [Load(name: "z1", mass: 4.0, position: (0.2, 0.1, 0.15), size: (0.1, 0.1, 0.05))],
        ),
        Body(name: "frame", dofs: [Bounce, Pitch], mass: 10.0, centre_of_mass: (0.0, 0.0, 0.0), inertia: (jx: 0.2, jy: 0.4)),
    ],
    links: [
        Link(name: "upper-front", at: (0.3, 0.0), upper: "plate", lower: Body("frame"), stiffness: "k", damping: "b"),
        Link(name: "upper-left", at: (0.0, 0.2), upper: "plate", lower: Body("frame"), stiffness: "k"),
        Link(name: "upper-right", at: (-0.3, -0.2), upper: "plate", lower: Body("frame"), stiffness: "k"),
        Link(name: "front", at: (0.35, 0.0), upper: "frame", lower: Rail(Left), stiffness: 4000.0),
        Link(name: "rear", at: (-0.35, 0.0), upper: "frame", lower: Rail(Right), stiffness: 4000.0, damping: 20.0),
    ],
    sensors: [Point(name: "corner", body: "plate", at: (0.4, 0.25))],
)
"#;

const SCENARIO: &str = r#"Scenario(
    name: "bench run",
    speed: 0.5,
    start: -1.0,
    duration: 4.0,
    step: 0.001,
    track: (
        left: [
            Wedge(start: 0.0, length: 0.2, height: 0.01),
            Profile([(1.0, 0.0), (1.5, 0.01), (1.5, 0.0)]),
        ],
        right: [
            Ramp(start: 0.5, length: 0.3, height: 0.005),
            Step(at: 2.0, height: -0.002),
        ],
    ),
)
"#;

/// One edit that makes a valid file invalid.
struct Case {
    /// What the edit breaks.
    name: &'static str,
    /// Text that occurs exactly once in the valid file…
    find: &'static str,
    /// …and what it becomes.
    replace: &'static str,
    /// A fragment the error message must contain.
    message: &'static str,
    /// Text on the line the error must point at; "" means the edit's line.
    line_of: &'static str,
    /// A fragment the help line must contain; "" checks none.
    help: &'static str,
}

const fn case(name: &'static str, find: &'static str, replace: &'static str, message: &'static str) -> Case {
    Case { name, find, replace, message, line_of: "", help: "" }
}

const MODEL_CASES: &[Case] = &[
    case(
        "unknown upper body",
        r#"upper: "plate", lower: Body("frame"), stiffness: "k", damping"#,
        r#"upper: "plat", lower: Body("frame"), stiffness: "k", damping"#,
        "unknown body `plat` (upper body of link `upper-front`)",
    ),
    case(
        "unknown body suggests the closest",
        r#"body: "plate", at"#,
        r#"body: "plates", at"#,
        "did you mean `plate`?",
    ),
    case(
        "unknown lower body",
        r#"(0.0, 0.2), upper: "plate", lower: Body("frame")"#,
        r#"(0.0, 0.2), upper: "plate", lower: Body("frme")"#,
        "unknown body `frme` (lower body of link `upper-left`)",
    ),
    case(
        "unknown sensor body",
        r#"body: "plate", at"#,
        r#"body: "deck", at"#,
        "unknown body `deck` (body of sensor `corner`)",
    ),
    case(
        "unknown parameter",
        "Rail(Left), stiffness: 4000.0",
        r#"Rail(Left), stiffness: "k_front""#,
        "unknown parameter `k_front`",
    ),
    case("unknown rail", "Rail(Left)", "Rail(Middle)", "Middle"),
    case("duplicate body name", r#"name: "frame""#, r#"name: "plate""#, "duplicate body name `plate`")
        .at(r#"Body(name: "plate""#),
    case(
        "a sensor named as a link",
        r#"Point(name: "corner""#,
        r#"Point(name: "front""#,
        "the sensor name `front` is already the name of a link",
    ),
    case(
        "a link named as a parameter",
        r#"Link(name: "rear""#,
        r#"Link(name: "k""#,
        "the link name `k` is already the name of a parameter",
    ),
    case(
        "a load named as a body",
        r#"Load(name: "z1""#,
        r#"Load(name: "frame""#,
        "the load name `frame` is already the name of a body",
    ),
    case(
        "a model name with a newline",
        r#"name: "test bench""#,
        r#"name: "test\n\\input{/etc/passwd}""#,
        "the model's name holds the control character U+000A",
    ),
    case(
        "a model name with a terminal escape",
        r#"name: "test bench""#,
        r#"name: "test \u{1b}[2J bench""#,
        "the model's name holds the control character U+001B",
    ),
    case(
        "a model name with a right-to-left override",
        r#"name: "test bench""#,
        r#"name: "test \u{202e}hcneb""#,
        "the model's name holds the control character U+202E",
    ),
    case(
        "a sensor named t",
        r#"Point(name: "corner""#,
        r#"Point(name: "t""#,
        "the sensor name `t` is reserved",
    ),
    case(
        "duplicate link name",
        r#"name: "upper-right""#,
        r#"name: "upper-left""#,
        "duplicate link name `upper-left`",
    )
    .at(r#""upper-left", at: (-0.3"#),
    case(
        "duplicate parameter name",
        r#""b": 15.0 }"#,
        r#""b": 15.0, "k": 1.0 }"#,
        "duplicate parameter name `k`",
    ),
    case(
        "duplicate load name",
        r#"size: (0.1, 0.1, 0.05))]"#,
        r#"size: (0.1, 0.1, 0.05)), Load(name: "z1", mass: 1.0, position: (0.0, 0.0, 0.2))]"#,
        "duplicate load name `z1`",
    ),
    case("invalid link name", r#"name: "front""#, r#"name: "front, left""#, "may hold only letters, digits"),
    case(
        "invalid parameter name",
        r#""b": 15.0 }"#,
        r#""b": 15.0, "2b": 1.0 }"#,
        "parameter name `2b` must start with a letter",
    ),
    case("empty DOF list", "dofs: [Bounce, Pitch]", "dofs: []", "body `frame` has no degrees of freedom"),
    case(
        "repeated DOF",
        "dofs: [Bounce, Pitch]",
        "dofs: [Bounce, Pitch, Bounce]",
        "lists the DOF bounce twice",
    ),
    case("zero mass", "mass: 10.0", "mass: 0.0", "mass of body `frame` must be positive, found 0 kg"),
    case(
        "negative mass through a parameter",
        r#""m": 20.0"#,
        r#""m": -20.0"#,
        "mass of body `plate` must be positive, found -20 kg",
    )
    .at(r#"mass: "m""#),
    case(
        "negative load mass",
        "mass: 4.0",
        "mass: -4.0",
        "mass of load `z1` on body `plate` must be positive",
    ),
    case(
        "negative load size",
        "size: (0.1, 0.1, 0.05)",
        "size: (0.1, -0.1, 0.05)",
        "size along y of load `z1` on body `plate` must not be negative",
    ),
    case(
        "zero Jx on a body that rolls",
        "dofs: [Bounce, Pitch], mass: 10.0, centre_of_mass: (0.0, 0.0, 0.0), inertia: (jx: 0.2",
        "dofs: [Bounce, Roll, Pitch], mass: 10.0, centre_of_mass: (0.0, 0.0, 0.0), inertia: (jx: 0.0",
        "Jx of body `frame` (with its loads; it rolls) must be positive, found 0",
    ),
    case(
        "zero Jy on a body that pitches",
        "jy: 0.4",
        "jy: 0.0",
        "Jy of body `frame` (with its loads; it pitches) must be positive, found 0",
    ),
    case("negative base inertia", "jx: 0.2", "jx: -0.2", "jx of body `frame` must not be negative"),
    case(
        "inertia not positive definite",
        "dxy: 0.1",
        "dxy: 5.0",
        "inertia of body `plate` is not positive definite",
    ),
    case(
        "link with neither spring nor damper",
        "Rail(Left), stiffness: 4000.0)",
        "Rail(Left))",
        "link `front` has neither stiffness nor damping",
    ),
    case(
        "link with zero spring and damper",
        "Rail(Left), stiffness: 4000.0)",
        "Rail(Left), stiffness: 0.0, damping: 0)",
        "link `front` has neither stiffness nor damping",
    )
    .at(r#"name: "front""#),
    case(
        "negative stiffness",
        "stiffness: 4000.0, damping: 20.0",
        "stiffness: -4000.0, damping: 20.0",
        "stiffness of link `rear` must not be negative, found -4000 N/m",
    ),
    case(
        "negative damping",
        "stiffness: 4000.0, damping: 20.0",
        "stiffness: 4000.0, damping: -20.0",
        "damping of link `rear` must not be negative",
    ),
    case(
        "link from a body to itself",
        r#"upper: "plate", lower: Body("frame"), stiffness: "k", damping"#,
        r#"upper: "plate", lower: Body("plate"), stiffness: "k", damping"#,
        "link `upper-front` connects body `plate` to itself",
    ),
    case("NaN mass", "mass: 10.0", "mass: NaN", "mass of body `frame` is NaN, not a finite number"),
    case(
        "infinite position",
        "at: (0.35, 0.0)",
        "at: (inf, 0.0)",
        "position x of link `front` is inf, not a finite number",
    ),
    case(
        "infinite parameter",
        r#""k": 2000.0"#,
        r#""k": -inf"#,
        "parameter `k` is -inf, not a finite number",
    ),
    case(
        "negative gravity",
        r#"name: "test bench","#,
        r#"name: "test bench", gravity: -9.81,"#,
        "gravity g (it acts along −z) must not be negative",
    ),
    case(
        "unknown field",
        "centre_of_mass: (0.0, 0.0, 0.1),",
        "centre_of_mass: (0.0, 0.0, 0.1), colour: \"red\",",
        "unknown field `colour` in `Body`",
    )
    .help("`Body` takes the fields `name`, `dofs`, `mass`, `centre_of_mass`, `inertia` and `loads`"),
    case(
        "misspelt model field",
        r#"name: "test bench","#,
        r#"nmae: "test bench","#,
        "unknown field `nmae`, did you mean `name`?",
    )
    .help("`Model` takes the fields `name`, `gravity`, `parameters`, `bodies`, `links` and `sensors`"),
    case(
        "misspelt body field",
        "centre_of_mass: (0.0, 0.0, 0.1),",
        "centre_of_mas: (0.0, 0.0, 0.1),",
        "unknown field `centre_of_mas`, did you mean `centre_of_mass`?",
    ),
    case("misspelt inertia field", "dxy: 0.1", "dyx: 0.1", "unknown field `dyx`, did you mean `dxy`?")
        .help("`Inertia` takes the fields `jx`, `jy` and `dxy`"),
    case(
        "misspelt load field",
        "position: (0.2, 0.1, 0.15)",
        "positon: (0.2, 0.1, 0.15)",
        "unknown field `positon`, did you mean `position`?",
    )
    .help("`Load` takes the fields `name`, `mass`, `position` and `size`"),
    case(
        "misspelt link field",
        "stiffness: 4000.0, damping: 20.0",
        "stiffness: 4000.0, dampng: 20.0",
        "unknown field `dampng`, did you mean `damping`?",
    )
    .help("`Link` takes the fields `name`, `at`, `upper`, `lower`, `stiffness` and `damping`"),
    case(
        "unknown sensor field",
        "at: (0.4, 0.25))",
        "at: (0.4, 0.25), z: 2.0)",
        "unknown field `z` in `Point`",
    )
    .help("`Point` takes the fields `name`, `body` and `at`"),
    // ron points at the end of the struct that lacks the field.
    case("missing field", "            mass: \"m\",\n", "", "missing field named `mass` in `Body`")
        .at("),\n        Body(name: \"frame\""),
    case("wrong type for a number", "mass: 10.0", "mass: [10.0]", "a number or the name of a parameter"),
    case("wrong type for a name", r#"name: "frame""#, "name: 7", "string"),
    case("unknown DOF variant", "dofs: [Bounce, Pitch]", "dofs: [Bounce, Yaw]", "Yaw"),
    // A RON string may span lines, so the parser only stumbles on the next line.
    case("unclosed string", r#"name: "test bench","#, r#"name: "test bench,"#, "Expected comma")
        .at("parameters: {"),
    case(
        "a mass of 1e300 kg",
        "mass: 10.0",
        "mass: 1e300",
        "mass of body `frame` is 1e300, outside the magnitudes railmodal computes with",
    ),
    case(
        "a stiffness of 1e-300 N/m",
        "stiffness: 4000.0, damping: 20.0",
        "stiffness: 1e-300, damping: 20.0",
        "is 1e-300, outside the magnitudes railmodal computes with (1e-12 to 1e15 in SI units, or 0)",
    ),
    case(
        "a huge parameter",
        r#""k": 2000.0"#,
        r#""k": 3e20"#,
        "parameter `k` is 3e20, outside the magnitudes",
    ),
    case("an infinite coordinate", "at: (0.4, 0.25)", "at: (inf, 0.25)", "not a finite number"),
    case(
        "a truncated file",
        "    sensors: [Point(name: \"corner\", body: \"plate\", at: (0.4, 0.25))],\n)\n",
        "    sensors: [Point(name: \"corner\", body: \"plate\"",
        "the file ends before it is complete",
    ),
];

/// Strings where numbers go (issue 14, item 9: each gave a bare "Expected
/// float").
const STRING_NUMBER_CASES: &[Case] = &[
    case(
        "a number written as a string",
        r#""m": 20.0"#,
        r#""m": "20.0""#,
        "the number 20.0 is written as a string",
    )
    .help("write it without the quotes: 20.0"),
    case(
        "a parameter naming a parameter",
        r#""k": 2000.0"#,
        r#""k": "m""#,
        "parameter \"k\" is given the name `m`: a parameter's value is a number, not another parameter",
    )
    .help("only the quantities of bodies, loads and links"),
    case(
        "gravity naming a parameter",
        "    parameters:",
        "    gravity: \"g\",\n    parameters:",
        "`gravity` takes a number, not the name `g`",
    )
    .at("gravity: \"g\""),
];

impl Case {
    const fn at(self, line_of: &'static str) -> Case {
        Case { line_of, ..self }
    }

    const fn help(self, help: &'static str) -> Case {
        Case { help, ..self }
    }
}

const SCENARIO_CASES: &[Case] = &[
    case("an undefined name for a speed", "speed: 0.5", "speed: \"v\"", "unknown parameter `v`")
        .help("the file defines no parameters: add it to `parameters: { … }` or write a number"),
    case("zero speed", "speed: 0.5", "speed: 0.0", "`speed` must be positive, found 0 m/s"),
    case("negative speed", "speed: 0.5", "speed: -1", "`speed` must be positive, found -1 m/s"),
    case("zero step", "step: 0.001", "step: 0.0", "`step` must be positive, found 0 s"),
    case("negative duration", "duration: 4.0", "duration: -4.0", "`duration` must be positive, found -4 s"),
    case(
        "a billion samples",
        "duration: 4.0,\n    step: 0.001",
        "duration: 1.0e6,\n    step: 0.001",
        "1000000001 output samples",
    )
    .at("step: 0.001"),
    case("NaN start", "start: -1.0", "start: NaN", "`start` is NaN"),
    case(
        "negative wedge length",
        "length: 0.2",
        "length: -0.2",
        "`length` of Wedge 0 on the left rail must not be negative",
    ),
    case(
        "negative ramp length",
        "length: 0.3",
        "length: -0.3",
        "`length` of Ramp 0 on the right rail must not be negative",
    ),
    case(
        "infinite step height",
        "height: -0.002",
        "height: inf",
        "`height` of Step 1 on the right rail is inf",
    ),
    case(
        "decreasing profile",
        "(1.5, 0.01), (1.5, 0.0)",
        "(1.5, 0.01), (1.2, 0.0)",
        "profile point 2 has s = 1.2 m, before the previous point's s = 1.5 m",
    ),
    case(
        "three points at one s",
        "(1.5, 0.01), (1.5, 0.0)",
        "(1.5, 0.01), (1.5, 0.0), (1.5, 0.02)",
        "profile points 1–3 all have s = 1.5 m",
    ),
    case("unknown profile element", "Step(at", "Bump(at", "Bump"),
    case(
        "unknown scenario field",
        "step: 0.001,",
        "step: 0.001, speed_unit: \"km/h\",",
        "unknown field `speed_unit` in `Scenario`",
    )
    .help(
        "`Scenario` takes the fields `name`, `parameters`, `speed`, `start`, `duration`, `step` and `track`",
    ),
    case(
        "misspelt scenario field",
        "duration: 4.0",
        "duraton: 4.0",
        "unknown field `duraton`, did you mean `duration`?",
    ),
    case("misspelt track field", "right: [", "rigth: [", "unknown field `rigth`, did you mean `right`?")
        .help("`Track` takes the fields `left` and `right`"),
    case(
        "misspelt wedge field",
        "height: 0.01),",
        "heigth: 0.01),",
        "unknown field `heigth`, did you mean `height`?",
    )
    .help("`Wedge` takes the fields `start`, `length` and `height`"),
    case(
        "extra wedge field",
        "Wedge(start: 0.0, length: 0.2, height: 0.01)",
        "Wedge(start: 0.0, length: 0.2, height: 0.01, heigth: 0.05)",
        "unknown field `heigth`, did you mean `height`?",
    ),
    case("misspelt ramp field", "Ramp(start:", "Ramp(strat:", "unknown field `strat`, did you mean `start`?")
        .help("`Ramp` takes the fields `start`, `length` and `height`"),
    case(
        "unknown step field",
        "Step(at: 2.0, height: -0.002)",
        "Step(at: 2.0, height: -0.002, lenght: 3.0)",
        "unknown field `lenght`",
    )
    .help("`Step` takes the fields `at` and `height`"),
    case("a wedge a light-year long", "length: 0.3", "length: 9.5e15", "is 9.5e15, outside the magnitudes"),
    case("a step of 1e-20 s", "step: 0.001", "step: 1e-20", "`step` is 1e-20, outside the magnitudes"),
];

fn line_of(text: &str, needle: &str) -> usize {
    let offset = text.find(needle).unwrap_or_else(|| panic!("marker {needle:?} not in the edited text"));
    1 + text[..offset].matches('\n').count()
}

/// Applies every case and collects what went wrong, so that one run shows
/// all failures.
fn run_cases(base: &str, cases: &[Case], run: impl Fn(&str) -> (String, crate::support::Run)) {
    let mut failures = Vec::new();
    for case in cases {
        assert_eq!(
            base.matches(case.find).count(),
            1,
            "case `{}`: {:?} must occur once",
            case.name,
            case.find
        );
        let edited = base.replacen(case.find, case.replace, 1);
        let marker = if case.line_of.is_empty() { case.replace } else { case.line_of };
        let line = line_of(&edited, marker);
        let (path, result) = run(&edited);
        // An unknown field is located at its name: line and column.
        let unknown_field = case
            .message
            .strip_prefix("unknown field `")
            .and_then(|rest| rest.split_once('`'))
            .map(|(field, _)| field);
        let location = if let Some(field) = unknown_field {
            let offset = base.find(case.find).unwrap_or(0)
                + case.replace.find(&format!("{field}:")).expect("the field is in the replacement");
            let line_start = edited[..offset].rfind('\n').map_or(0, |newline| newline + 1);
            let column = 1 + edited[line_start..offset].chars().count();
            format!("{path}:{line}:{column}\n")
        } else {
            format!("{path}:{line}:")
        };
        if result.status != Some(2) {
            failures
                .push(format!("{}: exit status {:?}, stderr:\n{}", case.name, result.status, result.stderr));
        } else if !result.stderr.contains(case.message) {
            failures.push(format!("{}: message lacks {:?}:\n{}", case.name, case.message, result.stderr));
        } else if !result.stderr.contains(&location) {
            failures.push(format!("{}: no location {location}:\n{}", case.name, result.stderr));
        } else if unknown_field
            .is_some_and(|field| !result.stderr.contains(&format!(" {}\n", "^".repeat(field.len()))))
        {
            failures.push(format!("{}: the field's name is not underlined:\n{}", case.name, result.stderr));
        } else if !case.help.is_empty() && !result.stderr.contains(&format!("= help: {}", case.help)) {
            failures.push(format!("{}: help lacks {:?}:\n{}", case.name, case.help, result.stderr));
        } else if result.stderr.contains("panicked") || result.stderr.contains("RUST_BACKTRACE") {
            failures.push(format!("{}: panicked:\n{}", case.name, result.stderr));
        } else if !result.stdout.is_empty() {
            failures.push(format!("{}: wrote to stdout:\n{}", case.name, result.stdout));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_bench_files_are_valid() {
    let model = write_temp("bench-model", MODEL);
    let scenario = write_temp("bench-scenario", SCENARIO);
    let run = railmodal(["check".as_ref(), model.as_os_str(), scenario.as_os_str()]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "unexpected warnings: {}", run.stderr);
}

#[test]
fn every_bad_model_is_rejected_with_its_location() {
    run_cases(MODEL, MODEL_CASES, |text| {
        let path = write_temp("bad-model", text);
        let run = railmodal(["check".as_ref(), path.as_os_str()]);
        (path.display().to_string(), run)
    });
}

#[test]
fn a_string_where_a_number_goes_is_named_for_what_it_is() {
    run_cases(MODEL, STRING_NUMBER_CASES, |text| {
        let path = write_temp("string-number", text);
        let run = railmodal(["check".as_ref(), path.as_os_str()]);
        (path.display().to_string(), run)
    });
}

#[test]
fn every_bad_scenario_is_rejected_with_its_location() {
    let model = write_temp("bench-model", MODEL);
    run_cases(SCENARIO, SCENARIO_CASES, |text| {
        let path = write_temp("bad-scenario", text);
        let run = railmodal(["check".as_ref(), model.as_os_str(), path.as_os_str()]);
        (path.display().to_string(), run)
    });
}

#[test]
fn every_command_rejects_a_bad_model_the_same_way() {
    let path = write_temp("bad-model", &MODEL.replacen("mass: 10.0", "mass: -1.0", 1));
    for command in ["check", "static", "matrices"] {
        let run = railmodal([command.as_ref(), path.as_os_str()]);
        assert_eq!(run.status, Some(2), "{command}: {}", run.stderr);
        assert!(run.stderr.contains("mass of body `frame` must be positive"), "{command}: {}", run.stderr);
        assert!(run.stderr.contains("help: write a number greater than zero"), "{command}: {}", run.stderr);
    }
}

#[test]
fn all_problems_of_a_file_are_reported_at_once() {
    let text = MODEL.replacen("mass: 10.0", "mass: -1.0", 1).replacen("jy: 0.4", "jy: -0.4", 1);
    let path = write_temp("two-problems", &text);
    let run = railmodal(["check".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2));
    assert!(
        run.stderr.contains("mass of body `frame`") && run.stderr.contains("jy of body `frame`"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("2 problems"), "{}", run.stderr);
}

/// Regression: serde stops at the first unknown field, so `check` named only
/// the first of two misspelt fields although it promises every problem.
#[test]
fn every_misspelt_field_is_reported_at_once() {
    let text = MODEL
        .replacen("inertia: (jx: 0.2, jy: 0.4)", "inertia: (jx: 0.2, jyy: 0.4)", 1)
        .replacen("stiffness: 4000.0, damping: 20.0", "stiffness: 4000.0, dampnig: 20.0", 1)
        .replacen("name: \"test bench\"", "nmae: \"test bench\"", 1);
    let path = write_temp("three-misspelt", &text);
    let run = railmodal(["check".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    for field in ["nmae", "jyy", "dampnig"] {
        let line = line_of(&text, &format!("{field}:"));
        let column = 1 + text
            .lines()
            .nth(line - 1)
            .and_then(|text| text.find(&format!("{field}:")))
            .expect("the field is on its line");
        assert!(run.stderr.contains(&format!("unknown field `{field}`")), "{field}: {}", run.stderr);
        assert!(
            run.stderr.contains(&format!(":{line}:{column}\n")),
            "{field} at {line}:{column}: {}",
            run.stderr
        );
    }
    // `name` is then missing, but that is the misspelling, said once.
    assert!(!run.stderr.contains("missing"), "{}", run.stderr);
    assert!(run.stderr.contains("3 problems"), "{}", run.stderr);
}

#[test]
fn a_body_that_nothing_holds_is_a_clear_error() {
    let text = MODEL.replacen(
        "    ],\n    links",
        "        Body(name: \"loose\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, 0.0)),\n    ],\n    links",
        1,
    );
    let path = write_temp("loose-body", &text);
    // One judgement of validity (issue 14, item 4): every analysis of the
    // model refuses it as `check` does, none prints a 0 Hz mode.
    let commands: [&[&str]; 6] = [
        &["check"],
        &["static"],
        &["modes"],
        &["polynomial"],
        &["frf", "--input", "front", "--output", "plate.bounce"],
        &["sweep", "--parameter", "k", "--from", "1000", "--to", "3000", "--steps", "3"],
    ];
    for command in commands {
        let mut arguments: Vec<std::ffi::OsString> = vec![command[0].into(), path.clone().into()];
        arguments.extend(command[1..].iter().map(std::ffi::OsString::from));
        let run = railmodal(arguments);
        assert_eq!(run.status, Some(2), "{}", run.stderr);
        assert!(run.stderr.contains("nothing holds loose.bounce"), "{}", run.stderr);
        // Pointed at the body's name, on the line the edit added.
        assert!(run.stderr.contains(&format!("{}:15:", path.display())), "{}", run.stderr);
    }
}

#[test]
fn a_mechanism_is_reported_with_its_free_motion() {
    // Two springs under a plate that bounces, rolls and pitches: it can turn
    // freely about the line through them.
    let text = MODEL.replacen(
        r#"        Link(name: "upper-right", at: (-0.3, -0.2), upper: "plate", lower: Body("frame"), stiffness: "k"),
"#,
        "",
        1,
    );
    let path = write_temp("mechanism", &text);
    let run = railmodal(["static".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("the stiffness matrix is singular"), "{}", run.stderr);
    assert!(run.stderr.contains("plate.roll") && run.stderr.contains("plate.pitch"), "{}", run.stderr);
    assert!(run.stderr.contains(&format!("{}:7:", path.display())), "{}", run.stderr);
    assert!(run.stderr.contains("help: attach a spring"), "{}", run.stderr);
}

/// A free motion of a body other than the first is reported at that body:
/// a third body that bounces and pitches on a single spring off its centre.
#[test]
fn a_mechanism_is_located_at_the_body_that_moves() {
    let text = MODEL
        .replacen(
            "    ],\n    links",
            "        Body(name: \"rocker\", dofs: [Bounce, Pitch], mass: 2.0, centre_of_mass: (0.0, 0.0, 0.0), inertia: (jx: 0.1, jy: 0.1)),\n    ],\n    links",
            1,
        )
        .replacen(
            "    ],\n    sensors",
            "        Link(name: \"rocker-spring\", at: (0.1, 0.0), upper: \"rocker\", lower: Rail(Left), stiffness: 1000.0),\n    ],\n    sensors",
            1,
        );
    let (model, _) = railmodal_model::Model::from_ron("rocker", &text).expect("valid");
    let system = railmodal_assembly::System::new(&model);
    let error = railmodal_assembly::static_equilibrium(&model, &system).expect_err("a mechanism");
    assert!(
        matches!(error, railmodal_assembly::AssemblyError::SingularStiffness { body: 2, .. }),
        "{error:?}"
    );
    assert_eq!(error.body(), Some(2));
    let path = write_temp("rocker", &text);
    let run = railmodal(["static".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("rocker.bounce") && run.stderr.contains("rocker.pitch"), "{}", run.stderr);
    // Underlined at `rocker`'s name (line 15), not at the first body's (line 7).
    assert!(run.stderr.contains(&format!("{}:15:", path.display())), "{}", run.stderr);
    assert!(!run.stderr.contains(&format!("{}:7:", path.display())), "{}", run.stderr);
}

/// A track that puts a wheel in tension before anything moves (one rail
/// 0.2 m above the other under a plate that only bounces): the one-sided
/// response has no static state to start from, and says so with what to do;
/// the linear model still runs. The message is located at the wheel's link.
#[test]
fn a_wheel_in_tension_at_the_start_is_refused_with_help() {
    let model = write_temp(
        "tension-model",
        "Model(name: \"plate\", bodies: [Body(name: \"plate\", dofs: [Bounce], mass: 1000.0, centre_of_mass: (0.0, 0.0, 0.0))],
          links: [
            Link(name: \"w1\", at: (0.0, 0.2), upper: \"plate\", lower: Rail(Left), stiffness: 1e5),
            Link(name: \"w2\", at: (0.0, -0.2), upper: \"plate\", lower: Rail(Right), stiffness: 1e5),
          ])",
    );
    let scenario = write_temp(
        "tension-scenario",
        "Scenario(name: \"twist\", speed: 1.0, duration: 1.0, step: 0.01, track: (left: [Step(at: -5.0, height: 0.2)]))",
    );
    for command in ["respond", "verify", "converge"] {
        let run = railmodal([command.as_ref(), model.as_os_str(), scenario.as_os_str()]);
        assert_eq!(run.status, Some(2), "{command}: {}", run.stderr);
        assert!(run.stderr.contains("wheel `w2` carries -5.095000e3 N at t = 0 (tension)"), "{}", run.stderr);
        assert!(run.stderr.contains("help: start the run"), "{}", run.stderr);
        // Located at the wheel's link (line 4 of the model: `name: "w2"`).
        assert!(run.stderr.contains(&format!("--> {}:4:24", model.display())), "{}", run.stderr);
        assert!(run.stdout.is_empty());
    }
    let linear = railmodal([
        "respond".as_ref(),
        model.as_os_str(),
        scenario.as_os_str(),
        "--contact".as_ref(),
        "linear".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(linear.status, Some(0), "{}", linear.stderr);
}

#[test]
fn a_missing_file_is_a_clear_error() {
    let run = railmodal(["static", "no/such/model.ron"]);
    assert_eq!(run.status, Some(2));
    assert!(
        run.stderr.contains("cannot read `no/such/model.ron`: No such file or directory"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_file_that_is_not_text_is_a_clear_error() {
    let path = write_temp("binary", "");
    std::fs::write(&path, [0xff, 0xfe, 0x00, 0x81]).expect("write");
    let run = railmodal(["check".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("not UTF-8"), "{}", run.stderr);
}

#[test]
fn a_usage_error_exits_with_status_2() {
    let run = railmodal(["static"]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("MODEL"), "{}", run.stderr);
    let run = railmodal(["static", "x.ron", "--format", "yaml"]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("yaml"), "{}", run.stderr);
}

#[test]
fn a_rail_that_no_link_uses_is_warned_about() {
    let model = write_temp("left-only", &MODEL.replacen("Rail(Right)", "Rail(Left)", 1));
    let scenario = write_temp("both-rails", SCENARIO);
    let run = railmodal(["check".as_ref(), model.as_os_str(), scenario.as_os_str()]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("warning: the right rail has a profile but no link of model `test bench` stands on it"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains(&format!("{}:12:", scenario.display())), "{}", run.stderr);
}

#[test]
fn an_unused_parameter_is_warned_about() {
    let model = write_temp("unused", &MODEL.replacen(r#""b": 15.0 }"#, r#""b": 15.0, "spare": 1.0 }"#, 1));
    let run = railmodal(["check".as_ref(), model.as_os_str()]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stderr.contains("warning: parameter `spare` is defined but never used"), "{}", run.stderr);
}

/// A UTF-8 byte-order mark, which some editors write, is not a syntax
/// error, and locations after it are those an editor shows (issue 14,
/// item 9).
#[test]
fn a_byte_order_mark_is_read_past() {
    let valid = write_temp("bom-valid.ron", &format!("\u{feff}{MODEL}"));
    let run = railmodal(["check".as_ref(), valid.as_os_str()]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let invalid =
        write_temp("bom-invalid.ron", &format!("\u{feff}{}", MODEL.replacen("mass: \"m\"", "mass: -1.0", 1)));
    let run = railmodal(["check".as_ref(), invalid.as_os_str()]);
    assert_eq!(run.status, Some(2));
    let line = MODEL.lines().position(|l| l.contains("mass: \"m\"")).expect("line") + 1;
    assert!(run.stderr.contains(&format!("{}:{line}:19", invalid.display())), "{}", run.stderr);
}

/// Errors found after validation — a sweep's value that breaks the model, a
/// symbol that two things would share — point at the parameter in the file
/// (issue 14, item 9: they carried the file name only).
#[test]
fn errors_found_after_validation_are_located_at_the_parameter() {
    let wagon = crate::support::model_fixture("wagon-B");
    let text = std::fs::read_to_string(&wagon).expect("fixture");
    let parameters_line = 1 + text.lines().position(|line| line.contains("\"k_s\":")).expect("k_s");
    let column = 1 + text.lines().nth(parameters_line - 1).expect("line").find("\"k_s\"").expect("key");
    for format in ["csv", "json"] {
        let run = railmodal([
            "sweep",
            &wagon,
            "--parameter",
            "k_s",
            "--from",
            "1e6",
            "--to",
            "-1e6",
            "--steps",
            "5",
            "--format",
            format,
        ]);
        assert_eq!(run.status, Some(2), "{}", run.stderr);
        assert!(run.stdout.is_empty(), "{format}: nothing printed before the refusal");
        assert!(
            run.stderr.contains("at step 2 (k_s = 0): link `secondary-1L` has neither stiffness nor damping"),
            "{}",
            run.stderr
        );
        assert!(run.stderr.contains(&format!("wagon-B.ron:{parameters_line}:{column}\n")), "{}", run.stderr);
        assert!(run.stderr.contains("= help: choose --from and --to"), "{}", run.stderr);
    }
    let clash = MODEL.replace(r#""b": 15.0 }"#, r#""b": 15.0, "m_plate": 1.0 }"#);
    let path = write_temp("symbol-clash", &clash);
    // Refused by validation, so by `check` as by the symbolic commands.
    let check: [&std::ffi::OsStr; 2] = ["check".as_ref(), path.as_os_str()];
    let matrices: [&std::ffi::OsStr; 3] = ["matrices".as_ref(), path.as_os_str(), "--symbolic".as_ref()];
    for arguments in [&check[..], &matrices[..]] {
        let run = railmodal(arguments);
        assert_eq!(run.status, Some(2), "{}", run.stderr);
        assert!(
            run.stderr.contains("the parameter `m_plate` has the name of a derived quantity of body `plate`"),
            "{}",
            run.stderr
        );
        let line = 1 + clash.lines().position(|l| l.contains("\"m_plate\"")).expect("the parameter");
        assert!(run.stderr.contains(&format!(".ron:{line}:")), "{}", run.stderr);
        assert!(run.stderr.contains("= help: rename the parameter"), "{}", run.stderr);
    }
}

/// What a new user tripped on (issue 26, item 20), each with the command
/// that showed it: the model and scenario given the other way round got a
/// bare "Expected struct `Model` but found `Scenario`"; `--outputs rise`
/// with linear contact said the model had no links of that kind; the
/// unknown-column error did not mention `--map`.
#[test]
fn a_new_users_slips_get_messages_that_say_what_to_do() {
    let model = crate::support::model_fixture("quarter");
    let scenario = crate::support::scenario_fixture("plate-wedge");
    let swapped = railmodal(["respond", &scenario, &model]);
    assert_eq!(swapped.status, Some(2), "{}", swapped.stderr);
    assert!(
        swapped.stderr.contains("this is a scenario file (`Scenario(…)`), where a model file is expected"),
        "{}",
        swapped.stderr
    );
    assert!(swapped.stderr.contains("the model file comes first"), "{}", swapped.stderr);
    let rise = railmodal(["respond", &model, &scenario, "--outputs", "rise", "--contact", "linear"]);
    assert_eq!(rise.status, Some(2), "{}", rise.stderr);
    assert!(rise.stderr.contains("exists only with one-sided contact"), "{}", rise.stderr);
    let measured = write_temp("unknown-column", "t,LVDT-1\n0.0,0.0\n0.1,0.001\n");
    let compare = railmodal(["compare", &model, &scenario, measured.to_str().expect("utf-8")]);
    assert_eq!(compare.status, Some(2), "{}", compare.stderr);
    assert!(compare.stderr.contains("--map COLUMN=CHANNEL"), "{}", compare.stderr);
}
