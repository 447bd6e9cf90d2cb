//! Simulation speed: ns per robot-step on one thread for the scalar reference and each batch
//! (SIMD) path, robot-steps per second on all cores, and the wall time of a full
//! 512-generation `central-mountain` run.
//!
//! `cargo bench --bench sim`; `cargo bench --bench sim -- robot-step` for the per-step group
//! alone. The bench starts by naming the CPU it runs on (model, the kernel chosen and its
//! vector width, the paths this CPU lacks) and ends with the batch/scalar ratio from
//! interleaved repetitions (on a loaded machine the ratio is the figure that counts).
//!
//! `HEXEVO_BENCH=ratios` skips the criterion groups and prints only the CPU and the ratios;
//! `HEXEVO_BENCH=profile:NAME` (NAME `scalar`, `avx512`, `avx2` or `portable`) evaluates the
//! population with that evaluator 40 times on one thread and nothing else, for a profiler
//! (`perf record`, `valgrind --tool=callgrind`); `profile:NAME:N` N times
//! (scripts/profile-phases.sh samples 1000).

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Problem;
use hexevo::sim::batch::{Evaluator, Path};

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

/// The CPU's model name as the OS reports it (Linux: /proc/cpuinfo).
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| format!("unknown {} CPU", std::env::consts::ARCH))
}

/// Names the CPU, the kernel the GA picks on it and the paths it lacks (not measured here).
fn describe_cpu() {
    let best = Path::best();
    eprintln!(
        "cpu: {}, {} logical cores; batch kernel chosen: {} ({}-bit vectors, {} trials in lanes)",
        cpu_model(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        best,
        best.vector_bits(),
        best.lanes()
    );
    for p in Path::ALL.into_iter().filter(|p| !p.available()) {
        eprintln!(
            "note: this CPU lacks the {p} path (needs {:?}); it is not benchmarked here",
            p.features()
        );
    }
}

fn bench(c: &mut Criterion) {
    describe_cpu();
    let p = problem(1);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let all = rayon::ThreadPoolBuilder::new().build().expect("pool");
    let g = one.install(|| evolved_population(&p));
    let steps = steps_of(&p.evaluate(65, g.population.clone()));
    let mode = std::env::var("HEXEVO_BENCH").unwrap_or_default();
    if let Some(spec) = mode.strip_prefix("profile:") {
        let (name, reps) = match spec.split_once(':') {
            Some((n, r)) => (n, r.parse().expect("profile:NAME:REPETITIONS")),
            None => (spec, 40),
        };
        let e = match name {
            "scalar" => Evaluator::Scalar,
            n => Evaluator::Batch(Path::parse(n).expect("scalar, avx512, avx2 or portable")),
        };
        for _ in 0..reps {
            std::hint::black_box(
                one.install(|| p.evaluate_individuals(65, &g.population, 0, e))
                    .expect("an available evaluator"),
            );
        }
        eprintln!("profiled {name}: {reps} x {steps} robot-steps");
        return;
    }

    // The same population through each evaluator on one thread: elements are robot-steps,
    // so criterion's time per element is the ns per robot-step.
    let evaluators: Vec<(String, Evaluator)> =
        std::iter::once(("scalar".to_string(), Evaluator::Scalar))
            .chain(Path::ALL.into_iter().filter(|p| p.available()).map(|p| {
                (
                    format!("batch-{p} ({} lanes)", p.lanes()),
                    Evaluator::Batch(p),
                )
            }))
            .collect();
    if mode == "ratios" {
        ratios(&p, &g, &one, &evaluators, steps);
        return;
    }
    let mut group = c.benchmark_group("robot-step");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(20);
    for (name, e) in &evaluators {
        group.bench_function(format!("{name}, 1 thread"), |b| {
            b.iter(|| one.install(|| p.evaluate_individuals(65, &g.population, 0, *e)))
        });
    }
    group.finish();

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

    ratios(&p, &g, &one, &evaluators, steps);
}

/// ns per robot-step of each evaluator from interleaved repetitions on one thread (medians),
/// and each one's speed-up over the scalar path: background load hits all of them alike.
fn ratios(
    p: &Problem,
    g: &hexevo::ga::Generation,
    one: &rayon::ThreadPool,
    evaluators: &[(String, Evaluator)],
    steps: u64,
) {
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); evaluators.len()];
    for _ in 0..15 {
        for (k, (_, e)) in evaluators.iter().enumerate() {
            let t = Instant::now();
            std::hint::black_box(
                one.install(|| p.evaluate_individuals(65, &g.population, 0, *e))
                    .expect("an available evaluator"),
            );
            times[k].push(t.elapsed().as_secs_f64() * 1e9 / steps as f64);
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let ns: Vec<f64> = times.iter_mut().map(median).collect();
    eprintln!(
        "robot-step on {}, 1 thread, median of 15 interleaved repetitions ({steps} steps each):",
        cpu_model()
    );
    for ((name, _), &t) in evaluators.iter().zip(&ns) {
        eprintln!(
            "  {name:<28} {t:7.2} ns/step  {:6.2} M steps/s  x{:.2} vs scalar",
            1e3 / t,
            ns[0] / t
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
