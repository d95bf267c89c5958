//! `compare` and `fit`: the model against a measured record, here records
//! the model itself made (with other parameter values), so the answers are
//! known exactly.

use crate::support::{json, model_fixture, railmodal, scenario_fixture, write_temp};

const CHANNELS: &str = "body.bounce,body.roll,primary-11L:deflection,secondary-2R:force";

/// A record of `CHANNELS` of `model_text` over wedges III at 0.02 s steps
/// to 6 s, as `respond --at` writes it (the CSV `compare` reads).
fn record(model_text: &str, stem: &str) -> String {
    let model = write_temp(&format!("{stem}.ron"), model_text);
    let times: Vec<String> = (0..=300).map(|i| format!("{}", f64::from(i) * 0.02)).collect();
    let run = railmodal([
        "respond".to_owned(),
        model.display().to_string(),
        scenario_fixture("wedges-III"),
        "--outputs".to_owned(),
        CHANNELS.to_owned(),
        "--contact".to_owned(),
        "linear".to_owned(),
        "--at".to_owned(),
        times.join(","),
        "--quiet".to_owned(),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    write_temp(&format!("{stem}.csv"), &run.stdout).display().to_string()
}

fn wagon_text() -> String {
    std::fs::read_to_string(model_fixture("wagon-damped")).expect("fixture")
}

fn with_values(k_s: &str, b_s: &str) -> String {
    let text = wagon_text();
    assert!(
        text.contains("\"k_s\": 1.2e6") && text.contains("\"b_s\": 8.0e3"),
        "the fixture's parameters moved"
    );
    text.replace("\"k_s\": 1.2e6", &format!("\"k_s\": {k_s}"))
        .replace("\"b_s\": 8.0e3", &format!("\"b_s\": {b_s}"))
}

fn run(command: &str, measured: &str, extra: &[&str]) -> crate::support::Run {
    let mut args = vec![
        command.to_owned(),
        model_fixture("wagon-damped"),
        scenario_fixture("wedges-III"),
        measured.to_owned(),
    ];
    args.extend(["--contact", "linear", "--format", "json"].map(str::to_owned));
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    railmodal(args)
}

/// Against its own response the model has no error and correlation 1 on
/// every channel; against a stiffer wagon's, a clear one.
#[test]
fn compare_measures_the_difference_channel_by_channel() {
    let own = record(&wagon_text(), "compare-own");
    let report = json(&run("compare", &own, &[]));
    let channels = report["channels"].as_array().expect("channels");
    assert_eq!(channels.len(), 4);
    for channel in channels {
        // The same computation at the same instants: the CSV's shortest
        // round-trip text reads back to the same doubles.
        assert_eq!(channel["rms_error"], 0.0, "{channel}");
        assert_eq!(channel["peak_error"], 0.0, "{channel}");
        assert!((channel["correlation"].as_f64().expect("r") - 1.0).abs() < 1e-12, "{channel}");
        assert_eq!(channel["normalised_rms_error"], 0.0, "{channel}");
    }
    assert_eq!(report["samples"], 301);
    let stiffer = record(&with_values("1.5e6", "8.0e3"), "compare-stiffer");
    let report = json(&run("compare", &stiffer, &[]));
    for channel in report["channels"].as_array().expect("channels") {
        let normalised = channel["normalised_rms_error"].as_f64().expect("a number");
        assert!(normalised > 0.05 && normalised < 1.0, "{channel}");
        let rms = channel["rms_error"].as_f64().expect("rms");
        assert!(channel["peak_error"].as_f64().expect("peak") >= rms, "{channel}");
    }
}

/// The fit finds the values that made the record, to the precision of the
/// record's digits, and writes the model file with only them changed.
#[test]
fn fit_recovers_the_parameters_that_made_the_record() {
    let measured = record(&with_values("1.5e6", "1.1e4"), "fit-true");
    let directory = crate::support::fresh_directory("fit-output");
    let fitted = directory.join("fitted.ron");
    let run = run(
        "fit",
        &measured,
        &["--parameter", "k_s", "--parameter", "b_s", "--output", fitted.to_str().expect("utf-8")],
    );
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let report = json(&run);
    assert_eq!(report["converged"], true, "{report}");
    let parameters = report["parameters"].as_array().expect("parameters");
    let value = |name: &str| parameters.iter().find(|p| p["name"] == name).expect("fitted parameter").clone();
    let (k_s, b_s) = (value("k_s"), value("b_s"));
    assert_eq!((k_s["initial"].as_f64(), b_s["initial"].as_f64()), (Some(1.2e6), Some(8.0e3)));
    // The record holds shortest round-trip doubles of an exact response: the
    // fit is exact to about 1e-12; 1e-9 leaves room for the conditioning.
    assert!((k_s["value"].as_f64().expect("k_s") / 1.5e6 - 1.0).abs() < 1e-9, "{k_s}");
    assert!((b_s["value"].as_f64().expect("b_s") / 1.1e4 - 1.0).abs() < 1e-9, "{b_s}");
    assert!(report["rms_residual"].as_f64().expect("rms") < 1e-10, "{report}");
    for parameter in [&k_s, &b_s] {
        let error = parameter["standard_error"].as_f64().expect("a standard error");
        assert!(error >= 0.0 && error < 1e-6 * parameter["value"].as_f64().expect("value"), "{parameter}");
    }
    let text = std::fs::read_to_string(&fitted).expect("the fitted model is written");
    let original = wagon_text();
    assert_eq!(text.lines().count(), original.lines().count(), "only the values change");
    let check = railmodal(["check".to_owned(), fitted.display().to_string()]);
    assert_eq!(check.status, Some(0), "{}", check.stderr);
    let against = railmodal([
        "compare".to_owned(),
        fitted.display().to_string(),
        scenario_fixture("wedges-III"),
        measured,
        "--contact".to_owned(),
        "linear".to_owned(),
        "--format".to_owned(),
        "json".to_owned(),
    ]);
    for channel in json(&against)["channels"].as_array().expect("channels") {
        assert!(channel["normalised_rms_error"].as_f64().expect("number") < 1e-9, "{channel}");
    }
}

/// A record that is not one is refused at its cell, with what would be
/// right; a channel the model lacks is named with the closest one.
#[test]
fn a_bad_record_is_located_at_its_cell() {
    let cases = [
        ("t,body.bounce\n0,0\n0,1\n", "the time 0 s does not follow the row before", ":3:1"),
        ("t,body.bounce\n0,0\n0.1,abc\n", "`abc` is not a finite number", ":3:5"),
        ("time,body.bounce\n0,0\n", "the first column is `time`, not `t`", ":1:1"),
        ("t,body.bounse\n0,0\n", "`body.bounse` is not a channel of the model", ":1:3"),
        ("t,body.bounce\n", "the record has a header but no rows", ":1:1"),
    ];
    for (index, (text, message, place)) in cases.into_iter().enumerate() {
        let path = write_temp(&format!("bad-record-{index}.csv"), text);
        let run = run("compare", &path.display().to_string(), &[]);
        assert_eq!(run.status, Some(2), "{text}: {}", run.stderr);
        assert!(run.stderr.starts_with(&format!("error: {message}")), "{text}: {}", run.stderr);
        assert!(run.stderr.contains(place), "{text}: {}", run.stderr);
        assert!(run.stderr.contains("= help:"), "{text}: {}", run.stderr);
    }
    let unknown = write_temp("bad-record-channel.csv", "t,body.bounse\n0,0\n");
    let run = run("compare", &unknown.display().to_string(), &[]);
    assert!(run.stderr.contains("did you mean `body.bounce"), "{}", run.stderr);
    let fit = crate::support::railmodal([
        "fit".to_owned(),
        model_fixture("wagon-damped"),
        scenario_fixture("wedges-III"),
        write_temp("record-ok.csv", "t,body.bounce\n0,0\n1,0\n").display().to_string(),
        "--parameter".to_owned(),
        "k_z".to_owned(),
    ]);
    assert_eq!(fit.status, Some(2), "{}", fit.stderr);
    assert!(fit.stderr.contains("`k_z` is not a parameter of the model"), "{}", fit.stderr);
}

/// Noise the test can repeat: a linear congruential generator's uniform
/// numbers summed by twelve (about normal, σ = 1).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        let mut sum = 0.0;
        for _ in 0..12 {
            self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            sum += (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        }
        sum - 6.0
    }
}

/// The issue's test: a stiffness, a damping and a load position recovered
/// from a noisy record (2 % of each channel's rms, seeded) from starting
/// values a third off, within 3 standard errors and 2 %; and a parameter
/// the record cannot see reported as such, not estimated.
#[test]
fn fit_recovers_three_parameters_from_a_noisy_record_and_names_what_it_cannot_see() {
    let base = std::fs::read_to_string(model_fixture("wagon-D-damped")).expect("fixture");
    let with = |k_s: &str, b_s: &str, x: &str| {
        assert!(base.contains("position: (2.6, -0.9, 1.305)"), "the load moved");
        base.replace("\"k_s\": 1.2e6", &format!("\"k_s\": {k_s}"))
            .replace("\"b_s\": 8.0e3", &format!("\"b_s\": {b_s}, \"x_unit\": {x}, \"unseen\": 1.0"))
            .replace("position: (2.6, -0.9, 1.305)", "position: (\"x_unit\", -0.9, 1.305)")
    };
    let truth = write_temp("fit-truth.ron", &with("1.5e6", "1.1e4", "3.0"));
    let start = write_temp("fit-start.ron", &with("1.0e6", "7.0e3", "2.0"));
    let times: Vec<String> = (0..=400).map(|i| format!("{}", f64::from(i) * 0.015)).collect();
    let channels = "body.bounce,body.roll,body.pitch,primary-11L:deflection,primary-22R:deflection,secondary-1L:deflection";
    let clean = railmodal([
        "respond".to_owned(),
        truth.display().to_string(),
        scenario_fixture("wedges-III"),
        "--outputs".to_owned(),
        channels.to_owned(),
        "--contact".to_owned(),
        "linear".to_owned(),
        "--at".to_owned(),
        times.join(","),
        "--quiet".to_owned(),
    ]);
    assert_eq!(clean.status, Some(0), "{}", clean.stderr);
    let mut lines = clean.stdout.lines();
    let header = lines.next().expect("header").to_owned();
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|c| c.parse().expect("number")).collect()).collect();
    let columns = rows[0].len();
    let rms: Vec<f64> = (0..columns)
        .map(|c| (rows.iter().map(|r| r[c] * r[c]).sum::<f64>() / rows.len() as f64).sqrt())
        .collect();
    let mut noise = Noise(20_261_216);
    let mut noisy = header + "\n";
    for row in &rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(
                |(c, v)| {
                    if c == 0 { format!("{v}") } else { format!("{}", v + 0.02 * rms[c] * noise.next()) }
                },
            )
            .collect();
        noisy.push_str(&cells.join(","));
        noisy.push('\n');
    }
    let measured = write_temp("fit-noisy.csv", &noisy).display().to_string();
    let run = railmodal([
        "fit".to_owned(),
        start.display().to_string(),
        scenario_fixture("wedges-III"),
        measured,
        "--contact".to_owned(),
        "linear".to_owned(),
        "--parameter".to_owned(),
        "k_s=1e5..5e6".to_owned(),
        "--parameter".to_owned(),
        "b_s".to_owned(),
        "--parameter".to_owned(),
        "x_unit=0..4".to_owned(),
        "--parameter".to_owned(),
        "unseen".to_owned(),
        "--format".to_owned(),
        "json".to_owned(),
    ]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let report = json(&run);
    assert_eq!(report["converged"], true, "{report}");
    assert_eq!(report["non_identifiable"], serde_json::json!(["unseen"]), "{report}");
    for (name, truth) in [("k_s", 1.5e6), ("b_s", 1.1e4), ("x_unit", 3.0)] {
        let fitted = report["parameters"]
            .as_array()
            .expect("parameters")
            .iter()
            .find(|p| p["name"] == name)
            .expect(name);
        let value = fitted["value"].as_f64().expect("value");
        let error = fitted["standard_error"].as_f64().expect("a standard error");
        assert!((value - truth).abs() <= 3.0 * error, "{name}: {value} ± {error} against {truth}");
        assert!((value / truth - 1.0).abs() <= 0.02, "{name}: {value} against {truth}");
    }
    let unseen = &report["parameters"][3];
    assert!(unseen["standard_error"].is_null(), "{unseen}");
    let correlation = report["correlation"].as_array().expect("matrix");
    assert_eq!(correlation[0][0], 1.0);
    assert!(correlation[3][3].is_null());
    // The weighted residual is the noise: 2 % of each channel's rms.
    let rms_residual = report["rms_residual"].as_f64().expect("rms");
    assert!((0.015..0.025).contains(&rms_residual), "{rms_residual}");
}

