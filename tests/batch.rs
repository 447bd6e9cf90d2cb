//! The batch evaluator (src/sim/batch.rs) against the scalar reference (`run_trial`), bit
//! for bit, with each dispatch path forced in turn: random designs, every shipped
//! environment, the `paper`, `reality-gap` and noiseless profiles, random seeds and keys;
//! and the GA's evaluation of whole populations (mean and min combine, the elite-keep
//! offset) on each path against the scalar path.

use hexevo::experiment::config::SHIPPED_ENVIRONMENTS;
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::{Chromosome, Problem, TrialCombine};
use hexevo::sim::batch::{run_batch, run_batch_par, Evaluator, Job, Path, Unsupported};
use hexevo::sim::rng::{Purpose, Stream};
use hexevo::sim::trial::NoObserver;
use hexevo::sim::{run_trial, Design, NoiseProfile, Pose, TrialKey, TrialOptions, TrialOutcome};
use proptest::prelude::*;

/// Every bit of an outcome (`PartialEq` on f64 would let -0.0 equal 0.0).
fn bits(o: &TrialOutcome) -> (Option<u32>, u32, u32, [u64; 4]) {
    (
        o.reached_at,
        o.steps,
        o.limit,
        [
            o.end.pos.x.to_bits(),
            o.end.pos.y.to_bits(),
            o.end.heading.to_bits(),
            o.final_distance.to_bits(),
        ],
    )
}

fn design(seed: u64, i: u64) -> Design {
    let s = Stream::new(seed, Purpose::InitialPopulation).child(i);
    Chromosome::from_words([s.bits(0), s.bits(1), s.bits(2), s.bits(3)]).decode()
}

fn profile(cfg: &ExperimentConfig, which: usize) -> NoiseProfile {
    match which {
        0 => cfg.noise_profile("paper").unwrap().clone(),
        1 => cfg.noise_profile("reality-gap").unwrap().clone(),
        _ => cfg
            .noise_profile("paper")
            .unwrap()
            .noiseless(cfg.sensors.light_spread_deg),
    }
}

/// Every outcome's bits for `jobs` run one by one by the scalar reference, `run_trial`.
fn scalar_bits(
    world: &hexevo::sim::World,
    env: &hexevo::sim::Environment,
    opts: &TrialOptions,
    jobs: &[Job],
) -> Vec<(Option<u32>, u32, u32, [u64; 4])> {
    jobs.iter()
        .map(|j| {
            bits(&run_trial(
                world,
                env,
                j.design,
                &j.key,
                opts,
                &mut Vec::new(),
                &mut NoObserver,
            ))
        })
        .collect()
}

/// The paths this CPU lacks must be refused by name, not replaced by another.
fn check_or_refused(
    p: Path,
    got: Result<Vec<TrialOutcome>, Unsupported>,
) -> Option<Vec<TrialOutcome>> {
    if p.available() {
        Some(got.unwrap_or_else(|e| panic!("{p} is available but refused: {e}")))
    } else {
        assert_eq!(got.unwrap_err(), Unsupported(p));
        eprintln!(
            "note: this CPU lacks the {p} path ({:?}); it was not exercised",
            p.features()
        );
        None
    }
}

