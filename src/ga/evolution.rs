//! The generational loop (docs/model.md, "Genetic algorithm"): evaluate, report, keep the elite, breed.

use rayon::prelude::*;

use super::chromosome::Chromosome;
use super::fitness::trial_fitness;
use super::params::{ElitePolicy, FitnessParams, GaParams};
use crate::sim::batch::{self, Evaluator, Job, Unsupported};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::trial::run_trials;
use crate::sim::{
    record_trial, run_trial, trial::NoObserver, Design, Environment, NoiseProfile, Trajectory,
    TrialKey, TrialOptions, TrialOutcome, World,
};

/// Everything that defines a run's evaluations, fixed for the whole run.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The world.
    pub world: World,
    /// The environment trained in.
    pub env: Environment,
    /// Noise profile of training.
    pub profile: NoiseProfile,
    /// Fitness weights.
    pub fitness: FitnessParams,
    /// GA settings.
    pub ga: GaParams,
    /// Trials per individual.
    pub trials: u32,
    /// Run seed.
    pub seed: u64,
}

/// What evaluating one individual gave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// Mean trial fitness.
    pub fitness: f64,
    /// Trials that reached the goal.
    pub successes: u32,
    /// Robot-steps simulated.
    pub robot_steps: u64,
}

/// One evaluated generation: the population and what each individual earned.
#[derive(Clone, Debug, PartialEq)]
pub struct Generation {
    /// Generation number (0 = the random population).
    pub index: u32,
    /// The individuals; index 0 is the previous generation's elite.
    pub population: Vec<Chromosome>,
    /// One evaluation per individual.
    pub evaluations: Vec<Evaluation>,
}

/// A generation's report line (one row of `generations.csv`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Summary {
    /// Generation number.
    pub generation: u32,
    /// Best fitness.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Lowest fitness.
    pub min: f64,
    /// Individuals with at least one successful trial.
    pub successes: u32,
    /// Non-gait mutation rate this generation sets for breeding the next.
    pub mutation_rate_next: f64,
    /// Index of the best individual (lowest on a tie).
    pub best_index: usize,
    /// The best individual.
    pub best_chromosome: Chromosome,
    /// Its enabled sensors.
    pub sensors_on: u32,
    /// Its rules used (sensors on + 1).
    pub rules_used: u32,
    /// Robot-steps simulated this generation.
    pub robot_steps: u64,
}

impl Problem {
    /// The initial population: random, except index 0 when the configuration names an
    /// initial design (`ga.initial_design`). Individual i is drawn from child i of the
    /// seed's stream either way, so individuals 1..N are those of the plain run.
    pub fn initial_population(&self) -> Vec<Chromosome> {
        let root = Stream::new(self.seed, Purpose::InitialPopulation);
        (0..self.ga.population)
            .map(|i| match self.ga.initial_design {
                Some(c) if i == 0 => c,
                _ => {
                    let s = root.child(i as u64);
                    Chromosome::from_words([s.bits(0), s.bits(1), s.bits(2), s.bits(3)])
                }
            })
            .collect()
    }

    /// The key of training trial `trial` of individual `individual` in `generation`: what
    /// the GA evaluated, so recording with it reproduces that trial exactly.
    pub fn trial_key(&self, generation: u32, individual: usize, trial: u32) -> TrialKey {
        TrialKey {
            seed: self.seed,
            generation: generation as u64,
            individual: individual as u64,
            trial: trial as u64,
        }
    }

