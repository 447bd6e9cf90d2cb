//! A run folder's history: `lineage.csv` (who bred whom) and `morphology.csv` (what the
//! population's bodies looked like), one row per generation each, appended like
//! `generations.csv` (README, "Contracts").
//!
//! `lineage.csv`: `generation,best,parents`. `best` is the generation's best individual
//! (lowest index on a tie; the next generation's elite, individual 0). `parents` holds the
//! two parents of individuals 1, 2, ... N-1 in order, first parent then second, each a
//! fixed-width lowercase hexadecimal index into the generation before (width: the hex
//! digits of N-1, 2 for 256 individuals), all run together; empty for generation 0.
//! Hexadecimal without separators is what keeps a 512-generation run of 256 individuals
//! near 0.5 MB; the crossover cuts and mutated bits are not stored because they are keyed
//! draws that [`Pedigree::breed`] makes again exactly.
//!
//! `morphology.csv`: `generation,diversity`, then `on_S` (individuals with sensor S on),
//! `angle_S_B` (of those, the ones whose angle is in bin B of 22.5 degrees), `range_S_B`
//! for the light slots 4..11 (range gene in bin B of 4 genes), `gait_R,gait_R_count` (the
//! gait most individuals that can fire rule R use, and how many). Diversity is the mean
//! pairwise Hamming distance in bits, written with 3 decimals.
//!
//! A folder written before these files existed has neither; [`recompute`] evolves such a
//! run again from generation 0 (deterministic, so the same parents) to give the same rows.

use super::run::{RunDir, RunFiles, RunInputs};
use crate::error::{Error, Result};
use crate::ga::lineage::LineageRecord;
use crate::ga::morphology::Morphology;
use crate::ga::{Chromosome, Generation, Pedigree, Problem};
mod rows;

use rows::complete_rows;
pub use rows::{
    lineage_row, morphology_header, morphology_row, parse_lineage, parse_morphology, pooled,
    rows_of, MorphologyRow, LINEAGE_FILE, LINEAGE_HEADER, MORPHOLOGY_FILE,
};

/// A run's history, read from its folder or made again.
#[derive(Clone, Debug)]
pub struct History {
    /// Who bred whom, generation by generation.
    pub lineage: Vec<LineageRecord>,
    /// The morphology of each generation.
    pub morphology: Vec<MorphologyRow>,
    /// Whether the folder had no history files and it was made again by evolving the run
    /// from generation 0.
    pub recomputed: bool,
    /// The genealogy bred again from `lineage` and checked against `generations.csv`.
    pub pedigree: Pedigree,
}

/// The files of a run a history is read from: on disk or a page's copy.
pub enum Source<'a> {
    /// A run folder.
    Dir(&'a RunDir),
    /// A run's files in memory.
    Files(&'a RunFiles),
}

impl Source<'_> {
    fn text(&self, name: &str) -> Result<Option<String>> {
        match self {
            Source::Dir(d) => {
                let p = d.file(name);
                match std::fs::read_to_string(&p) {
                    Ok(t) => Ok(Some(t)),
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
                    Err(e) => Err(Error::io(&p, e)),
                }
            }
            Source::Files(f) => Ok(f.get(name).map(str::to_string)),
        }
    }

    fn origin(&self, name: &str) -> String {
        match self {
            Source::Dir(d) => d.file(name).display().to_string(),
            Source::Files(_) => name.to_string(),
        }
    }

    fn inputs(&self) -> Result<RunInputs> {
        match self {
            Source::Dir(d) => d.inputs(),
            Source::Files(f) => f.inputs(),
        }
    }
}

/// What `generations.csv` says that the genealogy needs: per generation, the best
/// chromosome and the mutation rate it set for the next.
fn generation_rows(text: &str, origin: &str) -> Result<(Vec<Chromosome>, Vec<f64>)> {
    let mut bests = Vec::new();
    let mut rates = Vec::new();
    for (line_no, line) in complete_rows(text) {
        let bad = || Error::input(format!("{origin}:{line_no}: malformed row"));
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 9 {
            return Err(bad());
        }
        rates.push(f[5].parse::<f64>().map_err(|_| bad())?);
        bests.push(Chromosome::parse(f[8]).map_err(|_| bad())?);
    }
    Ok((bests, rates))
}