/// Against a perturbed model, `compare`'s figures are the ones computed
/// here from the two records: rms and peak of the difference, the rms
/// relative to the measurement's, and Pearson's correlation.
#[test]
fn compare_gives_the_figures_computed_independently() {
    let measured = record(&with_values("1.35e6", "9.0e3"), "compare-independent");
    let model = record(&wagon_text(), "compare-model");
    let read = |path: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(path)
            .expect("record")
            .lines()
            .skip(1)
            .map(|line| line.split(',').map(|cell| cell.parse().expect("number")).collect())
            .collect()
    };
    let (x, m) = (read(&measured), read(&model));
    let report = json(&run("compare", &measured, &[]));
    for (c, channel) in report["channels"].as_array().expect("channels").iter().enumerate() {
        let column = c + 1;
        let n = x.len() as f64;
        let errors: Vec<f64> = m.iter().zip(&x).map(|(m, x)| m[column] - x[column]).collect();
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
        let measured_rms = (x.iter().map(|r| r[column] * r[column]).sum::<f64>() / n).sqrt();
        let peak = errors.iter().fold(0.0f64, |p, e| p.max(e.abs()));
        let (mean_m, mean_x) =
            (m.iter().map(|r| r[column]).sum::<f64>() / n, x.iter().map(|r| r[column]).sum::<f64>() / n);
        let covariance: f64 =
            m.iter().zip(&x).map(|(a, b)| (a[column] - mean_m) * (b[column] - mean_x)).sum();
        let spread = |rows: &[Vec<f64>], mean: f64| {
            rows.iter().map(|r| (r[column] - mean).powi(2)).sum::<f64>().sqrt()
        };
        let correlation = covariance / (spread(&m, mean_m) * spread(&x, mean_x));
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(close(channel["rms_error"].as_f64().expect("rms"), rms), "{channel} against {rms}");
        assert!(close(channel["peak_error"].as_f64().expect("peak"), peak), "{channel} against {peak}");
        assert!(close(channel["normalised_rms_error"].as_f64().expect("n"), rms / measured_rms), "{channel}");
        assert!((channel["correlation"].as_f64().expect("r") - correlation).abs() < 1e-12, "{channel}");
    }
}

