//! The hexevo binary as the tests run it.

use assert_cmd::Command;

/// `hexevo` as a headless machine runs it: `DISPLAY` and `WAYLAND_DISPLAY` removed.
pub fn hexevo() -> Command {
    let mut c = Command::cargo_bin("hexevo").unwrap();
    c.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    c
}

/// `hexevo` with its own `XDG_RUNTIME_DIR` (`$TMPDIR/hexevo-xdg`, mode 0700), for the
/// commands that draw (the renderer's backends look there).
pub fn hexevo_xdg() -> Command {
    let mut c = Command::cargo_bin("hexevo").unwrap();
    let xdg = std::env::temp_dir().join("hexevo-xdg");
    let _ = std::fs::create_dir_all(&xdg);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&xdg, std::fs::Permissions::from_mode(0o700));
    }
    c.env("XDG_RUNTIME_DIR", xdg);
    c
}

/// Runs `hexevo args` to its end in the test's own environment and returns its output.
pub fn hexevo_output(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(args)
        .output()
        .expect("run hexevo")
}
