//! The studio in a real window under Xvfb opening a lesson (`hexevo studio --lesson NAME`):
//! it shows the lesson's world and design with its text beside the view, screenshots its
//! own window and exits 0. Beside `tests/studio_window.rs`, with the same needs: `xvfb-run`
//! (Debian: `apt-get install xvfb xauth`) and a Vulkan driver (Mesa's lavapipe). A missing
//! `xvfb-run` fails the test.

mod common;

use common::process::{find_in_path, run_with_timeout};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

fn private_dir(p: &Path) {
    std::fs::create_dir_all(p).expect("dir");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o700)).expect("chmod");
    }
}

/// Max-channel distance of the closest pixel within `r` px of (x, y) to `want`.
fn near(img: &image::RgbaImage, x: f32, y: f32, want: [u8; 3], r: i32) -> i32 {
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
}

#[test]
fn studio_window_opens_a_lesson_and_screenshots_it() {
    let Some(xvfb) = find_in_path("xvfb-run") else {
        panic!(
            "xvfb-run not found: install Xvfb to run the studio window tests \
             (Debian/Ubuntu: apt-get install -y xvfb xauth mesa-vulkan-drivers libvulkan1)"
        );
    };
    let tmp = tempfile::tempdir().expect("tempdir");
    let png = tmp.path().join("lesson.png");
    let xdg = tmp.path().join("xdg");
    private_dir(&xdg);
    // eframe's remembered state goes to a fresh folder, not the user's.
    let data = tmp.path().join("data");
    private_dir(&data);
    let bin = env!("CARGO_BIN_EXE_hexevo");
    let mut cmd = Command::new(xvfb);
    cmd.args(["-a", "-s", "-screen 0 1280x800x24", bin, "studio"])
        .args(["--lesson", "feeler-at-ridge", "--out"])
        .arg(tmp.path().join("run"))
        .arg("--screenshot")
        .arg(&png)
        .env("XDG_RUNTIME_DIR", &xdg)
        .env("XDG_DATA_HOME", &data);
    let (code, output) = run_with_timeout(cmd, Duration::from_secs(180));
    assert_eq!(code, Some(0), "the studio failed:\n{output}");
    assert!(
        !tmp.path().join("run").exists(),
        "opening a lesson started no run"
    );

    let img = image::open(&png).expect("screenshot is a PNG").to_rgba8();
    assert!(img.width() >= 800 && img.height() >= 500);
    let side: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(png.with_extension("json")).expect("sidecar json"),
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
    // The lesson's world: single-left-ridge's ridge at x = 120 (blocks at y = 45..195
    // never move more than 10 from their centres), floor far from it.
    let px = |cx: f32, cy: f32| (x0 + cx / 300.0 * (x1 - x0), y0 + cy / 300.0 * (y1 - y0));
    let block_fill = [0x6b, 0x72, 0x80];
    let ridge = [45.0, 75.0, 105.0, 135.0, 165.0, 195.0]
        .iter()
        .filter(|&&y| {
            let (x, y) = px(120.0, y);
            near(&img, x, y, block_fill, 3) <= 14
        })
        .count();
    assert!(
        ridge >= 5,
        "only {ridge} of 6 ridge blocks have the block colour"
    );
    let (fx, fy) = px(220.0, 60.0);
    assert!(
        near(&img, fx, fy, block_fill, 3) > 30,
        "no block where single-left-ridge has none"
    );
    // The lesson's design is on show, held at its last step: the robot is drawn where the
    // sidecar says, and the lesson's text stands beside the view (left of the colony: many
    // text pixels, light grey on the dark theme's panel).
    let robot = side["robot"].as_array().expect("the robot's position");
    let (rx, ry) = px(
        robot[0].as_f64().expect("x") as f32,
        robot[1].as_f64().expect("y") as f32,
    );
    assert!(
        near(&img, rx, ry, [0x3b, 0x4a, 0x5c], 6) <= 16,
        "no robot body at ({rx:.0}, {ry:.0})"
    );
    let text_px = (0..(x0 as u32).min(300))
        .flat_map(|x| (60..600).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y).0;
            p[0] > 110 && p[1] > 110 && p[2] > 110
        })
        .count();
    // About 15,000 with the lesson open, under 4,000 with the Experiment panel alone there.
    assert!(
        text_px > 9000,
        "no lesson text beside the view ({text_px} text pixels)"
    );
}
