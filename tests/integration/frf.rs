//! `frf --track`: the track frequency response against the closed-form time
//! response to a long sinusoidal profile, against the delayed single-link
//! responses through the command line, and its arguments and JSON keys.

use faer::c64;
use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue as catalogue;
use railmodal_duhamel::{Instant, ModalBasis, Trajectory};
use railmodal_modal::{Track, track_frequency_response};
use railmodal_model::{ProfileElement, Rail, RailProfile, Scenario};
use railmodal_response::{Channel, channels, dynamic_channels};

use crate::support::{csv_table, fresh_directory, json, model_fixture, railmodal, read_npz};

/// Profile points per wavelength.
const POINTS_PER_WAVELENGTH: usize = 200;

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
const GAUSS: [(f64, f64); 5] = [
    (0.0, 128.0 / 225.0),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// What one run over a sinusoidal track gave for one channel.
struct Measured {
    name: String,
    /// H(iω) of the channel from the library.
    expected: c64,
    /// The fundamental of the steady time response over the profile's
    /// amplitude, phased as H (relative to the track under x = 0).
    measured: c64,
}

/// Runs `stem` in the linear model over `h(s) = A sin(ks)` (k = 2πf/V) on
/// the rails `track` puts it on, a piecewise-linear `Profile` of
/// [`POINTS_PER_WAVELENGTH`] points per wavelength, from flat track, and
/// measures each named channel's fundamental over four whole periods once
/// the transient has decayed to `decay` of its start. Returns the channels
/// and kΔs.
fn sinusoidal_run(
    stem: &str,
    track: Track,
    speed: f64,
    frequency: f64,
    names: &[&str],
    decay: f64,
) -> (Vec<Measured>, f64) {
    let model = catalogue::model(stem);
    let system = System::new(&model);
    let statics = static_equilibrium(&model, &system).expect("statics");
    let basis = ModalBasis::new(&system).expect("a damped wagon's modal basis");
    let omega = std::f64::consts::TAU * frequency;
    let (wavelength, k) = (speed / frequency, omega / speed);
    let spacing = wavelength / POINTS_PER_WAVELENGTH as f64;
    // The slowest decay rate of the transient: the run starts measuring
    // once e^{−σ t} after the last wheel meets the profile is below `decay`.
    let sigma = basis.eigenvalues.iter().map(|l| -l.re).fold(f64::INFINITY, f64::min);
    assert!(sigma > 0.0, "{stem} is damped");
    let xs: Vec<f64> = model.rail_links().iter().map(|&l| model.links[l].at[0].value).collect();
    let (front, back) = xs.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(f, b), &x| (f.max(x), b.min(x)));
    // Every wheel starts on level track; a whole number of wavelengths
    // behind the profile's start, so the origin's track is A sin(k(start + Vt)).
    let start = -wavelength * ((front / wavelength).floor() + 1.0);
    let entered = (-start - back) / speed;
    let period = 1.0 / frequency;
    let from = ((entered + decay.ln() / -sigma) / period).ceil() * period;
    let to = from + 4.0 * period;
    // The profile runs beyond the front wheel at the end of the window.
    let length = start + speed * to + front + wavelength;
    let count = (length / spacing).ceil() as usize;
    let amplitude = 0.001;
    // The rails' profiles as the command's help states them, not from the
    // library's `Track::factor`.
    let (left, right) = match track {
        Track::InPhase => (1.0, 1.0),
        Track::Antiphase => (1.0, -1.0),
        Track::Left => (1.0, 0.0),
        Track::Right => (0.0, 1.0),
    };
    let points = |factor: f64| -> Vec<ProfileElement> {
        if factor == 0.0 {
            return Vec::new();
        }
        let points = (0..=count)
            .map(|j| j as f64 * spacing)
            .map(|s| (s, factor * amplitude * (k * s).sin()))
            .collect();
        vec![ProfileElement::Profile(points)]
    };
    let scenario = Scenario {
        name: "a sinusoidal track".to_owned(),
        speed,
        start,
        duration: to,
        step: period / 100.0,
        left: RailProfile::new(points(left)),
        right: RailProfile::new(points(right)),
        parameters: Vec::new(),
    };
    let trajectory = Trajectory::new(&basis, &scenario.signals(&model), to);
    // The fundamental (2/T)∫ y e^{−iωt} dt over whole periods, by Gauss–
    // Legendre between consecutive breakpoints: the response is smooth on
    // each, so the quadrature is exact to rounding, and the profile's
    // harmonics (whole multiples of f) and the static force drop out.
    let mut tiles = vec![from];
    tiles.extend(trajectory.breakpoints().filter(|&t| t > from && t < to));
    tiles.push(to);
    let (mut instants, mut weights) = (Vec::new(), Vec::new());
    for pair in tiles.windows(2) {
        let (middle, half) = (0.5 * (pair[0] + pair[1]), 0.5 * (pair[1] - pair[0]));
        for (node, weight) in GAUSS {
            instants.push(Instant::at(middle + half * node));
            weights.push(weight * half);
        }
    }
    let all = channels(&model, &statics);
    let dynamic = dynamic_channels(&model);
    let pick = |list: &[Channel], name: &str| {
        list.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("{stem}: no channel {name}")).clone()
    };
    let chosen: Vec<Channel> = names.iter().map(|name| pick(&all, name)).collect();
    let response = trajectory.evaluate(&instants, &chosen);
    let measured = names
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let mut fundamental = c64::new(0.0, 0.0);
            for ((instant, weight), value) in instants.iter().zip(&weights).zip(response.channel(c)) {
                fundamental += c64::from_polar(weight * value, -omega * instant.time);
            }
            fundamental *= 2.0 / (to - from);
            // A sin(k(start + Vt)) = Re(−iA e^{ik·start} e^{iωt}).
            let measured = fundamental / (c64::new(0.0, -amplitude) * c64::from_polar(1.0, k * start));
            let row = &pick(&dynamic, name).row;
            let expected = track_frequency_response(&model, &system, track, speed, row, &[omega])[0];
            Measured { name: (*name).to_owned(), expected, measured }
        })
        .collect();
    (measured, k * spacing)
}

