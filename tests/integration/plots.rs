//! `--plot FILE.svg`: the picture, and the all-or-nothing file rule.

use std::path::{Path, PathBuf};

use crate::support::{model_fixture, railmodal, scenario_fixture, write_temp};

/// A fresh, empty directory for one test's files.
fn fresh_directory(name: &str) -> PathBuf {
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join("railmodal-plots").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).expect("directory");
    directory
}

fn entries(directory: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(directory)
        .expect("list")
        .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Curves are the only 2-pixel polylines (mesh and axes are 1 pixel).
fn curves(svg: &str) -> usize {
    svg.split("<polyline").skip(1).filter(|element| element.contains("stroke-width=\"2\" points")).count()
}

fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("the plot was written");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"), "not a whole SVG document");
    text
}

#[test]
fn modes_plot_has_a_panel_per_mode_and_leaves_the_table_alone() {
    let directory = fresh_directory("modes");
    let path = directory.join("shapes.svg");
    let model = model_fixture("wagon-D");
    let plain = railmodal(["modes", &model]);
    let plotted = railmodal(["modes".as_ref(), model.as_ref(), "--plot".as_ref(), path.as_os_str()]);
    assert_eq!(plotted.status, Some(0), "{}", plotted.stderr);
    assert_eq!(plotted.stdout, plain.stdout, "--plot changes only the file");
    let text = svg(&path);
    for k in 1..=9 {
        assert!(text.contains(&format!("mode {k}: ")), "panel {k} missing");
    }
    for dof in ["body.bounce", "body.roll", "body.pitch", "bogie-1.bounce", "bogie-2.pitch"] {
        assert!(text.contains(dof), "{dof} missing");
    }
    assert_eq!(entries(&directory), ["shapes.svg"], "no temporary file is left behind");
}

#[test]
fn frf_plot_draws_magnitude_and_phase() {
    let directory = fresh_directory("frf");
    let path = directory.join("frf.svg");
    let model = model_fixture("wagon-D");
    let run = railmodal([
        "frf".as_ref(),
        model.as_ref(),
        "--input".as_ref(),
        "primary-11L".as_ref(),
        "--output".as_ref(),
        "body.bounce".as_ref(),
        "--from".as_ref(),
        "0.1".as_ref(),
        "--log".as_ref(),
        "--plot".as_ref(),
        path.as_os_str(),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let text = svg(&path);
    assert!(text.contains("|H| [m/m]") && text.contains("phase [°]"));
    assert_eq!(curves(&text), 2, "one curve per panel, no legend for one curve");
}

#[test]
fn sweep_plot_draws_one_curve_per_mode() {
    let directory = fresh_directory("sweep");
    let path = directory.join("sweep.svg");
    let model = model_fixture("wagon-B");
    let run = railmodal([
        "sweep".as_ref(),
        model.as_ref(),
        "--parameter".as_ref(),
        "k_s".as_ref(),
        "--from".as_ref(),
        "6e5".as_ref(),
        "--to".as_ref(),
        "2.4e6".as_ref(),
        "--steps".as_ref(),
        "50".as_ref(),
        "--plot".as_ref(),
        path.as_os_str(),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let text = svg(&path);
    // Nine curves, and each legend entry draws a short line of its own.
    assert_eq!(curves(&text), 18);
    assert!(text.contains("mode 9") && text.contains("against k_s"));
}

#[test]
fn a_plot_in_a_missing_directory_fails_before_any_output() {
    let directory = fresh_directory("missing");
    let path = directory.join("no-such-directory").join("shapes.svg");
    let run =
        railmodal(["modes".as_ref(), model_fixture("wagon-D").as_ref(), "--plot".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2));
    assert!(run.stdout.is_empty(), "no table that looks like success: {}", run.stdout);
    assert!(run.stderr.contains("does not exist") && run.stderr.contains("help:"), "{}", run.stderr);
    assert!(!run.stderr.contains("panicked"));
    assert_eq!(entries(&directory), Vec::<String>::new());
}

#[test]
fn a_failed_run_leaves_an_existing_plot_untouched() {
    let directory = fresh_directory("untouched");
    let path = directory.join("shapes.svg");
    std::fs::write(&path, "an earlier plot").expect("seed");
    let broken = write_temp("broken-for-plot", "(name: \"broken\", bodies: [");
    let run = railmodal(["modes".as_ref(), broken.as_os_str(), "--plot".as_ref(), path.as_os_str()]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "an earlier plot");
    let unknown_parameter = railmodal([
        "sweep".as_ref(),
        model_fixture("wagon-B").as_ref(),
        "--parameter".as_ref(),
        "nothing".as_ref(),
        "--from".as_ref(),
        "1".as_ref(),
        "--to".as_ref(),
        "2".as_ref(),
        "--steps".as_ref(),
        "3".as_ref(),
        "--plot".as_ref(),
        path.as_os_str(),
    ]);
    assert_eq!(unknown_parameter.status, Some(2));
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "an earlier plot");
    assert_eq!(entries(&directory), ["shapes.svg"]);
}

#[test]
fn a_plot_path_that_is_a_directory_is_refused() {
    let directory = fresh_directory("is-a-directory");
    let run = railmodal([
        "modes".as_ref(),
        model_fixture("quarter").as_ref(),
        "--plot".as_ref(),
        directory.as_os_str(),
    ]);
    assert_eq!(run.status, Some(2));
    assert!(run.stderr.contains("is a directory"), "{}", run.stderr);
}

#[test]
fn respond_plot_draws_the_chosen_channels_one_panel_per_measure() {
    let directory = fresh_directory("plot");
    let path = directory.join("forces.svg");
    let run = railmodal([
        "respond",
        &model_fixture("wagon-B-damped"),
        &scenario_fixture("wedges-III"),
        "--quiet",
        "--outputs",
        "body.bounce",
        "--plot",
        path.to_str().expect("utf-8"),
        "--plot-channels",
        "primary-11L:force,primary-11R:force,bogie-1.bounce",
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let svg = svg(&path);
    // One curve per channel, and a legend line for each curve of the force
    // panel, the one panel with more than one curve.
    assert_eq!(curves(&svg), 3 + 2);
    assert!(
        svg.contains("primary-11L:force") && svg.contains("force [N]") && svg.contains("displacement [m]")
    );
}
