//! A run folder's history (`lineage.csv`, `morphology.csv`) is what the run did: the
//! recorded parents are the GA's own picks, the morphology rows count the populations, the
//! genealogy bred again from the parents is the run's, the files do not depend on threads
//! or on resuming, an older folder without them gets the same history by evolving again,
//! and a 512-generation run of 256 keeps its history within 1 MB.

mod common;

use std::path::{Path, PathBuf};

use hexevo::experiment::history::{self, Source, LINEAGE_FILE, MORPHOLOGY_FILE};
use hexevo::experiment::lineage::{resolve, Lineage};
use hexevo::experiment::run::{problem, Runner};
use hexevo::experiment::{load_environment, ExperimentConfig, RunDir};
use hexevo::ga::{Individual, Morphology};

use common::cli::hexevo;

/// A small run's config: `population` individuals, `generations` generations.
fn small_config(dir: &Path, population: u32, generations: u32, elite: &str) -> PathBuf {
    let p = dir.join("small.toml");
    std::fs::write(
        &p,
        format!(
            "[ga]\npopulation = {population}\ngenerations = {generations}\nelite = \"{elite}\"\n[trial]\ntrials = 2\n"
        ),
    )
    .unwrap();
    p
}

fn evolve(out: &Path, config: &Path, extra: &[&str]) {
    let cfg = config.to_str().unwrap();
    let mut args = vec!["--env", "central-mountain", "--seed", "7", "--config", cfg];
    args.extend_from_slice(extra);
    common::run::evolve(out, &args);
}

/// `hexevo evolve --resume DIR --generations N`, to success.
fn resume(dir: &Path, generations: u32) {
    hexevo()
        .args(["evolve", "--resume"])
        .arg(dir)
        .args(["--generations", &generations.to_string()])
        .assert()
        .success();
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn recorded_parents_are_the_gas_picks_and_the_morphology_counts_the_population() {
    let tmp = tempfile::tempdir().unwrap();
    for elite in ["reevaluate", "keep"] {
        let cfg = small_config(tmp.path(), 24, 6, elite);
        let run = tmp.path().join(format!("run-{elite}"));
        evolve(&run, &cfg, &[]);
        let rd = RunDir::open(&run).unwrap();
        let p = problem(&rd.inputs().unwrap()).unwrap();
        let records =
            history::parse_lineage(&read(&run.join(LINEAGE_FILE)), "lineage.csv", 24).unwrap();
        assert_eq!(records.len(), 6);
        assert!(records[0].parents.is_empty(), "generation 0 is random");
        for g in 1..6u32 {
            let t = p.trace_generation(g).unwrap();
            let traced: Vec<[u32; 2]> = t
                .trace
                .children
                .iter()
                .map(|c| [c.parents[0] as u32, c.parents[1] as u32])
                .collect();
            assert_eq!(
                records[g as usize].parents, traced,
                "{elite}: generation {g}"
            );
            assert_eq!(
                records[g as usize - 1].best as usize,
                t.trace.elite,
                "{elite}: the best of generation {} is the elite of {g}",
                g - 1
            );
        }
        // The last row counts the checkpoint's population.
        let ck = rd.checkpoint().unwrap().unwrap();
        let rows = history::parse_morphology(&read(&run.join(MORPHOLOGY_FILE)), "m", 24).unwrap();
        let mut want = Morphology::of(&ck.population);
        want.diversity = format!("{:.3}", want.diversity).parse().unwrap();
        assert_eq!(rows.last().unwrap().morphology, want, "{elite}");
        assert_eq!(rows.last().unwrap().generation, ck.generation);
        // The genealogy bred again from the parents is every population of the run.
        let h = history::read_dir(&rd, &mut |_, _| panic!("nothing to recompute")).unwrap();
        assert!(!h.recomputed);
        assert_eq!(h.pedigree.population(5), &ck.population[..], "{elite}");
        for g in 0..6 {
            assert_eq!(h.pedigree.population(g), &p.regenerate(g).population[..]);
        }
    }
}

#[test]
fn history_files_do_not_depend_on_threads_or_resuming() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = small_config(tmp.path(), 20, 8, "reevaluate");
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    let resumed = tmp.path().join("resumed");
    evolve(&one, &cfg, &["--threads", "1"]);
    evolve(&two, &cfg, &["--threads", "2"]);
    evolve(&resumed, &cfg, &["--generations", "3"]);
    // A torn last row (a kill in the middle of an append) is dropped on resume.
    for f in [LINEAGE_FILE, MORPHOLOGY_FILE] {
        use std::io::Write;
        let mut file = std::fs::OpenOptions::new()
            .append(true)
            .open(resumed.join(f))
            .unwrap();
        file.write_all(b"3,1,0a").unwrap();
    }
    resume(&resumed, 8);
    for f in [LINEAGE_FILE, MORPHOLOGY_FILE, "generations.csv"] {
        let a = read(&one.join(f));
        assert_eq!(a, read(&two.join(f)), "{f}: 1 thread against 2");
        assert_eq!(
            a,
            read(&resumed.join(f)),
            "{f}: resumed against uninterrupted"
        );
        assert_eq!(a.lines().count(), 9, "{f}: header and 8 rows");
    }
}

