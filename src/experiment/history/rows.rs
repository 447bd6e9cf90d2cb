//! The two history files' format: their names, headers and rows, written from a
//! generation and parsed back (the columns are in the [history module](super)'s comment).
//! Pure text in and out, apart from the run folder, so that the folder's readers and
//! writers (`experiment::run`) and the history reader both build on it.

use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::ga::lineage::LineageRecord;
use crate::ga::morphology::{Morphology, ANGLE_BINS, LIGHT_SLOTS, RANGE_BINS, RULES};
use crate::ga::{Generation, Problem};
use crate::sim::sensor::SLOT_COUNT;

/// `lineage.csv`.
pub const LINEAGE_FILE: &str = "lineage.csv";
/// `morphology.csv`.
pub const MORPHOLOGY_FILE: &str = "morphology.csv";
/// Header of `lineage.csv`.
pub const LINEAGE_HEADER: &str = "generation,best,parents";

/// Header of `morphology.csv` (see the module docs for its columns).
pub fn morphology_header() -> String {
    let mut h = String::from("generation,diversity");
    for s in 0..SLOT_COUNT {
        let _ = write!(h, ",on_{s}");
    }
    for s in 0..SLOT_COUNT {
        for b in 0..ANGLE_BINS {
            let _ = write!(h, ",angle_{s}_{b}");
        }
    }
    for s in LIGHT_SLOTS {
        for b in 0..RANGE_BINS {
            let _ = write!(h, ",range_{s}_{b}");
        }
    }
    for r in 0..RULES {
        let _ = write!(h, ",gait_{r},gait_{r}_count");
    }
    h
}

/// Hex digits of a parent index in a population of `n`.
pub(super) fn hex_width(n: usize) -> usize {
    let mut w = 1;
    while (n.saturating_sub(1)) >> (4 * w) > 0 {
        w += 1;
    }
    w
}

/// The `lineage.csv` row of generation `g`, whose best is `best` and whose children
/// 1..`n` have `parents` (empty for generation 0).
pub fn lineage_row(g: u32, best: usize, parents: &[[u32; 2]], n: usize) -> String {
    let w = hex_width(n);
    let mut row = String::with_capacity(16 + parents.len() * 2 * w);
    let _ = write!(row, "{g},{best},");
    for p in parents.iter().flatten() {
        let _ = write!(row, "{p:0w$x}");
    }
    row
}

/// The `morphology.csv` row of generation `g`.
pub fn morphology_row(g: u32, m: &Morphology) -> String {
    let mut row = String::with_capacity(800);
    let _ = write!(row, "{g},{:.3}", m.diversity);
    for v in m.on {
        let _ = write!(row, ",{v}");
    }
    for v in m.angles.iter().flatten() {
        let _ = write!(row, ",{v}");
    }
    for v in m.ranges.iter().flatten() {
        let _ = write!(row, ",{v}");
    }
    for (gait, count) in m.gaits {
        let _ = write!(row, ",{gait},{count}");
    }
    row
}

/// The complete (newline-terminated) data lines of a CSV text, after its header.
pub(super) fn complete_rows(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split_inclusive('\n')
        .enumerate()
        .skip(1)
        .filter_map(|(i, l)| l.strip_suffix('\n').map(|l| (i + 1, l)))
}

/// Parses a `lineage.csv` of a run of `n` individuals (from `origin`, named in errors).
pub fn parse_lineage(text: &str, origin: &str, n: usize) -> Result<Vec<LineageRecord>> {
    check_header(text, LINEAGE_HEADER, origin)?;
    let w = hex_width(n);
    let mut out = Vec::new();
    for (line_no, line) in complete_rows(text) {
        let bad = |what: &str| Error::input(format!("{origin}:{line_no}: {what}"));
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 3 {
            return Err(bad("expected 3 fields: generation,best,parents"));
        }
        let generation: u32 = f[0].parse().map_err(|_| bad("generation: not a number"))?;
        let best: u32 = f[1].parse().map_err(|_| bad("best: not an index"))?;
        let hex = f[2].as_bytes();
        if hex.len() % (2 * w) != 0 {
            return Err(bad(&format!(
                "parents: {} characters, not pairs of {w}-digit hexadecimal indices",
                hex.len()
            )));
        }
        let mut parents = Vec::with_capacity(hex.len() / (2 * w));
        for pair in hex.chunks(2 * w) {
            let idx = |s: &[u8]| {
                std::str::from_utf8(s)
                    .ok()
                    .and_then(|s| u32::from_str_radix(s, 16).ok())
                    .ok_or_else(|| bad("parents: not hexadecimal"))
            };
            parents.push([idx(&pair[..w])?, idx(&pair[w..])?]);
        }
        out.push(LineageRecord {
            generation,
            best,
            parents,
        });
    }
    Ok(out)
}

