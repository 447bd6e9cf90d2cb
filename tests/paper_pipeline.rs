//! The paper pipeline through the library (`experiment::pipeline::run_paper`), without the
//! command line: it writes what `hexevo paper` writes, byte for byte, asks its drawer for
//! the curves of `curves.csv` and each environment's best design, and a drawer that cannot
//! draw scenes gets the curves only and one warning.

mod common;

use std::path::{Path, PathBuf};

use common::cli::hexevo_xdg;
use hexevo::cli::PngFigures;
use hexevo::error::Result;
use hexevo::experiment::pipeline::{
    paper_best_runs, paper_curves, run_paper, ExecHooks, Executor, FigureDrawer, PaperFigure,
    PaperJob, PaperOutcome, Quiet,
};
use hexevo::experiment::ExperimentConfig;

/// Two environments, one seed, three generations: a few seconds.
const TINY: &str = "[paper_experiment.quick]\nenvironments = [\"central-mountain\", \"open\"]\nseeds = [1]\ngenerations = 3\npopulation = 16\ntrials = 5\n";

/// What a drawer was asked to draw: the figure's kind, its file and its data in words.
#[derive(Debug, PartialEq)]
struct Asked {
    file: String,
    what: String,
}

fn describe(f: &PaperFigure<'_>) -> String {
    match f {
        PaperFigure::Curves {
            panels,
            width,
            height,
        } => format!("curves {width}x{height} {panels:?}"),
        PaperFigure::BestDesigns {
            designs,
            seed,
            trials,
            width,
            height,
            ..
        } => {
            let d: Vec<String> = designs
                .iter()
                .map(|d| format!("{} {}", d.env_name, d.chromosome))
                .collect();
            format!("best designs {width}x{height} seed {seed} trials {trials} {d:?}")
        }
        PaperFigure::TwoWorlds {
            design,
            seed,
            trials,
            width,
        } => format!(
            "two worlds {width} seed {seed} trials {trials} {} {}",
            design.env_name, design.chromosome
        ),
    }
}

/// Records every figure asked for, and draws it with `inner` when there is one.
struct Recording {
    inner: Option<PngFigures>,
    asked: Vec<Asked>,
}

impl FigureDrawer for Recording {
    fn scenes_ready(&mut self) -> std::result::Result<(), String> {
        match &mut self.inner {
            Some(d) => d.scenes_ready(),
            None => Err("this drawer draws charts only".into()),
        }
    }
    fn paper(&mut self, figure: &PaperFigure<'_>, out: &Path) -> Result<()> {
        self.asked.push(Asked {
            file: out.file_name().unwrap().to_string_lossy().into_owned(),
            what: describe(figure),
        });
        match &mut self.inner {
            Some(d) => d.paper(figure, out),
            None => Ok(()),
        }
    }
}

/// Collects the notes an execution makes.
#[derive(Default)]
struct Notes(Vec<String>);
impl ExecHooks for Notes {
    fn note(&mut self, line: &str) {
        self.0.push(line.to_string());
    }
}

/// Every file under `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// `report.md` without its wall time, the one thing two executions of a plan differ in.
fn without_wall_time(md: &str) -> String {
    let (head, tail) = md.split_once("Wall time ").expect("a wall time");
    let (_, rest) = tail.split_once(" s.").expect("its unit");
    format!("{head}Wall time ? s.{rest}")
}

#[test]
fn the_paper_pipeline_runs_through_the_library_as_the_cli_runs_it() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg_path = tmp.path().join("tiny.toml");
    std::fs::write(&cfg_path, TINY).unwrap();
    let cfg = ExperimentConfig::load(Some(&cfg_path)).unwrap();
    let (lib, cli) = (tmp.path().join("lib"), tmp.path().join("cli"));

    let mut drawer = Recording {
        inner: Some(PngFigures::default()),
        asked: Vec::new(),
    };
    let job = PaperJob {
        config: &cfg,
        quick: true,
        out: &lib,
        collect_only: false,
    };
    let report = match run_paper(&job, &Executor::default(), &mut Quiet, &mut drawer).unwrap() {
        PaperOutcome::Reported(r) => r,
        PaperOutcome::Submitted => panic!("a local execution is not submitted"),
    };
    assert_eq!(report.figures, ["curves.png", "fig6.png", "fig7.png"]);
    assert_eq!(report.report, lib.join("report.md"));
    assert_eq!(report.claims.len(), 6);
    let envs: Vec<&str> = report
        .results
        .envs
        .iter()
        .map(|e| e.env.name.as_str())
        .collect();
    assert_eq!(envs, ["central-mountain", "open"]);

    // The drawer drew the curves of curves.csv and each environment's best design.
    let panels = paper_curves(&lib).unwrap();
    assert_eq!(panels.len(), 2);
    assert!(panels.iter().all(|(_, rows)| rows.len() == 3), "{panels:?}");
    let best: Vec<String> = paper_best_runs(&lib)
        .unwrap()
        .iter()
        .map(|(env, run)| {
            let c = std::fs::read_to_string(run.join("best.txt")).unwrap();
            format!("{env} {}", c.trim())
        })
        .collect();
    assert_eq!(
        drawer.asked,
        [
            Asked {
                file: "curves.png".into(),
                what: format!("curves 1500x1000 {panels:?}"),
            },
            Asked {
                file: "fig6.png".into(),
                what: format!(
                    "best designs 1500x1100 seed {} trials 3 {best:?}",
                    cfg.evaluation.seed
                ),
            },
            Asked {
                file: "fig7.png".into(),
                what: format!(
                    "two worlds 1400 seed {} trials 1 {}",
                    cfg.evaluation.seed, best[0]
                ),
            },
        ]
    );

    // The CLI writes the same files with the same bytes (the report but for its wall time).
    hexevo_xdg()
        .args(["paper", "--quick", "--config"])
        .arg(&cfg_path)
        .arg("--out")
        .arg(&cli)
        .assert()
        .success();
    let names = files(&cli);
    assert_eq!(files(&lib), names);
    for f in [
        "curves.png",
        "fig6.png",
        "fig7.png",
        "table.csv",
        "report.md",
    ] {
        assert!(names.contains(&PathBuf::from(f)), "{f} missing: {names:?}");
    }
    for f in &names {
        let (a, b) = (
            std::fs::read(lib.join(f)).unwrap(),
            std::fs::read(cli.join(f)).unwrap(),
        );
        if f == Path::new("report.md") {
            let (a, b) = (String::from_utf8(a).unwrap(), String::from_utf8(b).unwrap());
            assert_eq!(without_wall_time(&a), without_wall_time(&b));
        } else {
            assert!(a == b, "{} differs from the CLI's", f.display());
        }
    }

    // A drawer that cannot draw scenes: the curves, one warning, the report says so.
    let mut charts = Recording {
        inner: None,
        asked: Vec::new(),
    };
    let mut notes = Notes::default();
    let again = PaperJob {
        collect_only: true,
        ..job
    };
    let PaperOutcome::Reported(r) =
        run_paper(&again, &Executor::default(), &mut notes, &mut charts).unwrap()
    else {
        panic!("collected");
    };
    assert_eq!(r.figures, ["curves.png"]);
    assert_eq!(charts.asked.len(), 1);
    assert_eq!(
        notes.0,
        ["warning: figures skipped: this drawer draws charts only"]
    );
    let md = std::fs::read_to_string(lib.join("report.md")).unwrap();
    assert!(
        md.contains("(curves.png)") && !md.contains("(fig6.png)"),
        "{md}"
    );
}
