//! Golden-image tests for `hexevo::render`: fixed scenes and the real Fig. 6 and Fig. 7
//! layouts (built by the same functions as `hexevo render --figure 6/7`, at their default
//! sizes: 1024x1024 and 1024 x Fig. 7's fitted height) rendered offscreen and compared with
//! the PNGs in `tests/golden/`.
//!
//! * The comparison (`tests/common/golden.rs`) counts differing pixels in absolute numbers,
//!   over the whole image and per 32x32 region, on RGB only; `golden_detects_each_alteration`
//!   proves it rejects each small element removed (block, feeler, UV cone, label, panel
//!   title, path, robot body), and every golden test renders its image three times.
//! * On failure `<name>.actual.png`, `.expected.png` and `.diff.png` are written to
//!   `target/golden-failures/`.
//! * To regenerate on purpose: `UPDATE_GOLDEN=1 cargo test --test render_golden` (exactly
//!   "1"; any other value compares, and `.ci/run` refuses to run with it set). Look at the
//!   new PNGs before committing them.
//! * Without a GPU adapter these tests FAIL with the NoAdapter message (never skip).

mod common;

use std::sync::{Mutex, OnceLock};

use common::designs;
use common::golden::{self, compare, TOLERANCE};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Chromosome;
use hexevo::render::build::PathColoring;
use hexevo::render::colony::{ColonyScene as Scene, RobotStyle};
use hexevo::render::figures::{design_panel, figure6, figure7, record_trials, DesignView};
use hexevo::render::{self, demo, Figure, GpuContext, Offscreen};
use hexevo::sim::Environment;
use hexevo::sim::{Block, SensorKind};
use image::RgbaImage;

/// `hexevo render`'s default size.
const FIG_SIZE: u32 = 1024;

fn gpu() -> &'static Mutex<Offscreen> {
    static OFF: OnceLock<Mutex<Offscreen>> = OnceLock::new();
    OFF.get_or_init(|| {
        let ctx = match GpuContext::headless() {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        };
        eprintln!("render_golden: adapter {}", ctx.info);
        Mutex::new(Offscreen::new(&ctx))
    })
}

/// Something to render: a scene or a figure, at a size.
#[derive(Clone)]
enum Subject {
    Scene(Box<Scene>, u32, u32),
    Figure(Figure, u32, u32),
}

impl Subject {
    fn render(&self) -> RgbaImage {
        let mut off = gpu().lock().unwrap_or_else(|e| e.into_inner());
        match self {
            Subject::Scene(s, w, h) => off.render_scene(s, *w, *h).expect("render scene"),
            Subject::Figure(f, w, h) => off.render_figure(f, *w, *h).expect("render figure"),
        }
    }

    /// Every scene of the subject (one, or one per panel).
    fn scenes_mut(&mut self) -> Vec<&mut Scene> {
        match self {
            Subject::Scene(s, ..) => vec![&mut **s],
            Subject::Figure(f, ..) => f.panels.iter_mut().map(|p| &mut p.scene).collect(),
        }
    }
}

fn colony_scene() -> Subject {
    Subject::Scene(Box::new(demo::demo_scene()), 384, 384)
}

fn two_panels() -> Subject {
    Subject::Figure(demo::demo_figure(), 512, 300)
}

fn config() -> ExperimentConfig {
    ExperimentConfig::shipped()
}

fn view<'a>(cfg: &'a ExperimentConfig, env: &'a Environment, c: Chromosome) -> DesignView<'a> {
    DesignView {
        config: cfg,
        env,
        chromosome: c,
        caption: String::new(),
        coloring: PathColoring::Time,
    }
}

/// Fig. 6 as `hexevo render --figure 6 --paper DIR` builds it (`paper_figure6`): one panel
/// per paper environment, 3 fresh trials at the evaluation seed in the training profile.
/// The designs are fixed here instead of read from a paper folder's best runs.
fn fig6() -> Subject {
    let cfg = config();
    let picks = [designs::seeker(), designs::mixed(), designs::feelers()];
    let profile = cfg.noise_profile(&cfg.profile).unwrap();
    let panels = cfg
        .paper_experiment
        .environments
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let env = load_environment(name, &cfg).unwrap();
            let v = view(&cfg, &env, picks[i % picks.len()]);
            let t = record_trials(&v, profile, cfg.evaluation.seed, 3, true);
            design_panel(&v, &t, None)
        })
        .collect();
    Subject::Figure(figure6(panels, PathColoring::Time), FIG_SIZE, FIG_SIZE)
}

/// Fig. 7 as `hexevo render --figure 7` builds it (`fig7` in src/cli/render.rs), at its default
/// size: one fresh
/// trial in the training profile and in the transfer profile, outlines every 10 steps.
fn fig7() -> Subject {
    let cfg = config();
    let env = load_environment("central-mountain", &cfg).unwrap();
    let v = view(&cfg, &env, designs::mixed());
    let seed = cfg.evaluation.seed;
    let train = record_trials(&v, cfg.noise_profile(&cfg.profile).unwrap(), seed, 1, true);
    let gap = record_trials(
        &v,
        cfg.noise_profile(&cfg.paper_experiment.transfer_profile)
            .unwrap(),
        seed,
        1,
        true,
    );
    let f = figure7(&v, &train, &gap, 10);
    // `render --figure 7`'s default size: the width, and the height its two panels fill.
    let h = f.fitted_height_for(FIG_SIZE);
    Subject::Figure(f, FIG_SIZE, h)
}