    /// The trial options of training.
    pub fn trial_options(&self) -> TrialOptions<'_> {
        TrialOptions::training(&self.profile)
    }

    /// Records the training trials of individual `individual` of generation `generation`:
    /// the trials the GA evaluated for it ([`Problem::trial_key`]), reproduced exactly.
    pub fn record_training_trials(
        &self,
        generation: u32,
        individual: usize,
        design: &Design,
    ) -> Vec<Trajectory> {
        let opts = self.trial_options();
        (0..self.trials)
            .map(|trial| {
                let key = self.trial_key(generation, individual, trial);
                record_trial(&self.world, &self.env, design, &key, &opts)
            })
            .collect()
    }

    /// Evaluates individual `individual` of generation `generation` on its own trials, on
    /// the scalar reference path (the batch path of [`Problem::evaluate`] gives the same).
    pub fn evaluate_one(&self, generation: u32, individual: usize, c: &Chromosome) -> Evaluation {
        let design = c.decode();
        let opts = self.trial_options();
        let keys: Vec<TrialKey> = (0..self.trials)
            .map(|trial| self.trial_key(generation, individual, trial))
            .collect();
        let outcomes = run_trials(&self.world, &self.env, &design, &keys, &opts);
        self.evaluation_of(&design, &outcomes)
    }

    /// What an individual earned from its trials' outcomes, in trial order.
    fn evaluation_of(&self, design: &Design, outcomes: &[TrialOutcome]) -> Evaluation {
        let off = design.sensors_off();
        let (mut successes, mut steps) = (0, 0u64);
        for out in outcomes {
            successes += out.reached_at.is_some() as u32;
            steps += out.steps as u64;
        }
        let fitness = self.fitness.combine.combine(
            outcomes
                .iter()
                .map(|o| trial_fitness(&self.fitness, off, o)),
        );
        Evaluation {
            fitness,
            successes,
            robot_steps: steps,
        }
    }

    /// Evaluates `population`, whose individual `i` has index `first + i` in generation
    /// `generation`, with `evaluator` ([`Problem::evaluate`] uses [`batch::evaluator`]): on a
    /// batch path every trial of every individual
    /// goes into one batch job list, stepped in SIMD lanes on every thread of the current
    /// rayon pool. The result does not depend on the number of threads or the path: each
    /// trial is keyed by its individual's index and trial number.
    pub fn evaluate_individuals(
        &self,
        generation: u32,
        population: &[Chromosome],
        first: usize,
        evaluator: Evaluator,
    ) -> Result<Vec<Evaluation>, Unsupported> {
        self.evaluate_on(generation, population, first, evaluator, Threads::Pool)
    }

    /// [`Problem::evaluate_individuals`] on the current rayon pool ([`Threads::Pool`]) or
    /// on the calling thread alone ([`Threads::Caller`]): the same trials and keys either
    /// way, so the same evaluations.
    fn evaluate_on(
        &self,
        generation: u32,
        population: &[Chromosome],
        first: usize,
        evaluator: Evaluator,
        threads: Threads,
    ) -> Result<Vec<Evaluation>, Unsupported> {
        let path = match evaluator {
            Evaluator::Batch(path) => path,
            Evaluator::Scalar => {
                let one =
                    |(i, c): (usize, &Chromosome)| self.evaluate_one(generation, first + i, c);
                return Ok(match threads {
                    Threads::Pool => population.par_iter().enumerate().map(one).collect(),
                    Threads::Caller => population.iter().enumerate().map(one).collect(),
                });
            }
        };
        let designs: Vec<Design> = population.iter().map(Chromosome::decode).collect();
        let jobs: Vec<Job> = designs
            .iter()
            .enumerate()
            .flat_map(|(i, design)| {
                (0..self.trials).map(move |trial| Job {
                    design,
                    key: self.trial_key(generation, first + i, trial),
                })
            })
            .collect();
        let opts = self.trial_options();
        let outcomes = match threads {
            Threads::Pool => batch::run_batch_par(&self.world, &self.env, &opts, &jobs, path)?,
            Threads::Caller => batch::run_batch(&self.world, &self.env, &opts, &jobs, path)?,
        };
        let n = self.trials as usize;
        Ok(designs
            .iter()
            .enumerate()
            .map(|(i, d)| self.evaluation_of(d, &outcomes[i * n..(i + 1) * n]))
            .collect())
    }

    /// [`Problem::evaluate_individuals`] with [`batch::evaluator`], which picks only paths
    /// this CPU has.
    fn evaluate_all(
        &self,
        generation: u32,
        population: &[Chromosome],
        first: usize,
    ) -> Vec<Evaluation> {
        self.evaluate_individuals(generation, population, first, batch::evaluator())
            .expect("batch::evaluator picks an available path")
    }

    /// Evaluates a population in parallel on the current rayon pool. The result does not
    /// depend on the number of threads: each individual's trials are keyed by its index.
    pub fn evaluate(&self, generation: u32, population: Vec<Chromosome>) -> Generation {
        let evaluations = self.evaluate_all(generation, &population, 0);
        Generation {
            index: generation,
            population,
            evaluations,
        }
    }

    /// Generation 0, evaluated.
    pub fn first_generation(&self) -> Generation {
        self.evaluate(0, self.initial_population())
    }

    /// Breeds and evaluates the generation after `prev`. With [`ElitePolicy::Keep`] the
    /// elite (index 0) is not simulated again: it carries the evaluation it earned in `prev`
    /// (its robot-steps count 0, since none were simulated for it).
    pub fn next_generation(&self, prev: &Generation) -> Generation {
        self.next_generation_bred(prev).0
    }

    /// [`Problem::next_generation`] with who bred it: the two parents of each child
    /// (individuals 1..), as the roulette picked them (a run folder's `lineage.csv`).
    pub fn next_generation_bred(&self, prev: &Generation) -> (Generation, Vec<[u32; 2]>) {
        let index = prev.index + 1;
        let (population, parents) = self.breed_on(prev, index, Threads::Pool);
        let generation = match self.ga.elite {
            ElitePolicy::Reevaluate => self.evaluate(index, population),
            ElitePolicy::Keep => {
                let kept = kept_elite(prev);
                let rest = self.evaluate_all(index, &population[1..], 1);
                let mut evaluations = Vec::with_capacity(population.len());
                evaluations.push(kept);
                evaluations.extend(rest);
                Generation {
                    index,
                    population,
                    evaluations,
                }
            }
        };
        (generation, parents)
    }

    /// Generation `g` of this problem's run, evolved again from generation 0 on the current
    /// rayon pool: the same generation, bit for bit, as the run's (every draw is keyed by
    /// seed, generation and index, and evaluation does not depend on threads), for a view
    /// of a generation the run folder keeps no population of.
    pub fn regenerate(&self, g: u32) -> Generation {
        let mut gen = self.first_generation();
        while gen.index < g {
            gen = self.next_generation(&gen);
        }
        gen
    }

    /// The generation after `prev` (generation 0 when `None`), bred on the calling thread,
    /// with nothing evaluated yet but, under [`ElitePolicy::Keep`], the kept elite. Evaluated
    /// to the end with [`Problem::evaluate_slice`] it is [`Problem::next_generation`]'s (or
    /// [`Problem::first_generation`]'s) generation, bit for bit.
    pub fn begin_generation(&self, prev: Option<&Generation>) -> PartialGeneration {
        let Some(prev) = prev else {
            return PartialGeneration {
                index: 0,
                population: self.initial_population(),
                evaluations: Vec::new(),
                parents: Vec::new(),
            };
        };
        let index = prev.index + 1;
        let evaluations = match self.ga.elite {
            ElitePolicy::Reevaluate => Vec::new(),
            ElitePolicy::Keep => vec![kept_elite(prev)],
        };
        let (population, parents) = self.breed_on(prev, index, Threads::Caller);
        PartialGeneration {
            index,
            population,
            evaluations,
            parents,
        }
    }

    /// Evaluates the next `n` individuals of `g` (fewer at its end) on the calling thread
    /// alone, with [`batch::evaluator`]'s path, and returns how many it evaluated. This is
    /// how a page without threads keeps its frames short: a few individuals per frame.
    pub fn evaluate_slice(&self, g: &mut PartialGeneration, n: usize) -> usize {
        let first = g.evaluations.len();
        let end = first.saturating_add(n).min(g.population.len());
        let done = self
            .evaluate_on(
                g.index,
                &g.population[first..end],
                first,
                batch::evaluator(),
                Threads::Caller,
            )
            .expect("batch::evaluator picks an available path");
        g.evaluations.extend(done);
        end - first
    }

    /// The report line of an evaluated generation.
    pub fn summarize(&self, g: &Generation) -> Summary {
        let fitness: Vec<f64> = g.evaluations.iter().map(|e| e.fitness).collect();
        let best_index = best_index(&fitness);
        let best_chromosome = g.population[best_index];
        let sensors_on = best_chromosome.sensors_on();
        Summary {
            generation: g.index,
            best: fitness[best_index],
            mean: fitness.iter().sum::<f64>() / fitness.len() as f64,
            min: fitness.iter().copied().fold(f64::INFINITY, f64::min),
            successes: g.evaluations.iter().filter(|e| e.successes > 0).count() as u32,
            mutation_rate_next: self.mutation_rate_after(g),
            best_index,
            best_chromosome,
            sensors_on,
            rules_used: sensors_on + 1,
            robot_steps: g.evaluations.iter().map(|e| e.robot_steps).sum(),
        }
    }
}

