//! How a body was found: a run's genealogy bred again from the parents it recorded, the
//! line of descent of any individual, and where each of its sensors came from.
//!
//! A run records only who bred whom ([`LineageRecord`]: each generation's best and the two
//! parents of every child). That is all the genealogy needs, because everything else about
//! breeding is keyed: the crossover cuts and the mutation draws of child `i` of generation
//! `g` are drawn from streams of (seed, generation, child), and the mutation rate is the one
//! the generation before set (`generations.csv`'s `mutation_rate_next`). So
//! [`Pedigree::breed`] makes every population of the run again, bit for bit, without
//! simulating a single step, and checks itself against the best chromosome the run wrote
//! for each generation.
//!
//! Three readings of "ancestor", each exact:
//! - the *parents* of an individual: the elite (individual 0 of a generation after the
//!   first) has one, the previous generation's best, copied unchanged; every other child
//!   has the two the roulette picked, the first giving each field's bits before its cut,
//!   the second the rest; generation 0 has none (random);
//! - the *line of descent*: from the individual back to generation 0, each step to the
//!   parent its chromosome is closest to (fewest differing bits; the first parent on a
//!   tie): the one chain a person follows to see the body change;
//! - the *origin of a sensor*: its enable bit followed back through the parent that gave
//!   that very bit (the first parent if the bit lies before the enable field's cut, the
//!   second otherwise) to the child in which mutation flipped it on, or to generation 0.

use super::breeding::ChildTrace;
use super::chromosome::{fields, Chromosome, FieldKind};
use super::evolution::Problem;
use crate::sim::sensor::{SensorKind, SLOT_COUNT};

/// What a run recorded about one generation (a row of `lineage.csv`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineageRecord {
    /// Generation number.
    pub generation: u32,
    /// Index of its best individual (lowest index on a tie): the elite of the next one.
    pub best: u32,
    /// The two parents (indices into the generation before) of individuals 1..; empty for
    /// generation 0.
    pub parents: Vec<[u32; 2]>,
}

/// An individual of a run: generation and index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct Individual {
    /// Generation number.
    pub generation: u32,
    /// Index in its generation's population.
    pub index: u32,
}

/// How an individual came to be.
#[derive(Clone, Debug, PartialEq)]
pub enum Birth {
    /// Drawn at random (generation 0).
    Random,
    /// The elite: the previous generation's best, copied unchanged.
    Elite(Individual),
    /// Bred from two parents.
    Bred(Box<ChildTrace>),
}

/// What changed in a design from its parent, field by field, as a person reads it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "change", rename_all = "snake_case")]
pub enum Change {
    /// Sensor `slot` switched on.
    SensorOn {
        /// Slot 0..11.
        slot: usize,
    },
    /// Sensor `slot` switched off.
    SensorOff {
        /// Slot 0..11.
        slot: usize,
    },
    /// The angle of a sensor that is on moved (degrees, 0..359).
    Angle {
        /// Slot.
        slot: usize,
        /// Before.
        from: u16,
        /// After.
        to: u16,
    },
    /// The range gene of a light sensor that is on moved (0..31).
    Range {
        /// Slot 4..11.
        slot: usize,
        /// Before.
        from: u8,
        /// After.
        to: u8,
    },
    /// The gait of a rule that can fire changed (rule 12 is the default rule).
    Gait {
        /// Rule 0..12.
        rule: usize,
        /// Before.
        from: u8,
        /// After.
        to: u8,
    },
}

impl Change {
    /// A short text: `+uv#8`, `-tactile#0`, `ir#5 angle 30->45`, `range uv#9 12->20`,
    /// `rule 3 gait 2->7`.
    pub fn label(&self) -> String {
        match *self {
            Change::SensorOn { slot } => format!("+{}", slot_name(slot)),
            Change::SensorOff { slot } => format!("-{}", slot_name(slot)),
            Change::Angle { slot, from, to } => {
                format!("{} angle {from}->{to}", slot_name(slot))
            }
            Change::Range { slot, from, to } => {
                format!("{} range {from}->{to}", slot_name(slot))
            }
            Change::Gait { rule, from, to } => format!("rule {rule} gait {from}->{to}"),
        }
    }
}

/// `tactile#0`, `ir#5`, `uv#8`: the names `decode` and the design files use.
pub fn slot_name(slot: usize) -> String {
    let kind = match SensorKind::of_slot(slot) {
        SensorKind::Tactile => "tactile",
        SensorKind::Ir => "ir",
        SensorKind::Uv => "uv",
    };
    format!("{kind}#{slot}")
}

