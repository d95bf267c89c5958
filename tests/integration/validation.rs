//! `docs/validation.md`: every published case the tests use and every
//! cross-check, with the figures of this build — generated here, so it
//! cannot go stale. `just validation` (`RAILMODAL_BLESS=1 cargo test --test
//! integration validation`) rewrites it; otherwise the test fails unless
//! every line of the file still holds for this build: the same rows, the
//! same published comparisons, and each cross-check figure no larger than
//! the bound the file states.
//!
//! Cross-check figures are printed as bounds (the power of ten above twice
//! the figure). A
//! build on another machine may land a figure just below the bound it
//! shows here (the last bits of floating point differ with the CPU's vector
//! width); that still holds, so the check passes, while a figure that grows
//! past its stated bound fails it.

use std::fmt::Write as _;

use railmodal_assembly::{Keep, SymbolicAssembly, System};
use railmodal_catalogue as catalogue;
use railmodal_duhamel::{Grid, ModalBasis, Trajectory};
use railmodal_modal::{frequency_polynomial, undamped_modes};
use railmodal_response::ContactMode;
use railmodal_timestep::{Method, integrate_contact};

/// `< 1e-k`: the smallest power of ten above twice `value` (or "0"): at
/// least a factor of two of headroom, so that a figure a little different
/// on another machine still lies under the bound this file states.
fn bound(value: f64) -> String {
    if value == 0.0 {
        return "0".to_owned();
    }
    let exponent = (2.0 * value).log10().floor() as i32 + 1;
    format!("< 1e{exponent}")
}