#[test]
fn the_track_response_is_the_steady_response_to_a_long_sinusoidal_profile() {
    // The piecewise-linear sine differs from the sine by at most
    // (kΔs)²/8 of its amplitude; its fundamental is the sine's times
    // sinc²(kΔs/2) = 1 − (kΔs)²/12 + …, exactly (the interpolant's Fourier
    // series), with no phase shift, and its other harmonics are whole
    // multiples of f, orthogonal over whole periods. So |H| must agree to
    // (kΔs)²/8 = 1.2·10⁻⁴ and arg H far better; after dividing out sinc²
    // only the transient's e^{−σt} (10⁻⁹ by construction) and rounding
    // remain.
    let names = [
        "body.bounce",
        "body.roll",
        "body.pitch",
        "bogie-2.bounce",
        "bogie-1.roll",
        "3L:acceleration",
        "secondary-1L:deflection",
        "secondary-2R:force",
        "primary-11L:force",
        "body.pitch:velocity",
    ];
    let cases = [
        ("wagon-D-damped", Track::InPhase, 20.0, 2.0),
        ("wagon-D-damped", Track::Antiphase, 20.0, 2.0),
        ("wagon-D-damped", Track::Left, 20.0, 2.0),
        ("wagon-D-damped", Track::Right, 20.0, 2.0),
        ("wagon-damped", Track::Left, 25.0, 3.2),
    ];
    let (mut worst_amplitude, mut worst_phase, mut worst_corrected) = (0.0f64, 0.0f64, 0.0f64);
    for (stem, track, speed, frequency) in cases {
        let (measured, k_ds) = sinusoidal_run(stem, track, speed, frequency, &names, 1e-9);
        let interpolation = (k_ds * k_ds) / 8.0;
        let sinc = (0.5 * k_ds).sin() / (0.5 * k_ds);
        for Measured { name, expected, measured } in measured {
            // Every chosen channel responds (none is zero by symmetry here).
            assert!(expected.norm() > 1e-3, "{stem}: {name}: |H| = {}", expected.norm());
            let ratio = measured / expected;
            let (amplitude, phase) = (ratio.norm() - 1.0, ratio.arg());
            let corrected = (measured / (sinc * sinc) - expected).norm() / expected.norm();
            eprintln!(
                "{stem} {} {frequency} Hz {name}: |H| {:.6e}, amplitude {amplitude:+.3e}, phase {phase:+.3e} rad, \
                 after sinc² {corrected:.2e}",
                track.as_str(),
                expected.norm()
            );
            assert!(
                amplitude.abs() <= interpolation && phase.abs() <= interpolation,
                "{stem} {}: {name}: measured {measured} against H = {expected}",
                track.as_str()
            );
            assert!(corrected <= 1e-7, "{stem} {}: {name}: {corrected:e} after sinc²", track.as_str());
            worst_amplitude = worst_amplitude.max(amplitude.abs());
            worst_phase = worst_phase.max(phase.abs());
            worst_corrected = worst_corrected.max(corrected);
        }
    }
    eprintln!(
        "worst: amplitude {worst_amplitude:.3e}, phase {worst_phase:.3e} rad, after sinc² {worst_corrected:.3e}"
    );
}