#[test]
fn a_run_in_memory_writes_the_history_the_cli_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg_path = small_config(tmp.path(), 16, 4, "reevaluate");
    let run = tmp.path().join("cli");
    evolve(&run, &cfg_path, &[]);
    let inputs = RunDir::open(&run).unwrap().inputs().unwrap();
    let mut r = Runner::in_memory(&inputs.config, &inputs.env).unwrap();
    // Sliced like a page: a few individuals at a time.
    while !r.finished() {
        r.step_slice(5).unwrap();
    }
    let files = r.files().unwrap();
    for f in [LINEAGE_FILE, MORPHOLOGY_FILE] {
        assert_eq!(files.get(f).unwrap(), read(&run.join(f)), "{f}");
    }
    let h = history::read(&Source::Files(files), &mut |_, _| {}).unwrap();
    assert_eq!(h.pedigree.generations(), 4);
}

#[test]
fn an_older_folder_without_history_resumes_as_before_and_its_history_is_evolved_again() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = small_config(tmp.path(), 20, 6, "keep");
    let with = tmp.path().join("with");
    let old = tmp.path().join("old");
    evolve(&with, &cfg, &[]);
    evolve(&old, &cfg, &["--generations", "4"]);
    for f in [LINEAGE_FILE, MORPHOLOGY_FILE] {
        std::fs::remove_file(old.join(f)).unwrap();
    }
    resume(&old, 6);
    assert!(
        !old.join(LINEAGE_FILE).exists(),
        "an older folder is not given half a history"
    );
    assert_eq!(
        read(&old.join("generations.csv")),
        read(&with.join("generations.csv"))
    );

    let recorded = history::read_dir(&RunDir::open(&with).unwrap(), &mut |_, _| {}).unwrap();
    let mut seen = Vec::new();
    let again = history::read_dir(&RunDir::open(&old).unwrap(), &mut |d, of| {
        seen.push((d, of))
    })
    .unwrap();
    assert!(again.recomputed && !recorded.recomputed);
    assert_eq!(
        seen.last(),
        Some(&(6, 6)),
        "progress up to the last generation"
    );
    assert_eq!(again.lineage, recorded.lineage);
    assert_eq!(again.morphology, recorded.morphology);
    for who in [
        resolve(&recorded.pedigree, None, None).unwrap(),
        Individual {
            generation: 4,
            index: 11,
        },
    ] {
        let (a, b) = (Lineage::of(&recorded, who), Lineage::of(&again, who));
        assert_eq!(a.line, b.line);
        assert_eq!(a.sensor_origins, b.sensor_origins);
        assert_eq!(a.key_steps, b.key_steps);
    }

    // The CLI says it evolves the run again, then gives the same lineage.
    let json = |dir: &Path| {
        let out = hexevo()
            .args(["lineage", "--json", "--run"])
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("recomputed");
        (v, String::from_utf8_lossy(&out.stderr).to_string())
    };
    let (a, quiet) = json(&with);
    let (b, said) = json(&old);
    assert_eq!(a, b);
    assert!(quiet.is_empty(), "{quiet}");
    assert!(
        said.contains("evolving it again from generation 0"),
        "{said}"
    );
}