/// `--align` finds the offset of a record whose clock started late, and
/// `--map` reads a column named otherwise as the channel it is.
#[test]
fn compare_aligns_a_late_clock_and_maps_column_names() {
    let own = std::fs::read_to_string(record(&wagon_text(), "align-own")).expect("record");
    let mut lines = own.lines();
    let header = lines.next().expect("header").replacen("body.bounce", "LVDT-1", 1);
    let late: Vec<String> = lines
        .filter_map(|line| {
            let (t, rest) = line.split_once(',').expect("row");
            let t: f64 = t.parse().expect("time");
            (t >= 0.5).then(|| format!("{},{rest}", t - 0.137))
        })
        .collect();
    let path =
        write_temp("align-late.csv", &format!("{header}\n{}\n", late.join("\n"))).display().to_string();
    let unmapped = run("compare", &path, &[]);
    assert_eq!(unmapped.status, Some(2));
    assert!(unmapped.stderr.contains("`LVDT-1` is not a channel of the model"), "{}", unmapped.stderr);
    assert!(
        unmapped.stderr.contains("with --map COLUMN=CHANNEL"),
        "the help names --map: {}",
        unmapped.stderr
    );
    let plain = json(&run("compare", &path, &["--map", "LVDT-1=body.bounce"]));
    assert!(plain.get("time_offset").is_none());
    assert!(plain["channels"][0]["normalised_rms_error"].as_f64().expect("n") > 0.05, "the clocks disagree");
    let aligned = json(&run("compare", &path, &["--map", "LVDT-1=body.bounce", "--align"]));
    let offset = aligned["time_offset"].as_f64().expect("an offset");
    assert!((offset - 0.137).abs() < 1e-6, "{offset}");
    for channel in aligned["channels"].as_array().expect("channels") {
        assert!(channel["normalised_rms_error"].as_f64().expect("n") < 1e-4, "{channel}");
    }
}