#[test]
fn paths_report_their_features() {
    // The portable path runs everywhere; the best path is one the CPU has.
    assert!(Path::Portable.available());
    assert!(Path::best().available());
    assert_eq!(Path::parse("avx512"), Some(Path::Avx512));
    assert_eq!(Path::parse("sse9"), None);
    for p in Path::ALL {
        eprintln!("{p}: {} lanes, available: {}", p.lanes(), p.available());
    }
    #[cfg(target_arch = "x86_64")]
    {
        assert_eq!(Path::Avx2.available(), is_x86_feature_detected!("avx2"));
        assert_eq!(
            Path::Avx512.available(),
            is_x86_feature_detected!("avx512f")
                && is_x86_feature_detected!("avx512dq")
                && is_x86_feature_detected!("avx512vl")
                && is_x86_feature_detected!("avx512bw")
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// Random designs in one batch (more jobs than lanes, so lanes are refilled), on a
    /// random shipped environment and profile, random keys, with or without jitter, a start
    /// pose given by hand and a step limit of its own: every path equals `run_trial`.
    #[test]
    fn batch_equals_scalar_on_every_path(
        env_index in 0..SHIPPED_ENVIRONMENTS.len(),
        which_profile in 0usize..3,
        seed in any::<u64>(),
        generation in 0u64..1000,
        designs in 1usize..24,
        trials in 1u64..4,
        jitter in prop::bool::weighted(0.8),
        start in prop::option::weighted(0.15, (20.0f64..280.0, 20.0f64..280.0, -720.0f64..720.0)),
        steps in prop::option::weighted(0.2, 0u32..60),
    ) {
        let cfg = ExperimentConfig::shipped();
        let world = cfg.world();
        let env = load_environment(SHIPPED_ENVIRONMENTS[env_index].0, &cfg).unwrap();
        let prof = profile(&cfg, which_profile);
        let opts = TrialOptions {
            jitter,
            start: start.map(|(x, y, h)| Pose::new(x, y, h)),
            steps,
            ..TrialOptions::training(&prof)
        };
        let ds: Vec<Design> = (0..designs as u64).map(|i| design(seed, i)).collect();
        let jobs: Vec<Job> = ds
            .iter()
            .enumerate()
            .flat_map(|(i, d)| {
                (0..trials).map(move |trial| Job {
                    design: d,
                    key: TrialKey { seed, generation, individual: i as u64, trial },
                })
            })
            .collect();
        let scalar = scalar_bits(&world, &env, &opts, &jobs);
        for p in Path::ALL {
            if let Some(out) = check_or_refused(p, run_batch(&world, &env, &opts, &jobs, p)) {
                let got: Vec<_> = out.iter().map(bits).collect();
                prop_assert_eq!(&got, &scalar, "path {}", p);
            }
            if let Some(out) = check_or_refused(p, run_batch_par(&world, &env, &opts, &jobs, p)) {
                let got: Vec<_> = out.iter().map(bits).collect();
                prop_assert_eq!(&got, &scalar, "path {} (parallel)", p);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// The most blocks an environment may hold (64, so block 63 is the top bit of a lane's
    /// near-block mask), jittered per trial over the whole colony, so that feelers and
    /// footprints meet several near blocks at once: every path equals `run_trial`, on each
    /// profile (noisy readings read every active slot).
    #[test]
    fn batch_equals_scalar_with_the_most_blocks(
        which_profile in 0usize..3,
        seed in any::<u64>(),
        designs in 1usize..20,
        start in prop::option::weighted(0.3, (20.0f64..280.0, 20.0f64..280.0, 0.0f64..360.0)),
    ) {
        let cfg = ExperimentConfig::shipped();
        let world = cfg.world();
        assert_eq!(hexevo::sim::env::MAX_BLOCKS, 64);
        let blocks: Vec<[f64; 2]> = (0..64)
            .map(|i| [18.0 + 37.0 * (i % 8) as f64, 18.0 + 37.0 * (i / 8) as f64])
            .collect();
        let env = hexevo::sim::Environment::new("grid-64", blocks);
        let prof = profile(&cfg, which_profile);
        let opts = TrialOptions {
            start: start.map(|(x, y, h)| Pose::new(x, y, h)),
            steps: Some(120),
            ..TrialOptions::training(&prof)
        };
        let ds: Vec<Design> = (0..designs as u64).map(|i| design(seed, i)).collect();
        let jobs: Vec<Job> = ds
            .iter()
            .enumerate()
            .map(|(i, d)| Job { design: d, key: TrialKey { seed, generation: 1, individual: i as u64, trial: 0 } })
            .collect();
        let scalar = scalar_bits(&world, &env, &opts, &jobs);
        for p in Path::ALL {
            if let Some(out) = check_or_refused(p, run_batch(&world, &env, &opts, &jobs, p)) {
                let got: Vec<_> = out.iter().map(bits).collect();
                prop_assert_eq!(&got, &scalar, "path {}", p);
            }
        }
    }
}

fn problem(env: &str, profile: &str, combine: TrialCombine, seed: u64) -> Problem {
    let cfg = ExperimentConfig::shipped();
    let mut fitness = cfg.fitness.clone();
    fitness.combine = combine;
    Problem {
        world: cfg.world(),
        env: load_environment(env, &cfg).unwrap(),
        profile: cfg.noise_profile(profile).unwrap().clone(),
        fitness,
        ga: cfg.ga.clone(),
        trials: cfg.trial.trials,
        seed,
    }
}

/// A whole evolved population (realistic designs: evolved sensors, many successes) is
/// evaluated the same on every path and on the scalar path, for both ways of combining
/// trials, from index 0 (every individual) and from index 1 (the elite-keep path), on one
/// thread and on all.
#[test]
fn ga_evaluation_equals_scalar_on_every_path() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for (env, prof, combine, seed) in [
        ("central-mountain", "paper", TrialCombine::Mean, 1),
        ("double-ridge", "reality-gap", TrialCombine::Min, 2),
    ] {
        let p = problem(env, prof, combine, seed);
        // Evolve until the population holds successes (realistic designs, early ends).
        let mut g = p.first_generation();
        for _ in 0..60 {
            g = p.next_generation(&g);
            if g.index >= 8 && g.evaluations.iter().any(|e| e.successes > 0) {
                break;
            }
        }
        let gen = g.index + 1;
        for first in [0usize, 1] {
            let pop = &g.population[first..];
            let scalar = p
                .evaluate_individuals(gen, pop, first, Evaluator::Scalar)
                .unwrap();
            assert!(
                scalar.iter().any(|e| e.successes > 0),
                "{env}: a population with successes"
            );
            let key = |e: &[hexevo::ga::evolution::Evaluation]| -> Vec<(u64, u32, u64)> {
                e.iter()
                    .map(|e| (e.fitness.to_bits(), e.successes, e.robot_steps))
                    .collect()
            };
            for path in Path::ALL {
                let got = p.evaluate_individuals(gen, pop, first, Evaluator::Batch(path));
                if !path.available() {
                    assert_eq!(got.unwrap_err(), Unsupported(path));
                    continue;
                }
                assert_eq!(
                    key(&got.unwrap()),
                    key(&scalar),
                    "{env} {path} first={first}"
                );
                let got1 = one
                    .install(|| p.evaluate_individuals(gen, pop, first, Evaluator::Batch(path)))
                    .unwrap();
                assert_eq!(
                    key(&got1),
                    key(&scalar),
                    "{env} {path} first={first}, 1 thread"
                );
            }
        }
    }
}

/// Not a random draw: every shipped environment under every profile, on every path this CPU
/// has, the pose after each of a ladder of step limits (1, 2, 3, 5, ... 377, then the whole
/// trial) equals the scalar step's, bit for bit, so a lane that drifts from the reference is
/// caught at the step it drifts, not only at the trial's end (issue 19's guards). A path the
/// CPU lacks is named in the output.
#[test]
fn batch_equals_scalar_step_by_step_in_every_environment_and_profile() {
    let cfg = ExperimentConfig::shipped();
    let world = cfg.world();
    let ladder = [1u32, 2, 3, 5, 8, 13, 21, 34, 55, 89, 144, 233, 377];
    let ds: Vec<Design> = (0..12u64).map(|i| design(20_261_224, i)).collect();
    let mut compared = 0usize;
    for (name, _) in SHIPPED_ENVIRONMENTS {
        let env = load_environment(name, &cfg).unwrap();
        for which in 0..3 {
            let prof = profile(&cfg, which);
            let jobs: Vec<Job> = ds
                .iter()
                .enumerate()
                .map(|(i, d)| Job {
                    design: d,
                    key: TrialKey {
                        seed: 77,
                        generation: which as u64,
                        individual: i as u64,
                        trial: 0,
                    },
                })
                .collect();
            for steps in ladder.iter().map(|&k| Some(k)).chain([None]) {
                let opts = TrialOptions {
                    steps,
                    ..TrialOptions::training(&prof)
                };
                let scalar = scalar_bits(&world, &env, &opts, &jobs);
                for p in Path::ALL {
                    if let Some(out) = check_or_refused(p, run_batch(&world, &env, &opts, &jobs, p))
                    {
                        let got: Vec<_> = out.iter().map(bits).collect();
                        for (i, (g, s)) in got.iter().zip(&scalar).enumerate() {
                            assert_eq!(
                                g, s,
                                "{name}, profile {which}, design {i}, {steps:?} steps: path {p} differs from the scalar step"
                            );
                        }
                        compared += got.len();
                    }
                }
            }
        }
    }
    eprintln!("compared {compared} trial prefixes with the scalar step");
    assert!(compared > 0);
}
