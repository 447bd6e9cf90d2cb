//! The studio in a real window under Xvfb: it evolves 5 generations into its run folder
//! (the same `generations.csv` as `hexevo evolve`), screenshots its own window and exits 0.
//!
//! Needs `xvfb-run` (Debian: `apt-get install xvfb xauth`) and a Vulkan driver (Mesa's
//! lavapipe: `mesa-vulkan-drivers libvulkan1`). A missing `xvfb-run` fails the test.

mod common;

use common::process::{find_in_path, run_with_timeout};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// Central-mountain's block centres (assets/environments/central-mountain.toml).
const BLOCKS: [[f32; 2]; 8] = [
    [150.0, 105.0],
    [120.0, 135.0],
    [150.0, 135.0],
    [180.0, 135.0],
    [120.0, 165.0],
    [150.0, 165.0],
    [180.0, 165.0],
    [150.0, 195.0],
];

fn luminance(img: &image::RgbaImage, x: f32, y: f32) -> f32 {
    // Mean of a 5 x 5 patch.
    let mut sum = 0.0;
    let mut n = 0.0;
    for dy in -2..=2 {
        for dx in -2..=2 {
            let px = (x.round() as i64 + dx).clamp(0, img.width() as i64 - 1) as u32;
            let py = (y.round() as i64 + dy).clamp(0, img.height() as i64 - 1) as u32;
            let p = img.get_pixel(px, py).0;
            sum += 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32;
            n += 1.0;
        }
    }
    sum / n
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

fn check_screenshot(png: &Path) {
    let img = image::open(png).expect("screenshot is a PNG").to_rgba8();
    assert!(
        img.width() >= 800 && img.height() >= 500,
        "{}x{}",
        img.width(),
        img.height()
    );
    let side: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(png.with_extension("json")).expect("screenshot sidecar json"),
    )
    .expect("sidecar is JSON");
    let r: Vec<f32> = side["colony_px"]
        .as_array()
        .expect("colony_px")
        .iter()
        .map(|v| v.as_f64().expect("number") as f32)
        .collect();
    let (x0, y0, x1, y1) = (r[0], r[1], r[2], r[3]);
    assert!(
        x1 - x0 > 200.0 && y1 - y0 > 200.0,
        "colony too small: {r:?}"
    );
    assert!(x0 >= 0.0 && y0 >= 0.0 && x1 <= img.width() as f32 && y1 <= img.height() as f32);
    let at = |cx: f32, cy: f32| {
        luminance(
            &img,
            x0 + cx / 300.0 * (x1 - x0),
            y0 + cy / 300.0 * (y1 - y0),
        )
    };
    let blocks: Vec<f32> = BLOCKS.iter().map(|&[x, y]| at(x, y)).collect();
    // Floor points far from the blocks, the lights and the start area.
    let floor: Vec<f32> = [
        [60.0, 40.0],
        [60.0, 260.0],
        [240.0, 40.0],
        [240.0, 260.0],
        [100.0, 285.0],
        [200.0, 285.0],
        [20.0, 80.0],
        [20.0, 220.0],
        [110.0, 60.0],
    ]
    .iter()
    .map(|&[x, y]| at(x, y))
    .collect();
    let (mb, mf) = (median(blocks.clone()), median(floor.clone()));
    assert!(
        (mb - mf).abs() > 25.0,
        "blocks (median luminance {mb:.0}: {blocks:?}) do not stand out from the floor ({mf:.0}: {floor:?})"
    );
    // The blocks look alike (most of them: a path may cross one).
    let alike = blocks.iter().filter(|b| (*b - mb).abs() < 20.0).count();
    assert!(alike >= 6, "block pixels differ: {blocks:?}");
    // Not just the floor and blocks: the block colour, the IR light's glow and the robot
    // (body and outline, the dark theme's colours) are where they belong in the colony.
    let px = |cx: f32, cy: f32| -> (f32, f32) {
        (x0 + cx / 300.0 * (x1 - x0), y0 + cy / 300.0 * (y1 - y0))
    };
    // How far the closest pixel within `r` px of colony point (cx, cy) is from `want`.
    let near = |cx: f32, cy: f32, want: [u8; 3], r: i32| -> i32 {
        let (x, y) = px(cx, cy);
        let mut best = i32::MAX;
        for dy in -r..=r {
            for dx in -r..=r {
                let qx = (x.round() as i32 + dx).clamp(0, img.width() as i32 - 1) as u32;
                let qy = (y.round() as i32 + dy).clamp(0, img.height() as i32 - 1) as u32;
                let q = img.get_pixel(qx, qy).0;
                let d = (0..3)
                    .map(|i| (q[i] as i32 - want[i] as i32).abs())
                    .max()
                    .unwrap_or(255);
                best = best.min(d);
            }
        }
        best
    };
    let block_fill = [0x6b, 0x72, 0x80];
    let hits = BLOCKS
        .iter()
        .filter(|&&[x, y]| near(x, y, block_fill, 2) <= 14)
        .count();
    assert!(hits >= 6, "only {hits} of 8 blocks have the block colour");
    // The IR light glows yellow just below the middle of the top wall.
    let (gx, gy) = px(150.0, 14.0);
    let glow = img.get_pixel(gx as u32, gy as u32).0;
    assert!(
        glow[0] as i32 > glow[2] as i32 + 30 && glow[1] as i32 > glow[2] as i32 + 15,
        "no IR glow at the top wall: {glow:?}"
    );
    let robot = side["robot"]
        .as_array()
        .expect("the sidecar names the robot's position");
    let (rx, ry) = (
        robot[0].as_f64().expect("x") as f32,
        robot[1].as_f64().expect("y") as f32,
    );
    for (what, want, tol, r) in [
        ("body", [0x3b, 0x4a, 0x5c], 16, 6),
        ("outline", [0xd8, 0xe1, 0xea], 40, 14),
    ] {
        let d = near(rx, ry, want, r);
        assert!(
            d <= tol,
            "no robot {what} {want:?} near ({rx:.0}, {ry:.0}) (closest differs by {d})"
        );
    }
    // Not a blank window: plenty of distinct colours.
    let mut colours = std::collections::HashSet::new();
    for p in img.pixels().step_by(97) {
        colours.insert(p.0);
    }
    assert!(
        colours.len() > 50,
        "screenshot looks blank ({} colours)",
        colours.len()
    );
}

