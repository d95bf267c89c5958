//! The numeric stepper on the 9-DOF wagon fixtures crossing wedges I (30 s
//! sampled every 1 ms, the nine DOF displacements), so that the closed
//! form's speed-up is on record: `cargo bench -p railmodal-duhamel` times the
//! closed form on the same grid ("scenario grid" cases).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use railmodal_catalogue as catalogue;
use railmodal_timestep::{Method, integrate};

fn wagon(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("stepper");
    group.sample_size(10);
    for stem in ["wagon", "wagon-damped"] {
        let case = catalogue::Case::new(stem, "wedges-I");
        let (system, scenario) = (&case.system, &case.scenario);
        let displacements = case.displacements();
        let (signals, times) = (case.signals(), case.times());
        for (name, method) in [
            ("rk45 tolerance 1e-10", Method::Rk45 { tolerance: 1e-10 }),
            ("newmark step 0.1 ms", Method::Newmark { step: scenario.step / 10.0 }),
        ] {
            group.bench_function(
                format!("{stem}, wedges-I, 30 001 samples x 9 displacements, {name}"),
                |b| {
                    b.iter(|| {
                        integrate(black_box(system), &signals, &times, &displacements, method)
                            .expect("integrates")
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, wagon);
criterion_main!(benches);
