//! `--plot FILE.svg`: the picture, and the all-or-nothing file rule. The
//! figures are checked on their SVG text: tick labels, legends, the curves'
//! coordinates, colours and dashes (`src/plot.rs` states the rules).

use std::path::Path;

use crate::support::{fresh_directory, model_fixture, railmodal, scenario_fixture, write_temp};

fn entries(directory: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(directory)
        .expect("list")
        .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("the plot was written");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"), "not a whole SVG document");
    text
}

/// Runs railmodal with `args` and `--plot PATH`, and returns the figure.
fn plotted(args: &[&str], path: &Path) -> String {
    let mut all: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_ref()).collect();
    all.extend(["--plot".as_ref(), path.as_os_str()]);
    let run = railmodal(all);
    assert_eq!(run.status, Some(0), "{args:?}: {}", run.stderr);
    svg(path)
}

fn unescape(text: &str) -> String {
    text.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&amp;", "&")
}

/// The value of attribute `name` in the tag that `element` starts.
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let tag = &element[..element.find('>').unwrap_or(element.len())];
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    tag[start..].split('"').next()
}

fn number(element: &str, name: &str) -> f64 {
    attribute(element, name).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{name} in {element}"))
}

/// One `<text>`: position, anchor and content.
#[derive(Debug)]
struct Text {
    x: f64,
    y: f64,
    anchor: String,
    content: String,
}

fn texts(svg: &str) -> Vec<Text> {
    svg.split("<text")
        .skip(1)
        .map(|element| {
            let content =
                element[element.find('>').expect("tag") + 1..].split("</text>").next().expect("text");
            Text {
                x: number(element, "x"),
                y: number(element, "y"),
                anchor: attribute(element, "text-anchor").unwrap_or("start").to_owned(),
                content: unescape(content.trim()),
            }
        })
        .collect()
}

/// One drawn series: its class (`curve` or `reference`), its name, its
/// stroke and dashes, and the points of its polylines, in pixels.
#[derive(Debug)]
struct Curve {
    class: String,
    name: String,
    stroke: String,
    dash: String,
    points: Vec<(f64, f64)>,
    /// The coordinates as written.
    coordinates: Vec<String>,
    markers: usize,
}

fn curves(svg: &str) -> Vec<Curve> {
    let mut list = Vec::new();
    for group in svg.split("<g class=\"").skip(1) {
        let class = group.split('"').next().expect("class");
        if class != "curve" && class != "reference" {
            continue;
        }
        let body = &group[..group.find("</g>").expect("closed group")];
        let name = body.split("<title>").nth(1).and_then(|t| t.split("</title>").next()).expect("title");
        let polylines: Vec<&str> = body.split("<polyline").skip(1).collect();
        let coordinates: Vec<String> = polylines
            .iter()
            .flat_map(|p| attribute(p, "points").expect("points").split([' ', ',']))
            .map(str::to_owned)
            .collect();
        let values: Vec<f64> = coordinates.iter().map(|c| c.parse().expect("a coordinate")).collect();
        list.push(Curve {
            class: class.to_owned(),
            name: unescape(name),
            stroke: polylines.first().and_then(|p| attribute(p, "stroke")).unwrap_or("").to_owned(),
            dash: polylines.first().and_then(|p| attribute(p, "stroke-dasharray")).unwrap_or("").to_owned(),
            points: values.chunks(2).map(|c| (c[0], c[1])).collect(),
            coordinates,
            markers: body.matches("class=\"marker\"").count(),
        });
    }
    list
}

/// The legends' frames: (x, y, width, height).
fn legends(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    svg.split("<g class=\"legend\">")
        .skip(1)
        .map(|group| {
            let rect = group.split("<rect").nth(1).expect("a legend frame");
            (number(rect, "x"), number(rect, "y"), number(rect, "width"), number(rect, "height"))
        })
        .collect()
}

fn superscript_digit(c: char) -> Option<u32> {
    "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().position(|d| d == c).map(|p| p as u32)
}