/// Where evaluation and breeding run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Threads {
    /// Every thread of the current rayon pool (the CLI, the desktop studio's worker).
    Pool,
    /// The calling thread only (a generation in slices, e.g. in a browser page).
    Caller,
}

/// A generation bred but not yet wholly evaluated ([`Problem::begin_generation`]),
/// evaluated a slice at a time ([`Problem::evaluate_slice`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PartialGeneration {
    index: u32,
    population: Vec<Chromosome>,
    evaluations: Vec<Evaluation>,
    /// The parents of individuals 1.. (none for generation 0).
    parents: Vec<[u32; 2]>,
}

impl PartialGeneration {
    /// Its generation number.
    pub fn index(&self) -> u32 {
        self.index
    }

    /// Individuals evaluated so far (they are the first ones).
    pub fn evaluated(&self) -> usize {
        self.evaluations.len()
    }

    /// The population size.
    pub fn population_size(&self) -> usize {
        self.population.len()
    }

    /// The evaluated generation, once every individual is evaluated; otherwise `self`.
    pub fn into_generation(self) -> Result<Generation, Self> {
        self.into_bred().map(|(g, _)| g)
    }

    /// [`PartialGeneration::into_generation`] with the parents of individuals 1.. (as
    /// [`Problem::next_generation_bred`] gives them; none for generation 0).
    pub fn into_bred(self) -> Result<(Generation, Vec<[u32; 2]>), Self> {
        if self.evaluations.len() < self.population.len() {
            return Err(self);
        }
        let g = Generation {
            index: self.index,
            population: self.population,
            evaluations: self.evaluations,
        };
        Ok((g, self.parents))
    }
}