/// `frf … --format json` on `stem` with `args`.
fn frf_json(stem: &str, args: &[&str]) -> serde_json::Value {
    let mut full = vec!["frf".to_owned(), model_fixture(stem)];
    full.extend(args.iter().map(|s| (*s).to_owned()));
    full.extend(["--format", "json"].map(str::to_owned));
    json(&railmodal(&full))
}

fn complex_series(value: &serde_json::Value) -> Vec<c64> {
    let part = |key: &str| -> Vec<f64> { serde_json::from_value(value[key].clone()).expect("numbers") };
    part("real").into_iter().zip(part("imaginary")).map(|(re, im)| c64::new(re, im)).collect()
}

#[test]
fn frf_track_is_the_sum_of_the_delayed_frf_inputs_on_the_command_line() {
    // Through the command line: `--track` against Σ f_r e^{iωx_r/V} times
    // each rail link's `--input` response, x_r and the rail read from the
    // model, for each track input, on channels of each kind.
    let stem = "wagon-D-damped";
    let model = catalogue::model(stem);
    let speed = 15.0;
    let grid = ["--from", "0.5", "--to", "20", "--points", "40"];
    for output in ["body.roll", "3L:acceleration", "primary-21R:force", "secondary-1R"] {
        let mut args = vec!["--output", output];
        args.extend(grid);
        let single: Vec<(f64, Rail, Vec<c64>)> = model
            .rail_links()
            .iter()
            .map(|&l| {
                let link = &model.links[l];
                let mut with_input = args.clone();
                with_input.extend(["--input", link.name.as_str()]);
                let value = frf_json(stem, &with_input);
                (link.at[0].value, link.rail().expect("a rail link"), complex_series(&value))
            })
            .collect();
        for track in ["in-phase", "antiphase", "left", "right"] {
            let mut with_track = args.clone();
            with_track.extend(["--track", track, "--speed", "15"]);
            let value = frf_json(stem, &with_track);
            let frequencies: Vec<f64> =
                serde_json::from_value(value["frequency_hz"].clone()).expect("numbers");
            let response = complex_series(&value);
            for (w, f) in frequencies.iter().enumerate() {
                let omega = std::f64::consts::TAU * f;
                let (mut sum, mut scale) = (c64::new(0.0, 0.0), 0.0);
                for (x, rail, h) in &single {
                    let factor = match (track, rail) {
                        ("in-phase", _) | ("antiphase" | "left", Rail::Left) | ("right", Rail::Right) => 1.0,
                        ("antiphase", Rail::Right) => -1.0,
                        _ => 0.0,
                    };
                    let term = h[w] * c64::from_polar(factor, omega * x / speed);
                    sum += term;
                    scale += term.norm();
                }
                assert!(
                    (response[w] - sum).norm() <= 1e-12 * scale,
                    "{output} on the {track} track at {f} Hz: {} vs {sum}",
                    response[w]
                );
            }
        }
    }
}

