//! `hexevo study PLAN --quick`: the replication study's whole pipeline for both shipped
//! plans (every stage's sweeps, the claim tests, the bootstrap, the intervals, the report, its
//! CSVs and figures), that every number of the report comes from the runs (perturbing one
//! run's data changes the tables) and that a study folder keeps to its plan.

use std::path::Path;

mod common;
use common::cli::hexevo;
use common::replication::{csv_table, mismatches};

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn study(out: &Path) -> String {
    study_of("v1", out)
}

fn study_of(plan: &str, out: &Path) -> String {
    let o = hexevo()
        .args(["study", plan, "--quick", "--jobs", "2", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "study --quick failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The rows of `quantities.csv` for one world, environment and quantity: the plain value.
fn quantity(csv: &str, world: &str, env: &str, q: &str) -> String {
    csv.lines()
        .find(|l| {
            let f: Vec<&str> = l.split(',').collect();
            f[0] == world && f[3] == env && f[4] == q
        })
        .unwrap_or_else(|| panic!("no {world} {env} {q} in quantities.csv"))
        .split(',')
        .nth(5)
        .unwrap()
        .to_string()
}

#[test]
fn study_quick_writes_its_report_and_every_number_follows_the_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("study");
    let stdout = study(&out);
    for k in 1..=6 {
        assert!(stdout.contains(&format!("claim {k}: ")), "{stdout}");
    }
    assert!(stdout.contains("calibrated world: "), "{stdout}");

    // Structure: the sections, the claim table of both worlds, the CSVs, the figures.
    let md = read(&out.join("report.md"));
    for section in [
        "## How each claim is tested",
        "## The claims in both worlds",
        "## The quantities behind the claims: defaults",
        "## Sensitivity: which unpublished choices decide the claims",
        "## Calibration",
        "## Learning curves",
        "## Specialisation",
    ] {
        assert!(md.contains(section), "report.md lacks {section:?}");
    }
    for k in 1..=6 {
        assert!(md.contains(&format!("\n| {k} | ")), "claim {k} row");
    }
    let figures: Vec<String> = md
        .match_indices("](figures/")
        .map(|(i, _)| md[i + 2..].split(')').next().unwrap().to_string())
        .collect();
    assert!(figures.len() >= 10, "{figures:?}");
    for f in &figures {
        let (w, h) = image::image_dimensions(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(w >= 600 && h >= 130, "{f}: {w}x{h}");
    }
    let claims = read(&out.join("claims.csv"));
    assert!(claims.starts_with("world,setting,seeds,claim,probability,plain_seeds_1_5\n"));
    // Every screened choice is in the sensitivity table, each with its six probabilities.
    let sens = read(&out.join("sensitivity.csv"));
    for c in [
        "gait_step",
        "gait_turn",
        "gait_noise_s",
        "light_spread",
        "goal_radius",
        "gait_noise_deg",
        "random_two_layout",
        "start_spread",
        "ir_light_x",
        "elite",
        "fitness",
    ] {
        let row = sens
            .lines()
            .find(|l| l.starts_with(&format!("screen,{c},")))
            .unwrap_or_else(|| panic!("{c} missing from sensitivity.csv"));
        assert_eq!(row.split(',').count(), 14, "{row}");
    }
    assert!(
        read(&out.join("calibrated.toml")).contains("[calibrated]")
            || read(&out.join("calibrated.toml")).contains("is the\n# default world")
    );

    // The report's claim probabilities are claims.csv's.
    let p1 = claims
        .lines()
        .find(|l| l.starts_with("defaults,default,1..6,1,"))
        .expect("the defaults' claim 1");
    let p1: f64 = p1.split(',').nth(4).unwrap().parse().unwrap();
    let table = &md[md.find("## The claims in both worlds").unwrap()..];
    let row1 = table.lines().find(|l| l.starts_with("| 1 | ")).unwrap();
    assert!(
        row1.contains(&format!("{:.0}%", 100.0 * p1)),
        "{row1} vs {p1}"
    );

    // Perturb one run: the defaults' central-mountain seed 1 starts from a far lower mean.
    let q0 = read(&out.join("quantities.csv"));
    let before = quantity(&q0, "defaults", "central-mountain", "half_gain_generation");
    let run = out.join("sweeps/default/s1-6/cells/base/central-mountain/seed-1/generations.csv");
    let csv = read(&run);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mi = header
        .iter()
        .position(|h| *h == "mean")
        .expect("a mean column");
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[1].split(',').map(String::from).collect();
    f[mi] = "-1000000".into();
    lines[1] = f.join(",");
    std::fs::write(&run, lines.join("\n") + "\n").unwrap();
    // The study reads a finished sweep from its measures ledger: as is, the edit is unseen;
    // with the ledger removed, the sweep is measured again from its run folders.
    study(&out);
    assert_eq!(
        read(&out.join("quantities.csv")),
        q0,
        "a ledgered sweep is not re-read"
    );
    std::fs::remove_file(out.join("measures/default/s1-6.json")).unwrap();
    study(&out);
    let q1 = read(&out.join("quantities.csv"));
    let after = quantity(&q1, "defaults", "central-mountain", "half_gain_generation");
    assert_ne!(
        before, after,
        "the half-gain generation follows generation 0's mean"
    );
    assert_eq!(
        quantity(&q0, "defaults", "double-ridge", "half_gain_generation"),
        quantity(&q1, "defaults", "double-ridge", "half_gain_generation"),
        "another environment's runs are untouched"
    );
    assert_ne!(
        read(&out.join("report.md")),
        md,
        "the report's tables change with it"
    );

    // Another plan in the same folder is refused, nothing written.
    let other = tmp.path().join("other.toml");
    std::fs::write(
        &other,
        read(Path::new("assets/studies/v1.toml")).replace("seeds = 20", "seeds = 21"),
    )
    .unwrap();
    let listing = || {
        let mut v: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        v.sort();
        v
    };
    let before = listing();
    let o = hexevo()
        .args(["study", "--quick", "--out"])
        .arg(&out)
        .arg(&other)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("another plan") && err.lines().count() == 1,
        "{err}"
    );
    assert_eq!(listing(), before, "nothing written");
    assert_eq!(
        read(&out.join("plan.toml")),
        read(Path::new("assets/studies/v1.toml"))
    );
}

#[test]
fn study_v2_quick_runs_every_stage_with_intervals_and_valid_data() {
    use sha2::Digest;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v2");
    let stdout = study_of("v2", &out);
    assert!(stdout.contains("confirmation default: "), "{stdout}");
    assert!(stdout.contains("winner: "), "{stdout}");

    let md = read(&out.join("report.md"));
    let plan_text = read(Path::new("assets/studies/v2.toml"));
    let sha = format!("{:x}", sha2::Sha256::digest(plan_text.as_bytes()));
    assert!(md.contains(&sha), "the report states the plan's SHA-256");
    assert_eq!(read(&out.join("plan.toml")), plan_text);
    for section in [
        "## Findings: the confirmation",
        "## How each claim is tested",
        "## The selection",
        "## The search (screen",
        "## Sensitivity (screen",
    ] {
        assert!(md.contains(section), "report.md lacks {section:?}");
    }

    // Its figures: the confirmation's claims with intervals, and a true learning curve per
    // confirmation world.
    let figures: Vec<String> = md
        .match_indices("](figures/")
        .map(|(i, _)| md[i + 2..].split(')').next().unwrap().to_string())
        .collect();
    assert!(
        figures.contains(&"figures/claims.png".to_string()),
        "{figures:?}"
    );
    assert!(
        figures
            .iter()
            .filter(|f| f.contains("true-curves-"))
            .count()
            >= 2,
        "{figures:?}"
    );
    for f in &figures {
        let (w, h) = image::image_dimensions(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(w >= 1000 && h >= 700, "{f}: {w}x{h}");
    }

    // Every table is valid CSV; every confirmation probability in the report is claims.csv's,
    // with its interval.
    for f in [
        "claims.csv",
        "quantities.csv",
        "sensitivity.csv",
        "search.csv",
    ] {
        let (h, rows) = csv_table(&out.join(f));
        assert!(!rows.is_empty(), "{f} has rows");
        assert!(rows.iter().all(|r| r.len() == h.len()), "{f}");
    }
    let (h, rows) = csv_table(&out.join("claims.csv"));
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let conf: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[col("stage")] == "confirmation")
        .collect();
    assert!(
        conf.len() >= 12,
        "the default and the origin, six claims each"
    );
    let findings = &md[md.find("## Findings").unwrap()..md.find("## How each claim").unwrap()];
    for r in &conf {
        let p: f64 = r[col("probability")].parse().unwrap();
        let (lo, hi): (f64, f64) = (
            r[col("lo95")].parse().unwrap(),
            r[col("hi95")].parse().unwrap(),
        );
        assert!(lo <= hi, "{r:?}");
        let text = format!("{:.0}% [{:.0}%, {:.0}%]", 100.0 * p, 100.0 * lo, 100.0 * hi);
        assert!(findings.contains(&text), "{text} not in the findings");
    }
    // Every stage is there, and no seed serves two stages.
    for stage in ["screen", "rung 0", "rung 1", "selection", "confirmation"] {
        assert!(rows.iter().any(|r| r[col("stage")] == stage), "{stage}");
    }
    let family = |stage: &str| match stage {
        "selection" | "confirmation" => stage.to_string(),
        _ => "search".to_string(),
    };
    let labels = |f: &str| -> std::collections::BTreeSet<String> {
        rows.iter()
            .filter(|r| family(&r[col("stage")]) == f)
            .map(|r| r[col("seeds")].clone())
            .collect()
    };
    let (search, selection, confirmation) = (
        labels("search"),
        labels("selection"),
        labels("confirmation"),
    );
    assert!(search.is_disjoint(&selection) && search.is_disjoint(&confirmation));
    assert!(selection.is_disjoint(&confirmation));

    // The layout the rule picked is kept; a binary that picks another is refused.
    let layout = out.join("layout.toml");
    let kept = read(&layout);
    assert!(kept.contains("random_two_layout = 21"), "{kept}");
    std::fs::write(&layout, kept.replace("= 21", "= 22")).unwrap();
    let o = hexevo()
        .args(["study", "v2", "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("layout rule picks seed 21") && err.trim_end().lines().count() == 1,
        "{err}"
    );
    std::fs::write(&layout, kept).unwrap();

    // The study is made again from its ledgers alone: without the run folders, the same
    // report and data.
    let data: Vec<String> = ["report.md", "claims.csv", "search.csv"]
        .iter()
        .map(|f| read(&out.join(f)))
        .collect();
    std::fs::remove_dir_all(out.join("sweeps")).unwrap();
    study_of("v2", &out);
    for (f, before) in ["report.md", "claims.csv", "search.csv"].iter().zip(&data) {
        assert_eq!(&read(&out.join(f)), before, "{f} from the ledgers");
    }

    // A ledger's numbers are what the report reads: every confirmation run of the default
    // loses its sensors, and claim 4's tables follow.
    let quantities = read(&out.join("quantities.csv"));
    let ledger = out.join("measures/default/s301-302.json");
    let mut l: serde_json::Value = serde_json::from_str(&read(&ledger)).unwrap();
    for r in l["runs"].as_array_mut().unwrap() {
        r["sensors_on"] = serde_json::json!(0);
        r["own_success"] = serde_json::json!(1.0);
    }
    std::fs::write(&ledger, l.to_string()).unwrap();
    study_of("v2", &out);
    assert_ne!(
        read(&out.join("quantities.csv")),
        quantities,
        "the quantities follow the ledger"
    );

    // --docs: the report beside its data, and every number the report quotes is the data's.
    let docs = tmp.path().join("docs");
    let o = hexevo()
        .args(["study", "v2", "--quick", "--out"])
        .arg(&out)
        .arg("--docs")
        .arg(docs.join("replication.md"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = read(&docs.join("replication.md"));
    for f in hexevo::experiment::study::search_report::DATA_FILES {
        assert!(
            docs.join("replication").join(f).is_file(),
            "docs/replication/{f}"
        );
    }
    assert_eq!(
        mismatches(&md, &docs.join("replication")),
        Vec::<String>::new()
    );
    // The check sees a number that is not the data's.
    let (_, rows) = common::replication::md_table(&md, "## Findings", "| # | claim |");
    let cell = rows[3][2].replace("**", "").replace(" (robust)", "");
    let edited = md.replacen(&cell, "99% [98%, 100%]", 1);
    assert!(
        !mismatches(&edited, &docs.join("replication")).is_empty(),
        "an edited cell is caught"
    );
}
