//! `hexevo study --quick`: the replication study's whole pipeline (every stage's sweeps,
//! the claim tests, the bootstrap, the report, its CSVs and figures), and that every number
//! of the report comes from the runs: perturbing one run's data changes the tables.

use std::path::Path;

use assert_cmd::Command;

fn hexevo() -> Command {
    let mut c = Command::cargo_bin("hexevo").unwrap();
    c.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    c
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn study(out: &Path) -> String {
    let o = hexevo()
        .args(["study", "--quick", "--jobs", "2", "--out"])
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
    let o = hexevo()
        .args(["study", "--quick", "--seeds", "7", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("another plan") && err.lines().count() == 1,
        "{err}"
    );
}