#[test]
fn studio_window_evolves_screenshots_and_exits() {
    let Some(xvfb) = find_in_path("xvfb-run") else {
        panic!(
            "xvfb-run not found: install Xvfb to run the studio window test \
             (Debian/Ubuntu: apt-get install -y xvfb xauth mesa-vulkan-drivers libvulkan1)"
        );
    };
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("studio-run");
    let cli = tmp.path().join("cli-run");
    let png = tmp.path().join("studio.png");
    let bin = env!("CARGO_BIN_EXE_hexevo");

    let mut cmd = Command::new(xvfb);
    cmd.args(["-a", "-s", "-screen 0 1280x800x24", bin, "studio"])
        .args(["--env", "central-mountain", "--seed", "1", "--autostart"])
        .args(["--exit-after-generations", "5", "--stats", "--out"])
        .arg(&run)
        .arg("--screenshot")
        .arg(&png)
        // No runtime directory, as in a fresh root shell: the studio makes its own, so
        // nothing prints "error" (issue 21 item 16).
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        // eframe's remembered state (window, panels, zoom) in a fresh folder, not the user's.
        .env("XDG_DATA_HOME", tmp.path());
    let (code, output) = run_with_timeout(cmd, Duration::from_secs(180));
    assert_eq!(code, Some(0), "the studio failed:\n{output}");
    assert!(
        output.contains("frames: "),
        "--stats printed nothing:\n{output}"
    );
    assert!(
        !output.to_lowercase().contains("error"),
        "a successful start prints no error:\n{output}"
    );

    let out = Command::new(bin)
        .args([
            "evolve",
            "--env",
            "central-mountain",
            "--seed",
            "1",
            "--generations",
            "5",
        ])
        .arg("--out")
        .arg(&cli)
        .output()
        .expect("run hexevo evolve");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let studio_csv = std::fs::read(run.join("generations.csv")).expect("studio csv");
    let cli_csv = std::fs::read(cli.join("generations.csv")).expect("cli csv");
    let rows = String::from_utf8_lossy(&studio_csv).lines().count();
    assert_eq!(rows, 6, "header + 5 generations");
    assert!(
        studio_csv == cli_csv,
        "the studio's generations.csv differs from the CLI's"
    );
    // And the history (issue 22): who bred whom, the morphology.
    for f in ["lineage.csv", "morphology.csv"] {
        let studio = std::fs::read(run.join(f)).expect("the studio's history");
        assert!(
            studio == std::fs::read(cli.join(f)).expect("the CLI's history"),
            "the studio's {f} differs from the CLI's"
        );
    }
    assert!(run.join("checkpoint.json").is_file());

    check_screenshot(&png);
}
