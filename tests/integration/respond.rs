//! `railmodal respond`: the CSV and JSON contracts, exact instants and jump
//! limits, atomic output files, plots, the summary and argument errors.

use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue as catalogue;
use railmodal_duhamel::{Grid, ModalBasis, Trajectory};
use railmodal_response::{Measure, Subject, channels};

#[cfg(unix)]
use crate::support::railmodal_within;
use crate::support::{
    KilledOnDrop, csv_table, fresh_directory, json, model_fixture, railmodal, read_npz, scenario_fixture,
    write_temp,
};

fn respond(model: &str, scenario: &str, extra: &[&str]) -> crate::support::Run {
    let mut args = vec!["respond".to_owned(), model_fixture(model), scenario_fixture(scenario)];
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    railmodal(args)
}

/// The contract: a header row whose first column is `t` and whose next
/// columns are the DOFs by name, then one row per sample of the scenario's
/// grid, numbers that read back to the library's values bit for bit.
#[test]
fn csv_has_the_contract_columns_and_the_library_values() {
    let run = respond("wagon-B", "wedges-III", &["--quiet", "--contact", "linear"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "--quiet: {}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let model = catalogue::model("wagon-B");
    let dofs = model.dof_names();
    assert_eq!(header[0], "t");
    assert_eq!(&header[1..=dofs.len()], dofs.iter().map(String::as_str).collect::<Vec<_>>().as_slice());
    assert!(header.contains(&"3L:acceleration") && header.contains(&"primary-11L:force"));
    assert!(header.contains(&"secondary-1L:deflection") && header.contains(&"body.roll:velocity"));
    assert!(!header.iter().any(|name| name.ends_with(":rise")), "linear wheels never rise");
    let rows: Vec<Vec<f64>> =
        lines.map(|line| line.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
    let scenario = catalogue::scenario("wedges-III", &model);
    assert_eq!(rows.len(), scenario.sample_count());
    assert_eq!(rows[9][0], 0.009, "grid times read as decimal multiples of the step");

    let system = System::new(&model);
    let all: Vec<_> = channels(&model, &static_equilibrium(&model, &system).expect("statics"))
        .into_iter()
        .filter(|c| c.measure != Measure::Rise)
        .collect();
    let basis = ModalBasis::new(&system).expect("basis");
    let grid = Grid { step: scenario.step, count: scenario.sample_count() };
    let expected = Trajectory::new(&basis, &scenario.signals(&model), grid.end()).sample(grid, &all);
    assert_eq!(header.len(), all.len() + 1);
    for s in (0..rows.len()).step_by(997) {
        for c in 0..all.len() {
            assert_eq!(rows[s][c + 1], expected.channel(c)[s], "{} at sample {s}", all[c].name);
        }
    }
}

/// One-sided contact, the default: the CSV also has every rail link's
/// `:rise`, its values are the library's one-sided run bit for bit, no
/// wheel force is negative and no rise either, and where a wheel flies its
/// force is zero and its rise positive.
#[test]
fn one_sided_csv_has_rises_and_never_a_tensile_force() {
    let run = respond("wagon-B", "wedges-III", &["--quiet", "--outputs", "force,rise"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert!(header.contains(&"primary-11L:rise") && header.contains(&"primary-11L:force"), "{header:?}");
    assert!(!header.contains(&"secondary-1L:rise"), "body–body links do not lift");
    let rows: Vec<Vec<f64>> =
        lines.map(|line| line.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
    let case = catalogue::Case::new("wagon-B", "wedges-III");
    let chosen: Vec<_> = case
        .channels
        .iter()
        .filter(|c| matches!(c.measure, Measure::Force | Measure::Rise))
        .cloned()
        .collect();
    let basis = ModalBasis::new(&case.system).expect("basis");
    let grid = Grid { step: case.scenario.step, count: case.scenario.sample_count() };
    let trajectory = Trajectory::one_sided(&basis, &case.system, &case.wheels, &case.signals(), grid.end())
        .expect("one-sided run");
    let expected = trajectory.sample(grid, &chosen);
    let rise = header.iter().position(|&name| name == "primary-11L:rise").expect("rise column");
    let force = header.iter().position(|&name| name == "primary-11L:force").expect("force column");
    let mut flying = 0;
    for (s, row) in rows.iter().enumerate() {
        for c in 0..chosen.len() {
            assert_eq!(row[c + 1], expected.channel(c)[s], "{} at sample {s}", chosen[c].name);
            if chosen[c].measure == Measure::Force && chosen[c].name.starts_with("primary") {
                assert!(row[c + 1] >= 0.0, "{} at sample {s}: {}", chosen[c].name, row[c + 1]);
            }
        }
        assert!(row[rise] >= -1e-15, "rise {} at sample {s}", row[rise]);
        if row[rise] > 1e-6 {
            flying += 1;
            assert_eq!(row[force], 0.0, "a flying wheel carries nothing (sample {s})");
        }
    }
    assert!(flying > 1000, "the leading left wheel flies for seconds in all: {flying} samples");
}

#[test]
fn outputs_select_groups_and_channels_in_the_order_asked() {
    // In the order asked; a group in catalogue order where it is named.
    let run = respond("wagon-D", "wedges-I", &["--quiet", "--outputs", "primary-11L:force,displacement,3L"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let header = run.stdout.lines().next().expect("header");
    assert!(header.starts_with("t,primary-11L:force,body.bounce,body.roll,"), "{header}");
    assert!(header.ends_with(",3L,3R"), "{header}: 3L once, where the group put it");
    let asked = respond("wagon-D", "wedges-I", &["--quiet", "--outputs", "3L,body.bounce"]);
    assert_eq!(asked.stdout.lines().next(), Some("t,3L,body.bounce"));
    let unknown = respond("wagon-D", "wedges-I", &["--outputs", "body.bouncy"]);
    assert_eq!(unknown.status, Some(2));
    assert!(
        unknown.stderr.contains("`body.bouncy` is neither a channel group nor a channel"),
        "{}",
        unknown.stderr
    );
    assert!(unknown.stderr.contains("help: groups: all, displacement"), "{}", unknown.stderr);
    assert!(unknown.stdout.is_empty());
}

/// `--at` evaluates exactly at any time; `T-` gives the left limit, so the
/// damper's velocity jump at a wedge drop shows as two rows at one time.
#[test]
fn instants_and_the_limits_of_a_jump() {
    // The leading wheels drop off the wedges at t = 1.5 s (start −6.6, x = 5.6, 0.5 m wedge at 1 m/s).
    let run = respond(
        "wagon-D-damped",
        "wedges-I",
        &[
            "--quiet",
            "--contact",
            "linear",
            "--at",
            "1.5-,1.5,2.25",
            "--outputs",
            "bogie-1.bounce,bogie-1.bounce:velocity",
        ],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines[0], "t,limit,bogie-1.bounce,bogie-1.bounce:velocity");
    let field = |row: usize, column: usize| lines[row].split(',').nth(column).expect("field").to_owned();
    assert_eq!((field(1, 0), field(1, 1)), ("1.5".to_owned(), "before".to_owned()));
    assert_eq!((field(2, 0), field(2, 1)), ("1.5".to_owned(), "at".to_owned()));
    let number = |row: usize, column: usize| field(row, column).parse::<f64>().expect("number");
    assert!((number(1, 2) - number(2, 2)).abs() < 1e-15, "displacement is continuous");
    // Δq' = M⁻¹ Be Δh: the two leading wheels' 5 kN·s/m primary dampers
    // each pass 5000·(−0.03) N·s into bogie 1 (2200 kg), centred between
    // them, so its bounce velocity drops by 0.3/2.2 m/s (to 10⁻¹² of it;
    // the bogie's pitch and roll take no part by symmetry of that pair).
    let model = catalogue::model("wagon-D-damped");
    let bogie = &model.bodies[model.body_index("bogie-1").expect("bogie-1")];
    let expected = -2.0 * 5000.0 * 0.03 / bogie.mass_properties.mass;
    let jump = number(2, 3) - number(1, 3);
    assert!((jump - expected).abs() <= 1e-12 * expected.abs(), "velocity jump {jump} ≠ {expected}");
    // Grid-independent: the value at 2.25 s alone is the grid's.
    let grid = respond(
        "wagon-D-damped",
        "wedges-I",
        &["--quiet", "--contact", "linear", "--outputs", "bogie-1.bounce"],
    );
    let sample = grid.stdout.lines().nth(2251).expect("row of t = 2.25");
    assert!(sample.starts_with("2.25,"), "{sample}");
    let on_grid: f64 = sample.split(',').nth(1).expect("value").parse().expect("number");
    assert!((on_grid - number(3, 2)).abs() <= 1e-12 * on_grid.abs(), "{on_grid} vs {}", number(3, 2));
    // One-sided: a damper cannot pull the wheel down after the rail, so the
    // leading wheels fly from the drop with the drop as their rise, and the
    // bogie's velocity does not jump.
    let one_sided = respond(
        "wagon-D-damped",
        "wedges-I",
        &[
            "--quiet",
            "--at",
            "1.5-,1.5",
            "--outputs",
            "bogie-1.bounce:velocity,primary-11L:force,primary-11L:rise",
        ],
    );
    assert_eq!(one_sided.status, Some(0), "{}", one_sided.stderr);
    let rows: Vec<Vec<f64>> = one_sided
        .stdout
        .lines()
        .skip(1)
        .map(|line| line.split(',').skip(2).map(|v| v.parse().expect("number")).collect())
        .collect();
    assert!((rows[1][0] - rows[0][0]).abs() <= 1e-15, "no impulse: {} → {}", rows[0][0], rows[1][0]);
    assert!(rows[0][1] > 0.0 && rows[1][1] == 0.0, "force {} → {}", rows[0][1], rows[1][1]);
    assert!(rows[0][2] == 0.0 && (rows[1][2] - 0.03).abs() <= 1e-12, "rise {} → {}", rows[0][2], rows[1][2]);
    let bad = respond("wagon-D", "wedges-I", &["--at", "-1"]);
    assert_eq!(bad.status, Some(2));
    assert!(bad.stderr.contains("--at `-1` is not a time ≥ 0"), "{}", bad.stderr);
}

#[test]
fn json_holds_times_channels_and_the_summary() {
    let run = respond(
        "quarter",
        "plate-wedge",
        &["--quiet", "--format", "json", "--outputs", "displacement,force"],
    );
    let value = json(&run);
    let times = value["t"].as_array().expect("t");
    let channels = value["channels"].as_array().expect("channels");
    assert_eq!(channels[0]["name"], "plate.bounce");
    assert_eq!(channels[0]["unit"], "m");
    assert_eq!(channels[0]["values"].as_array().expect("values").len(), times.len());
    let wheels = value["summary"]["wheels"].as_array().expect("wheels");
    assert_eq!(wheels.len(), 4);
    assert!(wheels[0]["static_force"].as_f64().expect("Q0") > 0.0);
    assert_eq!(value["summary"]["modal_basis"], "damped complex modes");
}

/// The summary names each wheel's smallest force and, in case B-II
/// (undamped: the oscillation persists), the left wheels' loss of contact
/// at the wedge's drop, t = 1.5 s, while the loaded right ones stay down.
#[test]
fn the_summary_reports_extremes_and_loss_of_contact() {
    let run = respond("wagon-B", "wedges-II", &["--summary", "--outputs", "displacement"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "the summary goes to standard output with --summary: {}", run.stderr);
    assert!(run.stdout.contains("Extremes over the grid"), "{}", run.stdout);
    let wheel = run.stdout.lines().find(|line| line.starts_with("primary-11L ")).expect("wheel row");
    assert!(wheel.contains("1.50000–"), "contact lost from the drop at 1.5 s: {wheel}");
    assert!(
        wheel.contains(" 0 ") && wheel.contains("1.000"),
        "Q_min 0, ΔQ/Q₀ 1 where a wheel flies: {wheel}"
    );
    let right = run.stdout.lines().find(|line| line.starts_with("primary-11R ")).expect("wheel row");
    assert!(right.contains(" no "), "{right}");
    let json_summary =
        respond("wagon-B", "wedges-II", &["--summary", "--format", "json", "--outputs", "body.bounce"]);
    let value = json(&json_summary);
    assert_eq!(value["extremes"][0]["name"], "body.bounce");
    assert_eq!(value["contact"], "one-sided");
    let first = &value["wheels"][0];
    assert_eq!(first["link"], "primary-11L");
    assert_eq!(first["minimum_force"], 0.0);
    assert_eq!(first["contact_lost"][0]["start"], 1.5);
    let rise = first["contact_lost"][0]["max_rise"].as_f64().expect("max_rise");
    assert!(rise > 0.0 && rise <= 0.03 + 1e-9, "a wheel rises at most as far as the rail dropped: {rise}");
    assert!(first["time_in_air"].as_f64().expect("time in air") > 1.0);
    // Without --summary the short summary goes to standard error.
    let plain = respond("wagon-B", "wedges-II", &["--outputs", "body.bounce"]);
    assert!(
        plain.stderr.contains("Wheel–rail contact (one-sided") && plain.stderr.contains("primary-11L"),
        "{}",
        plain.stderr
    );
    // The linear model keeps the wheel on the rail and says what that means.
    let linear = respond(
        "wagon-B",
        "wedges-III",
        &["--summary", "--contact", "linear", "--format", "json", "--outputs", "body.bounce"],
    );
    let value = json(&linear);
    assert_eq!(value["contact"], "linear");
    assert_eq!(value["linear_model_valid_until"], 1.5, "the first drop puts primary-11L in tension");
    assert_eq!(value["first_tension_wheel"], "primary-11L");
    assert!(
        value["wheels"][0]["minimum_force"].as_f64().expect("Q_min") < -1e4,
        "tension in the linear model"
    );
    assert!(value["wheels"][0]["contact_lost"][0].get("max_rise").is_none());
    let text = respond("wagon-B", "wedges-II", &["--contact", "linear", "--outputs", "body.bounce"]);
    assert!(
        text.stderr.contains(
            "linear model describes no real vehicle after that instant; rerun with --contact one-sided"
        ),
        "{}",
        text.stderr
    );
}

/// `--output` writes the samples whole or not at all; a failed run leaves
/// an existing file as it was; a missing directory is refused before work.
#[test]
fn output_files_are_written_whole_or_not_at_all() {
    let directory = fresh_directory("output");
    let path = directory.join("b3.csv");
    let run = respond(
        "wagon-B",
        "wedges-III",
        &["--quiet", "--outputs", "displacement", "--output", path.to_str().expect("utf-8")],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stdout.is_empty());
    let written = std::fs::read_to_string(&path).expect("written");
    assert!(written.starts_with("t,body.bounce,") && written.lines().count() == 30_002);
    std::fs::write(&path, "an earlier result").expect("seed");
    let broken = write_temp(
        "broken-scenario",
        "Scenario(name: \"x\", speed: -1.0, duration: 1.0, step: 0.1, track: (left: [], right: []))",
    );
    let failed = railmodal([
        "respond",
        &model_fixture("wagon-B"),
        broken.to_str().expect("utf-8"),
        "--output",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(failed.status, Some(2), "{}", failed.stderr);
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "an earlier result");
    let missing = directory.join("no-such-directory").join("out.csv");
    let refused = respond("wagon-B", "wedges-III", &["--output", missing.to_str().expect("utf-8")]);
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("does not exist"), "{}", refused.stderr);
    let mut entries: Vec<String> = std::fs::read_dir(&directory)
        .expect("list")
        .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    entries.sort();
    assert_eq!(entries, ["b3.csv"], "no temporary file left behind");
}

/// More values than a run may hold in memory (a text table, pretty JSON,
/// `--at` and plots hold the whole record) are refused before anything is
/// allocated, with what to change.
#[test]
fn too_many_values_are_refused_before_allocating() {
    let scenario = write_temp(
        "dense",
        "Scenario(name: \"dense\", speed: 1.0, duration: 10.0, step: 1e-6, track: (left: [], right: []))",
    );
    let run = railmodal([
        "respond",
        &model_fixture("wagon"),
        scenario.to_str().expect("utf-8"),
        "--format",
        "text",
    ]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("values is more than one run holds in memory"), "{}", run.stderr);
    assert!(run.stderr.contains("help: write CSV to a file or to standard output"), "{}", run.stderr);
}

/// 100 s at 0.1 ms over one wedge: 10⁶ samples, 1.5·10⁷ values of the
/// wagon's displacements.
const LONG_SCENARIO: &str = "Scenario(name: \"long\", speed: 1.0, start: -6.35, duration: 100.0, step: 1e-4, \
                             track: (left: [Wedge(start: 0.0, length: 0.5, height: 0.03)], right: []))";

/// CSV streams: a record of 1.1·10⁷ values (88 MB as doubles) is written
/// whole under an address-space limit of 64 MiB, which holding it would
/// exceed; the file has every row, the last at the scenario's end.
/// Regression: every record was built in memory, its CSV text too.
#[cfg(unix)]
#[test]
fn a_long_csv_record_streams_in_bounded_memory() {
    let scenario = write_temp("long", LONG_SCENARIO);
    let path = scenario.with_extension("csv");
    let model = model_fixture("wagon");
    let run = railmodal_within(
        64 * 1024,
        &[
            "respond",
            &model,
            scenario.to_str().expect("utf-8"),
            "--outputs",
            "displacement",
            "--quiet",
            "--output",
            path.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let text = std::fs::read_to_string(&path).expect("the CSV");
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 1 + 1_000_001);
    assert_eq!(rows[0].split(',').count(), 16, "t and 15 displacements (9 DOFs, 6 sensors)");
    assert!(rows[rows.len() - 1].starts_with("100,"), "{}", rows[rows.len() - 1]);
    std::fs::remove_file(&path).expect("clean up");
    // Held in memory, the same record is more than the limit allows: the
    // limit is tight enough to tell the two apart.
    let held = railmodal_within(
        64 * 1024,
        &[
            "respond",
            &model,
            scenario.to_str().expect("utf-8"),
            "--outputs",
            "displacement",
            "--format",
            "text",
        ],
    );
    assert_ne!(held.status, Some(0), "the whole record fit under the limit: the test proves nothing");
}

/// A long record's JSON to standard output keeps its columns in the
/// system's temporary folder: where that folder cannot take them, the run
/// says so, with what to do, and fails with status 2 instead of panicking.
#[cfg(unix)]
#[test]
fn json_whose_scratch_folder_is_missing_is_refused_with_the_reason() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_railmodal"))
        .args([
            "respond",
            &model_fixture("wagon"),
            &scenario_fixture("wedges-I"),
            "--format",
            "json",
            "--quiet",
        ])
        .env("TMPDIR", "/nonexistent-railmodal-scratch")
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr
            .contains("cannot keep the JSON's columns in a scratch file in `/nonexistent-railmodal-scratch`"),
        "{stderr}"
    );
    assert!(stderr.contains("help: set TMPDIR to a writable folder"), "{stderr}");
    assert!(output.stdout.is_empty(), "nothing on standard output");
}

/// Compact JSON streams too: the same record of 1.5·10⁷ values (120 MB as
/// doubles, 0.3 GB of text) is written under an address-space limit of
/// 256 MiB (holding it takes 0.4 GB), its columns gathered in a spill file beside the output that
/// is gone afterwards; the JSON reads back with every sample of every
/// channel. Regression: JSON held the record and its whole text, and
/// aborted ("memory allocation of … bytes failed") under such a limit.
#[cfg(unix)]
#[test]
fn a_long_json_record_streams_in_bounded_memory() {
    let scenario = write_temp("long-json", LONG_SCENARIO);
    let directory = scenario.with_extension("d");
    std::fs::create_dir_all(&directory).expect("a folder of its own");
    let path = directory.join("long.json");
    let model = model_fixture("wagon");
    let run = railmodal_within(
        256 * 1024,
        &[
            "respond",
            &model,
            scenario.to_str().expect("utf-8"),
            "--outputs",
            "displacement",
            "--quiet",
            "--format",
            "json",
            "--output",
            path.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let json: serde_json::Value =
        serde_json::from_reader(std::io::BufReader::new(std::fs::File::open(&path).expect("the JSON")))
            .expect("valid JSON");
    let t = json["t"].as_array().expect("t");
    assert_eq!(t.len(), 1_000_001);
    assert_eq!(t[t.len() - 1].as_f64(), Some(100.0));
    let channels = json["channels"].as_array().expect("channels");
    assert_eq!(channels.len(), 15, "9 DOFs and 6 sensors");
    assert!(channels.iter().all(|channel| channel["values"].as_array().map(Vec::len) == Some(1_000_001)));
    std::fs::remove_file(&path).expect("clean up");
    let left: Vec<_> = std::fs::read_dir(&directory).expect("list").collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    std::fs::remove_dir(&directory).expect("clean up");
}

/// The channel catalogue used by the CLI: every measure of every DOF,
/// sensor and link, DOF displacements first.
#[test]
fn every_channel_of_the_wagon_is_offered() {
    let model = catalogue::model("wagon");
    let system = System::new(&model);
    let all = channels(&model, &static_equilibrium(&model, &system).expect("statics"));
    let count = |measure: Measure| all.iter().filter(|c| c.measure == measure).count();
    let (dofs, sensors, links) = (model.dofs.len(), model.sensors.len(), model.links.len());
    assert_eq!(count(Measure::Displacement), dofs + sensors);
    assert_eq!(count(Measure::Acceleration), dofs + sensors);
    assert_eq!(count(Measure::Force), links);
    assert!(
        all[..dofs]
            .iter()
            .all(|c| matches!(c.subject, Subject::Dof(_)) && c.measure == Measure::Displacement)
    );
}

/// The contract: one float64 array per CSV column, named as the column,
/// `t` included, holding the CSV's values bit for bit (the CSV's shortest
/// round-trip text reads back to the same doubles). Regression: `t` was
/// the product s·step in the archive and its 15-digit decimal in the CSV,
/// an ulp apart in 4140 of 30 001 rows; the JSON's `t` is the same too.
#[test]
fn npz_holds_the_csv_columns_bit_for_bit() {
    let directory = fresh_directory("npz");
    let path = directory.join("wagon.npz");
    let npz = respond(
        "wagon-B",
        "wedges-III",
        &["--format", "npz", "--output", path.to_str().expect("utf-8"), "--quiet"],
    );
    assert_eq!(npz.status, Some(0), "{}", npz.stderr);
    assert!(npz.stdout.is_empty());
    let csv = respond("wagon-B", "wedges-III", &["--quiet"]);
    let (header, rows) = csv_table(&csv.stdout);
    let (arrays, metadata) = read_npz(&path);
    assert_eq!(arrays.iter().map(|(name, _)| name.as_str()).collect::<Vec<_>>(), header);
    for (column, (name, values)) in arrays.iter().enumerate() {
        assert_eq!(values.len(), rows.len(), "{name}");
        for (row, value) in values.iter().enumerate() {
            assert_eq!(value.to_bits(), rows[row][column].to_bits(), "{name} at row {row}");
        }
    }
    let json = respond("wagon-B", "wedges-III", &["--format", "json", "--outputs", "body.bounce", "--quiet"]);
    let json: serde_json::Value = serde_json::from_str(&json.stdout).expect("json");
    let times: Vec<f64> =
        json["t"].as_array().expect("t").iter().map(|t| t.as_f64().expect("number")).collect();
    assert_eq!(times.len(), rows.len());
    for (row, time) in times.iter().enumerate() {
        assert_eq!(time.to_bits(), rows[row][0].to_bits(), "JSON t at row {row}");
    }
    assert_eq!(metadata["model"], "flat wagon, load B");
    assert_eq!(metadata["channels"][0]["unit"], "m");
    assert_eq!(metadata["summary"]["contact"], "one-sided");
}

/// The streamed CSV and the one built from the whole record (a plot needs
/// the record) are the same bytes: grid times from one clock on both
/// routes (0.0003·s written as its decimal multiple, not the product's
/// 17 digits).
#[test]
fn a_streamed_csv_is_the_csv_of_the_whole_record() {
    let directory = fresh_directory("csv-streamed");
    let scenario = std::fs::read_to_string(scenario_fixture("wedges-II")).expect("fixture");
    let scenario = write_temp("csv-streamed", &scenario.replace("step: 0.001", "step: 0.0003"));
    let (streamed, held, plot) = (directory.join("a.csv"), directory.join("b.csv"), directory.join("p.svg"));
    let run = |extra: &[&std::path::Path]| {
        let mut args = vec!["respond".to_owned(), model_fixture("wagon-B"), scenario.display().to_string()];
        args.extend(["--outputs", "displacement", "--quiet", "--output"].map(str::to_owned));
        args.extend(extra.iter().map(|p| p.display().to_string()));
        railmodal(args)
    };
    let a = run(&[&streamed]);
    let mut with_plot = vec![held.as_path()];
    let flag = std::path::Path::new("--plot");
    with_plot.extend([flag, plot.as_path()]);
    let b = run(&with_plot);
    assert_eq!((a.status, b.status), (Some(0), Some(0)), "{}{}", a.stderr, b.stderr);
    let (a, b) = (std::fs::read_to_string(&streamed).expect("a"), std::fs::read_to_string(&held).expect("b"));
    assert!(a.lines().nth(8).is_some_and(|row| row.starts_with("0.0021,")), "{}", &a[..200]);
    assert!(a.len() > 100_000 && a == b, "{} and {} bytes", a.len(), b.len());
}

/// The streamed archive (the grid, written as it is computed) and the one
/// built from the whole record (here because a plot needs the record) are
/// the same bytes: one writer, one layout.
#[test]
fn a_streamed_npz_is_the_archive_of_the_whole_record() {
    let directory = fresh_directory("npz-streamed");
    let (streamed, held, plot) = (directory.join("a.npz"), directory.join("b.npz"), directory.join("p.svg"));
    let path = |p: &std::path::Path| p.to_str().expect("utf-8").to_owned();
    let a = respond("wagon-B", "wedges-II", &["--format", "npz", "--output", &path(&streamed), "--quiet"]);
    let b = respond(
        "wagon-B",
        "wedges-II",
        &["--format", "npz", "--output", &path(&held), "--plot", &path(&plot), "--quiet"],
    );
    assert_eq!((a.status, b.status), (Some(0), Some(0)), "{}{}", a.stderr, b.stderr);
    let (a, b) = (std::fs::read(&streamed).expect("a"), std::fs::read(&held).expect("b"));
    assert!(a.len() > 100_000 && a == b, "{} and {} bytes", a.len(), b.len());
}

/// A file that cannot grow stops a streamed output midway: status 2, the
/// reason, the old file as it was and no temporary left. Here the file
/// size is limited (`ulimit -f 2048`: 1 MiB in dash's 512-byte blocks,
/// 2 MiB in bash's kilobytes; every output here is larger) with SIGXFSZ
/// ignored, so that a write fails
/// with EFBIG as it would with ENOSPC on a full disk: CSV (written behind,
/// on a thread of its own), NPZ, JSON (its scratch file too) and a sweep's
/// CSV.
#[cfg(target_os = "linux")]
#[test]
fn a_write_that_fails_midway_leaves_the_old_file_and_says_why() {
    let directory = fresh_directory("file-too-large");
    let (wagon, wedges) = (model_fixture("wagon"), scenario_fixture("wedges-I"));
    let respond = ["respond", wagon.as_str(), wedges.as_str(), "--quiet"];
    let sweep_model = model_fixture("wagon-B");
    let sweep = [
        "sweep",
        sweep_model.as_str(),
        "--parameter",
        "k_s",
        "--from",
        "6e5",
        "--to",
        "2.4e6",
        "--steps",
        "100000",
    ];
    let cases: [(&str, Vec<&str>); 4] = [
        ("r.csv", respond.to_vec()),
        ("r.npz", [respond.as_slice(), &["--format", "npz"]].concat()),
        ("r.json", [respond.as_slice(), &["--format", "json"]].concat()),
        ("s.csv", sweep.to_vec()),
    ];
    for (name, args) in cases {
        let path = directory.join(name);
        std::fs::write(&path, "old").expect("seed");
        let output = std::process::Command::new("sh")
            .arg("-c")
            .arg("ulimit -f 2048 && trap '' XFSZ && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_railmodal"))
            .args(&args)
            .arg("--output")
            .arg(&path)
            .env_remove("RUST_BACKTRACE")
            .output()
            .expect("sh runs");
        let run = crate::support::Run::of(&output);
        assert_eq!(run.status, Some(2), "{name}: {}", run.stderr);
        // The output, or (JSON past 16 MB) the scratch file beside it.
        assert!(
            (run.stderr.contains("cannot write") || run.stderr.contains("cannot keep the JSON's columns"))
                && run.stderr.contains("File too large"),
            "{name}: {}",
            run.stderr
        );
        assert!(!run.stderr.contains("panicked") && !run.stderr.contains("internal error"), "{}", run.stderr);
        assert_eq!(std::fs::read_to_string(&path).expect("the old file"), "old", "{name}");
        let left: Vec<String> = std::fs::read_dir(&directory)
            .expect("list")
            .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|file| file.contains("partial") || file.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "{name}: left behind {left:?}");
    }
}

/// A CSV into a file (its blocks written on a thread of their own, behind
/// the formatting) is the bytes the same run prints on standard output
/// (written there and then), every channel over thirty blocks, in both
/// contact modes.
#[test]
fn a_csv_into_a_file_is_the_csv_on_standard_output() {
    let directory = fresh_directory("file-is-stdout");
    for contact in ["one-sided", "linear"] {
        let path = directory.join(format!("{contact}.csv"));
        let filed = respond(
            "wagon-B",
            "wedges-III",
            &["--quiet", "--contact", contact, "--output", path.to_str().expect("utf-8")],
        );
        let printed = respond("wagon-B", "wedges-III", &["--quiet", "--contact", contact]);
        assert_eq!((filed.status, printed.status), (Some(0), Some(0)), "{}{}", filed.stderr, printed.stderr);
        let written = std::fs::read_to_string(&path).expect("written");
        assert!(
            written.lines().count() == 30_002 && written == printed.stdout,
            "{contact}: the file differs"
        );
    }
}

/// Regression: `--output /dev/stdout` into a pipe was refused ("cannot
/// write `/dev/stdout`: No such file or directory"): the link's text,
/// `/proc/self/fd/1` → `pipe:[…]`, was followed by hand to a name in no
/// folder. What the kernel opens is written now, as a pipe is.
#[cfg(target_os = "linux")]
#[test]
fn output_to_dev_stdout_into_a_pipe_is_the_pipe() {
    if !std::path::Path::new("/dev/stdout").exists() {
        return; // no /dev/stdout here: nothing to check the rule against
    }
    let run = respond(
        "quarter",
        "plate-wedge",
        &["--quiet", "--outputs", "displacement", "--output", "/dev/stdout"],
    );
    let direct = respond("quarter", "plate-wedge", &["--quiet", "--outputs", "displacement"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stdout.starts_with("t,") && run.stdout == direct.stdout, "{}", run.stdout);
}

/// `--output /dev/fd/3` of a file deleted while open names no file that a
/// run could replace: refused before any work, with the reason, and no
/// file named after the link's text (`x (deleted)`) left behind (found in
/// review: one was).
#[cfg(target_os = "linux")]
#[test]
fn output_to_an_open_deleted_file_is_refused() {
    let directory = fresh_directory("open-deleted");
    let (quarter, wedge) = (model_fixture("quarter"), scenario_fixture("plate-wedge"));
    let output = std::process::Command::new("sh")
        .arg("-c")
        .arg("exec 3>\"$1/x\" && rm \"$1/x\" && exec \"$0\" respond \"$2\" \"$3\" --quiet --output /dev/fd/3")
        .arg(env!("CARGO_BIN_EXE_railmodal"))
        .arg(&directory)
        .arg(&quarter)
        .arg(&wedge)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("sh runs");
    let run = crate::support::Run::of(&output);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("an open file with no name in any folder"), "{}", run.stderr);
    let left: Vec<_> = std::fs::read_dir(&directory).expect("list").collect();
    assert!(left.is_empty(), "{left:?}");
}

/// An archive is laid out first and written out of order: into a pipe it
/// cannot be, and the message says so (instead of "Illegal seek").
#[cfg(unix)]
#[test]
fn an_npz_into_a_pipe_is_refused_with_the_reason() {
    let directory = fresh_directory("npz-fifo");
    let fifo = directory.join("pipe.npz");
    if !std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|status| status.success()) {
        return; // no mkfifo here: nothing to check the rule against
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).expect("read the FIFO"))
    };
    let run =
        respond("quarter", "plate-wedge", &["--format", "npz", "--output", fifo.to_str().expect("utf-8")]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("an .npz archive is written out of order: it needs a file, not a pipe"),
        "{}",
        run.stderr
    );
    let _ = reader.join();
}

/// A name longer than a zip member's may be (a model file may name a body
/// with 70 000 letters) is refused, and nothing is written: cut to the
/// header's 16 bits it would leave an archive no reader opens.
#[test]
fn an_npz_of_a_name_too_long_for_a_zip_member_is_refused() {
    let text = std::fs::read_to_string(model_fixture("quarter")).expect("fixture");
    let model = write_temp("long-name", &text.replace("\"plate\"", &format!("\"{}\"", "p".repeat(70_000))));
    let directory = fresh_directory("npz-long-name");
    let path = directory.join("long.npz");
    let run = railmodal([
        "respond",
        model.to_str().expect("utf-8"),
        &scenario_fixture("plate-wedge"),
        "--format",
        "npz",
        "--output",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("longer than a zip member's name may be"), "{}", run.stderr);
    assert!(run.stderr.contains("help: shorten the name in the model, or write CSV"), "{}", run.stderr);
    assert!(!path.exists());
}

#[test]
fn npz_needs_an_output_file_and_samples() {
    for extra in [&["--format", "npz"][..], &["--format", "npz", "--summary", "--output", "x.npz"][..]] {
        let run = respond("wagon", "wedges-I", extra);
        assert_eq!(run.status, Some(2), "{}", run.stderr);
        assert!(run.stderr.starts_with("error: --format npz writes"), "{}", run.stderr);
    }
}

/// A rail link's `:height` is the track under it: the plate's front left
/// spring (x = 0.35 m) is halfway up the 10 mm wedge (s from 0 to 0.2 m)
/// at s = −0.5 + 0.5·t + 0.35 = 0.1 m, t = 0.5 s; the right rail is flat.
#[test]
fn a_height_channel_is_the_rail_under_its_link() {
    let run = respond("quarter", "plate-wedge", &["--outputs", "height", "--at", "0.5,0.25,0.7-", "--quiet"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines[0], "t,limit,k1:height,k2:height,k3:height,k4:height");
    let values =
        |line: &str| -> Vec<f64> { line.split(',').skip(2).map(|v| v.parse().expect("number")).collect() };
    let at_half = values(lines[1]);
    assert!((at_half[0] - 0.005).abs() < 1e-15, "{at_half:?}");
    assert_eq!(
        &at_half[1..],
        [0.0, 0.0, 0.0],
        "the rear left spring has not reached the wedge; the right rail is flat"
    );
    assert_eq!(values(lines[2])[0], 0.0, "before the wedge");
    assert!((values(lines[3])[0] - 0.01).abs() < 1e-15, "just before the drop, the top");
}

/// `--absolute` adds the static equilibrium to displacements and link
/// deflections, and nothing to the other measures: the difference from
/// the plain run is the `static` command's displacement and deflection.
#[test]
fn absolute_outputs_add_the_static_equilibrium() {
    let outputs = "body.bounce,body.roll,bogie-1.pitch,secondary-1L:deflection,primary-22R:deflection,primary-22R:force,body.bounce:velocity";
    let plain = respond("wagon-A", "wedges-II", &["--outputs", outputs, "--at", "0,1.3,2.7", "--quiet"]);
    let absolute = respond(
        "wagon-A",
        "wedges-II",
        &["--outputs", outputs, "--at", "0,1.3,2.7", "--quiet", "--absolute"],
    );
    assert_eq!(absolute.status, Some(0), "{}", absolute.stderr);
    let rows = |run: &crate::support::Run| -> Vec<Vec<f64>> {
        run.stdout
            .lines()
            .skip(1)
            .map(|line| line.split(',').map(|v| v.parse().expect("number")).collect())
            .collect()
    };
    let statics = json(&railmodal([
        "static".to_owned(),
        model_fixture("wagon-A"),
        "--format".to_owned(),
        "json".to_owned(),
    ]));
    let dof = |name: &str| {
        let index = statics["dofs"].as_array().expect("dofs").iter().position(|d| d == name).expect("dof");
        statics["displacement"][index].as_f64().expect("number")
    };
    let link = |name: &str| {
        statics["links"].as_array().expect("links").iter().find(|l| l["name"] == name).expect("link")["deflection"]
            .as_f64()
            .expect("number")
    };
    let expected = [
        dof("body.bounce"),
        dof("body.roll"),
        dof("bogie-1.pitch"),
        link("secondary-1L"),
        link("primary-22R"),
        0.0,
        0.0,
    ];
    for (plain, absolute) in rows(&plain).iter().zip(rows(&absolute)) {
        for (column, offset) in expected.iter().enumerate() {
            let difference = absolute[column + 1] - plain[column + 1];
            assert!(
                (difference - offset).abs() <= 1e-12 * offset.abs().max(1e-3),
                "column {column}: {difference} ≠ {offset}"
            );
        }
    }
}

/// A sweep's `.npz` has the CSV's columns: the parameter's values and
/// `mode1_hz` …, bit for bit.
#[test]
fn a_sweep_npz_holds_the_csv_columns() {
    let directory = fresh_directory("sweep-npz");
    let path = directory.join("sweep.npz");
    let arguments = |extra: &[&str]| {
        let mut list: Vec<String> = [
            "sweep",
            &model_fixture("wagon"),
            "--parameter",
            "k_s",
            "--from",
            "1e5",
            "--to",
            "2e6",
            "--steps",
            "9",
        ]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
        list.extend(extra.iter().map(|s| (*s).to_owned()));
        list
    };
    let npz = railmodal(arguments(&["--format", "npz", "--output", path.to_str().expect("utf-8")]));
    assert_eq!(npz.status, Some(0), "{}", npz.stderr);
    let csv = railmodal(arguments(&[]));
    let (header, rows) = csv_table(&csv.stdout);
    let (arrays, metadata) = read_npz(&path);
    assert_eq!(arrays.iter().map(|(name, _)| name.as_str()).collect::<Vec<_>>(), header);
    for (column, (_, values)) in arrays.iter().enumerate() {
        let expected: Vec<u64> = rows.iter().map(|row| row[column].to_bits()).collect();
        assert_eq!(values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), expected);
    }
    assert_eq!(metadata["parameter"], "k_s");
    // Streamed (as here) or held (a plot needs the rows), whole or a
    // shard, the archive is the same bytes.
    for shard in [None, Some("2/3")] {
        let shard: Vec<&str> = shard.map(|shard| vec!["--shard", shard]).unwrap_or_default();
        let streamed = directory.join("streamed.npz");
        let held = directory.join("held.npz");
        let plot = directory.join("held.svg");
        let run = |path: &std::path::Path, extra: &[&str]| {
            let mut list = shard.clone();
            list.extend(["--format", "npz", "--output", path.to_str().expect("utf-8")]);
            list.extend(extra);
            let run = railmodal(arguments(&list));
            assert_eq!(run.status, Some(0), "{}", run.stderr);
            std::fs::read(path).expect("the archive")
        };
        assert!(
            run(&streamed, &[]) == run(&held, &["--plot", plot.to_str().expect("utf-8")]),
            "streamed and held archives differ ({shard:?})"
        );
    }
}

/// `ProfileFile(path: …)` reads a measured profile relative to the
/// scenario file and is the `Profile` of the same points: the response is
/// the same value for value.
#[test]
fn a_profile_file_is_the_profile_of_its_points() {
    let directory = fresh_directory("profile-file");
    let points = [(0.0, 0.0), (0.1, 0.004), (0.25, 0.006), (0.25, -0.002), (0.6, 0.0)];
    let csv: String =
        std::iter::once("s,h\n".to_owned()).chain(points.iter().map(|(s, h)| format!("{s},{h}\n"))).collect();
    std::fs::create_dir_all(directory.join("tracks")).expect("directory");
    std::fs::write(directory.join("tracks").join("measured.csv"), csv).expect("csv");
    let scenario = |track: &str| {
        format!(
            "Scenario(name: \"measured\", speed: 0.5, start: -0.5, duration: 3.0, step: 0.001, track: (left: [{track}], right: [{track}]))"
        )
    };
    let inline: Vec<String> = points.iter().map(|(s, h)| format!("({s:?}, {h:?})")).collect();
    let from_file = directory.join("from-file.ron");
    std::fs::write(&from_file, scenario("ProfileFile(path: \"tracks/measured.csv\")")).expect("scenario");
    let written = directory.join("inline.ron");
    std::fs::write(&written, scenario(&format!("Profile([{}])", inline.join(", ")))).expect("scenario");
    let run = |path: &std::path::Path| {
        railmodal([
            "respond".to_owned(),
            model_fixture("spatial"),
            path.display().to_string(),
            "--quiet".to_owned(),
        ])
    };
    let (file_run, inline_run) = (run(&from_file), run(&written));
    assert_eq!(file_run.status, Some(0), "{}", file_run.stderr);
    assert_eq!(file_run.stdout, inline_run.stdout, "the same response, value for value");
    assert!(file_run.stdout.lines().count() == 3002);
}

/// A profile's problems are located in its CSV, by line and column; a
/// missing file at the path in the scenario.
#[test]
fn a_profile_files_problems_are_located_in_it() {
    let directory = fresh_directory("profile-file-errors");
    std::fs::write(directory.join("bad.csv"), "s,h\n0,0\n0.5,abc\n0.4,0.1\n0.2,0.1\n").expect("csv");
    let scenario = directory.join("bad.ron");
    std::fs::write(
        &scenario,
        "Scenario(name: \"bad\", speed: 0.5, duration: 1.0, step: 0.01,\n    track: (left: [ProfileFile(path: \"bad.csv\")], right: [ProfileFile(path: \"missing.csv\")]))\n",
    )
    .expect("scenario");
    let run = railmodal(["check".to_owned(), model_fixture("spatial"), scenario.display().to_string()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    let csv = directory.join("bad.csv").display().to_string();
    assert!(
        run.stderr.contains(&format!("error: `abc` is not a finite number\n --> {csv}:3:5")),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("3 | 0.5,abc"), "the CSV's own line is shown: {}", run.stderr);
    assert!(
        run.stderr.contains(&format!("error: s = 0.2 m comes after s = 0.4 m\n --> {csv}:5:1")),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("cannot read the profile `missing.csv`: No such file or directory"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("bad.ron:2:"), "{}", run.stderr);
}

/// A `Relative` sensor is `u_upper − u_lower` at its point: between two
/// bodies, the difference of the two `Point` sensors there; to a rail, the
/// body's point minus the rail's height under the wheel at that x. Both
/// routes (closed form and stepper) agree on it.
#[test]
fn a_relative_sensor_is_the_difference_of_its_ends() {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/integration/models/transducers.ron");
    let outputs = "2L,body-2L,bogie-2L,1L,bogie-1L,p11L:height,2L:velocity,1L:velocity,bogie-1L:velocity";
    let run = railmodal([
        "respond",
        model,
        &scenario_fixture("wedges-I"),
        "--outputs",
        outputs,
        "--contact",
        "linear",
        "--quiet",
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lifted = 0;
    for line in run.stdout.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|cell| cell.parse().expect("number")).collect();
        let scale = v[1..].iter().fold(1e-6f64, |m, x| m.max(x.abs()));
        // One subtraction apart: a few ulps of the largest value.
        assert!((v[1] - (v[2] - v[3])).abs() <= 4.0 * f64::EPSILON * scale, "2L at t = {}", v[0]);
        assert!((v[4] - (v[5] - v[6])).abs() <= 4.0 * f64::EPSILON * scale, "1L at t = {}", v[0]);
        lifted += usize::from(v[6] != 0.0);
    }
    assert!(lifted > 10, "the wedge passes under the wheel: {lifted} samples");
    let verify = railmodal(["verify", model, &scenario_fixture("wedges-I"), "--contact", "linear"]);
    assert_eq!(verify.status, Some(0), "{}{}", verify.stdout, verify.stderr);
    let check = railmodal(["check", model, "--format", "json"]);
    let sensors = json(&check)["sensors"].clone();
    assert_eq!(sensors[0]["lower"], "bogie-1");
    assert_eq!(sensors[3]["lower"], "left rail");
    assert!(sensors[1].get("lower").is_none(), "a point has no lower end: {}", sensors[1]);
}

/// A sensor relative to a rail stands where a wheel of that rail does (the
/// rail's height is known there); elsewhere it is refused at its `at`, with
/// the wheels' x, and one between a body and itself at its `lower`.
#[test]
fn a_relative_sensor_off_the_wheels_is_refused() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/integration/models/transducers.ron"
    ))
    .expect("model");
    let off = text.replace("lower: Rail(Left), at: (5.35, 1.0)", "lower: Rail(Left), at: (5.0, 1.0)");
    let run = railmodal(["check".to_owned(), write_temp("off-wheel.ron", &off).display().to_string()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains(
            "sensor `1L` is relative to the left rail at x = 5 m, where no link of that rail stands"
        ),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("(-4.45, 5.35, 3.55 m)"), "{}", run.stderr);
    let itself = text.replace(
        "upper: \"body\", lower: Body(\"bogie-1\"), at: (4.45, 1.1)",
        "upper: \"body\", lower: Body(\"body\"), at: (4.45, 1.1)",
    );
    let run = railmodal(["check".to_owned(), write_temp("self-sensor.ron", &itself).display().to_string()]);
    assert!(run.stderr.contains("sensor `2L` measures body `body` against itself"), "{}", run.stderr);
}

/// A relative sensor at a link's point, between the link's two ends, reads
/// that link's deflection: body–bogie at a secondary spring, bogie–rail at
/// a wheel.
#[test]
fn a_relative_sensor_at_a_link_is_its_deflection() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/integration/models/transducers.ron"))
        .expect("model")
        .replace(
            "sensors: [",
            "sensors: [\n        Relative(name: \"at-s1L\", upper: \"body\", lower: Body(\"bogie-1\"), at: (4.45, 0.95)),\n        Relative(name: \"at-p12R\", upper: \"bogie-1\", lower: Rail(Right), at: (3.55, -0.75)),",
        );
    let model = write_temp("transducers-at-links.ron", &text);
    let run = railmodal([
        "respond".to_owned(),
        model.display().to_string(),
        scenario_fixture("wedges-I"),
        "--outputs".to_owned(),
        "at-s1L,s1L:deflection,at-p12R,p12R:deflection".to_owned(),
        "--contact".to_owned(),
        "linear".to_owned(),
        "--quiet".to_owned(),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut moving = 0;
    for line in run.stdout.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|cell| cell.parse().expect("number")).collect();
        let scale = v[1..].iter().fold(1e-9f64, |m, x| m.max(x.abs()));
        assert!((v[1] - v[2]).abs() <= 4.0 * f64::EPSILON * scale, "at t = {}: {} ≠ {}", v[0], v[1], v[2]);
        assert!((v[3] - v[4]).abs() <= 4.0 * f64::EPSILON * scale, "at t = {}: {} ≠ {}", v[0], v[3], v[4]);
        moving += usize::from(v[4] != 0.0);
    }
    assert!(moving > 100);
}

/// A time so late that the closed form has lost the phase of its fastest
/// mode (ε·|λ|·t above 10⁻⁶ rad) is refused, not printed as NaN or noise
/// (issue 14, item 7).
#[test]
fn a_time_beyond_the_closed_forms_phase_is_refused() {
    for at in ["1e200", "1e17"] {
        let run =
            respond("wagon", "wedges-I", &["--outputs", "body.bounce", "--at", at, "--contact", "linear"]);
        assert_eq!(run.status, Some(2), "--at {at}: {}", run.stdout);
        assert!(run.stderr.contains("is beyond what the closed form keeps"), "{}", run.stderr);
        assert!(run.stderr.contains("help: evaluate at times up to about"), "{}", run.stderr);
    }
    let fine = respond(
        "wagon",
        "wedges-I",
        &["--outputs", "body.bounce", "--at", "1e4", "--contact", "linear", "--quiet"],
    );
    assert_eq!(fine.status, Some(0), "{}", fine.stderr);
}

/// A series' JSON is one compact line by default and indented with
/// `--pretty`; both parse to the same value.
#[test]
fn series_json_is_compact_unless_pretty() {
    let compact =
        respond("quarter", "plate-wedge", &["--format", "json", "--outputs", "displacement", "--quiet"]);
    let pretty = respond(
        "quarter",
        "plate-wedge",
        &["--format", "json", "--outputs", "displacement", "--quiet", "--pretty"],
    );
    assert_eq!(compact.stdout.lines().count(), 1, "one line");
    assert!(pretty.stdout.lines().count() > 100, "indented");
    assert_eq!(json(&compact), json(&pretty));
    assert!(compact.stdout.len() * 5 < pretty.stdout.len() * 4, "the compact form is the small one");
}

/// Whether process `pid` has a file open in `directory` (its temporary,
/// which on Linux has no name there: `/proc` shows `DIR/#INODE (deleted)`).
#[cfg(target_os = "linux")]
fn writing_into(pid: u32, directory: &std::path::Path) -> bool {
    let Ok(entries) = std::fs::read_dir(format!("/proc/{pid}/fd")) else { return false };
    let directory = directory.to_string_lossy().into_owned();
    entries
        .filter_map(Result::ok)
        .filter_map(|entry| std::fs::read_link(entry.path()).ok())
        .any(|link| link.to_string_lossy().starts_with(&directory))
}

/// What a directory holds, sorted.
fn listing(directory: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(directory)
        .expect("list")
        .filter_map(Result::ok)
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A scenario whose record takes minutes to write, so that a run can be
/// stopped while it writes.
fn long_scenario(directory: &std::path::Path) -> std::path::PathBuf {
    let scenario = directory.join("long.ron");
    std::fs::write(
        &scenario,
        "Scenario(name: \"long\", speed: 1.0, start: -6.35, duration: 2000.0, step: 1e-4, \
         track: (left: [Wedge(start: 0.0, length: 0.5, height: 0.03)], right: []))",
    )
    .expect("scenario");
    scenario
}

/// Regression: SIGINT (or SIGTERM) during a long `--output` left a hidden
/// `.NAME.PID.partial` beside the target, and SIGUSR1, SIGALRM and SIGHUP
/// did too. Now nothing is left beside the target (on Linux the temporary
/// has no name until it is complete), the target keeps what it held, and
/// the exit status is 130.
#[cfg(target_os = "linux")]
#[test]
fn a_run_stopped_by_a_signal_leaves_no_temporary_and_the_target_as_it_was() {
    let directory = fresh_directory("interrupt");
    let scenario = long_scenario(&directory);
    for signal in ["INT", "TERM", "HUP", "USR1", "ALRM"] {
        let target = directory.join("out.csv");
        std::fs::write(&target, "an earlier result").expect("seed");
        let mut child = KilledOnDrop(
            std::process::Command::new(env!("CARGO_BIN_EXE_railmodal"))
                .args([
                    "respond",
                    &model_fixture("wagon"),
                    scenario.to_str().expect("utf-8"),
                    "--quiet",
                    "--output",
                ])
                .arg(&target)
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("railmodal starts"),
        );
        let started = std::time::Instant::now();
        while !writing_into(child.0.id(), &directory) {
            assert!(started.elapsed().as_secs() < 60, "no temporary was opened");
            assert!(child.0.try_wait().expect("poll").is_none(), "the run ended before it could be stopped");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        let sent = std::process::Command::new("kill")
            .args([format!("-{signal}"), child.0.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(sent.success());
        // A run that does not stop is killed (by the guard) rather than
        // left writing its 2 000 s record.
        let (status, stderr) = child.end_within(30, &format!("SIG{signal}"));
        assert_eq!(status.code(), Some(130), "SIG{signal}: {stderr}");
        assert!(stderr.contains(&format!("stopped by SIG{signal}")), "SIG{signal}: {stderr}");
        assert_eq!(listing(&directory), ["long.ron", "out.csv"], "SIG{signal}: a temporary was left behind");
        assert_eq!(std::fs::read_to_string(&target).expect("target"), "an earlier result", "SIG{signal}");
    }
}

/// Regression: past `ulimit -f` the process was killed by SIGXFSZ and left
/// its temporary. Now the write that crosses the limit fails, the run says
/// why with status 2, and nothing is left or changed.
#[cfg(target_os = "linux")]
#[test]
fn a_file_size_limit_is_reported_and_leaves_nothing() {
    let directory = fresh_directory("file-size-limit");
    let scenario = long_scenario(&directory);
    let target = directory.join("out.csv");
    std::fs::write(&target, "an earlier result").expect("seed");
    // 2048 blocks of 512 bytes (dash's unit): 1 MiB.
    let output = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -f 2048 && exec \"$0\" respond \"$1\" \"$2\" --quiet --output \"$3\"")
        .arg(env!("CARGO_BIN_EXE_railmodal"))
        .arg(model_fixture("wagon"))
        .arg(&scenario)
        .arg(&target)
        .output()
        .expect("sh runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("too large"), "the reason is given: {stderr}");
    assert_eq!(listing(&directory), ["long.ron", "out.csv"], "a temporary was left behind");
    assert_eq!(std::fs::read_to_string(&target).expect("target"), "an earlier result");
}

/// Regression: a link planted at the temporary's old, predictable name
/// (`.out.csv.PID.partial`) was followed: its target was overwritten and
/// the output became the planted link. The temporary is now created
/// exclusively under an unpredictable name (or with none), so a planted
/// symbolic or hard link is never written through.
#[cfg(unix)]
#[test]
fn a_link_planted_at_the_temporary_is_not_followed() {
    let directory = fresh_directory("planted");
    let victim = directory.join("victim.txt");
    let hard = directory.join("hard-victim.txt");
    std::fs::write(&victim, "precious").expect("victim");
    std::fs::write(&hard, "precious too").expect("hard victim");
    let target = directory.join("out.csv");
    // The next process ids are the likeliest the run will have: plant links
    // at each one's old name.
    let next = std::process::id();
    for pid in next..next + 200 {
        let _ = std::os::unix::fs::symlink(&victim, directory.join(format!(".out.csv.{pid}.partial")));
    }
    for pid in next + 200..next + 400 {
        let _ = std::fs::hard_link(&hard, directory.join(format!(".out.csv.{pid}.partial")));
    }
    let run = crate::support::railmodal([
        "respond",
        &model_fixture("quarter"),
        &scenario_fixture("plate-wedge"),
        "--quiet",
        "--output",
        target.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(&victim).expect("victim"), "precious");
    assert_eq!(std::fs::read_to_string(&hard).expect("hard victim"), "precious too");
    let metadata = std::fs::symlink_metadata(&target).expect("target");
    assert!(metadata.is_file(), "the output is a file of its own, not a planted link");
    assert!(std::fs::read_to_string(&target).expect("target").starts_with("t,"));
}

/// Regression: an output named as one of the run's inputs (the model, the
/// scenario, a `ProfileFile`, the measured record of `fit`) replaced it.
/// Each is refused before any work with the reason, status 2, and the
/// input is as it was; through a symbolic link too.
#[cfg(unix)]
#[test]
fn an_output_onto_an_input_is_refused_and_the_input_kept() {
    let directory = fresh_directory("onto-input");
    let model = directory.join("quarter.ron");
    std::fs::copy(model_fixture("quarter"), &model).expect("model");
    let profile = directory.join("bump.csv");
    std::fs::write(&profile, "s,h\n0.0,0.0\n0.5,0.01\n1.0,0.0\n").expect("profile");
    let scenario = directory.join("bump.ron");
    std::fs::write(
        &scenario,
        "Scenario(name: \"bump\", speed: 1.0, start: -1.0, duration: 3.0, step: 1e-3, \
         track: (left: [ProfileFile(path: \"bump.csv\")], right: []))",
    )
    .expect("scenario");
    let link = directory.join("also-model.ron");
    std::os::unix::fs::symlink("quarter.ron", &link).expect("link");
    let before: Vec<Vec<u8>> =
        [&model, &scenario, &profile].iter().map(|path| std::fs::read(path).expect("input")).collect();
    for (index, (output, role)) in [
        (&model, "the model file"),
        (&scenario, "the scenario file"),
        (&profile, "a track profile of the scenario"),
        (&link, "the model file"),
    ]
    .into_iter()
    .enumerate()
    {
        for flag in ["--output", "--plot"] {
            let mut output = output.to_str().expect("utf-8").to_owned();
            if flag == "--plot" {
                // A plot must be named .svg: the same file through a link
                // so named.
                let svg = directory.join(format!("input-{index}.svg"));
                let _ = std::fs::remove_file(&svg);
                std::os::unix::fs::symlink(&output, &svg).expect("svg link");
                output = svg.to_str().expect("utf-8").to_owned();
            }
            let run = crate::support::railmodal([
                "respond",
                model.to_str().expect("utf-8"),
                scenario.to_str().expect("utf-8"),
                "--quiet",
                flag,
                &output,
            ]);
            assert_eq!(run.status, Some(2), "{flag} {output}: {}", run.stderr);
            assert!(run.stderr.contains(role), "{flag} {output}: {}", run.stderr);
            assert!(run.stderr.contains("would destroy it"), "{}", run.stderr);
        }
    }
    let after: Vec<Vec<u8>> =
        [&model, &scenario, &profile].iter().map(|path| std::fs::read(path).expect("input")).collect();
    assert!(before == after, "every input as it was");
}

/// The summary states how far the record's phases can have drifted by its
/// end: for one undamped oscillator of ω = 100 rad/s, the a posteriori
/// bound on ω² is the rounding of its Rayleigh quotient, (n + 2)·ε·ω² (the
/// residual is exactly zero, and no other mode is near), so ω's is
/// 3·ε·ω/2; with the rounding of ω·t, δ = (3/2 + 1)·ε·ω, over t: δ·t, and
/// the quasi-static terms' relative error δ/ω beside it, once (the record
/// enters its one basis once, however often it re-anchors).
#[test]
fn the_summary_states_the_phase_accuracy_of_the_record() {
    let model = write_temp(
        "phase-oscillator",
        "Model(name: \"oscillator\", bodies: [Body(name: \"mass\", dofs: [Bounce], mass: 1.0, \
         centre_of_mass: (0.0, 0.0, 0.0))], links: [Link(name: \"spring\", at: (0.0, 0.0), upper: \"mass\", \
         lower: Rail(Left), stiffness: 10000.0)])",
    );
    for duration in [10.0, 20.0] {
        let scenario = write_temp(
            "phase-scenario",
            &format!(
                "Scenario(name: \"step\", speed: 1.0, duration: {duration:?}, step: 0.01, \
                 track: (left: [Step(at: 0.5, height: 0.001)]))"
            ),
        );
        let (model, scenario) = (model.to_str().expect("utf-8"), scenario.to_str().expect("utf-8"));
        let run =
            railmodal(["respond", model, scenario, "--contact", "linear", "--summary", "--format", "json"]);
        let summary = json(&run);
        let drift = 2.5 * f64::EPSILON * 100.0;
        let expected = drift * duration + drift / 100.0;
        let stated = summary["phase_accuracy_rad"].as_f64().expect("phase_accuracy_rad");
        assert!((stated - expected).abs() <= 1e-9 * expected, "{stated} against {expected}");
        let text = railmodal(["respond", model, scenario, "--contact", "linear", "--summary"]);
        let shown = format!("phases to {expected:.1e} rad by the end");
        assert!(text.stdout.contains(&shown), "{shown} in {}", text.stdout);
    }
}

/// Regression: a wheel whose static load is exactly zero (a plate whose
/// centre of mass lies on the line through two corners' midpoints, so one
/// corner carries nothing), which the static solve rounds to −7·10⁻¹⁵ N,
/// was refused as "tension" on level track. Tension is judged against the
/// rounding of the static solve (the weight on the rails).
#[test]
fn a_wheel_with_no_static_load_is_not_tension() {
    let corner = |x: f64, y: f64, name: &str, rail: &str| {
        format!(
            "Link(name: \"{name}\", at: ({x}, {y}), upper: \"plate\", lower: Rail({rail}), stiffness: 2000.0)"
        )
    };
    let model = format!(
        "Model(name: \"unloaded corner\", bodies: [Body(name: \"plate\", dofs: [Bounce, Roll, Pitch], mass: 20.0, \
         centre_of_mass: (-1.25, -0.4, 0.1), inertia: (jx: 0.417, jy: 1.067))], links: [{}, {}, {}, {}])",
        corner(2.5, 0.8, "k1", "Left"),
        corner(-2.5, 0.8, "k2", "Left"),
        corner(-2.5, -0.8, "k3", "Right"),
        corner(2.5, -0.8, "k4", "Right"),
    );
    let model = write_temp("unloaded-corner.ron", &model);
    let scenario = write_temp(
        "unloaded-corner-level.ron",
        "Scenario(name: \"level\", speed: 1.0, duration: 1.0, step: 0.01, track: (left: [Step(at: 100.0, height: 0.001)], right: []))",
    );
    let statics = railmodal(["static", model.to_str().expect("utf-8"), "--format", "json"]);
    assert_eq!(statics.status, Some(0), "{}", statics.stderr);
    let force = json(&statics)["links"][0]["force"].as_f64().expect("force");
    assert!(force.abs() < 1e-12, "k1 carries nothing but rounding: {force}");
    let run = railmodal([
        "respond",
        model.to_str().expect("utf-8"),
        scenario.to_str().expect("utf-8"),
        "--summary",
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
}

/// Regression (issue 25, item 4): the stiff plate's one-sided record (10¹⁵
/// N/m corners, ζ ≈ 10⁻⁷) was printed "with phases to 0.32 rad by the end"
/// with rail forces of −0.5 N, and then refused: a flying damped wheel's
/// relaxing deflection decays at −k/b = −6.7·10¹³/s, and its rounding was
/// charged for the whole record although the term it multiplies is gone
/// within picoseconds. Each mode's phase error now counts only while its
/// term lasts, every damped root has its own a posteriori bound, and a
/// lifting wheel's force is never written below zero.
#[test]
fn a_stiff_plates_one_sided_record_keeps_its_phases_and_no_force_below_zero() {
    let model = catalogue::model_path("graded/stiff-plate");
    let scenario = write_temp(
        "stiff-plate-bump.ron",
        "Scenario(name: \"bump\", speed: 1.0, start: -0.5, duration: 3.0, step: 0.001, \
         track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)], right: []))",
    );
    let (model, scenario) = (model.to_str().expect("utf-8"), scenario.to_str().expect("utf-8"));
    let summary = railmodal(["respond", model, scenario, "--summary", "--format", "json"]);
    assert_eq!(summary.status, Some(0), "{}", summary.stderr);
    let summary: serde_json::Value = serde_json::from_str(&summary.stdout).expect("JSON");
    let phases = summary["phase_accuracy_rad"].as_f64().expect("phase accuracy");
    assert!(phases < 1e-7, "phases to {phases:e} rad");
    assert!(summary["contact_events"].as_u64().expect("events") > 100, "the plate bounces");
    let csv = railmodal(["respond", model, scenario, "--outputs", "force", "--quiet"]);
    assert_eq!(csv.status, Some(0), "{}", csv.stderr);
    let negative = csv
        .stdout
        .lines()
        .skip(1)
        .flat_map(|line| line.split(',').skip(1))
        .filter(|value| value.starts_with('-'))
        .count();
    assert_eq!(negative, 0, "no rail force below zero");
    let at = railmodal(["respond", model, scenario, "--at", "2.5", "--quiet"]);
    assert_eq!(at.status, Some(0), "--at 2.5: {}", at.stderr);
}

/// The one phase rule of both contact modes: an undamped stiff plate's
/// phases drift by ε·ω·t, past 10⁻⁶ rad after about 200 s; a 400 s record
/// is refused, linear or one-sided, before any work, with the reason and
/// the time up to which the phases would hold.
#[test]
fn a_record_beyond_its_phase_accuracy_is_refused_in_either_contact_mode() {
    let mut undamped = catalogue::model_text("graded/stiff-plate");
    for damping in ["15.0", "14.0", "16.0"] {
        undamped = undamped.replace(&format!(", damping: {damping}"), "");
    }
    assert!(!undamped.contains("damping:"), "every damper removed");
    let model = write_temp("stiff-plate-undamped.ron", &undamped);
    let scenario = write_temp(
        "stiff-plate-long.ron",
        "Scenario(name: \"long\", speed: 1.0, start: -0.5, duration: 400.0, step: 0.001, \
         track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)], right: []))",
    );
    let (model, scenario) = (model.to_str().expect("utf-8"), scenario.to_str().expect("utf-8"));
    for contact in ["one-sided", "linear"] {
        let run = railmodal(["respond", model, scenario, "--summary", "--contact", contact]);
        assert_eq!(run.status, Some(2), "{contact}: {}", run.stdout);
        assert!(run.stderr.contains("is beyond what the closed form keeps"), "{contact}: {}", run.stderr);
        assert!(run.stderr.contains("help: evaluate at times up to about"), "{contact}: {}", run.stderr);
        let at = railmodal(["respond", model, scenario, "--at", "300", "--quiet", "--contact", contact]);
        assert_eq!(at.status, Some(2), "{contact} --at 300: {}", at.stdout);
    }
}

/// A 400 kg body on 10³ N/m above a 40 kg wheel on a contact of
/// `contact` N/m, and a scenario running it over a 10 mm wedge for 3 s.
fn body_on_a_wheel(stem: &str, contact: f64) -> (std::path::PathBuf, std::path::PathBuf) {
    let model = write_temp(
        stem,
        &format!(
            "Model(name: \"{stem}\", bodies: [\
             Body(name: \"body\", dofs: [Bounce], mass: 400.0, centre_of_mass: (0.0, 0.0, 1.0)), \
             Body(name: \"wheel\", dofs: [Bounce], mass: 40.0, centre_of_mass: (0.0, 0.0, 0.5))], links: [\
             Link(name: \"suspension\", at: (0.0, 0.0), upper: \"body\", lower: Body(\"wheel\"), stiffness: 1e3), \
             Link(name: \"contact\", at: (0.0, 0.0), upper: \"wheel\", lower: Rail(Left), stiffness: {contact:e})])"
        ),
    );
    let scenario = write_temp(
        &format!("{stem}-bump"),
        "Scenario(name: \"bump\", speed: 1.0, start: -0.5, duration: 3.0, step: 0.001, \
         track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)], right: []))",
    );
    (model, scenario)
}

/// Regression (issue 25, item 3): a 10¹² stiffness ratio (a 40 kg wheel on
/// a 10¹⁵ N/m contact under a 400 kg body on 10³ N/m) was refused by
/// `respond` as a zero-frequency mode, though `modes` gives ω² = 2.5 to
/// full relative accuracy; then its phase bound n·ε·ω²_max/(2ω) would have
/// called 3 s unknowable. The soft mode's own strain energy and residual
/// say otherwise: answered, with phases to about 10⁻⁸ rad over 3 s.
#[test]
fn a_graded_model_is_answered_with_its_own_accuracy() {
    let (model, scenario) = body_on_a_wheel("graded", 1e15);
    let (model, scenario) = (model.to_str().expect("utf-8"), scenario.to_str().expect("utf-8"));
    // det(K − λM) = m_b m_w λ² − (m_b (k_s + k_c) + m_w k_s) λ + k_s k_c:
    // the small root as 2c / (b + √(b² − 4ac)), without cancellation.
    let (m_b, m_w, k_s, k_c) = (400.0f64, 40.0, 1e3, 1e15);
    let (a, b, c) = (m_b * m_w, m_b * (k_s + k_c) + m_w * k_s, k_s * k_c);
    let exact = 2.0 * c / (b + (b * b - 4.0 * a * c).sqrt());
    let modes = json(&railmodal(["modes", model, "--format", "json"]));
    let soft = modes["modes"][0]["omega_squared"].as_f64().expect("ω²");
    assert!((soft / exact - 1.0).abs() < 1e-12, "{soft} against {exact}");
    let run = railmodal(["respond", model, scenario, "--contact", "linear", "--summary", "--format", "json"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let phase = json(&run)["phase_accuracy_rad"].as_f64().expect("phase_accuracy_rad");
    // The stiff mode's own rounding of ω·t alone: ε·5·10⁶·3 = 3.3·10⁻⁹.
    assert!(phase < 1e-7 && phase > 3e-9, "{phase}");
}

/// Regression (issue 26, item 12): ordinary bouncing at a steady rate that
/// would pass the 10⁶-event limit (here an undamped wheel bouncing about 60
/// times a second, asked for 10⁵ s) ran until the limit and was then
/// called "chattering". The rate is judged early and the run refused with
/// it.
#[test]
fn bouncing_beyond_the_event_limit_is_refused_early_with_its_rate() {
    let (model, scenario) = body_on_a_wheel("bouncing", 1e7);
    let (model, scenario) = (model.to_str().expect("utf-8"), scenario.to_str().expect("utf-8"));
    let run = railmodal(["respond", model, scenario, "--at", "1e5", "--quiet"]);
    assert_eq!(run.status, Some(2), "{}", run.stdout);
    assert!(run.stderr.contains("the wheels lift and land about"), "{}", run.stderr);
    assert!(!run.stderr.contains("chatters"), "{}", run.stderr);
}