/// Whether `text` looks like a tick label (digits and number signs only).
fn numeric(text: &str) -> bool {
    text.chars().any(|c| c.is_ascii_digit())
        && text
            .chars()
            .all(|c| c.is_ascii_digit() || ".−-·^e+⁻".contains(c) || superscript_digit(c).is_some())
}

/// The value of a clean tick label: a plain decimal (`−2.5`, `0.001`) or
/// a power (`10⁻⁹`, `2·10⁻⁹`); `None` for anything else (`1.7·10^-18`).
fn tick_value(label: &str) -> Option<f64> {
    let plain = |text: &str| -> Option<f64> {
        let (sign, digits) = match text.strip_prefix('−') {
            Some(rest) => (-1.0, rest),
            None => (1.0, text),
        };
        let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
        let fine = !whole.is_empty()
            && whole.chars().all(|c| c.is_ascii_digit())
            && fraction.chars().all(|c| c.is_ascii_digit())
            && (digits.contains('.') != fraction.is_empty());
        fine.then(|| sign * digits.parse::<f64>().expect("digits"))
    };
    if let Some(value) = plain(label) {
        return Some(value);
    }
    let (mantissa, power) = label.split_once("10").filter(|(m, _)| m.is_empty() || m.ends_with('·'))?;
    let mantissa = if mantissa.is_empty() { 1.0 } else { plain(mantissa.trim_end_matches('·'))? };
    let (sign, digits) = match power.strip_prefix('⁻') {
        Some(rest) => (-1, rest),
        None => (1, power),
    };
    let exponent = digits.chars().try_fold(0i32, |e, c| superscript_digit(c).map(|d| 10 * e + d as i32))?;
    (!digits.is_empty()).then(|| mantissa * 10f64.powi(sign * exponent))
}

/// The significant digits of a tick label's mantissa.
fn significant_digits(label: &str) -> usize {
    let mantissa = label.split('·').next().unwrap_or(label);
    mantissa.chars().filter(char::is_ascii_digit).skip_while(|&c| c == '0').count()
}

/// The tick labels of the y axes (anchored at their end, left of the
/// plot) whose pixel row lies in `rows`, as (pixel, value).
fn y_ticks(svg: &str, rows: std::ops::Range<f64>) -> Vec<(f64, f64)> {
    texts(svg)
        .into_iter()
        .filter(|t| t.anchor == "end" && rows.contains(&t.y) && numeric(&t.content))
        .map(|t| (t.y, tick_value(&t.content).unwrap_or_else(|| panic!("unclean tick `{}`", t.content))))
        .collect()
}

/// The x axes' tick labels (centred, below a plot) in `rows`.
fn x_ticks(svg: &str, rows: std::ops::Range<f64>) -> Vec<(f64, f64)> {
    texts(svg)
        .into_iter()
        .filter(|t| t.anchor == "middle" && rows.contains(&t.y) && numeric(&t.content))
        .map(|t| (t.x, tick_value(&t.content).unwrap_or_else(|| panic!("unclean tick `{}`", t.content))))
        .collect()
}

/// The straight line through (pixel, value) ticks, as value per pixel and
/// the value at pixel 0, fitted by least squares; `log` fits log₁₀ values.
fn fit(ticks: &[(f64, f64)], log: bool) -> (f64, f64) {
    assert!(ticks.len() >= 2, "an axis with fewer than two ticks: {ticks:?}");
    let values: Vec<(f64, f64)> = ticks.iter().map(|&(p, v)| (p, if log { v.log10() } else { v })).collect();
    let n = values.len() as f64;
    let (sp, sv) = values.iter().fold((0.0, 0.0), |(a, b), (p, v)| (a + p, b + v));
    let (mp, mv) = (sp / n, sv / n);
    let slope = values.iter().map(|(p, v)| (p - mp) * (v - mv)).sum::<f64>()
        / values.iter().map(|(p, _)| (p - mp).powi(2)).sum::<f64>();
    let span = values.iter().map(|(_, v)| *v).fold(f64::NEG_INFINITY, f64::max)
        - values.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
    for (p, v) in &values {
        // Labels sit on whole pixels: a pixel's worth of the span.
        assert!((mv + slope * (p - mp) - v).abs() <= 0.01 * span, "ticks off their line: {ticks:?}");
    }
    (slope, mv - slope * mp)
}

