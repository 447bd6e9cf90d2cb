//! Breeding (docs/model.md, "Genetic algorithm"): the elite carried over, then each child of
//! two roulette-picked parents by a crossover cut in every field and bit-flip mutation, every
//! draw keyed by (seed, generation, child); the same code bred again from recorded parents
//! (a run's `lineage.csv`) and traced (the generation view, `hexevo trace`, the lineage).

use rayon::prelude::*;

use super::chromosome::Chromosome;
use super::evolution::{best_index, Generation, Problem, Threads};
use super::operators::{crossover_cuts, mask_of_cuts, mutate_traced, Roulette};
use crate::sim::rng::{Purpose, Stream};

impl Problem {
    /// How generation `g` was bred, every child traced, with the generation before (evolved
    /// again from generation 0: the run's own draws); `None` for generation 0, which is
    /// random, not bred.
    pub fn trace_generation(&self, g: u32) -> Option<GenerationTrace> {
        let before = g.checked_sub(1)?;
        Some(self.trace_of(self.regenerate(before), g))
    }

    /// Generation `g`'s breeding from `prev`, its generation before, every child traced.
    pub(crate) fn trace_of(&self, prev: Generation, g: u32) -> GenerationTrace {
        let children: Vec<usize> = (1..self.ga.population).collect();
        let trace = self.breed_traced(&prev, g, &children);
        GenerationTrace { prev, trace }
    }

    /// The non-gait mutation rate `g` sets for the next generation.
    pub fn mutation_rate_after(&self, g: &Generation) -> f64 {
        if g.evaluations.iter().any(|e| e.successes > 0) {
            self.ga.mutation_after_success
        } else {
            self.ga.mutation_no_success
        }
    }

    /// The population of generation `index` bred from `prev`: the elite at 0, then children
    /// of roulette-selected parents by per-field crossover and mutation.
    pub fn breed(&self, prev: &Generation, index: u32) -> Vec<Chromosome> {
        self.breed_on(prev, index, Threads::Pool).0
    }

    /// [`Problem::breed`] on the current rayon pool or on the calling thread, with each
    /// child's two parents: each child reads only its own keyed draws, so both give the
    /// same population.
    pub(super) fn breed_on(
        &self,
        prev: &Generation,
        index: u32,
        threads: Threads,
    ) -> (Vec<Chromosome>, Vec<[u32; 2]>) {
        let b = Breeding::new(self, prev, index);
        let child = |child: usize| {
            let parents = b.picks(child).1;
            let c = b.make(self, &prev.population, child, parents, None);
            (c, [parents[0] as u32, parents[1] as u32])
        };
        let (children, parents): (Vec<Chromosome>, Vec<[u32; 2]>) = match threads {
            Threads::Pool => (1..b.n).into_par_iter().map(child).unzip(),
            Threads::Caller => (1..b.n).map(child).unzip(),
        };
        let mut next = Vec::with_capacity(b.n);
        next.push(prev.population[b.elite]);
        next.extend(children);
        (next, parents)
    }

    /// The population of generation `index` bred again from `prev_population` (generation
    /// `index - 1`'s) with the parents a run recorded for it: the elite `elite` at 0, then
    /// child `i` of `parents[i - 1]` by the run's own keyed crossover and mutation at the
    /// non-gait rate `other_rate` (the rate generation `index - 1` set,
    /// `generations.csv`'s `mutation_rate_next`). Nothing is simulated: with the parents
    /// known, breeding needs no fitness, so a run's whole history is bred again from its
    /// `lineage.csv` in milliseconds.
    pub fn breed_recorded(
        &self,
        prev_population: &[Chromosome],
        index: u32,
        elite: usize,
        other_rate: f64,
        parents: &[[u32; 2]],
    ) -> Vec<Chromosome> {
        let b = Breeding::keyed(self, index, elite, other_rate, parents.len() + 1);
        let mut next = Vec::with_capacity(b.n);
        next.push(prev_population[elite]);
        next.extend(parents.iter().enumerate().map(|(i, pair)| {
            let pair = [pair[0] as usize, pair[1] as usize];
            b.make(self, prev_population, i + 1, pair, None)
        }));
        next
    }

    /// Child `child` (1..) of generation `index` bred again, traced, from the recorded
    /// `parents` in `prev_population` at the non-gait rate `other_rate`: the child of
    /// [`Problem::breed_recorded`], with its cuts, crossed chromosome and flipped bits.
    pub fn trace_recorded_child(
        &self,
        prev_population: &[Chromosome],
        index: u32,
        child: usize,
        parents: [u32; 2],
        other_rate: f64,
    ) -> ChildTrace {
        let b = Breeding::keyed(self, index, 0, other_rate, prev_population.len());
        let mut t = ChildTrace::empty(child);
        t.parents = [parents[0] as usize, parents[1] as usize];
        t.draws = b.picks(child).0;
        t.result = b.make(self, prev_population, child, t.parents, Some(&mut t));
        t
    }

