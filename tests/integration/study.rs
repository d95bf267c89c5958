//! `railmodal study`: the table's columns, the same bytes for every
//! `--jobs` and shard split, JSON lines beside CSV, an interrupted table
//! resumed to the bytes of one that was not, and located refusals.

use std::path::Path;

use crate::support::{KilledOnDrop, fresh_directory, json, model_fixture, railmodal, scenario_fixture};

/// A study of the quarter car over the plate wedge: `samples` Sobol draws
/// of its stiffness.
fn quarter_study(directory: &Path, samples: u64) -> String {
    let path = directory.join("quarter-study.ron");
    std::fs::write(
        &path,
        format!(
            "Study(name: \"q\", model: {:?}, scenario: {:?},\n  factors: [Factor(name: \"k\", values: Range(from: 1000.0, \
             to: 3000.0))],\n  design: Random(samples: {samples}, seed: 1, method: Sobol),\n  limits: (unloading: 0.5))\n",
            model_fixture("quarter"),
            scenario_fixture("plate-wedge"),
        ),
    )
    .expect("study file");
    path.display().to_string()
}

/// A file of `fixtures/studies/`.
fn studies_fixture(name: &str) -> String {
    railmodal_catalogue::fixtures_dir().join("studies").join(name).display().to_string()
}

fn study(args: &[&str]) -> crate::support::Run {
    railmodal(std::iter::once("study").chain(args.iter().copied()))
}