/// The height of one line-chart panel, in pixels.
const PANEL_HEIGHT: f64 = 420.0;

/// The Okabe–Ito colours a curve may take, and the references' grey.
const OKABE_ITO: [&str; 7] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"];

/// What every line chart must satisfy: clean ticks (zero as `0`), every
/// curve named in a legend, legends clear of the curves, sub-pixel
/// coordinates, Okabe–Ito colours and a style of its own per name.
fn assert_referee_ready(svg: &str, what: &str) {
    let labels: Vec<String> = texts(svg).into_iter().map(|t| t.content).filter(|c| numeric(c)).collect();
    assert!(labels.len() >= 4, "{what}: too few tick labels: {labels:?}");
    let values: Vec<f64> = labels
        .iter()
        .map(|l| tick_value(l).unwrap_or_else(|| panic!("{what}: unclean tick label `{l}`")))
        .collect();
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (label, value) in labels.iter().zip(&values) {
        assert!(significant_digits(label) <= 6, "{what}: float noise in the tick label `{label}`");
        if value.abs() <= 1e-12 * largest {
            assert_eq!(label, "0", "{what}: a zero tick");
        }
    }
    let curves = curves(svg);
    assert!(!curves.is_empty(), "{what}: no curves");
    let legend_texts: Vec<String> = texts(svg).into_iter().map(|t| t.content).collect();
    let frames = legends(svg);
    // The curves run to the right end of their plot area, and the legends
    // stand beyond it.
    let right = curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)).fold(f64::NEG_INFINITY, f64::max);
    for &(left, top, _, _) in &frames {
        assert!(left > right, "{what}: the legend at ({left}, {top}) is over the plot area (to x = {right})");
    }
    for curve in &curves {
        assert!(legend_texts.contains(&curve.name), "{what}: `{}` is not named in a legend", curve.name);
        if curve.class == "curve" {
            assert!(
                OKABE_ITO.contains(&curve.stroke.as_str()),
                "{what}: `{}` is {}",
                curve.name,
                curve.stroke
            );
        }
    }
    // Within a panel (panels are 420 pixels high).
    let panel = |curve: &Curve| curve.points.first().map(|p| (p.1 / PANEL_HEIGHT) as usize);
    for (i, a) in curves.iter().enumerate() {
        for b in &curves[i + 1..] {
            if a.name != b.name && panel(a) == panel(b) {
                assert!(
                    (&a.stroke, &a.dash) != (&b.stroke, &b.dash),
                    "{what}: `{}` and `{}` look alike",
                    a.name,
                    b.name
                );
            }
        }
    }
    // Sub-pixel: most coordinates of a long curve have a fractional part.
    let long: Vec<&Curve> = curves.iter().filter(|c| c.points.len() >= 20).collect();
    for curve in long {
        let fractional = curve.coordinates.iter().filter(|c| c.contains('.')).count();
        assert!(
            2 * fractional > curve.coordinates.len(),
            "{what}: `{}` is drawn on whole pixels ({fractional} of {})",
            curve.name,
            curve.coordinates.len()
        );
    }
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
fn frf_plot_draws_magnitude_and_unwrapped_phase() {
    let directory = fresh_directory("frf");
    let path = directory.join("frf.svg");
    let model = model_fixture("wagon-D-damped");
    let args = [
        "frf",
        &model,
        "--input",
        "primary-11L",
        "--output",
        "body.bounce",
        "--from",
        "0.1",
        "--to",
        "20",
        "--log",
    ];
    let text = plotted(&args, &path);
    assert_referee_ready(&text, "frf");
    assert!(text.contains("|H| [m/m]") && text.contains("phase [°]") && text.contains("frequency f [Hz]"));
    let curves = curves(&text);
    assert_eq!(curves.len(), 2, "one curve per panel");
    assert!(curves.iter().all(|c| c.name == "body.bounce"), "each single curve is named after the output");
    // The phase panel is the lower one: its curve in degrees, from its ticks.
    let phase = curves.iter().find(|c| c.points.iter().all(|p| p.1 > PANEL_HEIGHT)).expect("a phase curve");
    let (degrees_per_pixel, at_zero) = fit(&y_ticks(&text, PANEL_HEIGHT..2.0 * PANEL_HEIGHT), false);
    let degrees: Vec<f64> = phase.points.iter().map(|p| at_zero + degrees_per_pixel * p.1).collect();
    let jump = degrees.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    assert!(jump < 180.0, "the phase jumps by {jump:.1}° between neighbours");
    // Unwrapped, it runs past −180° (the wrapped phase jumped to +180°).
    let lowest = degrees.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(lowest < -200.0 && degrees[0].abs() < 5.0, "from {:.1}° down to {lowest:.1}°", degrees[0]);
}