/// What differs between `parent` and `child`, decoded: sensors switched, and the angle,
/// range and gait of what the child can use (a sensor it has on; a rule that can fire).
/// The genes of a sensor that is off in the child are latent and left out.
pub fn changes(parent: &Chromosome, child: &Chromosome) -> Vec<Change> {
    let (p, c) = (parent.decode(), child.decode());
    let mut out = Vec::new();
    for slot in 0..SLOT_COUNT {
        let (a, b) = (p.sensors[slot], c.sensors[slot]);
        match (a.enabled, b.enabled) {
            (false, true) => out.push(Change::SensorOn { slot }),
            (true, false) => out.push(Change::SensorOff { slot }),
            _ => {}
        }
        if !b.enabled {
            continue;
        }
        if a.angle_deg != b.angle_deg {
            out.push(Change::Angle {
                slot,
                from: a.angle_deg,
                to: b.angle_deg,
            });
        }
        if a.range_code != b.range_code {
            out.push(Change::Range {
                slot,
                from: a.range_code,
                to: b.range_code,
            });
        }
        if a.gait != b.gait {
            out.push(Change::Gait {
                rule: slot,
                from: a.gait,
                to: b.gait,
            });
        }
    }
    if p.default_gait != c.default_gait {
        out.push(Change::Gait {
            rule: SLOT_COUNT,
            from: p.default_gait,
            to: c.default_gait,
        });
    }
    out
}

/// The name of field `i` of the layout: `enable`, `angle uv#8`, `range ir#5`, `gait 3`.
pub fn field_name(i: usize) -> String {
    match fields()[i].kind {
        FieldKind::Enable => "enable".into(),
        FieldKind::Angle(s) => format!("angle {}", slot_name(s)),
        FieldKind::Range(s) => format!("range {}", slot_name(s)),
        FieldKind::Gait(r) => format!("gait {r}"),
    }
}

/// Where a bred child's fields came from, before mutation.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct FieldSources {
    /// Fields whose bits are the first parent's (or both parents', where they agree).
    pub first: Vec<usize>,
    /// Fields whose bits are the second parent's and not the first's.
    pub second: Vec<usize>,
    /// Fields mixed from both: the first's bits before the cut, the second's from it, equal
    /// to neither whole.
    pub mixed: Vec<usize>,
}

impl FieldSources {
    /// The sources of `t`'s fields, with its parents' chromosomes `a` and `b`.
    pub fn of(t: &ChildTrace, a: &Chromosome, b: &Chromosome) -> FieldSources {
        let mut s = FieldSources::default();
        for (i, f) in fields().iter().enumerate() {
            let v = t.crossed.value(f.from, f.to);
            if v == a.value(f.from, f.to) {
                s.first.push(i);
            } else if v == b.value(f.from, f.to) {
                s.second.push(i);
            } else {
                s.mixed.push(i);
            }
        }
        s
    }
}

/// Where one sensor of an individual came from.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SensorOrigin {
    /// Slot 0..11.
    pub slot: usize,
    /// The individual in which the enable bit got its value: where mutation flipped it on,
    /// or the generation-0 individual that had it on at random.
    pub origin: Individual,
    /// Whether it was switched on by mutation (else it was on in generation 0).
    pub by_mutation: bool,
    /// Every individual that carried that bit, from the origin to the individual asked
    /// about, one per generation.
    pub carriers: Vec<Individual>,
}

/// A run's genealogy: every generation's population bred again from its recorded parents.
#[derive(Clone, Debug)]
pub struct Pedigree {
    problem: Problem,
    records: Vec<LineageRecord>,
    /// The non-gait mutation rate each generation was bred with (index 0 unused).
    rates: Vec<f64>,
    populations: Vec<Vec<Chromosome>>,
}

impl Pedigree {
    /// Breeds `problem`'s run again from `records` (generations 0, 1, ... in order) and
    /// `rates_next` (generation `g`'s `mutation_rate_next`, the rate of breeding `g + 1`),
    /// checking each generation's recorded best against `bests` (the best chromosome
    /// `generations.csv` names for it; as many as records). An error names the generation
    /// and what is wrong.
    pub fn breed(
        problem: &Problem,
        records: Vec<LineageRecord>,
        rates_next: &[f64],
        bests: &[Chromosome],
    ) -> Result<Pedigree, String> {
        let n = problem.ga.population;
        if records.len() != bests.len() || rates_next.len() < records.len() {
            return Err(format!(
                "{} lineage records for {} generations",
                records.len(),
                bests.len()
            ));
        }
        let mut populations: Vec<Vec<Chromosome>> = Vec::with_capacity(records.len());
        let mut rates = vec![0.0];
        for (g, r) in records.iter().enumerate() {
            if r.generation as usize != g {
                return Err(format!(
                    "record {g} is of generation {}, expected {g}",
                    r.generation
                ));
            }
            if r.best as usize >= n {
                return Err(format!(
                    "generation {g}: best {} is not below the population size {n}",
                    r.best
                ));
            }
            let pop = match populations.last() {
                None => {
                    if !r.parents.is_empty() {
                        return Err("generation 0 has parents; it is random".into());
                    }
                    problem.initial_population()
                }
                Some(prev) => {
                    if r.parents.len() + 1 != n {
                        return Err(format!(
                            "generation {g}: {} parent pairs, expected {}",
                            r.parents.len(),
                            n - 1
                        ));
                    }
                    if let Some(p) = r.parents.iter().flatten().find(|&&p| p as usize >= n) {
                        return Err(format!(
                            "generation {g}: parent {p} is not below the population size {n}"
                        ));
                    }
                    let rate = rates_next[g - 1];
                    rates.push(rate);
                    let elite = records[g - 1].best as usize;
                    problem.breed_recorded(prev, g as u32, elite, rate, &r.parents)
                }
            };
            if pop[r.best as usize] != bests[g] {
                return Err(format!(
                    "generation {g}: the recorded parents do not breed the best that \
                     generations.csv names (individual {} differs)",
                    r.best
                ));
            }
            populations.push(pop);
        }
        Ok(Pedigree {
            problem: problem.clone(),
            records,
            rates,
            populations,
        })
    }