/// The templates of a model, a scenario and a study, saved side by side,
/// run: the header is the contract's columns in its order, and every row
/// is `ok`.
#[test]
fn the_templates_make_a_study_with_the_contracts_columns() {
    let directory = fresh_directory("study-template");
    for (kind, name) in [("model", "my-vehicle.ron"), ("scenario", "my-run.ron"), ("study", "study.ron")] {
        let run = railmodal(["template", kind]);
        assert_eq!(run.status, Some(0), "{}", run.stderr);
        std::fs::write(directory.join(name), run.stdout).expect("template");
    }
    let run = study(&[directory.join("study.ron").to_str().expect("utf-8")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert_eq!(header[..4], ["run", "k_s", "h_w", "status"]);
    let wheel = [
        "static_force",
        "min_force",
        "min_force_t",
        "unloading",
        "flights",
        "time_in_air",
        "first_lift_off",
        "max_rise",
    ];
    assert_eq!(header[4..12], wheel.map(|suffix| format!("front-stay:{suffix}")));
    for sensor_column in ["cab:min", "cab:max", "cab:acceleration_min", "cab:acceleration_max"] {
        assert!(header.contains(&sensor_column), "{sensor_column}");
    }
    let tail = [
        "critical_scale",
        "critical_wheel",
        "critical_time",
        "critical_cause",
        "worst_wheel",
        "worst_unloading",
    ];
    let end = header.len();
    assert_eq!(header[end - 9..end - 3], tail);
    assert_eq!(header[end - 3..], ["unloading_ok", "rise_ok", "acceleration_ok"]);
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 9, "3 × 3 configurations");
    for (index, row) in rows.iter().enumerate() {
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(fields.len(), header.len());
        assert_eq!((fields[0], fields[3]), (index.to_string().as_str(), "ok"), "{row}");
        // No `-0`: an empty sum is zero.
        assert!(!fields.contains(&"-0"), "{row}");
    }
    // The last factor runs fastest.
    assert!(rows[0].starts_with("0,500000,0.01,") && rows[1].starts_with("1,500000,0.02,"), "{}", rows[1]);
}

/// The table is the same bytes for one job and for two, and its shards
/// concatenated are the whole table; JSON lines carry the same values
/// under the CSV's column names.
#[test]
fn jobs_and_shards_change_no_byte_and_json_lines_are_the_csv() {
    let directory = fresh_directory("study-jobs");
    let file = quarter_study(&directory, 40);
    let one = study(&[&file, "--jobs", "1"]);
    let two = study(&[&file, "--jobs", "2"]);
    assert_eq!((one.status, two.status), (Some(0), Some(0)), "{}{}", one.stderr, two.stderr);
    assert_eq!(one.stdout, two.stdout);
    assert_eq!(one.stdout.lines().count(), 41);
    let shards: String =
        (1..=3).map(|k| study(&[&file, "--shard", &format!("{k}/3"), "--jobs", "2"]).stdout).collect();
    assert_eq!(shards, one.stdout);
    let json = study(&[&file, "--format", "json"]);
    assert_eq!(json.status, Some(0), "{}", json.stderr);
    let header: Vec<&str> = one.stdout.lines().next().expect("header").split(',').collect();
    for (line, row) in json.stdout.lines().zip(one.stdout.lines().skip(1)) {
        let object: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        let keys: Vec<&str> = object.as_object().expect("an object").keys().map(String::as_str).collect();
        let mut sorted = header.clone();
        sorted.sort_unstable();
        assert_eq!(keys, sorted, "the same keys");
        for (name, field) in header.iter().zip(row.split(',')) {
            let value = &object[*name];
            match value {
                serde_json::Value::Null => assert_eq!(field, "", "{name}"),
                serde_json::Value::String(text) => assert_eq!(text, field, "{name}"),
                serde_json::Value::Bool(flag) => assert_eq!(flag.to_string(), field, "{name}"),
                number => {
                    let parsed: f64 = field.parse().expect("a number");
                    assert_eq!(number.as_f64(), Some(parsed), "{name}");
                }
            }
        }
    }
}

/// SIGINT during a study into a file leaves the rows finished so far, as a
/// whole table, with exit status 130 and what to do; `--resume` completes
/// it to the bytes of a run that was not stopped. A table cut inside a
/// row (a machine that lost power) resumes from its last whole row.
#[cfg(target_os = "linux")]
#[test]
fn an_interrupted_study_resumes_to_the_same_bytes() {
    let directory = fresh_directory("study-resume");
    let file = quarter_study(&directory, 3000);
    let whole = study(&[&file, "--jobs", "2"]);
    assert_eq!(whole.status, Some(0), "{}", whole.stderr);
    let target = directory.join("table.csv");
    let mut child = KilledOnDrop(
        std::process::Command::new(env!("CARGO_BIN_EXE_railmodal"))
            .args(["study", &file, "--jobs", "2", "--output"])
            .arg(&target)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("railmodal starts"),
    );
    std::thread::sleep(std::time::Duration::from_millis(400));
    let sent = std::process::Command::new("kill").args(["-INT", &child.0.id().to_string()]).status();
    assert!(sent.expect("kill runs").success());
    let (status, stderr) = child.end_within(30, "SIGINT");
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("stopped by SIGINT after") && stderr.contains("--resume"), "{stderr}");
    let partial = std::fs::read_to_string(&target).expect("the rows so far");
    assert!(
        partial.len() < whole.stdout.len() && whole.stdout.starts_with(&partial),
        "whole rows of the table"
    );
    let resumed = study(&[&file, "--jobs", "2", "--output", target.to_str().expect("utf-8"), "--resume"]);
    assert_eq!(resumed.status, Some(0), "{}", resumed.stderr);
    assert_eq!(std::fs::read_to_string(&target).expect("table"), whole.stdout);
    // Cut inside a row: the row is dropped and computed again.
    let cut = whole.stdout.len() / 3;
    std::fs::write(&target, &whole.stdout[..cut]).expect("cut");
    let resumed = study(&[&file, "--output", target.to_str().expect("utf-8"), "--resume"]);
    assert_eq!(resumed.status, Some(0), "{}", resumed.stderr);
    assert_eq!(std::fs::read_to_string(&target).expect("table"), whole.stdout);
    // Another study's table is not continued.
    std::fs::write(&target, "run,x,status\n0,1,ok\n").expect("another table");
    let refused = study(&[&file, "--output", target.to_str().expect("utf-8"), "--resume"]);
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("another study's header"), "{}", refused.stderr);
    assert_eq!(std::fs::read_to_string(&target).expect("kept"), "run,x,status\n0,1,ok\n");
}