#[test]
fn sweep_plot_draws_one_curve_per_mode_with_the_repeated_pair_visible() {
    let directory = fresh_directory("sweep");
    let path = directory.join("sweep.svg");
    let model = model_fixture("wagon-B");
    let args = ["sweep", &model, "--parameter", "k_s", "--from", "6e5", "--to", "2.4e6", "--steps", "50"];
    let text = plotted(&args, &path);
    assert_referee_ready(&text, "sweep");
    let curves = curves(&text);
    let names: Vec<&str> = curves.iter().map(|c| c.name.as_str()).collect();
    for k in 1..=9 {
        assert!(names.contains(&format!("mode {k}").as_str()), "mode {k} missing: {names:?}");
    }
    assert_eq!(curves.len(), 9);
    assert!(text.contains("against k_s") && text.contains("stiffness k_s [10⁶ N/m]"));
    assert!(text.contains("natural frequency f [Hz]"));
    // The two bogies' pitch modes coincide for every k_s: the one drawn
    // later is dashed, so the one beneath still shows between its dashes.
    let mut pairs = 0;
    for (i, a) in curves.iter().enumerate() {
        for b in &curves[i + 1..] {
            let same = a.points.len() == b.points.len()
                && a.points.iter().zip(&b.points).all(|(p, q)| (p.1 - q.1).abs() < 0.5);
            if same {
                pairs += 1;
                assert!(!b.dash.is_empty(), "`{}` is drawn solid over `{}`", b.name, a.name);
                assert_ne!(a.stroke, b.stroke);
            }
        }
    }
    assert_eq!(pairs, 1, "wagon B has one repeated pair");
}

#[test]
fn a_sweep_axis_names_the_parameter_role_and_unit() {
    let directory = fresh_directory("sweep-units");
    let path = directory.join("sweep.svg");
    let cases = [
        ("wagon-B-damped", "b_s", "4e3", "1.2e4", "damping b_s [10³ N·s/m]"),
        ("wagon-B", "m_b", "6e3", "1.2e4", "mass m_b [10³ kg]"),
        ("quarter", "k", "1000", "3000", "stiffness k [N/m]"),
    ];
    for (model, parameter, from, to, label) in cases {
        let model = model_fixture(model);
        let args = ["sweep", &model, "--parameter", parameter, "--from", from, "--to", to, "--steps", "5"];
        let text = plotted(&args, &path);
        assert!(texts(&text).iter().any(|t| t.content == label), "no `{label}` in {:?}", texts(&text));
    }
    // A parameter that is a length and an inertia has no one unit.
    let quarter = std::fs::read_to_string(model_fixture("quarter")).expect("fixture");
    let mixed = quarter
        .replace("\"b\": 15.0 }", "\"b\": 15.0, \"a\": 0.417 }")
        .replace("jx: 0.417", "jx: \"a\"")
        .replace("at: (0.35, 0.2)", "at: (\"a\", 0.2)");
    assert_ne!(mixed, quarter);
    let model = write_temp("mixed-parameter", &mixed);
    let model = model.to_str().expect("utf-8");
    let text =
        plotted(&["sweep", model, "--parameter", "a", "--from", "0.3", "--to", "0.5", "--steps", "3"], &path);
    assert!(texts(&text).iter().any(|t| t.content == "value of a"), "{:?}", texts(&text));
}