    /// Generations in the genealogy.
    pub fn generations(&self) -> u32 {
        self.populations.len() as u32
    }

    /// Generation `g`'s population.
    pub fn population(&self, g: u32) -> &[Chromosome] {
        &self.populations[g as usize]
    }

    /// The records it was bred from.
    pub fn records(&self) -> &[LineageRecord] {
        &self.records
    }

    /// Generation `g`'s best individual.
    pub fn best(&self, g: u32) -> Individual {
        Individual {
            generation: g,
            index: self.records[g as usize].best,
        }
    }

    /// The run's problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// Whether `who` is an individual of the run.
    pub fn contains(&self, who: Individual) -> bool {
        (who.generation as usize) < self.populations.len()
            && (who.index as usize) < self.populations[who.generation as usize].len()
    }

    /// The chromosome of `who`.
    pub fn chromosome(&self, who: Individual) -> Chromosome {
        self.populations[who.generation as usize][who.index as usize]
    }

    /// How `who` came to be, its breeding traced.
    pub fn birth(&self, who: Individual) -> Birth {
        let g = who.generation;
        if g == 0 {
            return Birth::Random;
        }
        let before = g - 1;
        if who.index == 0 {
            return Birth::Elite(self.best(before));
        }
        let parents = self.records[g as usize].parents[who.index as usize - 1];
        Birth::Bred(Box::new(self.problem.trace_recorded_child(
            &self.populations[before as usize],
            g,
            who.index as usize,
            parents,
            self.rates[g as usize],
        )))
    }

    /// The parents of `who` (none, one for the elite, two for a bred child).
    pub fn parents(&self, who: Individual) -> Vec<Individual> {
        let g = who.generation;
        match (g, who.index) {
            (0, _) => Vec::new(),
            (_, 0) => vec![self.best(g - 1)],
            _ => self.records[g as usize].parents[who.index as usize - 1]
                .iter()
                .map(|&index| Individual {
                    generation: g - 1,
                    index,
                })
                .collect(),
        }
    }

    /// The parent of `who` its chromosome is closest to (fewest differing bits, the first
    /// on a tie); `None` in generation 0.
    pub fn main_parent(&self, who: Individual) -> Option<Individual> {
        let c = self.chromosome(who);
        let distance = |p: &Individual| hamming(&self.chromosome(*p), &c);
        let parents = self.parents(who);
        let mut best = *parents.first()?;
        for p in &parents[1..] {
            if distance(p) < distance(&best) {
                best = *p;
            }
        }
        Some(best)
    }

    /// The line of descent of `who`: its main parent, that one's, ... back to generation
    /// 0, listed from generation 0 to `who` (one individual per generation).
    pub fn line_of_descent(&self, who: Individual) -> Vec<Individual> {
        let mut line = vec![who];
        while let Some(p) = self.main_parent(*line.last().expect("not empty")) {
            line.push(p);
        }
        line.reverse();
        line
    }

    /// Where each sensor `who` has on came from, in slot order.
    pub fn sensor_origins(&self, who: Individual) -> Vec<SensorOrigin> {
        let c = self.chromosome(who);
        (0..SLOT_COUNT)
            .filter(|&s| c.bit(s))
            .map(|slot| self.origin_of_bit(who, slot))
            .collect()
    }

    /// The origin of bit `bit` of `who`'s chromosome (an enable bit: its slot).
    fn origin_of_bit(&self, who: Individual, bit: usize) -> SensorOrigin {
        let mut carriers = vec![who];
        let mut at = who;
        let by_mutation = loop {
            match self.birth(at) {
                Birth::Random => break false,
                Birth::Elite(p) => at = p,
                Birth::Bred(t) => {
                    if t.mutated.contains(&bit) {
                        break true;
                    }
                    let field = fields()
                        .iter()
                        .position(|f| (f.from..f.to).contains(&bit))
                        .expect("a bit of the layout");
                    let from_first = bit - fields()[field].from < t.cuts[field];
                    at = Individual {
                        generation: at.generation - 1,
                        index: t.parents[usize::from(!from_first)] as u32,
                    };
                }
            }
            carriers.push(at);
        };
        carriers.reverse();
        SensorOrigin {
            slot: bit,
            origin: carriers[0],
            by_mutation,
            carriers,
        }
    }
}

/// Bits that differ between two chromosomes.
pub fn hamming(a: &Chromosome, b: &Chromosome) -> u32 {
    a.words()
        .iter()
        .zip(b.words())
        .map(|(x, y)| (x ^ y).count_ones())
        .sum()
}