/// Bad studies are refused before any run, with status 2 and where.
#[test]
fn bad_studies_are_refused_with_where_and_why() {
    let directory = fresh_directory("study-bad");
    let file = quarter_study(&directory, 10);
    let text = std::fs::read_to_string(&file).expect("study");
    let write = |name: &str, text: String| {
        let path = directory.join(name);
        std::fs::write(&path, text).expect("write");
        path.display().to_string()
    };
    let unknown = write("unknown.ron", text.replace("name: \"k\"", "name: \"kk\""));
    let run = study(&[&unknown]);
    assert_eq!(run.status, Some(2));
    assert!(
        run.stderr.contains("unknown parameter `kk`") && run.stderr.contains("unknown.ron:2:"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("did you mean `k`"), "{}", run.stderr);
    let grid = write(
        "grid.ron",
        text.replace("design: Random(samples: 10, seed: 1, method: Sobol)", "design: Grid"),
    );
    let run = study(&[&grid]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("only a random design draws from"), "{}", run.stderr);
    let missing = write("missing.ron", text.replace("quarter.ron", "no-such-model.ron"));
    let run = study(&[&missing]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("cannot read") && run.stderr.contains("no-such-model.ron"), "{}", run.stderr);
    let run = study(&[&file, "--shard", "1/12"]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("holds none of them"), "{}", run.stderr);
    let run = study(&[&file, "--jobs", "0"]);
    assert_eq!(run.status, Some(2));
    let run = study(&[&model_fixture("quarter")]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("Study"), "{}", run.stderr);
    for run in [study(&[&unknown]), study(&[&grid])] {
        assert!(!run.stderr.contains("panicked") && run.stdout.is_empty());
    }
}

/// Before the first lift-off the response is linear in the track's
/// heights, so the critical wedge height `critical_scale · h_w` of a load
/// does not depend on the height the run was computed at: the same to a
/// few ulps for three heights, on loads A and B.
#[test]
fn the_critical_height_is_one_number_per_load_whatever_the_wedges_height() {
    let path = studies_fixture("loads-A-B.ron");
    let run = study(&[&path]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).unwrap_or_else(|| panic!("{name}"));
    let (load, height, scale) = (column("y_load"), column("h_w"), column("critical_scale"));
    let rows: Vec<Vec<f64>> =
        lines.map(|line| line.split(',').map(|cell| cell.parse().unwrap_or(f64::NAN)).collect()).collect();
    assert_eq!(rows.len(), 6);
    for rows in rows.chunks(3) {
        let heights: Vec<f64> = rows.iter().map(|row| row[scale] * row[height]).collect();
        assert!(rows.iter().all(|row| row[load] == rows[0][load]));
        for h in &heights {
            // Each scale is Q₀/(Q₀ − Q_min) of a response computed to ~10⁻¹⁵.
            assert!((h - heights[0]).abs() <= 1e-14 * heights[0], "{heights:?}");
        }
    }
}

/// `--plot` draws one factor as a curve and two on a grid as a map: a cell
/// per configuration, a colour bar, and the lift-off boundary where
/// `critical_scale` crosses 1; a study of three factors is refused before
/// it runs.
#[test]
fn plots_draw_a_curve_for_one_factor_and_a_map_for_two() {
    let directory = fresh_directory("study-plot");
    let (model, scenario) = (studies_fixture("wagon-load.ron"), studies_fixture("wedges-III-h.ron"));
    let write = |name: &str, factors: &str| {
        let path = directory.join(name);
        let text =
            format!("Study(name: \"p\", model: {model:?}, scenario: {scenario:?}, factors: [{factors}])");
        std::fs::write(&path, text).expect("study");
        path.display().to_string()
    };
    let one = write("one.ron", "Factor(name: \"y_load\", values: Linear(from: -0.9, to: 0.9, steps: 3))");
    let plot = directory.join("one.svg");
    let run = study(&[&one, "--plot", plot.to_str().expect("utf-8")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&plot).expect("drawn");
    assert!(svg.contains("<polyline") && svg.contains("critical_scale"), "a curve");
    let two = write(
        "two.ron",
        "Factor(name: \"y_load\", values: Linear(from: -0.9, to: 0.9, steps: 3)), \
         Factor(name: \"m_unit\", values: List([1000.0, 8000.0]))",
    );
    let map = directory.join("two.svg");
    let run = study(&[&two, "--plot", map.to_str().expect("utf-8"), "--plot-column", "worst_unloading"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&map).expect("drawn");
    let cells = svg.split("<g class=\"cells\">").nth(1).expect("cells").split("</g>").next().expect("end");
    assert_eq!(cells.matches("<rect").count(), 6, "one cell per configuration");
    assert!(svg.contains("class=\"colour-bar\"") && svg.contains("worst_unloading"));
    let three = write(
        "three.ron",
        "Factor(name: \"y_load\", values: List([0.0])), Factor(name: \"m_unit\", values: List([1000.0])), \
         Factor(name: \"h_w\", values: List([0.01]))",
    );
    let refused = study(&[&three, "--plot", directory.join("three.svg").to_str().expect("utf-8")]);
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("one or two factors") && refused.stdout.is_empty(), "{}", refused.stderr);
    let column = study(&[&one, "--plot", plot.to_str().expect("utf-8"), "--plot-column", "critical_wheel"]);
    assert_eq!(column.status, Some(2));
    assert!(column.stderr.contains("holds text"), "{}", column.stderr);
}

/// `--format npz`: a float64 array per CSV column, the same values (an
/// integer as itself, a flag 1 or 0, text as a code into the categories of
/// `metadata.json`, NaN for an empty cell); it needs `--output` and cannot
/// be resumed.
#[test]
fn an_npz_holds_the_csvs_values_with_text_as_codes() {
    let directory = fresh_directory("study-npz");
    let file = quarter_study(&directory, 12);
    let path = directory.join("table.npz");
    let run = study(&[&file, "--format", "npz", "--output", path.to_str().expect("utf-8")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let csv = study(&[&file]);
    let (arrays, metadata) = crate::support::read_npz(&path);
    let mut lines = csv.stdout.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let names: Vec<&str> = arrays.iter().map(|(name, _)| name.trim_end_matches(".npy")).collect();
    assert_eq!(names, header);
    assert_eq!(metadata["rows_computed"], 12);
    let rows: Vec<Vec<&str>> = lines.map(|line| line.split(',').collect()).collect();
    for (c, (name, values)) in arrays.iter().enumerate() {
        let kind = metadata["columns"][c]["kind"].as_str().expect("a kind");
        for (row, value) in rows.iter().zip(values) {
            let cell = row[c];
            match kind {
                "text" => {
                    let categories = &metadata["columns"][c]["categories"];
                    assert_eq!(categories[*value as usize].as_str(), Some(cell), "{name}");
                }
                "flag" => assert_eq!(*value, if cell == "true" { 1.0 } else { 0.0 }, "{name}"),
                _ if cell.is_empty() => assert!(value.is_nan(), "{name}"),
                _ => assert_eq!(*value, cell.parse::<f64>().expect("a number"), "{name}"),
            }
        }
    }
    let piped = study(&[&file, "--format", "npz"]);
    assert_eq!(piped.status, Some(2));
    assert!(piped.stderr.contains("needs --output"), "{}", piped.stderr);
    let resumed = study(&[&file, "--format", "npz", "--output", path.to_str().expect("utf-8"), "--resume"]);
    assert_eq!(resumed.status, Some(2));
    assert!(resumed.stderr.contains("CSV or JSON-lines"), "{}", resumed.stderr);
}

/// `--boundary y_load`: for each unit mass the lateral offset at which the
/// wedges as built first lift a wheel. One-sided runs a hair either side
/// of it (10⁻⁸ relative, far above the bisection's 10⁻¹⁰) differ: on the
/// lifting side a wheel flies, on the other none does.
#[test]
fn a_boundary_separates_runs_that_lift_a_wheel_from_runs_that_do_not() {
    let directory = fresh_directory("study-boundary");
    let (model, scenario) = (studies_fixture("wagon-load.ron"), studies_fixture("wedges-III-h.ron"));
    let write = |name: &str, factors: &str| {
        let path = directory.join(name);
        let text =
            format!("Study(name: \"b\", model: {model:?}, scenario: {scenario:?}, factors: [{factors}])");
        std::fs::write(&path, text).expect("study");
        path.display().to_string()
    };
    let search = write(
        "search.ron",
        "Factor(name: \"y_load\", values: Linear(from: -0.9, to: 0.9, steps: 13)), \
         Factor(name: \"m_unit\", values: List([2000.0, 7000.0]))",
    );
    let run = study(&[&search, "--boundary", "y_load"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines[0], "run,m_unit,status,y_load:boundary,lifts,crossings,critical_wheel,critical_time");
    assert!(lines[1].starts_with("0,2000,ok,,everywhere,0,,"), "{}", lines[1]);
    let fields: Vec<&str> = lines[2].split(',').collect();
    assert_eq!((fields[1], fields[2], fields[4]), ("7000", "ok", "below"), "{}", lines[2]);
    let boundary: f64 = fields[3].parse().expect("a boundary");
    let delta = 1e-8 * boundary.abs();
    let check = write(
        "check.ron",
        &format!(
            "Factor(name: \"y_load\", values: List([{:?}, {:?}])), Factor(name: \"m_unit\", values: List([7000.0]))",
            boundary - delta,
            boundary + delta
        ),
    );
    let run = study(&[&check]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let flights: Vec<usize> = (0..header.len()).filter(|&c| header[c].ends_with(":flights")).collect();
    let flown = |line: &str| {
        let fields: Vec<&str> = line.split(',').collect();
        flights.iter().map(|&c| fields[c].parse::<u64>().expect("a count")).sum::<u64>()
    };
    let (below, above) = (lines.next().expect("below"), lines.next().expect("above"));
    assert!(flown(below) > 0, "a wheel lifts just below the boundary: {below}");
    assert_eq!(flown(above), 0, "none just above it: {above}");
    let refused = study(&[&search, "--boundary", "k_s"]);
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("not a factor of this study"), "{}", refused.stderr);
}

/// A factor of the scenario re-reads the scenario for each configuration,
/// its measured profiles from the texts read once: a row is `respond`'s
/// summary of the scenario file written with that value, bit for bit, a
/// `ProfileFile` beside it included.
#[test]
fn a_scenario_factor_gives_the_run_of_the_scenario_written_with_its_value() {
    let directory = fresh_directory("study-scenario-factor");
    std::fs::write(directory.join("track.csv"), "s,h\n2.0,0.0\n2.5,0.004\n3.0,0.0\n").expect("profile");
    let scenario = |height: &str| {
        format!(
            "Scenario(name: \"p\", parameters: {{ \"h_w\": {height} }}, speed: 0.5, start: -1.0, duration: 8.0, step: 0.001, \
             track: (left: [Wedge(start: 0.0, length: 0.2, height: \"h_w\"), ProfileFile(path: \"track.csv\")], right: []))"
        )
    };
    std::fs::write(directory.join("scenario.ron"), scenario("0.01")).expect("scenario");
    let study = directory.join("study.ron");
    std::fs::write(
        &study,
        format!(
            "Study(name: \"s\", model: {:?}, scenario: \"scenario.ron\", factors: [Factor(name: \"h_w\", values: List([0.004, 0.012]))])",
            model_fixture("planar")
        ),
    )
    .expect("study");
    let run = crate::support::railmodal(["study", study.to_str().expect("utf-8")]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<&str> = lines.collect();
    let rise = header.iter().position(|c| *c == "k1:max_rise").expect("k1");
    let at = |row: &str| row.split(',').nth(rise).expect("a cell").to_owned();
    assert_ne!(at(rows[0]), at(rows[1]), "the wedge's height reaches the runs");
    for (line, height) in rows.into_iter().zip(["0.004", "0.012"]) {
        let row: Vec<&str> = line.split(',').collect();
        assert_eq!(row[2], "ok", "{line}");
        std::fs::write(directory.join("scenario.ron"), scenario(height)).expect("scenario");
        let summary = json(&crate::support::railmodal([
            "respond",
            &model_fixture("planar"),
            directory.join("scenario.ron").to_str().expect("utf-8"),
            "--summary",
            "--outputs",
            "force",
            "--format",
            "json",
        ]));
        let wheels = summary["wheels"].as_array().expect("wheels");
        assert_eq!(wheels.len(), 4, "the planar plate's four links on the rails");
        for wheel in wheels {
            let link = wheel["link"].as_str().expect("a name");
            for (suffix, key) in [("min_force", "minimum_force"), ("max_rise", "largest_rise")] {
                let column = header.iter().position(|c| *c == format!("{link}:{suffix}")).expect("a column");
                assert_eq!(
                    row[column].parse::<f64>().ok(),
                    wheel[key].as_f64(),
                    "{link} {key} at h_w = {height}"
                );
            }
        }
    }
}

/// A normally distributed factor: a Latin hypercube of the quarter car's
/// stiffness around 2000 N/m, every row run, the drawn values spread about
/// their mean; a draw the model cannot take (a negative stiffness, 20 σ
/// out) is a row whose status says why, not a refusal of the study.
#[test]
fn normal_factors_are_drawn_and_an_impossible_draw_is_a_status() {
    let directory = fresh_directory("study-normal");
    let write = |sd: f64| {
        let path = directory.join(format!("normal-{sd}.ron"));
        std::fs::write(
            &path,
            format!(
                "Study(name: \"n\", model: {:?}, scenario: {:?}, contact: Linear,\n  factors: [Factor(name: \"k\", \
                 values: Normal(mean: 2000.0, sd: {sd:?}))],\n  design: Random(samples: 16, seed: 4, method: LatinHypercube))\n",
                model_fixture("quarter"),
                scenario_fixture("plate-wedge"),
            ),
        )
        .expect("study file");
        path.display().to_string()
    };
    let run = study(&[&write(200.0)]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let stiffness: Vec<f64> = run
        .stdout
        .lines()
        .skip(1)
        .map(|line| line.split(',').nth(1).expect("k").parse().expect("a number"))
        .collect();
    assert_eq!(stiffness.len(), 16);
    assert!(run.stdout.lines().skip(1).all(|line| line.split(',').nth(2) == Some("ok")), "{}", run.stdout);
    let mean = stiffness.iter().sum::<f64>() / 16.0;
    assert!((mean - 2000.0).abs() < 100.0, "mean {mean}");
    assert!(stiffness.iter().any(|&k| k < 1900.0) && stiffness.iter().any(|&k| k > 2100.0), "{stiffness:?}");
    let run = study(&[&write(1e6)]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(
        run.stdout.lines().skip(1).any(|line| line.split(',').nth(2).is_some_and(|status| status != "ok")),
        "some draw is negative: {}",
        run.stdout
    );
}

/// A `Table` design: the configurations of a CSV (quoted cells allowed),
/// in its order, give the bytes a grid of the same values gives; its
/// problems are located in the CSV, a factor naming nothing at its header
/// cell, an unreadable table at the design.
#[test]
fn a_table_of_configurations_runs_as_the_grid_of_its_values() {
    let directory = fresh_directory("study-table");
    let head = format!(
        "Study(name: \"t\", model: {:?}, scenario: {:?}, contact: Linear,\n",
        model_fixture("quarter"),
        scenario_fixture("plate-wedge")
    );
    let write = |name: &str, text: &str| {
        let path = directory.join(name);
        std::fs::write(&path, text).expect("a file");
        path.display().to_string()
    };
    write("configs.csv", "k,\"b\"\r\n1500,15\r\n\"2500\",20\r\n");
    let table = write("table.ron", &format!("{head}  design: Table(path: \"configs.csv\"))\n"));
    let grid = write(
        "grid.ron",
        &format!(
            "{head}  factors: [Factor(name: \"k\", values: List([1500.0, 2500.0])), \
             Factor(name: \"b\", values: List([15.0, 20.0]))])\n"
        ),
    );
    let (from_table, from_grid) = (study(&[&table]), study(&[&grid]));
    assert_eq!(from_table.status, Some(0), "{}", from_table.stderr);
    let grid_rows: Vec<&str> = from_grid.stdout.lines().collect();
    let table_rows: Vec<&str> = from_table.stdout.lines().collect();
    assert_eq!(table_rows.len(), 3, "{}", from_table.stdout);
    // The table's rows are the grid's (1500, 15) and (2500, 20), renumbered.
    let body = |line: &str| line.split_once(',').map(|(_, rest)| rest.to_owned()).expect("a row");
    assert_eq!(table_rows[0], grid_rows[0]);
    assert_eq!(body(table_rows[1]), body(grid_rows[1]));
    assert_eq!(body(table_rows[2]), body(grid_rows[4]));
    // A study over table `csv` (written with `contents` unless None) is
    // refused with exit status 2 and every one of `expected` in its message.
    let refused = |csv: &str, contents: Option<&str>, expected: &[&str]| {
        if let Some(contents) = contents {
            write(csv, contents);
        }
        let file = write(&format!("{csv}.ron"), &format!("{head}  design: Table(path: {csv:?}))\n"));
        let run = study(&[&file]);
        assert_eq!(run.status, Some(2), "{}", run.stderr);
        assert!(expected.iter().all(|part| run.stderr.contains(part)), "{expected:?}: {}", run.stderr);
    };
    refused("bad.csv", Some("k,q\n1500,1\n2500\n"), &["bad.csv:3:1", "this row has 1 cells"]);
    refused("unknown.csv", Some("k,q\n1500,1\n"), &["unknown.csv:1:3", "unknown parameter `q`"]);
    refused("nowhere.csv", None, &["cannot read the table `nowhere.csv`"]);
    let both = write(
        "both.ron",
        &format!(
            "{head}  factors: [Factor(name: \"k\", values: List([1.0]))], design: Table(path: \"configs.csv\"))\n"
        ),
    );
    let run = study(&[&both]);
    assert!(run.stderr.contains("names its factors in its header row"), "{}", run.stderr);
}