fn six(value: f64) -> String {
    format!("{value:.6}").trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// One published value: where from, what, the printed value, how many
/// decimals were printed, ours.
struct Published {
    source: &'static str,
    quantity: &'static str,
    printed: f64,
    decimals: i32,
    ours: f64,
}

fn published() -> Vec<Published> {
    let omega = |stem: &str| undamped_modes(&System::new(&catalogue::model(stem))).expect("modes").omega;
    let bf = omega("published/barton-fieldhouse-quarter-car");
    let ep = omega("published/edwards-penney-two-axle-car");
    let bf_system = System::new(&catalogue::model("published/barton-fieldhouse-quarter-car"));
    let bf_modes = undamped_modes(&bf_system).expect("modes");
    let polynomial = frequency_polynomial(&bf_system, &bf_modes).expect("polynomial");
    let quarter = omega("quarter");
    let barton = "Barton & Fieldhouse, *Automotive Chassis Engineering* (2018) §3.13";
    let edwards = "Edwards & Penney, *Differential Equations and BVPs* §7.4 pr. 24";
    vec![
        Published { source: barton, quantity: "ω₁ [rad/s]", printed: 7.87, decimals: 2, ours: bf[0] },
        Published { source: barton, quantity: "ω₂ [rad/s]", printed: 68.7, decimals: 1, ours: bf[1] },
        Published {
            source: barton,
            quantity: "ω⁴ − c₁ ω² + c₀: c₁",
            printed: 4783.0,
            decimals: 0,
            ours: polynomial.monic[1],
        },
        Published {
            source: barton,
            quantity: "c₀ [10⁵]",
            printed: 2.93,
            decimals: 2,
            ours: polynomial.monic[0] / 1e5,
        },
        Published { source: edwards, quantity: "ω₁ [rad/s]", printed: 6.13, decimals: 2, ours: ep[0] },
        Published { source: edwards, quantity: "ω₂ [rad/s]", printed: 10.31, decimals: 2, ours: ep[1] },
        Published {
            source: "closed form √(4k/m), the source's quarter model with the fixture's values",
            quantity: "ω [rad/s]",
            printed: 20.0,
            decimals: 12,
            ours: quarter[0],
        },
    ]
}

/// The closed form against RK45 at 10⁻¹⁰ for one fixture and scenario in
/// one contact mode: the largest relative difference over every channel,
/// the number of contact events (the two routes must list the same ones)
/// and the largest difference of their instants.
fn closed_against_stepper(stem: &str, scenario: &str, contact: ContactMode) -> (f64, usize, f64) {
    let case = catalogue::Case::new(stem, scenario);
    let (system, chosen, wheels) = (&case.system, &case.channels, &case.wheels);
    let signals = case.signals();
    let grid = Grid { step: case.scenario.step, count: case.scenario.sample_count() };
    let basis = ModalBasis::new(system).expect("basis");
    let trajectory = match contact {
        ContactMode::Linear => Trajectory::new(&basis, &signals, grid.end()),
        ContactMode::OneSided => {
            Trajectory::one_sided(&basis, system, wheels, &signals, grid.end()).expect("one-sided run")
        }
    };
    let closed = trajectory.sample(grid, chosen);
    let stepped = integrate_contact(
        system,
        wheels,
        &signals,
        &closed.times,
        chosen,
        Method::Rk45 { tolerance: 1e-10 },
        contact,
    )
    .expect("steps");
    let ours: Vec<_> = trajectory.events().iter().filter(|e| e.time <= grid.end()).collect();
    assert_eq!(ours.len(), stepped.events.len(), "{stem} over {scenario}: the routes' contact events");
    let instants = ours.iter().zip(&stepped.events).map(|(a, b)| (a.time - b.time).abs()).fold(0.0, f64::max);
    let difference = closed.compare(&stepped.response).iter().map(|d| d.max_relative).fold(0.0, f64::max);
    (difference, ours.len(), instants)
}

/// Per fixture: polynomial roots against the eigenvalues (largest relative
/// error of ω² over non-repeated roots), the two polynomial routes (largest
/// coefficient difference), the modes' orthonormality, and the symbolic
/// stiffness evaluated against the numeric one.
struct FixtureChecks {
    roots: f64,
    routes: f64,
    orthonormality: f64,
    symbolic: f64,
}

fn fixture_checks(stem: &str) -> FixtureChecks {
    let model = catalogue::model(stem);
    let system = System::new(&model);
    let modes = undamped_modes(&system).expect("modes");
    let polynomial = frequency_polynomial(&system, &modes).expect("polynomial");
    let roots = polynomial
        .root_errors
        .iter()
        .zip(&polynomial.root_conditions)
        .filter(|(_, k)| k.is_finite())
        .map(|(e, _)| *e)
        .fold(0.0, f64::max);
    let routes = polynomial.route_differences.iter().copied().fold(0.0, f64::max);
    let n = system.len();
    let gram = modes.shapes.transpose() * &system.mass * &modes.shapes;
    let orthonormality = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (gram[(i, j)] - f64::from(u8::from(i == j))).abs())
        .fold(0.0, f64::max);
    let symbolic_assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic");
    let scale = (0..n).map(|i| system.stiffness[(i, i)].abs()).fold(0.0, f64::max);
    let symbolic = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| {
            (symbolic_assembly.evaluate(&symbolic_assembly.assembled.stiffness[(i, j)])
                - system.stiffness[(i, j)])
                .abs()
                / scale
        })
        .fold(0.0, f64::max);
    FixtureChecks { roots, routes, orthonormality, symbolic }
}