#[test]
fn converge_marks_each_level_beside_a_slope_2_reference() {
    let directory = fresh_directory("converge");
    let path = directory.join("converge.svg");
    let (model, scenario) = (model_fixture("spatial"), scenario_fixture("plate-wedge"));
    let text = plotted(&["converge", &model, &scenario, "--levels", "4"], &path);
    assert_referee_ready(&text, "converge");
    assert!(text.contains("step Δt [10⁻⁶ s]") && text.contains("max |Δ| / peak"));
    let curves = curves(&text);
    let data = curves.iter().find(|c| c.class == "curve").expect("the errors");
    assert_eq!(
        (data.name.as_str(), data.markers, data.points.len()),
        ("newmark", 4, 4),
        "a marker per level"
    );
    let reference = curves.iter().find(|c| c.class == "reference").expect("a reference line");
    assert_eq!(reference.name, "slope 2 (error ∝ Δt²)");
    // Its slope in decades per decade, from the axes' ticks.
    let (x_per_pixel, _) = fit(&x_ticks(&text, 0.0..PANEL_HEIGHT), true);
    let (y_per_pixel, _) = fit(&y_ticks(&text, 0.0..PANEL_HEIGHT), true);
    let slope = |a: (f64, f64), b: (f64, f64)| (y_per_pixel * (b.1 - a.1)) / (x_per_pixel * (b.0 - a.0));
    let (first, last) = (reference.points[0], reference.points[reference.points.len() - 1]);
    assert!((slope(first, last) - 2.0).abs() < 0.02, "slope {}", slope(first, last));
    // Beside the data, not over it: below every level.
    let data_slope = slope(data.points[0], data.points[3]);
    assert!((data_slope - 2.0).abs() < 0.1, "Newmark converges at second order: {data_slope}");
    for &(x, y) in &data.points {
        let t = (x - first.0) / (last.0 - first.0);
        assert!(y < first.1 + t * (last.1 - first.1) - 10.0, "the reference runs over the data at x = {x}");
    }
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
    let (model, scenario) = (model_fixture("wagon-B-damped"), scenario_fixture("wedges-II"));
    let args = [
        "respond",
        &model,
        &scenario,
        "--quiet",
        "--outputs",
        "body.bounce",
        "--plot-channels",
        "primary-11L:force,primary-11R:force,bogie-1.bounce",
    ];
    let svg = plotted(&args, &path);
    assert_referee_ready(&svg, "respond");
    let names: Vec<String> = curves(&svg).into_iter().map(|c| c.name).collect();
    assert_eq!(names, ["primary-11L:force", "primary-11R:force", "bogie-1.bounce"]);
    // Both panels have a legend, the single-channel one too.
    assert_eq!(legends(&svg).len(), 2);
    let labels: Vec<String> = texts(&svg).into_iter().map(|t| t.content).collect();
    for label in ["force [10³ N]", "displacement [10⁻³ m]", "time t [s]"] {
        assert!(labels.iter().any(|l| l == label), "no axis `{label}`: {labels:?}");
    }
}

#[test]
fn clean_tick_labels_are_told_from_float_noise() {
    // The checks above would pass on anything if these did not hold.
    assert_eq!(tick_value("0"), Some(0.0));
    assert_eq!(tick_value("−2.5"), Some(-2.5));
    assert_eq!(tick_value("10⁻³"), Some(1e-3));
    assert_eq!(tick_value("2·10⁶"), Some(2e6));
    for noise in ["1.73472·10^-18", "6·10^5", "1e-18", "1.", ".5"] {
        assert!(numeric(noise), "`{noise}` is looked at as a tick label");
        assert_eq!(tick_value(noise), None, "{noise}");
    }
    assert_eq!(significant_digits("0.30000000000000004"), 17);
    assert_eq!(significant_digits("−0.0250"), 3);
    assert_eq!(significant_digits("2·10⁻⁶"), 1);
}