/// One row of `morphology.csv`, read back.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphologyRow {
    /// Generation.
    pub generation: u32,
    /// The summary (its `population` is the run's population size; `diversity` as written,
    /// to 3 decimals).
    pub morphology: Morphology,
}

/// Parses a `morphology.csv` of a run of `n` individuals.
pub fn parse_morphology(text: &str, origin: &str, n: usize) -> Result<Vec<MorphologyRow>> {
    let header = morphology_header();
    check_header(text, &header, origin)?;
    let columns = header.split(',').count();
    let mut out = Vec::new();
    for (line_no, line) in complete_rows(text) {
        let bad = |what: String| Error::input(format!("{origin}:{line_no}: {what}"));
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != columns {
            return Err(bad(format!("{} fields, expected {columns}", f.len())));
        }
        let mut ints = f[2..].iter().enumerate().map(|(i, v)| {
            v.parse::<u32>().map_err(|_| {
                let name = header.split(',').nth(i + 2).unwrap_or("?");
                bad(format!("{name}: {v:?} is not a count"))
            })
        });
        let mut next = || ints.next().expect("counted columns");
        let mut m = Morphology {
            population: n as u32,
            on: [0; SLOT_COUNT],
            angles: [[0; ANGLE_BINS]; SLOT_COUNT],
            ranges: [[0; RANGE_BINS]; 8],
            gaits: [(0, 0); RULES],
            diversity: f[1]
                .parse()
                .map_err(|_| bad(format!("diversity: {:?} is not a number", f[1])))?,
        };
        for v in &mut m.on {
            *v = next()?;
        }
        for v in m.angles.iter_mut().flatten() {
            *v = next()?;
        }
        for v in m.ranges.iter_mut().flatten() {
            *v = next()?;
        }
        for g in &mut m.gaits {
            *g = (next()?.min(15) as u8, next()?);
        }
        out.push(MorphologyRow {
            generation: f[0]
                .parse()
                .map_err(|_| bad("generation: not a number".into()))?,
            morphology: m,
        });
    }
    Ok(out)
}

fn check_header(text: &str, header: &str, origin: &str) -> Result<()> {
    match text.lines().next() {
        Some(h) if h == header => Ok(()),
        _ => Err(Error::input(format!(
            "{origin}:1: not the header this hexevo writes ({})",
            if header.len() > 40 {
                format!("{}...", &header[..40])
            } else {
                header.to_string()
            }
        ))),
    }
}

/// Several runs' morphology pooled generation by generation (a sweep cell's seeds): the
/// counts summed, so a share is the mean share over runs of one population size and an
/// angle bin's share is that of all the runs' carriers together; diversity the mean over
/// runs; the modal gait that of the summed counts' rule (the most common gait of the runs'
/// modal ones, weighted by their counts). Only the generations every run has.
pub fn pooled(runs: &[Vec<MorphologyRow>]) -> Vec<MorphologyRow> {
    let n = runs.iter().map(Vec::len).min().unwrap_or(0);
    (0..n)
        .map(|g| {
            let rows: Vec<&Morphology> = runs.iter().map(|r| &r[g].morphology).collect();
            let mut m = Morphology {
                population: rows.iter().map(|m| m.population).sum(),
                on: [0; SLOT_COUNT],
                angles: [[0; ANGLE_BINS]; SLOT_COUNT],
                ranges: [[0; RANGE_BINS]; 8],
                gaits: [(0, 0); RULES],
                diversity: rows.iter().map(|m| m.diversity).sum::<f64>() / rows.len() as f64,
            };
            for r in &rows {
                for s in 0..SLOT_COUNT {
                    m.on[s] += r.on[s];
                    for b in 0..ANGLE_BINS {
                        m.angles[s][b] += r.angles[s][b];
                    }
                }
                for (acc, v) in m.ranges.iter_mut().zip(&r.ranges) {
                    for (a, x) in acc.iter_mut().zip(v) {
                        *a += x;
                    }
                }
            }
            for rule in 0..RULES {
                let mut votes = [0u32; 16];
                for r in &rows {
                    let (gait, count) = r.gaits[rule];
                    votes[usize::from(gait & 15)] += count;
                }
                let best = (0..16).fold(0, |b, k| if votes[k] > votes[b] { k } else { b });
                m.gaits[rule] = (best as u8, votes[best]);
            }
            MorphologyRow {
                generation: runs[0][g].generation,
                morphology: m,
            }
        })
        .collect()
}

/// The history rows a run writes for an evaluated generation `g` bred with `parents`:
/// its `lineage.csv` row and its `morphology.csv` row.
pub fn rows_of(p: &Problem, g: &Generation, best: usize, parents: &[[u32; 2]]) -> [String; 2] {
    [
        lineage_row(g.index, best, parents, p.ga.population),
        morphology_row(g.index, &Morphology::of(&g.population)),
    ]
}