/// Regression: a parameter the fit pins at its bound (the record's truth
/// beyond it) was reported "converged" with a standard error as if it
/// were free. Now it is `at_bound` (JSON, CSV and text say which bound),
/// without a standard error; the free parameter keeps its own.
#[test]
fn a_parameter_pinned_at_its_bound_says_so_and_has_no_standard_error() {
    let measured = record(&with_values("1.5e6", "1.1e4"), "fit-bound");
    let arguments = ["--parameter", "k_s=1.0e6..1.3e6", "--parameter", "b_s"];
    let report = json(&run("fit", &measured, &arguments));
    let parameters = report["parameters"].as_array().expect("parameters");
    let value = |name: &str| parameters.iter().find(|p| p["name"] == name).expect("fitted parameter").clone();
    let (k_s, b_s) = (value("k_s"), value("b_s"));
    assert_eq!(k_s["at_bound"], "upper", "{k_s}");
    assert_eq!(k_s["value"].as_f64(), Some(1.3e6), "{k_s}");
    assert!(k_s["standard_error"].is_null(), "{k_s}");
    assert!(b_s["at_bound"].is_null() && b_s["standard_error"].as_f64().is_some(), "{b_s}");
    let mut text_arguments = vec![
        "fit".to_owned(),
        model_fixture("wagon-damped"),
        scenario_fixture("wedges-III"),
        measured.clone(),
        "--contact".to_owned(),
        "linear".to_owned(),
    ];
    text_arguments.extend(arguments.iter().map(|a| (*a).to_owned()));
    let text = railmodal(text_arguments);
    assert!(text.stdout.contains("(at its upper bound)"), "{}", text.stdout);
    assert!(text.stdout.contains("At a bound (active"), "{}", text.stdout);
}