fn report() -> String {
    let mut out = String::new();
    out.push_str(
        "# Validation\n\n\
         Generated by `just validation` from the tests in `tests/integration/validation.rs`;\n\
         CI fails unless every line still holds for the build: the same rows and published\n\
         comparisons, and each cross-check figure under its stated bound. The bounds are the\n\
         power of ten above twice the figure, so that the last bits of another machine's\n\
         arithmetic do not break them. Every row is also asserted by a test elsewhere\n\
         (`crates/modal/tests/modes.rs`, `crates/assembly/tests/`, `crates/duhamel/tests/`,\n\
         `tests/integration/cross_checks.rs`).\n\n\
         ## Published values\n\n\
         Published values are printed to a few digits, often cut rather than rounded; a value\n\
         agrees when it is within one unit of the last printed digit.\n\n\
         | source | quantity | published | railmodal | difference | agrees |\n|---|---|---:|---:|---:|---|\n",
    );
    for case in published() {
        let unit = 10f64.powi(-case.decimals);
        let difference = case.ours - case.printed;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:+.2e} | {} |",
            case.source,
            case.quantity,
            case.printed,
            six(case.ours),
            difference,
            if difference.abs() <= unit.max(1e-12 * case.printed.abs()) { "yes" } else { "**no**" }
        );
    }
    out.push_str(
        "\nThe source's own matrix entries (Klimenda et al. 2022, §2.1: planar a11, a13, a22, a31,\n\
         a33, b11, b13, b22, F3; quarter a11–a33, b11–b33, F1) are reproduced exactly as formulas,\n\
         each misprint explained, in `docs/theory.md` (\"The source's matrices\").\n\n\
         ## Polynomial, modes and symbolic assembly, per fixture\n\n\
         | fixture | polynomial roots vs eigenvalues (max rel. error of ω², simple roots) | matrix vs Vieta route (max rel. coefficient difference) | ‖ΦᵀMΦ − I‖ (max entry) | symbolic K evaluated vs numeric K (max, relative to max K_ii) |\n|---|---:|---:|---:|---:|\n",
    );
    for stem in catalogue::MODELS {
        let checks = fixture_checks(stem);
        let _ = writeln!(
            out,
            "| `{stem}` | {} | {} | {} | {} |",
            bound(checks.roots),
            bound(checks.routes),
            bound(checks.orthonormality),
            bound(checks.symbolic)
        );
    }
    out.push_str(
        "\n## Damped roots of the graded fixtures against 60-digit roots\n\n\
         The fixtures in `fixtures/models/graded/` (contacts of 10¹³ and 10¹⁵ N/m, ζ down to\n\
         10⁻⁷, a stiffness ratio of 10¹²) against every root of the first-order form of the same\n\
         doubles in 60-digit arithmetic (`fixtures/reference/damped_roots.py`, mpmath): the largest\n\
         error of λ relative to |λ|, of the decay rate Re λ relative to itself, and the largest\n\
         a posteriori bound `railmodal modes` states for a root (relative to |λ|). The goal is\n\
         10⁻⁹; the raw state matrix the damped table used before was 0.8 % off on the 10¹⁵ plate.\n\n\
         | fixture | λ (rel. to abs λ) | Re λ (rel.) | stated bound (rel. to abs λ) |\n|---|---:|---:|---:|\n",
    );
    for stem in catalogue::GRADED {
        let damped =
            railmodal_modal::damped_modes(&System::new(&catalogue::model(stem))).expect("damped modes");
        let (mut error, mut decay, mut stated) = (0.0f64, 0.0f64, 0.0f64);
        for (mode, (re, im)) in damped.iter().zip(catalogue::damped_roots(stem)) {
            let exact = faer::c64::new(re, im);
            error = error.max((mode.eigenvalue - exact).norm() / exact.norm());
            decay = decay.max((mode.eigenvalue.re - re).abs() / re.abs());
            stated = stated.max(mode.eigenvalue_error / exact.norm());
        }
        let _ = writeln!(out, "| `{stem}` | {} | {} | {} |", bound(error), bound(decay), bound(stated));
    }
    out.push_str(
        "\n## Closed form against the numeric stepper\n\n\
         Largest difference over every channel (DOF and sensor motions, link deflections,\n\
         forces and wheel rises) and every sample, relative to the channel's peak, between the\n\
         closed form and Dormand–Prince 5(4) at tolerance 10⁻¹⁰ (`railmodal verify`'s default;\n\
         it passes below 10⁻⁶), with every wheel bonded (linear) and with one-sided contact,\n\
         where the two routes locate each lift-off and touchdown independently: their count\n\
         (the same on both routes, wheel by wheel and in order) and the largest difference of\n\
         their instants. The undamped wagons rattle for the whole 30 s, hundreds of impacts, and\n\
         the stepper carries its local error from flight to flight: on `wagon` over `wedges-II`\n\
         its differences fall tenfold with each tenfold tighter tolerance (event instants\n\
         4.7·10⁻⁸, 4.4·10⁻⁹, 4.4·10⁻¹⁰ s at 10⁻¹⁰, 10⁻¹¹, 10⁻¹²), converging to the closed form.\n\
         The table uses the one-rail case II: over the cases with wedges on both rails the\n\
         undamped wagon's record depends so strongly on each impact that at 10⁻¹⁰ the stepper's\n\
         accumulated error eventually changes one (`wagon` over `wedges-I`: the first differing\n\
         event at 26.1 s, then 26.9 s at 10⁻¹¹ and 29.3 s at 10⁻¹², moving later as the stepper\n\
         converges), and `verify` says so.\n\n\
         | model | scenario | linear | one-sided | contact events | event instants [s] |\n|---|---|---:|---:|---:|---:|\n",
    );
    // The one-rail case II for every load, undamped and damped, and the
    // plates' wedge; here the report stays quick to regenerate.
    let pairs = catalogue::MODELS
        .iter()
        .filter(|stem| stem.starts_with("wagon"))
        .map(|stem| (*stem, "wedges-II"))
        .chain(["quarter", "planar", "spatial"].into_iter().map(|stem| (stem, "plate-wedge")));
    for (stem, scenario) in pairs {
        let (linear, _, _) = closed_against_stepper(stem, scenario, ContactMode::Linear);
        let (one_sided, events, instants) = closed_against_stepper(stem, scenario, ContactMode::OneSided);
        let _ = writeln!(
            out,
            "| `{stem}` | `{scenario}` | {} | {} | {events} | {} |",
            bound(linear),
            bound(one_sided),
            bound(instants)
        );
    }
    out.push_str(&crate::campaign::section());
    out
}