/// The evaluation [`ElitePolicy::Keep`] carries over for `prev`'s elite: what it earned
/// there, with no robot-steps (none are simulated for it).
fn kept_elite(prev: &Generation) -> Evaluation {
    let fitness: Vec<f64> = prev.evaluations.iter().map(|e| e.fitness).collect();
    Evaluation {
        robot_steps: 0,
        ..prev.evaluations[best_index(&fitness)]
    }
}

/// Index of the highest fitness, lowest index on a tie.
pub fn best_index(fitness: &[f64]) -> usize {
    let mut best = 0;
    for (i, &f) in fitness.iter().enumerate() {
        if f > fitness[best] {
            best = i;
        }
    }
    best
}

/// What fresh trials of one design gave (`evaluate`, reports).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FreshEvaluation {
    /// Trials run.
    pub trials: u32,
    /// Trials that reached the goal.
    pub successes: u32,
    /// `successes / trials`.
    pub success_rate: f64,
    /// Mean step of arrival over successful trials.
    pub mean_steps_to_goal: Option<f64>,
    /// Mean trial fitness.
    pub mean_fitness: f64,
}

/// Runs `trials` fresh trials of `design` keyed by `seed` (in parallel, thread-independent).
pub fn evaluate_fresh(
    world: &World,
    env: &Environment,
    design: &Design,
    fitness: &FitnessParams,
    opts: &TrialOptions,
    seed: u64,
    trials: u32,
) -> FreshEvaluation {
    let outcomes: Vec<_> = (0..trials)
        .into_par_iter()
        .map_init(Vec::new, |scratch, k| {
            let key = TrialKey::fresh(seed, k as u64);
            run_trial(world, env, design, &key, opts, scratch, &mut NoObserver)
        })
        .collect();
    FreshEvaluation::of_outcomes(design, fitness, &outcomes)
}

impl FreshEvaluation {
    /// What the outcomes of `design`'s fresh trials, in trial order, amount to: the one
    /// formula of [`evaluate_fresh`] and of the studio's design lab (which records the
    /// trials to draw them).
    pub fn of_outcomes(
        design: &Design,
        fitness: &FitnessParams,
        outcomes: &[TrialOutcome],
    ) -> Self {
        let off = design.sensors_off();
        let trials = outcomes.len() as u32;
        let successes: Vec<u32> = outcomes.iter().filter_map(|o| o.reached_at).collect();
        let mean_fitness = outcomes
            .iter()
            .map(|o| trial_fitness(fitness, off, o))
            .sum::<f64>()
            / trials.max(1) as f64;
        FreshEvaluation {
            trials,
            successes: successes.len() as u32,
            success_rate: successes.len() as f64 / trials.max(1) as f64,
            mean_steps_to_goal: (!successes.is_empty())
                .then(|| successes.iter().map(|&t| t as f64).sum::<f64>() / successes.len() as f64),
            mean_fitness,
        }
    }
}
