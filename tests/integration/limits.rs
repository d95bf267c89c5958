//! Inputs too large to hold are refused before they are allocated, with
//! the limit named (docs/format.md, "Limits"); each run here is held to an
//! address space that the input's full size would exceed, so a regression
//! fails instead of exhausting the machine.

use crate::support::{model_fixture, railmodal_within, write_temp};

/// 256 MiB: the binary and a small model fit many times over.
const SMALL: u64 = 256 * 1024;

#[test]
fn a_device_that_never_ends_is_refused_after_the_file_limit() {
    let run = railmodal_within(SMALL, &["check", "/dev/zero"]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("cannot read `/dev/zero`"), "{}", run.stderr);
    assert!(run.stderr.contains("larger than 32 MiB"), "{}", run.stderr);
}

#[test]
fn a_model_of_ten_thousand_bodies_is_refused_before_its_matrices_exist() {
    // Its mass matrix alone would be 800 MB; the refusal needs a few MB.
    let mut text = String::from("Model(name: \"big\", bodies: [\n");
    for i in 0..10_000 {
        text.push_str(&format!(
            "Body(name: \"b{i}\", dofs: [Bounce], mass: 10.0, centre_of_mass: (0.0, {i}.0, 0.0)),\n"
        ));
    }
    text.push_str("], links: [\n");
    for i in 0..10_000 {
        text.push_str(&format!(
            "Link(name: \"l{i}\", at: (0.0, {i}.0), upper: \"b{i}\", lower: Rail(Left), stiffness: 1000.0),\n"
        ));
    }
    text.push_str("])\n");
    let path = write_temp("ten-thousand-bodies", &text);
    for command in ["check", "modes", "static"] {
        let run = railmodal_within(SMALL, &[command, path.to_str().expect("utf-8")]);
        assert_eq!(run.status, Some(2), "{command}: {}", run.stderr);
        assert!(
            run.stderr.contains("the model has 10000 bodies, more than the limit of 1000"),
            "{}",
            run.stderr
        );
        assert!(
            run.stderr.contains("the model has 10000 DOFs, more than the limit of 1000"),
            "{}",
            run.stderr
        );
        // Located at the list: line 1, where `bodies: [` is.
        assert!(run.stderr.contains(".ron:1:"), "{}", run.stderr);
        assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    }
}

#[test]
fn a_term_budget_beyond_memory_is_refused_before_expanding() {
    let run = railmodal_within(
        SMALL,
        &["polynomial", &model_fixture("spatial"), "--symbolic", "--budget", "100000000000"],
    );
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("more than the expansion may hold (5000000"), "{}", run.stderr);
    assert!(run.stderr.contains("help: give a budget of at most 5000000"), "{}", run.stderr);
}

