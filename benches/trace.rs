//! The generation view's trace (issue 21 item 8: "a trace of a late generation should take
//! well under a second"): tracing a generation of a 512-generation central-mountain run in
//! the default world (population 256, all cores), from generation 0 as `hexevo trace` does,
//! and from the generations the studio's worker kept while it evolved the run
//! ([`hexevo::ga::Snapshots`], every 16th and the two latest): generation 511, the last
//! (its generation before is kept), and generation 495, the farthest from a kept one (14
//! generations evolved again).
//!
//! `cargo bench --bench trace`.

use std::sync::Mutex;

use criterion::{criterion_group, criterion_main, Criterion};
use hexevo::experiment::run::{problem, RunInputs};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Snapshots;

fn bench(c: &mut Criterion) {
    let config = ExperimentConfig::shipped();
    let env = load_environment("central-mountain", &config).expect("shipped environment");
    let p = problem(&RunInputs { config, env }).expect("problem");
    // The run, each generation offered as the worker offers it.
    let kept = Mutex::new(Snapshots::default());
    let mut g = p.first_generation();
    kept.lock().unwrap().offer(&g);
    while g.index < p.ga.generations - 1 {
        g = p.next_generation(&g);
        kept.lock().unwrap().offer(&g);
    }
    let mut group = c.benchmark_group("trace");
    group.sample_size(10);
    for t in [511, 495] {
        group.bench_function(format!("generation {t}, from the kept generations"), |b| {
            b.iter(|| p.trace_generation_from(&kept, t).expect("bred"))
        });
    }
    group.bench_function("generation 511, from generation 0", |b| {
        b.iter(|| p.trace_generation(511).expect("bred"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