/// Regression: a record of large finite values (±1e308) gave `inf` and
/// `NaN` statistics (JSON `null`) with status 0: the squares overflowed.
/// The statistics are computed on scaled values and stay finite.
#[test]
fn statistics_of_huge_finite_data_stay_finite() {
    let own = std::fs::read_to_string(record(&wagon_text(), "huge-own")).expect("record");
    let mut lines = own.lines();
    let header = lines.next().expect("header").to_owned();
    let rows: Vec<String> = lines
        .enumerate()
        .map(|(index, line)| {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells[1] = if index % 2 == 0 { "1e308" } else { "-1e308" };
            cells.join(",")
        })
        .collect();
    let path = write_temp("huge.csv", &format!("{header}\n{}\n", rows.join("\n"))).display().to_string();
    let run = run("compare", &path, &[]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    let channel = &json(&run)["channels"][0];
    let rms = channel["rms_error"].as_f64().expect("a finite rms error");
    assert!((rms / 1e308 - 1.0).abs() < 1e-6, "{channel}");
    assert!((channel["normalised_rms_error"].as_f64().expect("finite") - 1.0).abs() < 1e-6, "{channel}");
    assert!(channel["correlation"].as_f64().is_some_and(f64::is_finite), "{channel}");
}

/// Regression: `--map` clashes panicked (status 101) and maps were applied
/// one after another, so `--map body.bounce=body.roll --map
/// body.roll=body.bounce` undid the swap and reported a perfect fit. Maps
/// are one simultaneous renaming; a column renamed twice, or two columns
/// left with one name, is refused with the name (status 2).
#[test]
fn column_maps_are_one_renaming_and_clashes_are_refused() {
    let own = record(&wagon_text(), "map-own");
    let perfect = json(&run("compare", &own, &[]));
    assert!(perfect["channels"][0]["normalised_rms_error"].as_f64().expect("n") < 1e-9);
    let swapped =
        json(&run("compare", &own, &["--map", "body.bounce=body.roll", "--map", "body.roll=body.bounce"]));
    for channel in &swapped["channels"].as_array().expect("channels")[..2] {
        assert!(channel["normalised_rms_error"].as_f64().expect("n") > 0.1, "the swap is kept: {channel}");
    }
    let onto_existing = run("compare", &own, &["--map", "body.bounce=body.roll"]);
    assert_eq!(onto_existing.status, Some(2), "{}", onto_existing.stderr);
    assert!(
        onto_existing.stderr.contains("the channel `body.roll` is measured twice"),
        "{}",
        onto_existing.stderr
    );
    let two_onto_one =
        run("fit", &own, &["--map", "body.bounce=X", "--map", "body.roll=X", "--parameter", "k_s"]);
    assert_eq!(two_onto_one.status, Some(2), "{}", two_onto_one.stderr);
    assert!(two_onto_one.stderr.contains("measured twice"), "{}", two_onto_one.stderr);
    let renamed_twice = run("compare", &own, &["--map", "body.bounce=A", "--map", "body.bounce=B"]);
    assert_eq!(renamed_twice.status, Some(2), "{}", renamed_twice.stderr);
    assert!(
        renamed_twice.stderr.contains("the column `body.bounce` is renamed twice"),
        "{}",
        renamed_twice.stderr
    );
}

/// `compare --plot` draws each channel's measured and modelled values, one
/// panel per channel, the legend naming both.
#[test]
fn compare_plots_measured_against_modelled() {
    let measured = record(&with_values("1.35e6", "9.0e3"), "compare-plot");
    let directory = crate::support::fresh_directory("compare-plot");
    let plot = directory.join("compare.svg");
    let drawn = run("compare", &measured, &["--plot", plot.to_str().expect("utf-8")]);
    assert_eq!(drawn.status, Some(0), "{}", drawn.stderr);
    let svg = std::fs::read_to_string(&plot).expect("the plot is written");
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "an SVG");
    for text in ["measured", "model", "body.bounce", "secondary-2R:force"] {
        assert!(svg.contains(text), "the plot lacks {text}");
    }
    let png = run("compare", &measured, &["--plot", "x.png"]).stderr;
    assert!(png.contains("plots are SVG"), "{png}");
}

