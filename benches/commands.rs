//! Whole commands as a user runs them: the release binary as a process,
//! from parsing the files to the last byte of the output (written to a
//! file in a temporary directory, or read from standard output and thrown
//! away). These are the figures docs/performance.md sets beside scipy
//! (`benches/peers/peers.py` times both in one run); the kernels have their
//! own benchmarks in each crate.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

fn fixture(kind: &str, stem: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(kind)
        .join(format!("{stem}.ron"))
        .display()
        .to_string()
}

fn work_directory() -> PathBuf {
    let directory = std::env::temp_dir().join(format!("railmodal-bench-{}", std::process::id()));
    std::fs::create_dir_all(&directory).expect("a temporary directory");
    directory
}

/// Runs the binary to completion, its standard output discarded.
fn run(args: &[&str]) {
    let status = Command::new(env!("CARGO_BIN_EXE_railmodal"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("the railmodal binary runs");
    assert!(status.success(), "railmodal {args:?} failed");
}

/// The wagon over the wedges of case I on a 0.3 ms grid: 10⁵ samples.
fn dense_wedges(directory: &Path) -> String {
    let text = std::fs::read_to_string(fixture("scenarios", "wedges-I")).expect("the fixture");
    let path = directory.join("wedges-I-0.3ms.ron");
    std::fs::write(&path, text.replace("step: 0.001", "step: 0.0003")).expect("the scenario");
    path.display().to_string()
}

fn respond(c: &mut Criterion) {
    let directory = work_directory();
    let scenario = dense_wedges(&directory);
    let model = fixture("models", "wagon");
    let csv = directory.join("o.csv").display().to_string();
    let npz = directory.join("o.npz").display().to_string();
    let mut group = c.benchmark_group("command respond wagon, wedges I, 10^5 samples");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    let cases: [(&str, Vec<&str>); 5] = [
        ("displacements, CSV to a file", vec!["--outputs", "displacement", "--output", &csv, "--quiet"]),
        ("displacements, CSV, with the wheel summary", vec!["--outputs", "displacement", "--output", &csv]),
        ("all channels, CSV to a file", vec!["--output", &csv, "--quiet"]),
        ("--summary", vec!["--summary"]),
        ("all channels, NPZ", vec!["--format", "npz", "--output", &npz, "--quiet"]),
    ];
    for (name, extra) in &cases {
        for contact in ["one-sided", "linear"] {
            group.bench_function(format!("{name}, {contact}"), |b| {
                b.iter(|| {
                    let mut args = vec!["respond", model.as_str(), scenario.as_str(), "--contact", contact];
                    args.extend(extra.iter().copied());
                    run(&args)
                })
            });
        }
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&directory);
}

fn analyses(c: &mut Criterion) {
    let directory = work_directory();
    let csv = directory.join("sweep.csv").display().to_string();
    let mut group = c.benchmark_group("command");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    let wagon = fixture("models", "wagon");
    let wagon_b = fixture("models", "wagon-B");
    let wedges = fixture("scenarios", "wedges-I");
    group.bench_function("modes wagon", |b| b.iter(|| run(&["modes", &wagon])));
    group.bench_function("modes wagon --format json", |b| {
        b.iter(|| run(&["modes", &wagon, "--format", "json"]))
    });
    group.bench_function("sweep wagon-B k_s, 10^4 steps, CSV to a file", |b| {
        b.iter(|| {
            run(&[
                "sweep",
                &wagon_b,
                "--parameter",
                "k_s",
                "--from",
                "6e5",
                "--to",
                "2.4e6",
                "--steps",
                "10000",
                "--output",
                &csv,
            ])
        })
    });
    group.bench_function("verify wagon wedges-I", |b| b.iter(|| run(&["verify", &wagon, &wedges])));
    group.finish();
    let _ = std::fs::remove_dir_all(&directory);
}

/// `study` as a user runs it: 40 configurations (the secondary stiffness
/// on a grid) of the damped and the undamped wagon B over case III, 30 s
/// each with one-sided contact and every column, on one job and on two.
/// Divide by 40 for the CPU per configuration (the goals: 5 and 20
/// ms); the ratio of the two job counts is the pool's speed-up.
fn study(c: &mut Criterion) {
    let directory = work_directory();
    let mut group = c.benchmark_group("command study, 40 configurations of B-III");
    group.sample_size(10).measurement_time(Duration::from_secs(20));
    for stem in ["wagon-B-damped", "wagon-B"] {
        let path = directory.join(format!("{stem}.ron"));
        let text = format!(
            "Study(name: \"bench\", model: {:?}, scenario: {:?}, factors: [Factor(name: \"k_s\", values: \
             Linear(from: 1.0e6, to: 1.4e6, steps: 40))])",
            fixture("models", stem),
            fixture("scenarios", "wedges-III")
        );
        std::fs::write(&path, text).expect("the study");
        let study = path.display().to_string();
        for jobs in ["1", "2"] {
            group.bench_function(format!("{stem}, --jobs {jobs}"), |b| {
                b.iter(|| run(&["study", &study, "--jobs", jobs]))
            });
        }
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&directory);
}

criterion_group!(benches, respond, analyses, study);
criterion_main!(benches);
