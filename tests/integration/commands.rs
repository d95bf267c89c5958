//! The commands' outputs on fixtures: the contract keys of docs/commands.md, and
//! the printed numbers against the library's.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue as catalogue;

use crate::support::{fresh_directory, json, model_fixture, railmodal, scenario_fixture};

#[test]
fn static_json_has_the_contract_keys_and_the_library_values() {
    for &stem in catalogue::MODELS {
        let value = json(&railmodal(["static", &model_fixture(stem), "--format", "json"]));
        let model = catalogue::model(stem);
        let system = System::new(&model);
        let expected = static_equilibrium(&model, &system).expect("solvable");
        let dofs: Vec<String> = serde_json::from_value(value["dofs"].clone()).expect("dofs");
        assert_eq!(dofs, model.dof_names(), "{stem}");
        let displacement: Vec<f64> =
            serde_json::from_value(value["displacement"].clone()).expect("displacement");
        // JSON numbers are printed in full: the values come back exactly.
        assert_eq!(displacement, expected.displacement, "{stem}");
        let links = value["links"].as_array().expect("links");
        assert_eq!(links.len(), model.links.len());
        for (link, load) in links.iter().zip(&expected.links) {
            assert_eq!(link["name"], load.name.as_str());
            assert_eq!(link["deflection"].as_f64(), Some(load.deflection));
            assert_eq!(link["force"].as_f64(), Some(load.force));
        }
    }
}

