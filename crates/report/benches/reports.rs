//! The reports as a front end calls them: the model already read, the
//! whole command's computation (for the Python package's per-call
//! overhead, compare with the same call from Python, docs/performance.md).

use criterion::{Criterion, criterion_group, criterion_main};
use railmodal_catalogue::model;
use railmodal_report::ModesReport;
use std::hint::black_box;

fn modes(c: &mut Criterion) {
    for stem in ["wagon", "wagon-damped"] {
        let model = model(stem);
        c.bench_function(&format!("modes report, {stem}"), |b| {
            b.iter(|| ModesReport::new(black_box(&model)).expect("modes"))
        });
    }
}

criterion_group!(benches, modes);
criterion_main!(benches);