#[test]
fn the_validation_report_is_current() {
    let path = catalogue::fixtures_dir().join("../docs/validation.md");
    let fresh = report();
    if std::env::var_os("RAILMODAL_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write docs/validation.md");
        return;
    }
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    let stale = || {
        format!(
            "docs/validation.md no longer holds for this build: run `just validation` \
             (RAILMODAL_BLESS=1 cargo test --test integration validation) and review the diff.\n\nThis build:\n{fresh}"
        )
    };
    let (old, new): (Vec<&str>, Vec<&str>) = (current.lines().collect(), fresh.lines().collect());
    assert_eq!(old.len(), new.len(), "{}", stale());
    for (was, is) in old.iter().zip(&new) {
        assert!(still_holds(was, is), "`{was}` against `{is}`: {}", stale());
    }
    assert!(!fresh.contains("**no**"), "a published value disagrees:\n{fresh}");
}

/// Whether line `was` of the file is still true given the fresh line `is`:
/// equal, or the same row with every bound at least as large as the fresh
/// figure.
fn still_holds(was: &str, is: &str) -> bool {
    if was == is {
        return true;
    }
    let (old, new): (Vec<&str>, Vec<&str>) = (was.split('|').collect(), is.split('|').collect());
    let exponent = |cell: &str| cell.trim().strip_prefix("< 1e").and_then(|e| e.parse::<i32>().ok());
    old.len() == new.len()
        && old.iter().zip(&new).all(|(a, b)| {
            a == b
                || match (exponent(a), exponent(b)) {
                    (Some(stated), Some(measured)) => measured <= stated,
                    (Some(_), None) => b.trim() == "0",
                    _ => false,
                }
        })
}

#[test]
fn a_stated_bound_holds_only_for_smaller_figures() {
    assert!(still_holds("| `wagon` | < 1e-8 |", "| `wagon` | < 1e-9 |"));
    assert!(still_holds("| `wagon` | < 1e-8 |", "| `wagon` | 0 |"));
    assert!(!still_holds("| `wagon` | < 1e-8 |", "| `wagon` | < 1e-7 |"));
    assert!(!still_holds("| `wagon` | 7.87 |", "| `wagon` | 7.88 |"));
    assert!(!still_holds("| `wagon` | < 1e-8 |", "| `wagon-B` | < 1e-8 |"));
}