#[test]
fn a_tampered_lineage_is_refused_naming_the_file_and_generation() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = small_config(tmp.path(), 20, 4, "reevaluate");
    let run = tmp.path().join("run");
    evolve(&run, &cfg, &[]);
    let path = run.join(LINEAGE_FILE);
    let text = read(&path);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // Generation 2's first child gets other parents.
    let row = &mut lines[3];
    let (head, hex) = row.rsplit_once(',').unwrap();
    let swapped: String = hex[2..4].to_string() + &hex[..2] + &hex[4..];
    let changed = if swapped == hex {
        "0000".to_string() + &hex[4..]
    } else {
        swapped
    };
    *row = format!("{head},{changed}");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let out = hexevo()
        .args(["lineage", "--run"])
        .arg(&run)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("lineage.csv") && err.contains("generation 2"),
        "{err}"
    );
}

#[test]
fn lineage_json_follows_the_line_back_to_generation_0() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = small_config(tmp.path(), 24, 8, "reevaluate");
    let run = tmp.path().join("run");
    evolve(&run, &cfg, &[]);
    let out = hexevo()
        .args([
            "lineage",
            "--json",
            "--generation",
            "6",
            "--individual",
            "5",
            "--run",
        ])
        .arg(&run)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let line = v["line"].as_array().unwrap();
    assert_eq!(line.len(), 7, "generations 0..=6");
    assert_eq!(line[6]["individual"]["index"], 5);
    for (g, s) in line.iter().enumerate() {
        assert_eq!(s["individual"]["generation"], g as u64);
        if g > 0 {
            // Each step descends from the one before.
            let parents: Vec<u64> = s["parents"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p.as_u64().unwrap())
                .collect();
            let from = s["from"].as_u64().unwrap();
            assert!(parents.contains(&from));
            assert_eq!(from, line[g - 1]["individual"]["index"].as_u64().unwrap());
        }
    }
    let design = hexevo::ga::Chromosome::parse(line[6]["chromosome"].as_str().unwrap()).unwrap();
    let origins = v["sensor_origins"].as_array().unwrap();
    assert_eq!(origins.len() as u32, design.sensors_on());
    for o in origins {
        let carriers = o["carriers"].as_array().unwrap();
        assert_eq!(carriers.last().unwrap()["generation"], 6);
        assert_eq!(carriers[0], o["origin"]);
        assert_eq!(
            o["how"] == "initial",
            o["origin"]["generation"] == 0 && o["how"] != "mutation"
        );
    }
    // Out of range: one line, exit 2.
    for (flag, value, needle) in [
        ("--generation", "8", "expected 0..=7"),
        ("--individual", "24", "expected 0..=23"),
    ] {
        let out = hexevo()
            .args(["lineage", flag, value, "--run"])
            .arg(&run)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{err}");
    }
}

#[test]
fn a_full_run_keeps_its_history_within_1_mb() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    // The shipped config: 512 generations of 256.
    common::run::evolve(&run, &["--env", "central-mountain", "--seed", "1"]);
    let cfg = ExperimentConfig::shipped();
    assert_eq!((cfg.ga.population, cfg.ga.generations), (256, 512));
    let size: u64 = [LINEAGE_FILE, MORPHOLOGY_FILE]
        .iter()
        .map(|f| std::fs::metadata(run.join(f)).unwrap().len())
        .sum();
    assert!(size <= 1_000_000, "history of a full run: {size} bytes");
    let _ = load_environment("central-mountain", &cfg).unwrap();
}