    /// How generation `index` was bred from `prev`, for the children asked for (indices
    /// 1.. of the new population; others are left out): the same code as
    /// [`Problem::breed`], run again with its draws recorded, so every child of the trace
    /// is the child of the run, bit for bit.
    pub fn breed_traced(&self, prev: &Generation, index: u32, children: &[usize]) -> BreedTrace {
        let b = Breeding::new(self, prev, index);
        let children = children
            .iter()
            .filter(|&&c| (1..b.n).contains(&c))
            .map(|&child| {
                let mut t = ChildTrace::empty(child);
                let (draws, parents) = b.picks(child);
                t.draws = draws;
                t.parents = parents;
                t.result = b.make(self, &prev.population, child, parents, Some(&mut t));
                t
            })
            .collect();
        BreedTrace {
            generation: index,
            elite: b.elite,
            wheel_total: b.wheel.as_ref().map_or(0.0, Roulette::total),
            gait_rate: self.ga.gait_mutation,
            other_rate: b.other_rate,
            children,
        }
    }
}

/// What breeding one generation needs besides the problem: the wheel (when the parents
/// are to be picked, not given), the elite, the mutation rate and the generation's keyed
/// streams.
struct Breeding {
    wheel: Option<Roulette>,
    elite: usize,
    other_rate: f64,
    sel: Stream,
    cross: Stream,
    mutation: Stream,
    n: usize,
}

impl Breeding {
    fn new(p: &Problem, prev: &Generation, index: u32) -> Self {
        let fitness: Vec<f64> = prev.evaluations.iter().map(|e| e.fitness).collect();
        Self {
            wheel: Some(Roulette::new(&fitness)),
            ..Self::keyed(
                p,
                index,
                best_index(&fitness),
                p.mutation_rate_after(prev),
                p.ga.population,
            )
        }
    }

    /// The breeding of generation `index` with its parents given, not picked (no wheel:
    /// [`Breeding::picks`] then gives the draws only).
    fn keyed(p: &Problem, index: u32, elite: usize, other_rate: f64, n: usize) -> Self {
        let g = index as u64;
        Self {
            wheel: None,
            elite,
            other_rate,
            sel: Stream::new(p.seed, Purpose::Selection).child(g),
            cross: Stream::new(p.seed, Purpose::Crossover).child(g),
            mutation: Stream::new(p.seed, Purpose::Mutation).child(g),
            n,
        }
    }

    /// The two roulette draws of child `child` (1..) and the parents they pick (`[0, 0]`
    /// without a wheel).
    fn picks(&self, child: usize) -> ([f64; 2], [usize; 2]) {
        let s = self.sel.child(child as u64);
        let draws = [s.unit(0), s.unit(1)];
        let parents = match &self.wheel {
            Some(w) => [w.pick(draws[0]), w.pick(draws[1])],
            None => [0, 0],
        };
        (draws, parents)
    }

    /// Child `child` of the new population (1..) of `parents` (indices into `prev`): a
    /// crossover cut in every field, bit-flip mutation; the cuts, the crossed chromosome and
    /// the flipped bits written into `trace` when given.
    fn make(
        &self,
        p: &Problem,
        prev: &[Chromosome],
        child: usize,
        parents: [usize; 2],
        mut trace: Option<&mut ChildTrace>,
    ) -> Chromosome {
        let cuts = crossover_cuts(self.cross.child(child as u64));
        let mut c = Chromosome::splice(&prev[parents[0]], &prev[parents[1]], &mask_of_cuts(&cuts));
        if let Some(t) = trace.as_deref_mut() {
            t.cuts = cuts;
            t.crossed = c;
        }
        mutate_traced(
            &mut c,
            p.ga.gait_mutation,
            self.other_rate,
            self.mutation.child(child as u64),
            trace.map(|t| &mut t.mutated),
        );
        c
    }
}

/// How one child was bred: what the generation view shows.
#[derive(Clone, Debug, PartialEq)]
pub struct ChildTrace {
    /// Its index in the new population (1..; 0 is the elite).
    pub child: usize,
    /// The two roulette draws, uniform in `[0, 1)`: each picks the individual whose slice
    /// of the wheel holds `draw * total`.
    pub draws: [f64; 2],
    /// The parents the draws picked (indices into the previous population).
    pub parents: [usize; 2],
    /// The crossover cut of each of the 34 fields: the child has the first parent's bits
    /// before it, the second's from it.
    pub cuts: [usize; 34],
    /// The child after crossover, before mutation.
    pub crossed: Chromosome,
    /// The bits mutation flipped, in order.
    pub mutated: Vec<usize>,
    /// The child.
    pub result: Chromosome,
}

impl ChildTrace {
    /// The trace of child `child` before anything is recorded into it.
    fn empty(child: usize) -> Self {
        ChildTrace {
            child,
            draws: [0.0; 2],
            parents: [0; 2],
            cuts: [0; 34],
            crossed: Chromosome::default(),
            mutated: Vec::new(),
            result: Chromosome::default(),
        }
    }
}

/// A generation's breeding with the generation it was bred from: what the generation view
/// shows.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerationTrace {
    /// The generation before (its population, fitness and the wheel over it).
    pub prev: Generation,
    /// How the generation was bred from it.
    pub trace: BreedTrace,
}

/// How one generation was bred from the one before.
#[derive(Clone, Debug, PartialEq)]
pub struct BreedTrace {
    /// The generation bred.
    pub generation: u32,
    /// The previous generation's best (lowest index on a tie), carried over as index 0.
    pub elite: usize,
    /// The roulette wheel's size: the sum of the previous generation's fitness, each
    /// clamped at 0.
    pub wheel_total: f64,
    /// Mutation rate of the gait bits.
    pub gait_rate: f64,
    /// Mutation rate of the other bits (set by whether the previous generation had a
    /// success).
    pub other_rate: f64,
    /// The children asked for, in the order asked.
    pub children: Vec<ChildTrace>,
}
