//! The repository's documentation checked against the code: nothing points to the unshipped
//! SPEC.md, links to repository files resolve, `docs/model.md`'s bit layout, configuration
//! reference, gait and environment tables equal the code's and the shipped assets', the
//! licence files exist, and the quick start's first command is the committed script.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hexevo::experiment::claims::Verdict;
use hexevo::experiment::config::SHIPPED_ENVIRONMENTS;
use hexevo::experiment::paper::{
    append_figures, write_reports, EnvOutcome, PaperResults, Plan, RunOutcome,
};
use hexevo::experiment::run::CurveRow;
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::chromosome::{fields, FieldKind};
use hexevo::ga::{Chromosome, FreshEvaluation, BITS};

mod common;

const MODEL: &str = "docs/model.md";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// README.md and every `docs/*.md`, as paths relative to the repository root.
fn markdown_files() -> Vec<String> {
    let mut v = vec!["README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    assert!(docs.contains(&MODEL.to_string()), "{MODEL} is missing");
    v.extend(docs);
    v
}

/// Byte offsets of `SPEC` as a whole word (so `SPECIAL` does not count), and of `spec.md` in
/// any case.
fn spec_references(text: &str) -> Vec<String> {
    let mut hits = Vec::new();
    let b = text.as_bytes();
    for (i, _) in text.match_indices("SPEC") {
        let before = i.checked_sub(1).map(|j| b[j]);
        let after = b.get(i + 4).copied();
        let word = |c: Option<u8>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_');
        if !word(before) && !word(after) {
            hits.push(line_of(text, i));
        }
    }
    for (i, _) in text.to_ascii_lowercase().match_indices("spec.md") {
        hits.push(line_of(text, i));
    }
    hits
}

fn line_of(text: &str, offset: usize) -> String {
    let n = text[..offset].matches('\n').count();
    format!(
        "line {}: {}",
        n + 1,
        text.lines().nth(n).unwrap_or("").trim()
    )
}

/// Every file of `dir` (recursively) whose name ends with one of `exts`, relative to the root.
fn files_under(dir: &str, exts: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![root().join(dir)];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if exts.iter().any(|x| p.to_string_lossy().ends_with(x)) {
                out.push(
                    p.strip_prefix(root())
                        .unwrap()
                        .to_string_lossy()
                        .into_owned(),
                );
            }
        }
    }
    out.sort();
    out
}

#[test]
fn no_documentation_refers_to_spec_md() {
    // The rustdoc comments and the shipped config's comments are documentation too.
    let mut files = markdown_files();
    files.extend(files_under("src", &[".rs"]));
    // A committed study plan is a record fixed by its SHA-256 (a study folder refuses any
    // other text), so v2's one mention of the first spec stays as it was committed.
    files.extend(
        files_under("assets", &[".toml"])
            .into_iter()
            .filter(|f| f != "assets/studies/v2.toml"),
    );
    files.extend(
        files_under("tests", &[".rs"])
            .into_iter()
            .filter(|f| f != "tests/docs.rs"),
    );
    for f in files {
        let hits = spec_references(&read(&f));
        assert!(
            hits.is_empty(),
            "{f} refers to SPEC.md, which is not in the repository (point to {MODEL}):\n{}",
            hits.join("\n")
        );
    }
}

/// A small but complete set of results, enough for the report writers to run.
fn tiny_results(cfg: &ExperimentConfig, dir: &Path) -> PaperResults {
    let env = load_environment("central-mountain", cfg).unwrap();
    let best = Chromosome::parse(&"0".repeat(BITS)).unwrap();
    let fresh = FreshEvaluation {
        trials: 10,
        successes: 9,
        success_rate: 0.9,
        mean_steps_to_goal: Some(80.0),
        mean_fitness: 11000.0,
    };
    let curve: Vec<CurveRow> = (0..20)
        .map(|g| CurveRow {
            generation: g,
            best: 10000.0 + g as f64,
            mean: 5000.0 + 100.0 * g as f64,
            min: 0.0,
            successes: g,
            chromosome: best,
        })
        .collect();
    let run = RunOutcome {
        seed: 1,
        dir: dir.join("runs/central-mountain/seed-1"),
        best,
        final_fitness: 10019.0,
        first_success: Some(1),
        fresh,
        curve,
    };
    PaperResults {
        plan: Plan {
            environments: vec![env.name.clone()],
            seeds: vec![1],
            generations: 20,
            population: 8,
            trials: 10,
        },
        envs: vec![EnvOutcome {
            env,
            runs: vec![run],
            best_run: 0,
            transfer: fresh,
            specialisation: vec![fresh],
        }],
        verdict: Verdict {
            holds: [None; 6],
            supplementary: [None; 3],
            quantities: Vec::new(),
        },
        wall_s: 1.0,
    }
}