/// Reads a run's history from `source`, checked against its `generations.csv`, up to the
/// generations all three files have; a run without history files is evolved again
/// ([`recompute`]), `progress` told each generation made (`done`, `of`).
pub fn read(source: &Source<'_>, progress: &mut dyn FnMut(u32, u32)) -> Result<History> {
    let inputs = source.inputs()?;
    let problem = super::run::problem(&inputs)?;
    let n = problem.ga.population;
    let gen_text = source
        .text("generations.csv")?
        .ok_or_else(|| Error::input(format!("{}: missing", source.origin("generations.csv"))))?;
    let (mut bests, mut rates) = generation_rows(&gen_text, &source.origin("generations.csv"))?;
    let lineage_text = source.text(LINEAGE_FILE)?;
    let morph_text = source.text(MORPHOLOGY_FILE)?;
    let (mut lineage, mut morphology, recomputed) = match (lineage_text, morph_text) {
        (Some(l), Some(m)) => (
            parse_lineage(&l, &source.origin(LINEAGE_FILE), n)?,
            parse_morphology(&m, &source.origin(MORPHOLOGY_FILE), n)?,
            false,
        ),
        (None, None) => {
            let (l, m) = recompute(&problem, bests.len() as u32, progress);
            (l, m, true)
        }
        (Some(_), None) | (None, Some(_)) => {
            let (has, lacks) = if source.text(LINEAGE_FILE)?.is_some() {
                (LINEAGE_FILE, MORPHOLOGY_FILE)
            } else {
                (MORPHOLOGY_FILE, LINEAGE_FILE)
            };
            return Err(Error::input(format!(
                "{}: the run has {has} but not {lacks}; both or neither",
                source.origin(lacks)
            )));
        }
    };
    // A writer appends lineage, morphology, then generations.csv: keep what all three have.
    let done = bests.len().min(lineage.len()).min(morphology.len());
    bests.truncate(done);
    rates.truncate(done);
    lineage.truncate(done);
    morphology.truncate(done);
    for (g, row) in morphology.iter().enumerate() {
        if row.generation as usize != g {
            return Err(Error::input(format!(
                "{}: row {} is of generation {}, expected {g}",
                source.origin(MORPHOLOGY_FILE),
                g + 2,
                row.generation
            )));
        }
    }
    let pedigree = Pedigree::breed(&problem, lineage.clone(), &rates, &bests)
        .map_err(|m| Error::input(format!("{}: {m}", source.origin(LINEAGE_FILE))))?;
    // Every population bred again must be the one morphology.csv counted: a check of every
    // individual, not only of the best that generations.csv names.
    for row in &morphology {
        let mut m = Morphology::of(pedigree.population(row.generation));
        m.diversity = format!("{:.3}", m.diversity).parse().expect("a number");
        if m != row.morphology {
            return Err(Error::input(format!(
                "{}: generation {}: the recorded parents do not breed the population {} counts",
                source.origin(LINEAGE_FILE),
                row.generation,
                MORPHOLOGY_FILE
            )));
        }
    }
    Ok(History {
        lineage,
        morphology,
        recomputed,
        pedigree,
    })
}

/// Reads the history of the run folder `dir` ([`read`]).
pub fn read_dir(dir: &RunDir, progress: &mut dyn FnMut(u32, u32)) -> Result<History> {
    read(&Source::Dir(dir), progress)
}

/// The history of the first `generations` generations of `problem`'s run, evolved again
/// from generation 0 on the current rayon pool (the run's own parents and populations, bit
/// for bit: every draw is keyed); `progress(done, of)` after each generation.
pub fn recompute(
    problem: &Problem,
    generations: u32,
    progress: &mut dyn FnMut(u32, u32),
) -> (Vec<LineageRecord>, Vec<MorphologyRow>) {
    let mut lineage = Vec::new();
    let mut morphology = Vec::new();
    let mut push = |g: &Generation, parents: Vec<[u32; 2]>| {
        let fitness: Vec<f64> = g.evaluations.iter().map(|e| e.fitness).collect();
        lineage.push(LineageRecord {
            generation: g.index,
            best: crate::ga::evolution::best_index(&fitness) as u32,
            parents,
        });
        let mut m = Morphology::of(&g.population);
        // As written: 3 decimals.
        m.diversity = format!("{:.3}", m.diversity).parse().expect("a number");
        morphology.push(MorphologyRow {
            generation: g.index,
            morphology: m,
        });
    };
    if generations == 0 {
        return (lineage, morphology);
    }
    let mut gen = problem.first_generation();
    push(&gen, Vec::new());
    progress(1, generations);
    while gen.index + 1 < generations {
        let (next, parents) = problem.next_generation_bred(&gen);
        push(&next, parents);
        gen = next;
        progress(gen.index + 1, generations);
    }
    (lineage, morphology)
}

