//! Simulation speed: ns per robot-step on one thread, robot-steps per second on all cores,
//! and the wall time of a full 512-generation `central-mountain` run.
//!
//! `cargo bench --bench sim`

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Problem;

fn problem(seed: u64) -> Problem {
    let cfg = ExperimentConfig::shipped();
    let env = load_environment("central-mountain", &cfg).expect("shipped environment");
    Problem {
        world: cfg.world(),
        env,
        profile: cfg
            .noise_profile(&cfg.profile)
            .expect("paper profile")
            .clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: cfg.trial.trials,
        seed,
    }
}

/// A population 64 generations into a run: realistic designs (evolved sensors, many
/// successes), not just random bits.
fn evolved_population(p: &Problem) -> hexevo::ga::Generation {
    let mut g = p.first_generation();
    for _ in 0..64 {
        g = p.next_generation(&g);
    }
    g
}

fn steps_of(g: &hexevo::ga::Generation) -> u64 {
    g.evaluations.iter().map(|e| e.robot_steps).sum()
}

fn bench(c: &mut Criterion) {
    let p = problem(1);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let all = rayon::ThreadPoolBuilder::new().build().expect("pool");
    let g = one.install(|| evolved_population(&p));
    let steps = steps_of(&p.evaluate(65, g.population.clone()));

    let mut group = c.benchmark_group("evaluate-generation");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(20);
    group.bench_function("1-thread (elements = robot-steps)", |b| {
        b.iter(|| one.install(|| p.evaluate(65, g.population.clone())))
    });
    group.bench_function(
        format!(
            "{}-threads (elements = robot-steps)",
            all.current_num_threads()
        ),
        |b| b.iter(|| all.install(|| p.evaluate(65, g.population.clone()))),
    );
    group.finish();

    let mut group = c.benchmark_group("full-run");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function("central-mountain 512 generations, all cores", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let t = Instant::now();
                all.install(|| {
                    let mut g = p.first_generation();
                    while g.index + 1 < p.ga.generations {
                        g = p.next_generation(&g);
                    }
                    g
                });
                total += t.elapsed();
            }
            total
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
