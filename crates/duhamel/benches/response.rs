//! Closed-form response speed (issue: the 9-DOF undamped wagon, one wedge on
//! each rail, 10⁶ uniformly spaced samples of all nine displacements in
//! ≤ 30 ms single-threaded; the damped wagon in ≤ 60 ms). Each measurement
//! includes the modal basis, the trajectory over the breakpoints and the
//! sampling: everything after assembly.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use railmodal_catalogue as catalogue;
use railmodal_duhamel::{Grid, ModalBasis, Trajectory};

fn million_samples(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("respond");
    group.sample_size(20);
    for stem in ["wagon", "wagon-damped"] {
        let case = catalogue::Case::new(stem, "wedges-I");
        let (system, scenario) = (&case.system, &case.scenario);
        let displacements = case.displacements();
        assert_eq!(displacements.len(), 9);
        let signals = case.signals();
        let grid = Grid { step: scenario.duration / 999_999.0, count: 1_000_000 };
        // Into a reused output matrix: the closed form's own cost.
        let mut output = faer::Mat::<f64>::zeros(grid.count, displacements.len());
        group.bench_function(format!("{stem}, wedges-I, 10^6 samples x 9 displacements"), |b| {
            b.iter(|| {
                let basis = ModalBasis::new(black_box(system)).expect("basis");
                let trajectory = Trajectory::new(&basis, black_box(&signals), grid.end());
                trajectory.sample_into(grid, &displacements, output.as_mut());
            })
        });
        // Into a freshly allocated 72 MB response, as `respond` does: adds
        // the operating system's first touch of the pages.
        group.bench_function(
            format!("{stem}, wedges-I, 10^6 samples x 9 displacements, new allocation"),
            |b| {
                b.iter(|| {
                    let basis = ModalBasis::new(black_box(system)).expect("basis");
                    let trajectory = Trajectory::new(&basis, black_box(&signals), grid.end());
                    trajectory.sample(grid, &displacements)
                })
            },
        );
        // The scenario's own grid (30 s every 1 ms), for the ratio against
        // the numeric stepper (`cargo bench -p railmodal-timestep`, same grid).
        let scenario_grid = Grid { step: scenario.step, count: scenario.sample_count() };
        group.bench_function(
            format!("{stem}, wedges-I, scenario grid (30 001 samples) x 9 displacements"),
            |b| {
                b.iter(|| {
                    let basis = ModalBasis::new(black_box(system)).expect("basis");
                    Trajectory::new(&basis, black_box(&signals), scenario_grid.end())
                        .sample(scenario_grid, &displacements)
                })
            },
        );
    }
    // For scale: allocating and zeroing the same 10⁶ × 9 matrix, nothing else.
    group.bench_function("baseline: a new zeroed 10^6 x 9 matrix", |b| {
        b.iter(|| faer::Mat::<f64>::zeros(1_000_000, 9))
    });
    group.finish();
}

/// One-sided contact against the linear model on the same grid (issue: at
/// most 3× the linear cost): the undamped wagon with load B over wedges III,
/// whose left wheels fly over a hundred times each, 10⁶ samples of the nine
/// displacements. The one-sided figure includes the event search over the
/// whole run and every regime's basis.
fn one_sided_against_linear(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("contact");
    group.sample_size(10);
    for stem in ["wagon-B", "wagon-B-damped"] {
        let case = catalogue::Case::new(stem, "wedges-III");
        let (system, scenario, wheels) = (&case.system, &case.scenario, &case.wheels);
        let displacements = case.displacements();
        let signals = case.signals();
        let grid = Grid { step: scenario.duration / 999_999.0, count: 1_000_000 };
        let mut output = faer::Mat::<f64>::zeros(grid.count, displacements.len());
        group.bench_function(format!("{stem}, wedges-III, 10^6 samples, linear"), |b| {
            b.iter(|| {
                let basis = ModalBasis::new(black_box(system)).expect("basis");
                let trajectory = Trajectory::new(&basis, black_box(&signals), grid.end());
                trajectory.sample_into(grid, &displacements, output.as_mut());
            })
        });
        let basis = ModalBasis::new(system).expect("basis");
        let events =
            Trajectory::one_sided(&basis, system, wheels, &signals, grid.end()).expect("run").events().len();
        group.bench_function(format!("{stem}, wedges-III, 10^6 samples, one-sided ({events} events)"), |b| {
            b.iter(|| {
                let basis = ModalBasis::new(black_box(system)).expect("basis");
                let trajectory =
                    Trajectory::one_sided(&basis, system, wheels, black_box(&signals), grid.end())
                        .expect("run");
                trajectory.sample_into(grid, &displacements, output.as_mut());
            })
        });
    }
    group.finish();
}

criterion_group!(benches, million_samples, one_sided_against_linear);
criterion_main!(benches);