#[test]
fn frf_track_json_has_the_input_keys_and_the_track() {
    let keys = |value: &serde_json::Value| -> Vec<String> {
        value.as_object().expect("an object").keys().cloned().collect()
    };
    let grid = ["--from", "1", "--to", "3", "--points", "3"];
    let mut args = vec!["--output", "primary-11L:force", "--track", "antiphase", "--speed", "20"];
    args.extend(grid);
    let track = frf_json("wagon-damped", &args);
    let mut args = vec!["--output", "primary-11L:force", "--input", "primary-11L"];
    args.extend(grid);
    let input = frf_json("wagon-damped", &args);
    let expected = [
        "frequency_hz",
        "imaginary",
        "input",
        "magnitude",
        "model",
        "output",
        "phase_deg",
        "real",
        "speed",
        "track",
        "unit",
    ];
    assert_eq!(keys(&track), expected);
    assert_eq!(keys(&input), expected, "the same keys with --input");
    assert_eq!(track["track"], "antiphase");
    assert_eq!(track["speed"], 20.0);
    assert!(track["input"].is_null());
    assert_eq!(input["input"], "primary-11L");
    assert!(input["track"].is_null() && input["speed"].is_null());
    for value in [&track, &input] {
        assert_eq!(value["model"], "flat wagon, empty, damped");
        assert_eq!(value["output"], "primary-11L:force");
        assert_eq!(value["unit"], "N/m");
        assert_eq!(value["frequency_hz"], serde_json::json!([1.0, 2.0, 3.0]));
        for key in ["magnitude", "phase_deg", "real", "imaginary"] {
            assert_eq!(value[key].as_array().map(Vec::len), Some(3), "{key}");
        }
    }
    // The antiphase track differs from one wheel's input.
    assert_ne!(track["real"], input["real"]);
    // Units per metre of rail height; a link alone is its deflection.
    for (output, unit) in [
        ("body.roll", "rad/m"),
        ("3L:velocity", "(m/s)/m"),
        ("body.pitch:acceleration", "(rad/s²)/m"),
        ("secondary-1L", "m/m"),
    ] {
        let mut args = vec!["--output", output, "--track", "left", "--speed", "20"];
        args.extend(grid);
        assert_eq!(frf_json("wagon-damped", &args)["unit"], unit, "{output}");
    }
    let named = |output: &str| {
        let mut args = vec!["--output", output, "--track", "right", "--speed", "7.5"];
        args.extend(grid);
        complex_series(&frf_json("wagon-damped", &args))
    };
    assert_eq!(named("secondary-1L"), named("secondary-1L:deflection"));
}