#[test]
fn report_md_points_to_the_model_documentation_not_spec_md() {
    let cfg = ExperimentConfig::shipped();
    let dir = tempfile::tempdir().unwrap();
    let results = tiny_results(&cfg, dir.path());
    write_reports(&cfg, &results, dir.path()).unwrap();
    append_figures(dir.path(), &["curves.png".to_string()]).unwrap();
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    let hits = spec_references(&report);
    assert!(
        hits.is_empty(),
        "report.md refers to SPEC.md, which is not in the repository:\n{}",
        hits.join("\n")
    );
    assert!(
        report.contains(MODEL),
        "report.md does not point to {MODEL}:\n{report}"
    );
    assert!(root().join(MODEL).is_file());
}

/// The lines of `text` outside fenced code blocks, with inline code spans blanked, so code
/// that looks like a link is not taken for one.
fn prose_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut s = String::with_capacity(line.len());
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
                s.push(' ');
            } else {
                s.push(if in_code { ' ' } else { c });
            }
        }
        out.push((i + 1, s));
    }
    out
}

/// Every inline link or image target `[..](target)` with its line number.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut v = Vec::new();
    for (n, line) in prose_lines(text) {
        let mut rest = line.as_str();
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            match after.find(')') {
                Some(j) => {
                    v.push((n, after[..j].trim().to_string()));
                    rest = &after[j + 1..];
                }
                None => break,
            }
        }
    }
    v
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut v = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            v.push(slug(line.trim_start_matches('#')));
        }
    }
    v
}

#[test]
fn markdown_links_to_repository_files_resolve() {
    let mut problems = Vec::new();
    let mut checked = BTreeMap::new();
    for f in markdown_files() {
        let text = read(&f);
        let base = root().join(&f).parent().unwrap().to_path_buf();
        for (line, target) in link_targets(&text) {
            if target.starts_with("http://")
                || target.starts_with("https://")
                || target.starts_with("mailto:")
            {
                continue;
            }
            *checked.entry(f.clone()).or_insert(0) += 1;
            let (path, anchor) = match target.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (target.as_str(), None),
            };
            let file = if path.is_empty() {
                root().join(&f)
            } else {
                base.join(path)
            };
            if !file.exists() {
                problems.push(format!("{f}:{line}: ({target}): {path} does not exist"));
                continue;
            }
            if let Some(a) = anchor {
                if file.extension().is_some_and(|e| e == "md") {
                    let text = std::fs::read_to_string(&file).unwrap();
                    if !anchors(&text).iter().any(|h| h == a) {
                        problems.push(format!(
                            "{f}:{line}: ({target}): no heading with anchor #{a} in {}",
                            file.display()
                        ));
                    }
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "broken links:\n{}",
        problems.join("\n")
    );
    // The check must have something to check: the README links the model documentation.
    assert!(
        link_targets(&read("README.md"))
            .iter()
            .any(|(_, t)| t == MODEL),
        "README.md does not link {MODEL}"
    );
    assert!(checked.get(MODEL).copied().unwrap_or(0) > 0, "{checked:?}");
}

/// The cells of each row of the markdown table whose header row is exactly `header`, with
/// backticks removed; panics if there is no such table.
fn table(text: &str, header: &str) -> Vec<(usize, Vec<String>)> {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.trim() == header)
        .unwrap_or_else(|| panic!("{MODEL} has no table with the header `{header}`"));
    let mut rows = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(start + 2) {
        let l = l.trim();
        if !l.starts_with('|') {
            break;
        }
        let cells = l
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().replace('`', ""))
            .collect();
        rows.push((i + 1, cells));
    }
    rows
}