#[cfg(test)]
mod tests {
    use super::rows::hex_width;
    use super::*;
    use crate::sim::sensor::SLOT_COUNT;

    #[test]
    fn hex_width_fits_the_largest_index() {
        assert_eq!(hex_width(1), 1);
        assert_eq!(hex_width(16), 1);
        assert_eq!(hex_width(17), 2);
        assert_eq!(hex_width(256), 2);
        assert_eq!(hex_width(257), 3);
    }

    #[test]
    fn a_lineage_row_reads_back() {
        let parents = vec![[0, 255], [17, 3]];
        let row = lineage_row(4, 9, &parents, 256);
        assert_eq!(row, "4,9,00ff1103");
        let text = format!("{LINEAGE_HEADER}\n{row}\n5,1,00");
        let back = parse_lineage(&text, "lineage.csv", 256).unwrap();
        assert_eq!(back.len(), 1, "a last line without its newline is not read");
        assert_eq!(back[0].parents, parents);
        assert_eq!(back[0].best, 9);
    }

    #[test]
    fn bad_lineage_names_the_line_and_field() {
        let text = format!("{LINEAGE_HEADER}\n0,0,\n1,0,0g01\n");
        let e = parse_lineage(&text, "lineage.csv", 256)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lineage.csv:3: parents: not hexadecimal"), "{e}");
        let e = parse_lineage("x\n", "lineage.csv", 256)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lineage.csv:1: not the header"), "{e}");
    }

    #[test]
    fn pooled_runs_sum_their_counts_and_average_their_diversity() {
        let pop = |k: u64| -> Vec<Chromosome> {
            (0..4u64)
                .map(|i| Chromosome::from_words([(i + k) * 0x9E37_79B9, !(i * k), i << k, k]))
                .collect()
        };
        let row = |k: u64, g: u32| MorphologyRow {
            generation: g,
            morphology: Morphology::of(&pop(k)),
        };
        let a = vec![row(1, 0), row(2, 1)];
        let b = vec![row(3, 0)];
        let p = pooled(&[a.clone(), b.clone()]);
        assert_eq!(p.len(), 1, "only the generations both runs have");
        let (ma, mb) = (&a[0].morphology, &b[0].morphology);
        assert_eq!(p[0].morphology.population, 8);
        for s in 0..SLOT_COUNT {
            assert_eq!(p[0].morphology.on[s], ma.on[s] + mb.on[s]);
            assert_eq!(
                p[0].morphology.share_on(s),
                (ma.share_on(s) + mb.share_on(s)) / 2.0
            );
        }
        assert_eq!(
            p[0].morphology.diversity,
            (ma.diversity + mb.diversity) / 2.0
        );
        assert_eq!(pooled(std::slice::from_ref(&a)), a);
    }

    #[test]
    fn a_morphology_row_reads_back() {
        let pop: Vec<Chromosome> = (0..6u64)
            .map(|i| Chromosome::from_words([i.wrapping_mul(0x9E37_79B9_7F4A_7C15), !i, i << 7, i]))
            .collect();
        let m = Morphology::of(&pop);
        let text = format!("{}\n{}\n", morphology_header(), morphology_row(3, &m));
        let back = parse_morphology(&text, "morphology.csv", 6).unwrap();
        let mut want = m.clone();
        want.diversity = format!("{:.3}", m.diversity).parse().unwrap();
        assert_eq!(back[0].generation, 3);
        assert_eq!(back[0].morphology, want);
    }
}