#[test]
fn frf_track_argument_errors_exit_2_with_help() {
    let model = model_fixture("wagon");
    for (args, message, help) in [
        (vec!["--track", "in-phase"], "--speed <V>", "For more information, try '--help'."),
        (vec!["--track", "left", "--speed", "0"], "--speed 0 is not a speed", "= help: give the speed"),
        (vec!["--track", "left", "--speed", "-12"], "--speed -12 is not a speed", "= help: give the speed"),
        (vec!["--track", "left", "--speed", "inf"], "--speed inf is not a speed", "= help: give the speed"),
        (
            vec!["--input", "primary-11L", "--track", "left", "--speed", "20"],
            "the argument '--input <LINK>' cannot be used with",
            "For more information, try '--help'.",
        ),
        (
            vec!["--input", "primary-11L", "--speed", "20"],
            "the argument '--input <LINK>' cannot be used with '--speed <V>'",
            "For more information, try '--help'.",
        ),
        (vec![], "<--input <LINK>|--track <TRACK>>", "For more information, try '--help'."),
        (
            vec!["--track", "both", "--speed", "20"],
            "invalid value 'both' for '--track",
            "in-phase, antiphase",
        ),
        (
            vec!["--track", "left", "--speed", "20", "--output", "body.bounce:rise"],
            "--output `body.bounce:rise` is not a DOF, sensor or link",
            "= help: name a DOF or sensor",
        ),
    ] {
        let mut full = vec!["frf".to_owned(), model.clone()];
        full.extend(args.iter().map(|s| (*s).to_owned()));
        if !full.iter().any(|a| a == "--output") {
            full.extend(["--output", "body.bounce"].map(str::to_owned));
        }
        let run = railmodal(&full);
        assert_eq!(run.status, Some(2), "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(help), "{args:?}: {}", run.stderr);
        assert!(run.stdout.is_empty(), "{args:?}");
    }
}

/// `frf --format npz --file F`: the CSV's columns as float64 arrays, bit
/// for bit, and metadata naming the model, the input, the output and its
/// unit; without `--file` it is refused.
#[test]
fn frf_npz_holds_the_csv_columns_bit_for_bit() {
    let directory = fresh_directory("frf-npz");
    let path = directory.join("frf.npz");
    let base =
        ["frf".to_owned(), model_fixture("wagon-damped"), "--track".to_owned(), "antiphase".to_owned()];
    let mut args: Vec<String> = base.to_vec();
    args.extend(["--speed", "10", "--output", "body.roll", "--points", "57"].map(str::to_owned));
    let mut npz_args = args.clone();
    npz_args.extend(["--format", "npz", "--file", path.to_str().expect("utf-8")].map(str::to_owned));
    let run = railmodal(&npz_args);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(run.stdout.is_empty());
    let mut csv_args = args.clone();
    csv_args.extend(["--format", "csv"].map(str::to_owned));
    let csv = railmodal(&csv_args);
    let (header, rows) = csv_table(&csv.stdout);
    let (arrays, metadata) = read_npz(&path);
    assert_eq!(arrays.iter().map(|(name, _)| name.as_str()).collect::<Vec<_>>(), header);
    for (column, (name, values)) in arrays.iter().enumerate() {
        assert_eq!(values.len(), 57, "{name}");
        for (row, value) in values.iter().enumerate() {
            assert_eq!(value.to_bits(), rows[row][column].to_bits(), "{name} at row {row}");
        }
    }
    assert_eq!(metadata["output"], "body.roll");
    assert_eq!(metadata["unit"], "rad/m");
    args.extend(["--format", "npz"].map(str::to_owned));
    let refused = railmodal(&args);
    assert_eq!(refused.status, Some(2));
    assert!(refused.stderr.contains("it needs --file FILE.npz"), "{}", refused.stderr);
}

/// Every other command's `--output` is a file; frf's names the channel.
/// Regression: `frf … --output out.csv` was answered as an unknown channel
/// only, with no word of `--file`.
#[test]
fn an_output_file_given_as_the_frf_channel_points_to_file() {
    let model = model_fixture("wagon-damped");
    let run =
        railmodal(["frf", model.as_str(), "--track", "in-phase", "--speed", "10", "--output", "out.csv"]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("is not a DOF, sensor or link"), "{}", run.stderr);
    assert!(run.stderr.contains("--file FILE"), "{}", run.stderr);
    let channel =
        railmodal(["frf", model.as_str(), "--track", "in-phase", "--speed", "10", "--output", "nothing"]);
    assert_eq!(channel.status, Some(2), "{}", channel.stderr);
    assert!(!channel.stderr.contains("--file"), "no file hint for a channel's name: {}", channel.stderr);
}