fn field_name_and_kind(k: FieldKind) -> (String, &'static str) {
    match k {
        FieldKind::Enable => ("enable".into(), "enable"),
        FieldKind::Angle(s) => (format!("angle-{s}"), "angle"),
        FieldKind::Range(s) => (format!("range-{s}"), "range"),
        FieldKind::Gait(r) => (format!("gait-{r}"), "gait"),
    }
}

#[test]
fn bit_layout_table_matches_the_chromosome_fields() {
    let rows = table(
        &read(MODEL),
        "| index | name | kind | bit offset | width | meaning of values |",
    );
    let code = fields();
    let mut problems = Vec::new();
    if rows.len() != code.len() {
        problems.push(format!(
            "the table has {} rows, src/ga/chromosome.rs fields() has {} fields",
            rows.len(),
            code.len()
        ));
    }
    for (i, (f, (line, cells))) in code.iter().zip(&rows).enumerate() {
        let (name, kind) = field_name_and_kind(f.kind);
        let num = |c: usize| cells.get(c).and_then(|v| v.parse::<usize>().ok());
        let doc = (num(0), cells.get(1), cells.get(2), num(3), num(4));
        let want = (
            Some(i),
            Some(&name),
            Some(&kind.to_string()),
            Some(f.from),
            Some(f.len()),
        );
        if doc != want {
            problems.push(format!(
                "{MODEL}:{line}: field {i} reads (index, name, kind, offset, width) = \
                 ({}, {}, {}, {}, {}), but fields() says ({i}, {name}, {kind}, {}, {})",
                cells.first().map_or("-", |s| s.as_str()),
                cells.get(1).map_or("-", |s| s.as_str()),
                cells.get(2).map_or("-", |s| s.as_str()),
                cells.get(3).map_or("-", |s| s.as_str()),
                cells.get(4).map_or("-", |s| s.as_str()),
                f.from,
                f.len()
            ));
        }
    }
    let total: usize = rows
        .iter()
        .filter_map(|(_, c)| c.get(4).and_then(|w| w.parse::<usize>().ok()))
        .sum();
    if total != BITS {
        problems.push(format!("the table's widths add up to {total}, not {BITS}"));
    }
    assert!(
        problems.is_empty(),
        "{MODEL}'s bit layout disagrees with the code:\n{}",
        problems.join("\n")
    );
}

/// Every leaf of a TOML table as (dotted key, value); arrays are leaves.
fn flatten(prefix: &str, t: &toml::Table, out: &mut BTreeMap<String, toml::Value>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(sub) => flatten(&key, sub, out),
            v => {
                out.insert(key, v.clone());
            }
        }
    }
}

/// The tag (`[paper]`, `[derived]`, `[chosen]`) that opens the comment of each key's line
/// in a TOML file, by dotted key.
fn comment_tags(text: &str) -> BTreeMap<String, String> {
    let mut section = String::new();
    let mut tags = BTreeMap::new();
    for line in text.lines() {
        let l = line.trim();
        if l.starts_with('[') && l.ends_with(']') && !l.contains('=') {
            section = l.trim_matches(|c| c == '[' || c == ']').to_string();
        } else if let (Some((key, _)), Some((_, comment))) = (l.split_once('='), l.split_once('#'))
        {
            let tag = comment.split_whitespace().next().unwrap_or("");
            if ["[paper]", "[derived]", "[chosen]"].contains(&tag) {
                let key = key.trim();
                let full = if section.is_empty() {
                    key.to_string()
                } else {
                    format!("{section}.{key}")
                };
                tags.insert(full, tag.to_string());
            }
        }
    }
    tags
}