/// `record`'s text with the times moved `offset` earlier (the recorder
/// started `offset` late), from 0.5 s on.
fn late_record(stem: &str, model_text: &str, offset: f64) -> String {
    let own = std::fs::read_to_string(record(model_text, stem)).expect("record");
    let mut lines = own.lines();
    let header = lines.next().expect("header").to_owned();
    let late: Vec<String> = lines
        .filter_map(|line| {
            let (t, rest) = line.split_once(',').expect("row");
            let t: f64 = t.parse().expect("time");
            (t >= 0.5).then(|| format!("{},{rest}", t - offset))
        })
        .collect();
    write_temp(&format!("{stem}-late.csv"), &format!("{header}\n{}\n", late.join("\n"))).display().to_string()
}

/// Regression: `fit` had no `--align`, and on a record whose clock was off
/// by 0.1 s it converged silently to a wrong stiffness (1.52e6 for 1.32e6).
/// Now it warns that the residual is far above the record's noise (and
/// suggests --align); `--align` fits τ with the parameter and recovers both;
/// `--offset T` with the true τ recovers the stiffness with τ fixed.
#[test]
fn fit_aligns_a_late_clock_and_warns_of_a_residual_above_the_noise() {
    let path = late_record("fit-late", &with_values("1.32e6", "8.0e3"), 0.1);
    let plain = run("fit", &path, &["--parameter", "k_s"]);
    assert_eq!(plain.status, Some(0), "{}", plain.stderr);
    assert!(
        plain.stderr.contains("× the record's noise") && plain.stderr.contains("try --align"),
        "{}",
        plain.stderr
    );
    let report = json(&plain);
    assert!(report.get("time_offset").is_none());
    let ratio = report["channels"][0]["residual_to_noise"].as_f64().expect("a ratio");
    assert!(ratio > 10.0, "{report}");

    let aligned = run("fit", &path, &["--parameter", "k_s", "--align"]);
    assert_eq!(aligned.status, Some(0), "{}", aligned.stderr);
    assert!(!aligned.stderr.contains("noise"), "the aligned fit explains the record: {}", aligned.stderr);
    let report = json(&aligned);
    let k_s = report["parameters"][0]["value"].as_f64().expect("k_s");
    let offset = report["time_offset"].as_f64().expect("τ");
    // The record's digits are exact and its times moved by 0.1 s to an ulp:
    // the fit is exact to about 1e-11 (the conditioning of k_s against τ);
    // 1e-9 leaves room. (Regression: with a coarser step in τ the fit stalled
    // 7e-7 from the truth, at a kink of the misfit.)
    assert!((k_s / 1.32e6 - 1.0).abs() < 1e-9, "k_s = {k_s}");
    assert!((offset - 0.1).abs() < 1e-9, "τ = {offset}");
    assert!(report["time_offset_standard_error"].as_f64().is_some_and(|e| e < 1e-9), "{report}");

    let fixed = json(&run("fit", &path, &["--parameter", "k_s", "--offset", "0.1"]));
    let k_s = fixed["parameters"][0]["value"].as_f64().expect("k_s");
    assert!((k_s / 1.32e6 - 1.0).abs() < 1e-9, "k_s = {k_s}");
    assert_eq!(fixed["time_offset"].as_f64(), Some(0.1));
    assert!(fixed.get("time_offset_standard_error").is_none(), "{fixed}");

    let both = run("fit", &path, &["--parameter", "k_s", "--offset", "0.1", "--align"]);
    assert_eq!(both.status, Some(2), "{}", both.stderr);
    let compared = json(&run("compare", &path, &["--offset", "0.1"]));
    assert_eq!(compared["time_offset"].as_f64(), Some(0.1));
}

/// One "did you mean" rule for every name: a measured column is matched by
/// edit distance, as fields and names are. Regression: columns were
/// matched by their longest common prefix, so a slip in the first letters
/// (`obdy.bounce`) got no suggestion.
#[test]
fn a_misspelt_column_is_suggested_by_the_rule_names_have() {
    let path = write_temp("slip.csv", "t,obdy.bounce\n0,0\n1,0\n").display().to_string();
    let run = run("compare", &path, &[]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("did you mean `body.bounce`?"), "{}", run.stderr);
}
