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
    let fitted = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("fitted-{}.ron", std::process::id()));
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