#[test]
fn configuration_reference_lists_every_experiment_key_with_its_default_and_tag() {
    let asset = read("assets/experiment.toml");
    let mut keys = BTreeMap::new();
    flatten("", &asset.parse::<toml::Table>().unwrap(), &mut keys);
    let tags = comment_tags(&asset);
    let rows = table(&read(MODEL), "| key | default | tag | meaning |");
    let mut problems = Vec::new();
    let mut documented = BTreeMap::new();
    for (line, cells) in &rows {
        let (key, default, tag) = (&cells[0], &cells[1], &cells[2]);
        if documented.insert(key.clone(), *line).is_some() {
            problems.push(format!("{MODEL}:{line}: `{key}` is listed twice"));
        }
        if !["[paper]", "[derived]", "[chosen]"].contains(&tag.as_str()) {
            problems.push(format!(
                "{MODEL}:{line}: `{key}` has tag {tag:?}, expected [paper], [derived] or [chosen]"
            ));
        }
        let Some(want) = keys.get(key) else {
            problems.push(format!(
                "{MODEL}:{line}: `{key}` is not a key of assets/experiment.toml"
            ));
            continue;
        };
        match format!("v = {default}").parse::<toml::Table>() {
            Ok(t) if t.get("v") == Some(want) => {}
            Ok(t) => problems.push(format!(
                "{MODEL}:{line}: `{key}` = {} but assets/experiment.toml has {want}",
                t["v"]
            )),
            Err(_) => problems.push(format!(
                "{MODEL}:{line}: `{key}`: default {default:?} is not a TOML value"
            )),
        }
        if let Some(t) = tags.get(key) {
            if t != tag {
                problems.push(format!(
                    "{MODEL}:{line}: `{key}` is tagged {tag} but assets/experiment.toml says {t}"
                ));
            }
        }
    }
    for key in keys.keys() {
        if !documented.contains_key(key) {
            problems.push(format!(
                "assets/experiment.toml's `{key}` is missing from {MODEL}'s configuration reference"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn gait_table_matches_assets_gaits_toml() {
    let cfg = ExperimentConfig::shipped();
    let rows = table(&read(MODEL), "| gene | name | s (units) | Δθ (degrees) |");
    let doc: Vec<(String, String, f64, f64)> = rows
        .iter()
        .map(|(line, c)| {
            let num = |i: usize| {
                c[i].parse::<f64>()
                    .unwrap_or_else(|_| panic!("{MODEL}:{line}: {:?} is not a number", c[i]))
            };
            (c[0].clone(), c[1].clone(), num(2), num(3))
        })
        .collect();
    let code: Vec<(String, String, f64, f64)> = cfg
        .gaits
        .iter()
        .enumerate()
        .map(|(i, g)| (i.to_string(), g.name.clone(), g.s, g.dtheta))
        .collect();
    assert_eq!(
        doc, code,
        "{MODEL}'s gait table differs from assets/gaits.toml"
    );
}

#[test]
fn environment_table_matches_the_shipped_layouts() {
    let cfg = ExperimentConfig::shipped();
    let rows = table(
        &read(MODEL),
        "| environment | block centres (x, y) | what it is |",
    );
    let mut doc = BTreeMap::new();
    for (line, c) in &rows {
        let blocks: Vec<[f64; 2]> = if c[1] == "none" {
            Vec::new()
        } else {
            c[1].split(')')
                .map(|p| p.trim().trim_start_matches('('))
                .filter(|p| !p.is_empty())
                .map(|p| {
                    let (x, y) = p
                        .split_once(',')
                        .unwrap_or_else(|| panic!("{MODEL}:{line}: bad centre {p:?}"));
                    [x.trim().parse().unwrap(), y.trim().parse().unwrap()]
                })
                .collect()
        };
        doc.insert(c[0].clone(), blocks);
    }
    let shipped: BTreeMap<String, Vec<[f64; 2]>> = SHIPPED_ENVIRONMENTS
        .iter()
        .map(|(n, _)| (n.to_string(), load_environment(n, &cfg).unwrap().blocks))
        .collect();
    assert_eq!(
        doc, shipped,
        "{MODEL}'s environment table differs from assets/environments/"
    );
}

#[test]
fn licence_files_exist_and_cargo_toml_names_both() {
    let manifest: toml::Table = read("Cargo.toml").parse().unwrap();
    assert_eq!(
        manifest["package"]["license"].as_str(),
        Some("MIT OR Apache-2.0"),
        "Cargo.toml's package.license"
    );
    let mit = read("LICENSE-MIT");
    for needle in [
        "MIT License",
        "Copyright (c) 2026 the hexevo developers",
        "Permission is hereby granted, free of charge, to any person obtaining a copy",
        "THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND",
    ] {
        assert!(mit.contains(needle), "LICENSE-MIT lacks {needle:?}");
    }
    let apache = read("LICENSE-APACHE");
    for needle in [
        "Apache License",
        "Version 2.0, January 2004",
        "TERMS AND CONDITIONS FOR USE, REPRODUCTION, AND DISTRIBUTION",
        "9. Accepting Warranty or Additional Liability.",
        "END OF TERMS AND CONDITIONS",
        "Copyright 2026 the hexevo developers",
    ] {
        assert!(apache.contains(needle), "LICENSE-APACHE lacks {needle:?}");
    }
}

#[test]
fn quick_start_first_command_is_the_committed_studio_script() {
    let readme = read("README.md");
    let quick = &readme[readme
        .find("## Quick start")
        .expect("a Quick start section")..];
    let first_block: String = quick
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("```"))
        .skip(1)
        .take_while(|l| !l.trim_start().starts_with("```"))
        .map(str::trim)
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(
        first_block, "scripts/studio.sh",
        "the quick start's first command"
    );
    let script = root().join("scripts/studio.sh");
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(&script).unwrap().permissions().mode();
    assert!(mode & 0o111 != 0, "scripts/studio.sh is not executable");
    let status = std::process::Command::new("bash")
        .arg("-n")
        .arg(&script)
        .status()
        .unwrap();
    assert!(status.success(), "scripts/studio.sh has a syntax error");
    // What a fresh machine without a display needs for the window.
    let text = read("scripts/studio.sh");
    for needle in [
        "mesa-vulkan-drivers",
        "libvulkan1",
        "xvfb",
        "xauth",
        "libxkbcommon-x11-0",
        "libxcursor1",
        "libxrandr2",
        "libxi6",
        "libx11-xcb1",
        "xvfb-run -a",
        "--screenshot",
        "--exit-after-generations",
    ] {
        assert!(text.contains(needle), "scripts/studio.sh lacks {needle:?}");
    }
}

#[test]
fn claim_table_and_design_rule_equal_the_claim_tests_in_the_code() {
    use hexevo::experiment::claims::{CLAIM_TESTS, DESIGN_RULE};
    let model = read(MODEL);
    let rows = table(&model, "| # | the paper reports | the claim holds when |");
    assert_eq!(rows.len(), CLAIM_TESTS.len(), "{MODEL}: one row per claim");
    for (k, ((line, cells), (reports, holds))) in rows.iter().zip(CLAIM_TESTS).enumerate() {
        let want = [
            (k + 1).to_string(),
            reports.replace('`', ""),
            holds.replace('`', ""),
        ];
        assert_eq!(
            cells,
            &want,
            "{MODEL}:{line}: claim {} differs from CLAIM_TESTS",
            k + 1
        );
    }
    assert!(
        model.contains(&format!("**The environment's design** is {DESIGN_RULE}")),
        "{MODEL}: the environment's design must be said as DESIGN_RULE: {DESIGN_RULE}"
    );
}

/// The shipped replication report (issue 20) quotes its data: every probability and
/// interval of its findings equals `docs/replication/claims.csv`'s confirmation rows, every
/// selection row equals `search.csv`'s, every table in `docs/replication/` reads back as
/// strict CSV, and the README's results table is the report's findings table, cell for cell.
#[test]
fn the_replication_report_quotes_its_data_and_the_readme_quotes_the_report() {
    use common::replication::{csv_table, md_table, mismatches};
    let md = read("docs/replication.md");
    let data = root().join("docs/replication");
    for f in [
        "claims.csv",
        "quantities.csv",
        "sensitivity.csv",
        "search.csv",
        "supplementary.csv",
        "true_curve.csv",
    ] {
        let (h, rows) = csv_table(&data.join(f));
        assert!(
            !h.is_empty() && !rows.is_empty(),
            "docs/replication/{f} is empty"
        );
    }
    assert!(data.join("calibrated.toml").is_file() && data.join("plan.toml").is_file());
    let bad = mismatches(&md, &data);
    assert!(
        bad.is_empty(),
        "docs/replication.md against its data: {bad:#?}"
    );
    let (head, rows) = md_table(&md, "## Findings", "| # | claim |");
    let readme = read("README.md");
    let (rhead, rrows) = md_table(&readme, "## Results", "| # | claim |");
    assert_eq!(rhead, head, "the README's results table's columns");
    assert_eq!(
        rrows, rows,
        "the README's results table against docs/replication.md"
    );
}
