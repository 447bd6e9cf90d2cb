//! The `hexevo` binary: the command line, or in a browser (wasm32) the studio's page.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    hexevo::cli::main()
}

/// In a browser, `main` runs when the page loads the module (wasm-bindgen's start).
#[cfg(target_arch = "wasm32")]
fn main() {
    hexevo::web::start();
}