/// `svg` with every curve coordinate rounded to a whole pixel, as
/// plotters' backend draws them.
fn on_whole_pixels(svg: &str) -> String {
    let mut out = String::new();
    for (index, part) in svg.split("points=\"").enumerate() {
        if index == 0 {
            out.push_str(part);
            continue;
        }
        let (points, rest) = part.split_once('"').expect("closed attribute");
        let rounded: Vec<String> = points
            .split_whitespace()
            .map(|pair| {
                pair.split(',')
                    .map(|c| format!("{}", c.parse::<f64>().expect("coordinate").round()))
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect();
        out.push_str(&format!("points=\"{}\"{rest}", rounded.join(" ")));
    }
    out
}

#[test]
fn the_figure_checks_catch_each_fault_they_look_for() {
    let directory = fresh_directory("faults");
    let path = directory.join("respond.svg");
    let (model, scenario) = (model_fixture("wagon-B-damped"), scenario_fixture("wedges-II"));
    let args = [
        "respond",
        &model,
        &scenario,
        "--quiet",
        "--plot-channels",
        "primary-11L:force,primary-11R:force,bogie-1.bounce",
    ];
    let good = plotted(&args, &path);
    assert_referee_ready(&good, "as drawn");
    let fails = |fault: &str, svg: String| {
        assert_ne!(svg, good, "{fault}: the fault was not made");
        let caught = std::panic::catch_unwind(|| assert_referee_ready(&svg, fault)).is_err();
        assert!(caught, "{fault} passes the checks");
    };
    fails("whole pixels", on_whole_pixels(&good));
    fails("float noise at zero", good.replacen(">\n0\n</text>", ">\n1.73472·10^-18\n</text>", 1));
    fails("a hyphen for a minus", good.replacen(">\n−2.5\n</text>", ">\n-2.5\n</text>", 1));
    fails("an unnamed curve", good.replacen(">bogie-1.bounce</text>", "></text>", 1));
    let frame = good
        .split("<g class=\"legend\">\n<rect x=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("legend");
    fails("a legend over the curves", good.replacen(&format!("<rect x=\"{frame}\""), "<rect x=\"300\"", 1));
    fails("a colour outside the palette", good.replacen("stroke=\"#0072B2\"", "stroke=\"#DC143C\"", 1));
    let second = "stroke=\"#D55E00\" stroke-width=\"1.6\" stroke-dasharray=\"7 4\"";
    fails("two curves alike", good.replacen(second, "stroke=\"#0072B2\" stroke-width=\"1.6\"", 1));
}

/// The figures of `docs/guide.md` and the commands that drew them: the
/// ```sh lines (a `\` continues a line) with `--plot docs/figures/NAME`,
/// as (NAME, arguments after `railmodal`, up to a `>`).
fn guide_figures(guide: &str) -> Vec<(String, Vec<String>)> {
    let mut list = Vec::new();
    let (mut shell, mut command) = (false, String::new());
    for line in guide.lines().map(str::trim_end) {
        match line {
            "```sh" => shell = true,
            "```" => shell = false,
            _ if shell => {
                command.push_str(line.trim_end_matches('\\'));
                command.push(' ');
                if line.ends_with('\\') {
                    continue;
                }
                let words: Vec<String> =
                    command.split_whitespace().take_while(|w| *w != ">").map(str::to_owned).collect();
                command.clear();
                let plot = words.iter().position(|w| w == "--plot").and_then(|i| words.get(i + 1));
                if let (Some("railmodal"), Some(name)) =
                    (words.first().map(String::as_str), plot.and_then(|p| p.strip_prefix("docs/figures/")))
                {
                    list.push((name.to_owned(), words[1..].to_vec()));
                }
            }
            _ => {}
        }
    }
    list
}

#[test]
fn the_guide_shows_each_kind_of_figure_as_its_commands_draw_it_now() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).expect("the guide");
    let figures = guide_figures(&guide);
    let kinds: Vec<&str> = figures.iter().map(|(_, args)| args[0].as_str()).collect();
    for kind in ["modes", "frf", "sweep", "respond", "converge"] {
        assert!(kinds.contains(&kind), "no `{kind}` figure in the guide: {kinds:?}");
    }
    let shown: Vec<&str> = guide.split("](figures/").skip(1).filter_map(|s| s.split(')').next()).collect();
    let mut stored = entries(&root.join("docs/figures"));
    stored.sort();
    let mut drawn: Vec<&str> = figures.iter().map(|(name, _)| name.as_str()).collect();
    drawn.sort();
    let mut images = shown.clone();
    images.sort();
    assert_eq!(
        images, drawn,
        "every figure shown is drawn by a command beside it, and every one drawn is shown"
    );
    assert_eq!(stored, drawn, "docs/figures holds the figures the guide shows, no others");
    let directory = fresh_directory("guide");
    for (name, args) in &figures {
        let path = directory.join(name);
        let args: Vec<std::ffi::OsString> = args
            .iter()
            .map(|a| if a.ends_with(name.as_str()) { path.clone().into_os_string() } else { a.into() })
            .collect();
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_railmodal"))
            .args(&args)
            .current_dir(root)
            .output()
            .expect("railmodal runs");
        assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
        let (now, committed) = (svg(&path), svg(&root.join("docs/figures").join(name)));
        let regenerate = "run the guide's command to draw it again";
        let words = |svg: &str| texts(svg).into_iter().map(|t| t.content).collect::<Vec<_>>();
        assert_eq!(words(&committed), words(&now), "docs/figures/{name} is out of date: {regenerate}");
        let (a, b) = (curves(&committed), curves(&now));
        assert_eq!(a.len(), b.len(), "docs/figures/{name} is out of date: {regenerate}");
        for (old, new) in a.iter().zip(&b) {
            let close = old.points.len() == new.points.len()
                && old
                    .points
                    .iter()
                    .zip(&new.points)
                    .all(|(p, q)| (p.0 - q.0).abs() < 0.5 && (p.1 - q.1).abs() < 0.5);
            assert!(
                close && old.name == new.name,
                "`{}` of docs/figures/{name} is out of date: {regenerate}",
                old.name
            );
        }
        if !b.is_empty() {
            assert_referee_ready(&committed, name);
        }
    }
}

/// `--against`: a second model's channels beside the first's in each
/// panel, both named by their model; channels of different measures are
/// refused, and so is a count that does not match `--plot-channels`.
#[test]
fn against_draws_a_second_models_channels_beside_the_first() {
    let directory = fresh_directory("against");
    let path = directory.join("drop.svg");
    let (first, second) = (model_fixture("wagon-B-damped"), model_fixture("wagon-B-damped-wheelsets"));
    let scenario = scenario_fixture("wedge-drop");
    let run = |channels: &str| {
        railmodal([
            "respond",
            &first,
            &scenario,
            "--quiet",
            "--outputs",
            "force",
            "--plot",
            path.to_str().expect("utf-8"),
            "--plot-channels",
            "primary-11L:force",
            "--against",
            &second,
            "--against-channels",
            channels,
        ])
    };
    let drawn = run("contact-11L:force");
    assert_eq!(drawn.status, Some(0), "{}", drawn.stderr);
    let svg = svg(&path);
    for name in [
        "primary-11L:force (flat wagon, load B, damped)",
        "contact-11L:force (flat wagon, load B, with wheelsets, damped)",
    ] {
        assert!(svg.contains(name), "{name}");
    }
    let _ = std::fs::remove_file(&path);
    let mismatched = run("contact-11L:rise");
    assert_eq!(mismatched.status, Some(2));
    assert!(mismatched.stderr.contains("pair channels of one measure and unit"), "{}", mismatched.stderr);
    let counted = run("contact-11L:force,contact-11R:force");
    assert_eq!(counted.status, Some(2));
    assert!(counted.stderr.contains("for the 1 drawn"), "{}", counted.stderr);
    assert!(!path.exists(), "no plot from a refused run");
}