#[test]
fn a_sweep_held_in_memory_is_refused_beyond_the_value_limit() {
    // 10⁸ steps of 10 columns as JSON would hold 8 GB; CSV streams instead.
    let run = railmodal_within(
        SMALL,
        &[
            "sweep",
            &model_fixture("wagon-B"),
            "--parameter",
            "k_s",
            "--from",
            "6e5",
            "--to",
            "2.4e6",
            "--steps",
            "100000000",
            "--format",
            "json",
        ],
    );
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("100000000 steps × 10 columns"), "{}", run.stderr);
    assert!(run.stderr.contains("CSV to a file or to standard output"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
}

/// Regression: a shard of a long sweep held in memory (JSON, a plot) made
/// the list of all the sweep's values first, 800 MB for 10⁸ steps, to
/// compute 1000 of them. Each value is now made when its step is.
#[test]
fn a_shard_of_a_long_sweep_holds_only_its_own_rows() {
    let run = railmodal_within(
        SMALL,
        &[
            "sweep",
            &model_fixture("quarter"),
            "--parameter",
            "k",
            "--from",
            "1000",
            "--to",
            "3000",
            "--steps",
            "100000000",
            "--shard",
            "3/100000",
            "--format",
            "json",
        ],
    );
    let value = crate::support::json(&run);
    let values = value["values"].as_array().expect("values");
    assert_eq!(values.len(), 1000);
    // Step 2000 of 10⁸: from + (to − from)·2000/(10⁸ − 1).
    let expected = 1000.0 + 2000.0 * (2000.0 / 99_999_999.0);
    assert_eq!(values[0].as_f64(), Some(expected));
}

/// Regression: `--format npz` held the whole record and then the whole
/// archive (two copies, 440 MB for 2.5·10⁶ samples of ten columns), and
/// refused a record beyond the values limit. It streams now: laid out
/// first, each block's slice of each column written at its place.
#[test]
fn an_npz_streams_with_bounded_memory() {
    let scenario = write_temp(
        "long-npz",
        "Scenario(name: \"long\", speed: 0.5, start: -0.5, duration: 2.5, step: 0.000001, \
         track: (left: [Wedge(start: 0.0, length: 0.2, height: 0.01)]))",
    );
    let directory = crate::support::fresh_directory("long-npz");
    let path = directory.join("long.npz");
    let run = railmodal_within(
        SMALL,
        &[
            "respond",
            &model_fixture("spatial"),
            scenario.to_str().expect("utf-8"),
            "--contact",
            "linear",
            "--outputs",
            "displacement,velocity,acceleration",
            "--quiet",
            "--format",
            "npz",
            "--output",
            path.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let (arrays, _) = crate::support::read_npz(&path);
    assert_eq!(arrays[0].0, "t");
    assert!(arrays.iter().all(|(_, values)| values.len() == 2_500_001));
    assert!((arrays[0].1[2_500_000] - 2.5).abs() < 1e-12);
    std::fs::remove_file(&path).expect("clean up");
}

/// A sweep's NPZ streams too: 5·10⁵ steps of the quarter car (1.5·10⁶
/// values) under an address-space limit of 40 MiB, which the held rows and
/// archive (24 MB) exceeded. Regression: it held both and aborted.
#[test]
fn a_sweep_npz_streams_with_bounded_memory() {
    let directory = crate::support::fresh_directory("long-sweep-npz");
    let path = directory.join("sweep.npz");
    let run = railmodal_within(
        40 * 1024,
        &[
            "sweep",
            &model_fixture("quarter"),
            "--parameter",
            "k",
            "--from",
            "1000",
            "--to",
            "3000",
            "--steps",
            "500000",
            "--format",
            "npz",
            "--output",
            path.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let (arrays, metadata) = crate::support::read_npz(&path);
    assert_eq!(arrays[0].0, "k");
    assert!(arrays.iter().all(|(_, values)| values.len() == 500_000));
    assert_eq!((arrays[0].1[0], arrays[0].1[499_999]), (1000.0, 3000.0));
    assert_eq!(metadata["shard"], serde_json::json!([1, 1]));
    std::fs::remove_file(&path).expect("clean up");
}

/// The wedges of case I over 30 s on a finer grid (`step` seconds).
fn wedges_on_a_grid_of(step: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(crate::support::scenario_fixture("wedges-I")).expect("the fixture");
    assert!(text.contains("step: 0.001"), "the fixture's step");
    write_temp("fine-wedges", &text.replace("step: 0.001", &format!("step: {step}")))
}

/// A record the machine cannot hold, though under the value limit (a plot
/// holds it: 5·10⁵ samples of the wagon's 85 channels, 340 MB, under a
/// 256 MiB address space), is refused with what to do, status 2, no file
/// written. Regression: the matrix's allocation failed inside faer, and
/// the run ended as "internal error: railmodal has a bug".
#[test]
fn a_held_record_beyond_the_memory_at_hand_is_refused_with_what_to_do() {
    let scenario = wedges_on_a_grid_of("0.00006");
    let directory = crate::support::fresh_directory("held-beyond-memory");
    let (plot, csv) = (directory.join("plot.svg"), directory.join("o.csv"));
    let run = railmodal_within(
        SMALL,
        &[
            "respond",
            &model_fixture("wagon"),
            scenario.to_str().expect("utf-8"),
            "--quiet",
            "--plot",
            plot.to_str().expect("utf-8"),
            "--output",
            csv.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("not enough memory to hold 500001 samples × 85 channels"), "{}", run.stderr);
    assert!(run.stderr.contains("CSV, NPZ and compact JSON stream in bounded memory"), "{}", run.stderr);
    assert!(!run.stderr.contains("internal error"), "{}", run.stderr);
    assert_eq!(std::fs::read_dir(&directory).expect("list").count(), 0, "nothing written");
}

/// A text table whose record fits but whose text does not (2.5·10⁵ rows
/// of 15 displacements: 32 MB of doubles and times, 67 MB of table, under
/// 100 MiB) is refused with what to do, status 2. Regression: the table's
/// text grew until an allocation failed, and the process aborted.
#[test]
fn a_text_table_beyond_the_memory_at_hand_is_refused_with_what_to_do() {
    let scenario = wedges_on_a_grid_of("0.00012");
    let run = railmodal_within(
        100 * 1024,
        &[
            "respond",
            &model_fixture("wagon"),
            scenario.to_str().expect("utf-8"),
            "--quiet",
            "--outputs",
            "displacement",
            "--format",
            "text",
        ],
    );
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("not enough memory for the text table of 250001 rows × 16 columns"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("help: write CSV, NPZ or compact JSON"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
}

/// A measured profile costs about its own size, not a copy per wheel.
/// Regression: each of a wagon's eight wheels held its own copy of the
/// profile's knots (and the CLI a second copy of every profile's text), so
/// a 9.5 MB profile on both rails took more than 64 MiB of address space
/// and a 480 MiB one 5.1 GB; now a run's signals hold only the run's knots,
/// the profile's knots are worked out once per rail, and a file named on
/// both rails is read once: for a 16.7 MB profile `check` and a short
/// `respond` fit in 104 MiB (they need about 88, of which the debug binary
/// itself takes about 30; before, twice the rest).
#[test]
fn a_measured_profile_is_held_about_once() {
    let directory = crate::support::fresh_directory("profile-memory");
    let mut csv = String::with_capacity(24 * 800_001);
    csv.push_str("s,h\n");
    for i in 0..800_000u32 {
        csv.push_str(&format!("{:.3},{:.6e}\n", f64::from(i) * 0.001, 1e-3 * f64::from(i % 997) / 997.0));
    }
    std::fs::write(directory.join("line.csv"), &csv).expect("profile written");
    std::fs::write(
        directory.join("measured.ron"),
        "Scenario(name: \"measured line\", speed: 20.0, start: 0.0, duration: 0.5, step: 0.001,\n\
         track: (left: [ProfileFile(path: \"line.csv\")], right: [ProfileFile(path: \"line.csv\")]))\n",
    )
    .expect("scenario written");
    let scenario = directory.join("measured.ron");
    let scenario = scenario.to_str().expect("utf-8");
    let model = model_fixture("wagon");
    let check = railmodal_within(104 * 1024, &["check", &model, scenario]);
    assert_eq!(check.status, Some(0), "{}", check.stderr);
    let respond = railmodal_within(104 * 1024, &["respond", &model, scenario, "--summary"]);
    assert_eq!(respond.status, Some(0), "{}", respond.stderr);
    assert!(respond.stdout.contains("501 samples"), "{}", respond.stdout);
}
