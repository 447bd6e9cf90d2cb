//! The design lab's response time: one edit's fresh trials (30 by default, recorded for
//! drawing) on the lab's worker, for a homing design and a design that wanders the whole
//! step limit, in `central-mountain`. The issue asks for "within a fraction of a second".
//!
//! `cargo bench --bench lab` (or `cargo bench --profile dev --bench lab`: the dev profile
//! already optimises hexevo itself, and skips building every dependency in release).

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion};
use hexevo::app::lab::{compute, LabContext, LabJob, DEFAULT_TRIALS};
use hexevo::experiment::design_file::encode_text;
use hexevo::experiment::{load_environment, ExperimentConfig};

fn bench(c: &mut Criterion) {
    let config = ExperimentConfig::shipped();
    let env = load_environment("central-mountain", &config).expect("shipped environment");
    let homing = encode_text(
        "default_gait = \"right-7\"\n[[sensors]]\nslot = 8\nrange = 434\ngait = \"straight\"\n",
        "homing",
        &config,
    )
    .expect("design");
    let mut wander = homing;
    wander.set_bit(8, false);
    let context = Arc::new(LabContext { config, env });
    let mut group = c.benchmark_group("lab");
    for (name, chromosome) in [("homing", homing), ("wandering", wander)] {
        let job = LabJob {
            id: 1,
            chromosome,
            trials: DEFAULT_TRIALS,
            context: context.clone(),
        };
        group.bench_function(format!("{DEFAULT_TRIALS} fresh trials, {name}"), |b| {
            b.iter(|| compute(&job, || false).expect("not superseded"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
