//! What a run's history costs (issue 22: "<= 3% on the run's wall time"): the history rows
//! of one generation (`lineage.csv`'s parents and `morphology.csv`'s summary of 256
//! individuals, with the exact mean pairwise Hamming distance over all 32,640 pairs) against
//! one generation evolved (bred and evaluated on all cores), both in the default world of
//! central-mountain late in a run (generation 256, a converged population); and reading a
//! whole 512-generation history back, bred again from its parents, as `hexevo lineage` does.
//!
//! `cargo bench --bench history`.

use criterion::{criterion_group, criterion_main, Criterion};
use hexevo::experiment::history::{self, Source};
use hexevo::experiment::run::{problem, RunInputs, Runner};
use hexevo::experiment::{load_environment, ExperimentConfig};

fn bench(c: &mut Criterion) {
    let config = ExperimentConfig::shipped();
    let env = load_environment("central-mountain", &config).expect("shipped environment");
    let p = problem(&RunInputs {
        config: config.clone(),
        env: env.clone(),
    })
    .expect("problem");
    let g = p.regenerate(256);
    let (next, parents) = p.next_generation_bred(&g);
    let mut group = c.benchmark_group("history");
    group.sample_size(20);
    group.bench_function("one generation evolved (256 individuals)", |b| {
        b.iter(|| p.next_generation_bred(&g))
    });
    group.bench_function("its history rows", |b| {
        b.iter(|| history::rows_of(&p, &next, 0, &parents))
    });
    let mut run = Runner::in_memory(&config, &env).expect("run");
    while !run.finished() {
        run.step().expect("step");
    }
    let files = run.files().expect("in memory").clone();
    group.bench_function("a 512-generation history read and bred again", |b| {
        b.iter(|| history::read(&Source::Files(&files), &mut |_, _| {}).expect("history"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