#[test]
fn static_text_shows_units_and_the_weight_balance() {
    let run = railmodal(["static", &model_fixture("wagon-B")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    for needle in
        ["body.bounce", "mm", "mrad", "deflection [mm]", "force [kN]", "primary-11L", "weighs 209.934 kN"]
    {
        assert!(run.stdout.contains(needle), "missing {needle:?}:\n{}", run.stdout);
    }
}

/// Each DOF's unit is its kind's (`DofKind::unit`): m for bounce, rad for
/// roll and pitch in CSV, thousandths of them in the text table.
#[test]
fn static_units_are_those_of_each_dofs_kind() {
    for &stem in catalogue::MODELS {
        let model = catalogue::model(stem);
        let csv = railmodal(["static", &model_fixture(stem), "--format", "csv"]);
        assert_eq!(csv.status, Some(0), "{}", csv.stderr);
        let text = railmodal(["static", &model_fixture(stem)]);
        assert_eq!(text.status, Some(0), "{}", text.stderr);
        for &dof in &model.dofs {
            let name = model.dof_name(dof);
            let row = csv
                .stdout
                .lines()
                .find(|line| line.starts_with(&format!("displacement,{name},")))
                .unwrap_or_else(|| panic!("{stem}: no row for {name}"));
            assert_eq!(row.rsplit(',').next(), Some(dof.kind.unit()), "{stem}: {row}");
            let line = text
                .stdout
                .lines()
                .find(|line| line.split_whitespace().next() == Some(name.as_str()))
                .unwrap_or_else(|| panic!("{stem}: no line for {name}"));
            let readable = format!("m{}", dof.kind.unit());
            assert_eq!(line.split_whitespace().last(), Some(readable.as_str()), "{stem}: {line}");
        }
    }
}

#[test]
fn static_csv_reads_back_to_the_same_numbers() {
    let run = railmodal(["static", &model_fixture("spatial"), "--format", "csv"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let model = catalogue::model("spatial");
    let expected = static_equilibrium(&model, &System::new(&model)).expect("solvable");
    let mut lines = run.stdout.lines();
    assert_eq!(lines.next(), Some("quantity,name,value,unit"));
    let rows: Vec<Vec<&str>> = lines.map(|line| line.split(',').collect()).collect();
    let value = |quantity: &str, name: &str| -> f64 {
        let row = rows.iter().find(|row| row[0] == quantity && row[1] == name).expect("row");
        row[2].parse().expect("number")
    };
    assert_eq!(value("displacement", "plate.roll"), expected.displacement[1]);
    assert_eq!(value("force", "spring-3"), expected.links[2].force);
}

#[test]
fn matrices_json_holds_every_matrix_with_the_library_values() {
    let value = json(&railmodal(["matrices", &model_fixture("wagon-D-damped"), "--format", "json"]));
    let model = catalogue::model("wagon-D-damped");
    let system = System::new(&model);
    let matrix = |key: &str| -> Vec<Vec<f64>> {
        serde_json::from_value(value[key].clone()).unwrap_or_else(|error| panic!("{key}: {error}"))
    };
    let assembled = &system.assembled;
    let normalised = system.normalised();
    for (key, expected) in [
        ("mass", &assembled.mass),
        ("damping", &assembled.damping),
        ("stiffness", &assembled.stiffness),
        ("input_stiffness", &assembled.input_stiffness),
        ("input_damping", &assembled.input_damping),
        ("normalised_mass", &normalised.mass),
        ("normalised_stiffness", &normalised.stiffness),
        ("normalised_damping", &normalised.damping),
        ("normalised_input_stiffness", &normalised.input_stiffness),
        ("normalised_input_damping", &normalised.input_damping),
    ] {
        let rows = matrix(key);
        assert_eq!(rows.len(), expected.rows(), "{key}");
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row.as_slice(), expected.row(i), "{key} row {i}");
        }
    }
    let gravity: Vec<f64> = serde_json::from_value(value["gravity"].clone()).expect("gravity");
    assert_eq!(gravity, system.gravity);
    assert_eq!(value["inputs"].as_array().map(Vec::len), Some(8));
}

#[test]
fn matrices_text_and_csv_cover_every_matrix() {
    let text = railmodal(["matrices", &model_fixture("planar")]);
    assert_eq!(text.status, Some(0), "{}", text.stderr);
    for title in
        ["M, mass matrix", "B, damping matrix", "K, stiffness matrix", "Ke,", "Be,", "E + S = D·M", "D·K"]
    {
        assert!(text.stdout.contains(title), "missing {title:?}:\n{}", text.stdout);
    }
    let csv = railmodal(["matrices", &model_fixture("planar"), "--format", "csv"]);
    assert_eq!(csv.status, Some(0));
    assert!(csv.stdout.starts_with("matrix,row,column,value\n"));
    // Planar: 2 DOFs, 4 inputs. M, B, K: 4 entries each; Ke, Be: 8 each;
    // g and D: 2 each; the normalised five: 4 + 4 + 4 + 8 + 8.
    let rows = csv.stdout.lines().count() - 1;
    assert_eq!(rows, 3 * 4 + 2 * 8 + 2 * 2 + 3 * 4 + 2 * 8);
    assert!(csv.stdout.contains("stiffness,plate.bounce,plate.bounce,8000\n"), "{}", csv.stdout);
}

#[test]
fn check_summarises_the_model_and_the_scenario() {
    let run = railmodal(["check", &model_fixture("wagon-B"), &scenario_fixture("wedges-III")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    for needle in ["is valid", "9 DOFs", "17000.0", "-0.9", "8 inputs", "30001 samples", "primary-22R", "k_p"]
    {
        assert!(run.stdout.contains(needle), "missing {needle:?}:\n{}", run.stdout);
    }
    let value = json(&railmodal([
        "check",
        &model_fixture("wagon-B"),
        &scenario_fixture("wedges-III"),
        "--format",
        "json",
    ]));
    let body = &value["bodies"][0];
    let model = catalogue::model("wagon-B");
    let properties = model.bodies[0].mass_properties;
    assert_eq!(body["mass"].as_f64(), Some(properties.mass));
    assert_eq!(body["jx"].as_f64(), Some(properties.jx));
    assert_eq!(body["dxy"].as_f64(), Some(properties.dxy));
    assert_eq!(value["scenario"]["samples"], 30001);
    // III: the right rail's first wedge starts 0.75 m later, so the right
    // wheel of the leading wheelset (x = 5.6, 1 m before the origin) meets
    // it at 1.75 s.
    let right = &value["scenario"]["inputs"][1];
    assert_eq!(right["link"], "primary-11R");
    let first = right["breakpoints"][0].as_f64().expect("time");
    assert!((first - 1.75).abs() < 1e-12, "{first}");
}

#[test]
fn the_readme_commands_work() {
    // The main job of the README's set-up section.
    let run = railmodal(["modes", &model_fixture("wagon-A")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
}

#[test]
fn modes_json_has_the_contract_keys_and_the_library_values() {
    use railmodal_modal::undamped_modes;
    for &stem in catalogue::MODELS {
        let value = json(&railmodal(["modes", &model_fixture(stem), "--format", "json"]));
        let model = catalogue::model(stem);
        let system = System::new(&model);
        let modes = undamped_modes(&system).expect("modes");
        let dofs: Vec<String> = serde_json::from_value(value["dofs"].clone()).expect("dofs");
        assert_eq!(dofs, model.dof_names());
        let listed = value["modes"].as_array().expect("modes");
        assert_eq!(listed.len(), modes.len(), "{stem}");
        for (k, mode) in listed.iter().enumerate() {
            assert_eq!(mode["omega_rad_s"].as_f64(), Some(modes.omega[k]), "{stem}");
            assert_eq!(mode["frequency_hz"].as_f64(), Some(modes.frequency_hz(k)), "{stem}");
            let shape: Vec<f64> = serde_json::from_value(mode["shape"].clone()).expect("shape");
            assert_eq!(shape, modes.shape(k), "{stem}");
        }
        // damped_modes exactly when the model has a damper.
        let damped = value.get("damped_modes").and_then(|d| d.as_array());
        assert_eq!(damped.is_some(), system.is_damped(), "{stem}");
        if let Some(damped) = damped {
            let mut previous = 0.0;
            for mode in damped {
                let natural = mode["natural_frequency_hz"].as_f64().expect("natural frequency");
                assert!(
                    mode["damped_frequency_hz"].as_f64().is_some()
                        && mode["damping_ratio"].as_f64().is_some()
                );
                assert!(natural >= previous, "{stem}: not ascending");
                previous = natural;
            }
        }
    }
}

#[test]
fn modes_tables_for_papers_hold_every_mode() {
    let stem = model_fixture("wagon-B-damped");
    let markdown = railmodal(["modes", &stem, "--format", "markdown"]);
    assert_eq!(markdown.status, Some(0), "{}", markdown.stderr);
    assert!(markdown.stdout.contains("| mode | f [Hz] | ω [rad/s] | ζ |"), "{}", markdown.stdout);
    assert_eq!(
        markdown.stdout.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| mode")).count(),
        9
    );
    let latex = railmodal(["modes", &stem, "--format", "latex"]);
    assert!(latex.stdout.contains("\\begin{tabular}{r r r r l}") && latex.stdout.contains("\\end{tabular}"));
    assert_eq!(latex.stdout.matches(" \\\\\n").count(), 10, "{}", latex.stdout);
    let csv = railmodal(["modes", &stem, "--format", "csv"]);
    let mut lines = csv.stdout.lines();
    let header = lines.next().expect("header");
    assert!(header.starts_with("mode,frequency_hz,omega_rad_s,damping_ratio,description,share_body.bounce"));
    assert_eq!(lines.count(), 9);
    let text = railmodal(["modes", &stem]);
    for needle in ["bogie-1 pitch", "in phase", "antiphase", "Damped modes", "oscillatory"] {
        assert!(text.stdout.contains(needle), "missing {needle:?}:\n{}", text.stdout);
    }
}

#[test]
fn polynomial_json_has_the_contract_keys() {
    let value = json(&railmodal([
        "polynomial",
        &model_fixture("published/barton-fieldhouse-quarter-car"),
        "--format",
        "json",
    ]));
    let coefficients: Vec<f64> = serde_json::from_value(value["coefficients"].clone()).expect("coefficients");
    assert_eq!(coefficients.len(), 3);
    assert_eq!(coefficients[2], 1.0);
    assert!((coefficients[1] - 4783.0).abs() < 0.5 && (coefficients[0] - 2.93e5).abs() < 0.005e5);
    let roots: Vec<f64> = serde_json::from_value(value["roots_omega_rad_s"].clone()).expect("roots");
    let eigen: Vec<f64> = serde_json::from_value(value["eigen_omega_rad_s"].clone()).expect("eigen");
    for (root, eigen) in roots.iter().zip(&eigen) {
        assert!((root - eigen).abs() < 1e-9 * eigen);
    }
    // κᵢ = Σ|c_k||rᵢ|ᵏ / (|rᵢ||p′(rᵢ)|) for p(λ) = λ² + bλ + c, rᵢ = −ωᵢ².
    let kappa: Vec<f64> = serde_json::from_value(value["root_condition_numbers"].clone()).expect("κ");
    let (c, b) = (coefficients[0], coefficients[1]);
    let (w1, w2) = (eigen[0] * eigen[0], eigen[1] * eigen[1]);
    let expected = [(c + b * w1 + w1 * w1) / (w1 * (w2 - w1)), (c + b * w2 + w2 * w2) / (w2 * (w2 - w1))];
    for (got, want) in kappa.iter().zip(expected) {
        assert!((got - want).abs() < 1e-10 * want, "κ {got} against {want}");
    }
    let text = railmodal(["polynomial", &model_fixture("wagon")]);
    assert!(text.stdout.contains("condition κ") && text.stdout.contains('∞'), "{}", text.stdout);
    let repeated = json(&railmodal(["polynomial", &model_fixture("wagon"), "--format", "json"]));
    assert!(repeated["root_condition_numbers"].as_array().expect("array").iter().any(|k| k.is_null()));
    assert!(text.stdout.contains("Worst relative root error"), "{}", text.stdout);
    assert!(text.stdout.contains("Repeated or nearly repeated frequencies"), "{}", text.stdout);
}

#[test]
fn polynomial_residues_compare_the_laplace_and_modal_routes() {
    let value = json(&railmodal(["polynomial", &model_fixture("spatial"), "--residues", "--format", "json"]));
    let worst = value["residues"]["worst_relative_difference"].as_f64().expect("worst difference");
    assert!(worst < 1e-9, "{worst}");
    let modes = value["residues"]["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), 3);
    let laplace: Vec<Vec<f64>> = serde_json::from_value(modes[0]["laplace"].clone()).expect("matrix");
    let modal: Vec<Vec<f64>> = serde_json::from_value(modes[0]["modal"].clone()).expect("matrix");
    assert!((laplace[0][0] - modal[0][0]).abs() < 1e-9 * modal[0][0].abs());
    let text = railmodal(["polynomial", &model_fixture("wagon"), "--residues"]);
    assert!(text.stdout.contains("repeated root: not by Cramer's rule"), "{}", text.stdout);
}

#[test]
fn frf_tables_and_argument_errors() {
    let csv = railmodal([
        "frf",
        &model_fixture("quarter"),
        "--input",
        "k1",
        "--output",
        "plate.bounce",
        "--to",
        "10",
        "--points",
        "11",
        "--format",
        "csv",
    ]);
    assert_eq!(csv.status, Some(0), "{}", csv.stderr);
    let mut lines = csv.stdout.lines();
    assert_eq!(lines.next(), Some("frequency_hz,magnitude,phase_deg,real,imaginary"));
    let first: Vec<f64> = lines.next().expect("row").split(',').map(|v| v.parse().expect("number")).collect();
    // One corner of four at ω = 0: a quarter of the lift.
    assert_eq!(first[0], 0.0);
    assert!((first[1] - 0.25).abs() < 1e-15);
    assert_eq!(lines.count(), 10);
    let value = json(&railmodal([
        "frf",
        &model_fixture("wagon-D-damped"),
        "--input",
        "primary-22R",
        "--output",
        "secondary-2R",
        "--from",
        "0.5",
        "--to",
        "20",
        "--log",
        "--format",
        "json",
    ]));
    let frequencies = value["frequency_hz"].as_array().expect("frequencies");
    assert_eq!(frequencies.len(), 301);
    assert!((frequencies[300].as_f64().expect("f") - 20.0).abs() < 1e-12);
    for (args, message) in [
        (vec!["--input", "k9", "--output", "plate.bounce"], "--input `k9` is not a rail link"),
        (
            vec!["--input", "k1", "--output", "plate.roll"],
            "--output `plate.roll` is not a DOF, sensor or link",
        ),
        (vec!["--input", "k1", "--output", "k2", "--from", "5", "--to", "1"], "is empty or negative"),
        (vec!["--input", "k1", "--output", "k2", "--log"], "--log needs --from > 0"),
        (vec!["--input", "k1", "--output", "k2", "--points", "1"], "--points 1 is out of range"),
    ] {
        let mut full = vec!["frf".to_owned(), model_fixture("quarter")];
        full.extend(args.iter().map(|s| s.to_string()));
        let run = railmodal(&full);
        assert_eq!(run.status, Some(2), "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{args:?}: {}", run.stderr);
    }
}

#[test]
fn sweep_shards_concatenate_to_the_whole_table_byte_for_byte() {
    let model = model_fixture("wagon-B");
    let base =
        ["sweep", model.as_str(), "--parameter", "k_p", "--from", "5e5", "--to", "1.5e6", "--steps", "101"];
    let whole = railmodal(base);
    assert_eq!(whole.status, Some(0), "{}", whole.stderr);
    let header = whole.stdout.lines().next().expect("header");
    assert_eq!(
        header,
        "k_p,mode1_hz,mode2_hz,mode3_hz,mode4_hz,mode5_hz,mode6_hz,mode7_hz,mode8_hz,mode9_hz"
    );
    assert_eq!(whole.stdout.lines().count(), 102);
    for count in [2, 3, 7] {
        let mut joined = String::new();
        for index in 1..=count {
            let shard = format!("{index}/{count}");
            let mut args: Vec<&str> = base.to_vec();
            args.extend(["--shard", shard.as_str()]);
            let run = railmodal(args);
            assert_eq!(run.status, Some(0), "{}", run.stderr);
            joined.push_str(&run.stdout);
        }
        assert_eq!(joined, whole.stdout, "{count} shards");
    }
}

#[test]
fn sweep_arguments_are_checked() {
    let model = model_fixture("wagon-B");
    for (extra, message) in [
        (vec!["--parameter", "k_x", "--from", "1e6"], "--parameter `k_x` is not a parameter"),
        (vec!["--parameter", "k_p", "--from", "1e6", "--shard", "4/3"], "K must be from 1 to N"),
        (vec!["--parameter", "k_p", "--from", "1e6", "--shard", "two"], "write the shard as K/N"),
        (
            vec!["--parameter", "k_p", "--from", "-1e6"],
            "stiffness of link `primary-11L` must not be negative",
        ),
    ] {
        let mut args = vec!["sweep", model.as_str(), "--to", "2e6", "--steps", "3"];
        args.extend(extra.iter().copied());
        let run = railmodal(&args);
        assert_eq!(run.status, Some(2), "{extra:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{extra:?}: {}", run.stderr);
    }
}

/// Small consistency rules (issue "One home for every rule"): a plot is
/// SVG and its name must say so; `sweep --steps 1` with a range is refused
/// rather than ignoring `--to`; a scenario whose features reach no wheel
/// says so instead of running silently.
#[test]
fn plots_are_svg_one_step_is_no_range_and_an_empty_run_says_so() {
    let png = std::env::temp_dir().join(format!("railmodal-plot-{}.png", std::process::id()));
    let run = crate::support::railmodal([
        "modes",
        &crate::support::model_fixture("quarter"),
        "--plot",
        png.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("plots are SVG"), "{}", run.stderr);
    assert!(!png.exists(), "nothing written");
    let sweep = crate::support::railmodal([
        "sweep",
        &crate::support::model_fixture("quarter"),
        "--parameter",
        "k",
        "--from",
        "1000",
        "--to",
        "3000",
        "--steps",
        "1",
    ]);
    assert_eq!(sweep.status, Some(2), "{}", sweep.stderr);
    assert!(sweep.stderr.contains("--steps 1 gives one value"), "{}", sweep.stderr);
    let far = crate::support::write_temp(
        "far-wedge",
        "Scenario(name: \"far\", speed: 1.0, duration: 1.0, step: 0.01, track: (left: [Wedge(start: 100.0, length: 0.5, height: 0.01)]))",
    );
    let quiet = crate::support::railmodal([
        "respond",
        &crate::support::model_fixture("quarter"),
        far.to_str().expect("utf-8"),
        "--outputs",
        "plate.bounce",
    ]);
    assert_eq!(quiet.status, Some(0), "{}", quiet.stderr);
    assert!(quiet.stderr.contains("no track feature reaches a wheel"), "{}", quiet.stderr);
}

/// Regression: Newmark's default step (a tenth of the output step) failed
/// `verify`'s default tolerance on the plates (2–4·10⁻⁶); a fortieth passes,
/// with one-sided contact and without.
#[test]
fn verify_with_newmark_defaults_passes_on_the_plates() {
    for stem in ["quarter", "planar", "spatial"] {
        for contact in ["one-sided", "linear"] {
            let run = crate::support::railmodal([
                "verify",
                &crate::support::model_fixture(stem),
                &crate::support::scenario_fixture("plate-wedge"),
                "--method",
                "newmark",
                "--contact",
                contact,
            ]);
            assert_eq!(run.status, Some(0), "{stem}, {contact}: {}", run.stdout);
        }
    }
}

/// `sweep --output FILE` writes the table it would print, whole, and
/// prints nothing; a missing directory is refused before any work.
#[test]
fn sweep_writes_its_table_to_a_file() {
    let args = |extra: &[&str]| {
        let mut list = vec![
            "sweep".to_owned(),
            crate::support::model_fixture("quarter"),
            "--parameter".to_owned(),
            "k".to_owned(),
            "--from".to_owned(),
            "1000".to_owned(),
            "--to".to_owned(),
            "3000".to_owned(),
            "--steps".to_owned(),
            "5".to_owned(),
        ];
        list.extend(extra.iter().map(|s| (*s).to_owned()));
        list
    };
    let printed = crate::support::railmodal(args(&[]));
    assert_eq!(printed.status, Some(0), "{}", printed.stderr);
    let directory = crate::support::fresh_directory("sweep-output");
    let path = directory.join("sweep.csv");
    let written = crate::support::railmodal(args(&["--output", path.to_str().expect("utf-8")]));
    assert_eq!(written.status, Some(0), "{}", written.stderr);
    assert!(written.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&path).expect("written"), printed.stdout);
    let missing = std::env::temp_dir().join("railmodal-no-such-directory-815").join("s.csv");
    let refused = crate::support::railmodal(args(&["--output", missing.to_str().expect("utf-8")]));
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("does not exist"), "{}", refused.stderr);
}

/// Regression: a standard error that cannot be written (`2>/dev/full`)
/// made `eprint!` panic and the panic hook abort (SIGABRT, status 134). The
/// summary is lost, the run is not: the CSV still arrives and the status is
/// the run's own, also for a failing run (2).
#[cfg(unix)]
#[test]
fn an_unwritable_standard_error_does_not_abort_the_run() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full here: nothing to check the rule against
    };
    let run = |args: &[String]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_railmodal"))
            .args(args)
            .stderr(full.try_clone().expect("clone /dev/full"))
            .output()
            .expect("runs")
    };
    let ok = run(&[
        "respond".to_owned(),
        crate::support::model_fixture("quarter"),
        crate::support::scenario_fixture("plate-wedge"),
        "--outputs".to_owned(),
        "plate.bounce".to_owned(),
    ]);
    assert_eq!(ok.status.code(), Some(0), "{:?}", ok.status);
    assert!(String::from_utf8_lossy(&ok.stdout).starts_with("t,plate.bounce\n"));
    let bad = run(&["static".to_owned(), "no/such/model.ron".to_owned()]);
    assert_eq!(bad.status.code(), Some(2), "{:?}", bad.status);
}

/// `template model` and `template scenario` print starting files that
/// pass `check` together and run, with every kind of body, link, sensor
/// and track element in them.
#[test]
fn the_templates_are_valid_files_that_run() {
    let model = crate::support::railmodal(["template", "model"]);
    let scenario = crate::support::railmodal(["template", "scenario"]);
    assert_eq!((model.status, scenario.status), (Some(0), Some(0)));
    for kind in ["Load(", "Body(\"bogie\")", "Rail(Left)", "Point(", "Relative("] {
        assert!(model.stdout.contains(kind), "the model template lacks {kind}");
    }
    for kind in ["parameters: {", "height: \"h_w\"", "Wedge(", "Ramp(", "Step(", "Profile(", "ProfileFile("] {
        assert!(scenario.stdout.contains(kind), "the scenario template lacks {kind}");
    }
    let model_path = crate::support::write_temp("template-model.ron", &model.stdout);
    let scenario_path = crate::support::write_temp("template-scenario.ron", &scenario.stdout);
    let check = crate::support::railmodal([
        "check",
        model_path.to_str().expect("utf-8"),
        scenario_path.to_str().expect("utf-8"),
    ]);
    assert_eq!(check.status, Some(0), "{}", check.stderr);
    assert!(check.stderr.is_empty(), "no warnings: {}", check.stderr);
    assert!(check.stdout.contains("Parameters of the scenario: h_w = 0.0200000"), "{}", check.stdout);
    let json = crate::support::railmodal([
        "check",
        model_path.to_str().expect("utf-8"),
        scenario_path.to_str().expect("utf-8"),
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_str(&json.stdout).expect("JSON");
    assert_eq!(json["scenario"]["parameters"], serde_json::json!([["h_w", 0.02]]));
    let respond = crate::support::railmodal([
        "respond",
        model_path.to_str().expect("utf-8"),
        scenario_path.to_str().expect("utf-8"),
        "--summary",
    ]);
    assert_eq!(respond.status, Some(0), "{}", respond.stderr);
    // Regression: the template's parameter `m_body` was body `body`'s
    // derived symbol, which `check` let through and the symbolic commands
    // refused. Every command takes what `check` takes.
    for command in ["matrices", "polynomial"] {
        let symbolic =
            crate::support::railmodal([command, model_path.to_str().expect("utf-8"), "--symbolic"]);
        assert_eq!(symbolic.status, Some(0), "{command} --symbolic: {}", symbolic.stderr);
    }
}

/// A parameter named as a body's derived symbol is refused by `check`
/// (and so by every command), located at the parameter.
#[test]
fn a_parameter_named_as_a_derived_symbol_is_refused_by_check() {
    let model = crate::support::write_temp(
        "derived-clash.ron",
        "Model(name: \"m\", parameters: { \"m_body\": 10.0 }, bodies: [\n    Body(name: \"body\", dofs: [Bounce], mass: \"m_body\", centre_of_mass: (0.0, 0.0, 0.0), inertia: (jx: 1.0, jy: 1.0)),\n], links: [\n    Link(name: \"k\", at: (0.0, 0.0), upper: \"body\", lower: Rail(Left), stiffness: 100.0),\n])\n",
    );
    let check = crate::support::railmodal(["check", model.to_str().expect("utf-8")]);
    assert_eq!(check.status, Some(2), "{}", check.stderr);
    assert!(check.stderr.contains("derived quantity of body `body`"), "{}", check.stderr);
    assert!(check.stderr.contains(":1:"), "located on the parameters' line: {}", check.stderr);
    let modes = crate::support::railmodal(["modes", model.to_str().expect("utf-8")]);
    assert_eq!(modes.status, Some(2), "{}", modes.stderr);
}

/// Shards concatenate to the whole table even when there are more shards
/// than steps (some shards then hold no step, the first one only the
/// header, with every mode's column) (issue 14, item 8).
#[test]
fn more_shards_than_steps_still_concatenate_to_the_whole_table() {
    let sweep = |steps: &str, shard: Option<String>| {
        let mut arguments: Vec<String> = [
            "sweep",
            &model_fixture("wagon"),
            "--parameter",
            "k_s",
            "--from",
            "1e5",
            "--to",
            "1e6",
            "--steps",
            steps,
        ]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
        if let Some(shard) = shard {
            arguments.extend(["--shard".to_owned(), shard]);
        }
        let run = crate::support::railmodal(arguments);
        assert_eq!(run.status, Some(0), "{}", run.stderr);
        run.stdout
    };
    for (steps, shards) in [("5", 8), ("3", 4), ("2", 3)] {
        let joined: String = (1..=shards).map(|k| sweep(steps, Some(format!("{k}/{shards}")))).collect();
        assert_eq!(joined, sweep(steps, None), "{steps} steps in {shards} shards");
        assert!(joined.starts_with("k_s,mode1_hz,mode2_hz"), "{joined}");
    }
}

/// The sweep's CSV streams, so every value is judged before the first row:
/// a value that breaks the model half-way is refused with nothing on
/// standard output (rows already printed could not be taken back), and a
/// file destination keeps what it held.
#[test]
fn a_sweep_that_breaks_half_way_prints_no_row() {
    let model = model_fixture("wagon-B");
    let args =
        ["sweep", model.as_str(), "--parameter", "k_s", "--from", "1e6", "--to", "-1e6", "--steps", "5"];
    let run = railmodal(args);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert_eq!(run.stdout, "", "no row before the error");
    assert!(run.stderr.contains("at step 2 (k_s = 0)"), "{}", run.stderr);
    let directory = fresh_directory("sweep-breaks");
    let path = directory.join("table.csv");
    std::fs::write(&path, "an earlier table").expect("seed");
    let mut with_file: Vec<&str> = args.to_vec();
    with_file.extend(["--output", path.to_str().expect("utf-8")]);
    assert_eq!(railmodal(with_file).status, Some(2));
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "an earlier table");
}

/// Regression: an argument clap refused (`--outputs` given a terminal
/// escape, an unknown flag) was quoted raw by clap's own printer, and a
/// model whose line held a raw ESC had it echoed under the message: the
/// terminal obeyed them. Every message now shows them (`␛`), with status 2.
#[test]
fn escapes_in_arguments_and_files_are_shown_not_obeyed() {
    let raw = |text: &str| text.chars().any(|c| c.is_control() && c != '\n' && c != '\t');
    let flag = crate::support::railmodal(["modes", "--\u{1b}[2J"]);
    assert_eq!(flag.status, Some(2));
    assert!(flag.stderr.contains("'--␛[2J'") && !raw(&flag.stderr), "{:?}", flag.stderr);
    let value = crate::support::railmodal(["respond", "m.ron", "s.ron", "--contact", "\u{1b}]0;x\u{7}"]);
    assert_eq!(value.status, Some(2));
    assert!(value.stderr.contains("␛]0;x␇") && !raw(&value.stderr), "{:?}", value.stderr);
    let text = std::fs::read_to_string(crate::support::model_fixture("quarter")).expect("fixture");
    let model = crate::support::write_temp("escape", &text.replace("quarter model", "a\u{1b}[2Jb"));
    let file = crate::support::railmodal(["check", model.to_str().expect("UTF-8")]);
    assert_eq!(file.status, Some(2));
    assert!(file.stderr.contains("name: \"a␛[2Jb\"") && !raw(&file.stderr), "{:?}", file.stderr);
    // Help still goes to standard output, with status 0.
    let help = crate::support::railmodal(["--help"]);
    assert_eq!(help.status, Some(0));
    assert!(help.stdout.contains("Usage:"), "{:?}", help);
}

/// Regression (issue 26, item 20): `respond --help` listed the channel
/// groups by hand and left out `height`. Every group the library knows is
/// named there.
#[test]
fn respond_help_names_every_channel_group() {
    let help = crate::support::railmodal(["respond", "--help"]);
    for group in railmodal_report::GROUPS {
        assert!(help.stdout.contains(&format!("`{group}`")), "`{group}` is not in respond --help");
    }
}

/// Every format a command's `--format` offers (as its help lists them) is
/// written: exit 0 and output, or the located refusal of a format that
/// needs a file or `--symbolic` — never the panic of a format the command
/// offers but does not render (the offers and the renderings are two lists,
/// `cli::offered` and `railmodal_output::render`).
#[test]
fn every_offered_format_is_written() {
    let directory = fresh_directory("every-format");
    let (quarter, wagon) = (model_fixture("quarter"), model_fixture("wagon-damped"));
    let wedge = scenario_fixture("wedges-I");
    let measured = directory.join("measured.csv");
    let made = railmodal([
        "respond",
        wagon.as_str(),
        wedge.as_str(),
        "--outputs",
        "body.bounce",
        "--output",
        measured.to_str().expect("utf-8"),
    ]);
    assert_eq!(made.status, Some(0), "{}", made.stderr);
    let measured = measured.to_str().expect("utf-8").to_owned();
    let study = directory.join("study.ron");
    std::fs::write(
        &study,
        format!(
            "Study(name: \"s\", model: {wagon:?}, scenario: {wedge:?}, \
             factors: [Factor(name: \"k_s\", values: List([1.0e6, 1.2e6]))])"
        ),
    )
    .expect("the study");
    let study = study.to_str().expect("utf-8").to_owned();
    let commands: Vec<Vec<&str>> = vec![
        vec!["check", &quarter],
        vec!["modes", &wagon],
        vec!["static", &wagon],
        vec!["matrices", &wagon],
        vec!["matrices", &quarter, "--symbolic"],
        vec!["polynomial", &wagon],
        vec!["polynomial", &quarter, "--symbolic"],
        vec!["frf", &wagon, "--input", "primary-11L", "--output", "body.bounce"],
        vec!["sweep", &wagon, "--parameter", "k_s", "--from", "1e6", "--to", "2e6", "--steps", "3"],
        vec!["study", &study],
        vec!["respond", &wagon, &wedge, "--outputs", "body.bounce"],
        vec!["verify", &wagon, &wedge],
        vec!["converge", &wagon, &wedge, "--levels", "2"],
        vec!["compare", &wagon, &wedge, &measured],
        vec!["fit", &wagon, &wedge, &measured, "--parameter", "k_s"],
    ];
    for command in commands {
        let help = railmodal([command[0], "-h"]);
        // The values may wrap onto the line after the flag's.
        let offered = help
            .stdout
            .split_once("--format <FORMAT>")
            .and_then(|(_, after)| after.split_once("[possible values: "))
            .and_then(|(_, after)| after.split_once(']'))
            .map(|(values, _)| values)
            .unwrap_or_else(|| panic!("{}: no formats in its help:\n{}", command[0], help.stdout));
        let offered: Vec<&str> = offered.split(", ").collect();
        assert!(offered.len() >= 2, "{}: {offered:?}", command[0]);
        for format in offered {
            let mut args = command.clone();
            args.extend(["--format", format]);
            let run = railmodal(&args);
            assert!(!run.stderr.contains("panicked"), "{args:?}: {}", run.stderr);
            match run.status {
                Some(0) => assert!(!run.stdout.is_empty(), "{args:?}: nothing written"),
                Some(2) => assert!(
                    (format == "npz" && run.stderr.contains("needs"))
                        || (format == "latex" && run.stderr.contains("--symbolic")),
                    "{args:?}: {}",
                    run.stderr
                ),
                status => panic!("{args:?}: status {status:?}: {}", run.stderr),
            }
        }
    }
}
