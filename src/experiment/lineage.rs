//! The lineage of one individual of a run, as `hexevo lineage`, the studio's History window
//! and the lesson show it: its line of descent with what changed at each step, each step's
//! training fitness, and where each of its sensors came from (docs in [`crate::ga::lineage`]).

use serde::Serialize;

use super::history::History;
use crate::error::{Error, Result};
use crate::ga::lineage::{changes, field_name, slot_name, Birth, Change, FieldSources};
use crate::ga::{ElitePolicy, Individual, Pedigree};

/// One individual of the line of descent.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    /// Who.
    pub individual: Individual,
    /// `random` (generation 0), `elite` (copied from the generation before) or `bred`.
    pub birth: &'static str,
    /// Its parents (none, one, or two: first and second).
    pub parents: Vec<u32>,
    /// The parent it descends from on the line (the one before it on the line).
    pub from: Option<u32>,
    /// Its chromosome, as `best.txt` writes one.
    pub chromosome: String,
    /// Its sensors, `kind#slot`, in slot order.
    pub sensors: Vec<String>,
    /// What changed from the step before on the line.
    pub changes: Vec<Change>,
    /// The same as short texts.
    pub change_labels: Vec<String>,
    /// For a bred step, the fields it took from the parent not on the line (named as
    /// `angle uv#8`, `gait 3`), where that parent's value differs.
    pub from_other_parent: Vec<String>,
    /// Bits mutation flipped in it.
    pub mutated_bits: Vec<usize>,
}

/// A step of the line that changed the design, with its training fitness.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeyStep {
    /// Index into [`Lineage::line`].
    pub at: usize,
    /// Mean training fitness of the individual (what selection saw).
    pub fitness: f64,
    /// Its successful training trials.
    pub successes: u32,
    /// Its training trials.
    pub trials: u32,
}

/// Where one sensor came from, for people.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Origin {
    /// `kind#slot`.
    pub sensor: String,
    /// Slot 0..11.
    pub slot: usize,
    /// The individual in which it got its state.
    pub origin: Individual,
    /// `mutation` (switched on by mutation there) or `initial` (on at random in
    /// generation 0).
    pub how: &'static str,
    /// Its carriers, one per generation from the origin to the individual asked about.
    pub carriers: Vec<Individual>,
}

/// The lineage of one individual.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lineage {
    /// Who was asked about.
    pub individual: Individual,
    /// Its line of descent, generation 0 first.
    pub line: Vec<Step>,
    /// The steps that changed the design (and the first and last), with fitness.
    pub key_steps: Vec<KeyStep>,
    /// Where each of its sensors came from, in slot order.
    pub sensor_origins: Vec<Origin>,
    /// Whether the history was made again by evolving the run (a folder older than its
    /// history files).
    pub recomputed: bool,
}

/// The individual a `--generation G --individual I` pair names, checked against the run:
/// the last generation without `G`, its best without `I`.
pub fn resolve(p: &Pedigree, generation: Option<u32>, index: Option<u32>) -> Result<Individual> {
    let done = p.generations();
    if done == 0 {
        return Err(Error::input(
            "the run has no generation evaluated yet: nothing has a lineage",
        ));
    }
    let g = generation.unwrap_or(done - 1);
    if g >= done {
        return Err(Error::input(format!(
            "--generation {g}: expected 0..={} (the run has {done} generations done)",
            done - 1
        )));
    }
    let who = match index {
        None => p.best(g),
        Some(i) => Individual {
            generation: g,
            index: i,
        },
    };
    if !p.contains(who) {
        return Err(Error::input(format!(
            "--individual {}: expected 0..={} (the population size less one)",
            who.index,
            p.population(g).len() - 1
        )));
    }
    Ok(who)
}

/// The training fitness of `who` as the run computed it: its own trials, or under
/// [`ElitePolicy::Keep`] for an elite, those of the individual it was copied from.
pub fn training_fitness(p: &Pedigree, who: Individual) -> crate::ga::Evaluation {
    let mut at = who;
    if p.problem().ga.elite == ElitePolicy::Keep {
        while at.index == 0 && at.generation > 0 {
            at = p.best(at.generation - 1);
        }
    }
    p.problem()
        .evaluate_one(at.generation, at.index as usize, &p.chromosome(at))
}

impl Lineage {
    /// The lineage of `who` in `history`.
    pub fn of(history: &History, who: Individual) -> Lineage {
        let p = &history.pedigree;
        let chain = p.line_of_descent(who);
        let mut line: Vec<Step> = Vec::with_capacity(chain.len());
        for (k, &at) in chain.iter().enumerate() {
            let c = p.chromosome(at);
            let before = k.checked_sub(1).map(|j| chain[j]);
            let (birth, mutated, other) = match p.birth(at) {
                Birth::Random => ("random", Vec::new(), Vec::new()),
                Birth::Elite(_) => ("elite", Vec::new(), Vec::new()),
                Birth::Bred(t) => {
                    let [a, b] = t.parents.map(|i| {
                        p.chromosome(Individual {
                            generation: at.generation - 1,
                            index: i as u32,
                        })
                    });
                    let src = FieldSources::of(&t, &a, &b);
                    // The parent on the line is the one before; name the fields the other gave.
                    let line_is_first = before.is_some_and(|b| b.index as usize == t.parents[0]);
                    let other = if line_is_first {
                        src.second
                    } else {
                        src.first
                            .into_iter()
                            .filter(|&f| {
                                let fl = crate::ga::chromosome::fields()[f];
                                a.value(fl.from, fl.to) != b.value(fl.from, fl.to)
                            })
                            .collect()
                    };
                    ("bred", t.mutated.clone(), other)
                }
            };
            let ch = before.map_or_else(Vec::new, |b| changes(&p.chromosome(b), &c));
            line.push(Step {
                individual: at,
                birth,
                parents: p.parents(at).iter().map(|i| i.index).collect(),
                from: before.map(|b| b.index),
                chromosome: c.to_string(),
                sensors: c.decode().sensors_on_names(),
                change_labels: ch.iter().map(Change::label).collect(),
                changes: ch,
                from_other_parent: other.into_iter().map(field_name).collect(),
                mutated_bits: mutated,
            });
        }
        let last = line.len() - 1;
        let key_steps = line
            .iter()
            .enumerate()
            .filter(|(k, s)| *k == 0 || *k == last || !s.changes.is_empty())
            .map(|(k, s)| {
                let e = training_fitness(p, s.individual);
                KeyStep {
                    at: k,
                    fitness: e.fitness,
                    successes: e.successes,
                    trials: p.problem().trials,
                }
            })
            .collect();
        let sensor_origins = p
            .sensor_origins(who)
            .into_iter()
            .map(|o| Origin {
                sensor: slot_name(o.slot),
                slot: o.slot,
                origin: o.origin,
                how: if o.by_mutation { "mutation" } else { "initial" },
                carriers: o.carriers,
            })
            .collect();
        Lineage {
            individual: who,
            line,
            key_steps,
            sensor_origins,
            recomputed: history.recomputed,
        }
    }

    /// The step of the line at generation `g`.
    pub fn step_at(&self, g: u32) -> Option<&Step> {
        self.line.get(g as usize)
    }
}