/// Renders `subject` three times; each must match `tests/golden/<name>.png`.
fn check_golden(name: &str, subject: &Subject) {
    for run in 0..3 {
        let img = subject.render();
        if let Err(msg) = golden::check(name, &img) {
            panic!("render {run}: {msg}");
        }
        if golden::update_from_env() {
            break;
        }
    }
}

#[test]
fn golden_colony_scene() {
    check_golden("colony_scene", &colony_scene());
}

#[test]
fn golden_figure_two_panels() {
    check_golden("figure_two_panels", &two_panels());
}

#[test]
fn golden_fig6_default_size() {
    check_golden("fig6", &fig6());
}

#[test]
fn golden_fig7_default_size() {
    check_golden("fig7", &fig7());
}

/// An alteration of a subject: what it removes, and the edit.
type Alteration = (&'static str, fn(&mut Subject) -> bool);

fn remove_sensor(s: &mut Subject, kind: SensorKind) -> bool {
    for scene in s.scenes_mut() {
        for r in scene.robots.iter_mut().rev() {
            if let Some(i) = r.sensors.iter().position(|x| x.kind == kind) {
                r.sensors.remove(i);
                return true;
            }
        }
    }
    false
}

const ALTERATIONS: &[Alteration] = &[
    ("a block", |s| {
        s.scenes_mut().into_iter().any(|sc| {
            let n = sc.blocks.len();
            n > 0 && {
                sc.blocks.remove(n / 2);
                true
            }
        })
    }),
    ("a tactile feeler", |s| {
        remove_sensor(s, SensorKind::Tactile)
    }),
    ("a UV cone", |s| remove_sensor(s, SensorKind::Uv)),
    ("a label", |s| {
        s.scenes_mut()
            .into_iter()
            .any(|sc| sc.labels.pop().is_some())
    }),
    ("a panel title", |s| match s {
        Subject::Figure(f, ..) => f
            .panels
            .last_mut()
            // A blank title keeps the layout: only the text goes.
            .is_some_and(|p| {
                !std::mem::replace(&mut p.title, " ".into())
                    .trim()
                    .is_empty()
            }),
        Subject::Scene(..) => false,
    }),
    ("a path", |s| {
        s.scenes_mut()
            .into_iter()
            .any(|sc| sc.paths.pop().is_some())
    }),
    // The loneliest one of the trail (farthest from every other robot): the first can sit
    // under the start body, and a stuck robot's last ones lie on top of each other.
    ("a time-lapse outline", |s| {
        s.scenes_mut().into_iter().any(|sc| {
            let far = |i: usize| {
                let p = sc.robots[i].pos();
                (0..sc.robots.len())
                    .filter(|&j| j != i)
                    .map(|j| (sc.robots[j].pos() - p).length())
                    .fold(f32::INFINITY, f32::min)
            };
            (0..sc.robots.len())
                .filter(|&i| sc.robots[i].style == RobotStyle::Outline)
                .max_by(|&a, &b| far(a).total_cmp(&far(b)))
                .map(|i| sc.robots.remove(i))
                .is_some()
        })
    }),
    ("the robot body", |s| {
        s.scenes_mut().into_iter().any(|sc| {
            sc.robots
                .iter_mut()
                .rev()
                .find(|r| r.style == RobotStyle::Solid)
                .map(|r| r.style = RobotStyle::Outline)
                .is_some()
        })
    }),
];

/// The comparison must be able to fail: each small element removed from each subject (where
/// the subject has one) is rejected against the unaltered render, and the unaltered render
/// passes against itself rendered again (lavapipe's run-to-run noise).
#[test]
fn golden_detects_each_alteration() {
    let subjects = [
        ("colony_scene", colony_scene()),
        ("figure_two_panels", two_panels()),
        ("fig6", fig6()),
        ("fig7", fig7()),
    ];
    let mut passed = Vec::new();
    let mut tried = 0;
    for (name, subject) in &subjects {
        let base = subject.render();
        let (again, _) = compare(&subject.render(), &base, &TOLERANCE);
        assert!(
            again.passes(&TOLERANCE),
            "{name}: a second render of the same subject fails: {}",
            again.describe(&TOLERANCE)
        );
        for (what, alter) in ALTERATIONS {
            let mut altered = subject.clone();
            if !alter(&mut altered) {
                continue;
            }
            tried += 1;
            let (r, _) = compare(&altered.render(), &base, &TOLERANCE);
            eprintln!("{name} without {what}: {}", r.describe(&TOLERANCE));
            if r.passes(&TOLERANCE) {
                passed.push(format!("{name} without {what}: {}", r.describe(&TOLERANCE)));
            }
        }
    }
    assert!(tried >= 20, "only {tried} alterations applied");
    assert!(
        passed.is_empty(),
        "altered images passed the golden comparison:\n{}",
        passed.join("\n")
    );
}

/// Only `UPDATE_GOLDEN=1` rewrites; anything else (unset, "0", "true", "yes", " 1") compares,
/// and comparing a wrong image fails without touching the reference.
#[test]
fn only_update_golden_1_rewrites() {
    use std::ffi::OsStr;
    assert!(golden::update_requested(Some(OsStr::new("1"))));
    for v in ["0", "true", "yes", "", " 1", "1 ", "01", "2"] {
        assert!(
            !golden::update_requested(Some(OsStr::new(v))),
            "UPDATE_GOLDEN={v:?} must compare"
        );
    }
    assert!(!golden::update_requested(None));

    let tmp = tempfile::tempdir().unwrap();
    let white = RgbaImage::from_pixel(64, 64, image::Rgba([255, 255, 255, 255]));
    let mut black_square = white.clone();
    for y in 10..20 {
        for x in 10..20 {
            black_square.put_pixel(x, y, image::Rgba([0, 0, 0, 255]));
        }
    }
    let missing = golden::check_in(tmp.path(), "t", &white, false).unwrap_err();
    assert!(missing.contains("UPDATE_GOLDEN=1"), "{missing}");
    golden::check_in(tmp.path(), "t", &white, true).unwrap();
    let before = std::fs::read(tmp.path().join("t.png")).unwrap();
    golden::check_in(tmp.path(), "t", &white, false).unwrap();
    let e = golden::check_in(tmp.path(), "t", &black_square, false).unwrap_err();
    assert!(e.contains("100 pixels off by more than 48"), "{e}");
    assert_eq!(std::fs::read(tmp.path().join("t.png")).unwrap(), before);
    assert!(golden::failure_dir().join("t.diff.png").is_file());
}

/// The comparison ignores alpha and counts per region: one strongly wrong pixel is noise,
/// a faint 5x5 smudge in one spot is not.
#[test]
fn comparison_counts_rgb_per_region() {
    let base = RgbaImage::from_pixel(128, 128, image::Rgba([200, 200, 200, 255]));
    let mut alpha = base.clone();
    for p in alpha.pixels_mut() {
        p.0[3] = 0;
    }
    assert_eq!(compare(&alpha, &base, &TOLERANCE).0.max, 0);
    let mut one = base.clone();
    one.put_pixel(5, 5, image::Rgba([0, 0, 0, 255]));
    assert!(compare(&one, &base, &TOLERANCE).0.passes(&TOLERANCE));
    let mut smudge = base.clone();
    for y in 40..45 {
        for x in 40..45 {
            smudge.put_pixel(x, y, image::Rgba([170, 170, 170, 255]));
        }
    }
    let (r, _) = compare(&smudge, &base, &TOLERANCE);
    assert_eq!((r.strong, r.worst_tile), (0, (32, 32, 25)));
    assert!(!r.passes(&TOLERANCE));
}

/// Readback returns exactly width x height even when rows need padding (width*4 % 256 != 0).
#[test]
fn odd_size_readback() {
    let mut s = Scene::colony();
    s.blocks
        .push(Block::new(glam::DVec2::new(150.0, 150.0), 30.0));
    let img = Subject::Scene(Box::new(s), 203, 97).render();
    assert_eq!(img.dimensions(), (203, 97));
    // Centre pixel is the grey block, a corner is the white background.
    let c = img.get_pixel(101, 48).0;
    assert!(c[0] < 200 && c[0] > 100, "block grey at centre, got {c:?}");
    let corner = img.get_pixel(0, 0).0;
    assert_eq!(corner, [255, 255, 255, 255]);
}

#[test]
fn no_adapter_message_is_one_clear_line() {
    let msg = render::RenderError::NoAdapter.to_string();
    assert!(!msg.contains('\n'));
    assert!(msg.contains("apt-get install mesa-vulkan-drivers libvulkan1"));
}

/// The readback a page uses (it cannot block on the GPU): the figure started with
/// `start_render_figure` and taken when the GPU hands it back is the very image
/// `render_figure` returns, pixel for pixel; asking again before then never blocks.
#[test]
fn a_figure_read_back_without_waiting_equals_the_waited_one() {
    let Subject::Figure(f, w, h) = fig7() else {
        panic!("a figure")
    };
    let mut off = gpu().lock().unwrap_or_else(|e| e.into_inner());
    let waited = off.render_figure(&f, w, h).expect("render figure");
    let mut pending = off.start_render_figure(&f, w, h).expect("start");
    let t0 = std::time::Instant::now();
    let got = loop {
        if let Some(r) = pending.try_take() {
            break r.expect("readback");
        }
        assert!(t0.elapsed().as_secs() < 60, "the readback never came");
        std::thread::sleep(std::time::Duration::from_millis(2));
    };
    assert!(got == waited, "the two readbacks differ");
}
