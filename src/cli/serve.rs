//! `hexevo serve-web`: serves the built site (`dist/`, made by `scripts/build-web.sh`) on
//! 127.0.0.1, so a browser on this machine can open the studio. Any static file server
//! does the same; this one needs nothing installed and sends `.wasm` as
//! `application/wasm`, which browsers need to compile it while it downloads.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};

use clap::Args;

use crate::error::{Error, Result};

/// `hexevo serve-web`.
#[derive(Debug, Args)]
pub struct ServeWebArgs {
    /// Port on 127.0.0.1 (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The built site.
    #[arg(long, value_name = "DIR", default_value = "dist")]
    pub dir: PathBuf,
}

/// The Content-Type of a file served from the site.
pub fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("png") => "image/png",
        Some("json") => "application/json",
        Some("css") => "text/css; charset=utf-8",
        Some("csv" | "txt" | "toml") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

/// The file under `root` that request target `target` names (`/` is `index.html`); `None`
/// for anything that would leave `root` or is not a plain relative path.
pub fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next().unwrap_or("");
    let rel = path.strip_prefix('/')?;
    let rel = if rel.is_empty() { "index.html" } else { rel };
    let mut out = root.to_path_buf();
    for part in rel.split('/') {
        if part.is_empty() || part == "." || part == ".." || part.contains('\\') {
            return None;
        }
        out.push(part);
    }
    Some(out)
}

/// Serves `args.dir` until the process is stopped.
pub fn run(a: ServeWebArgs) -> Result<()> {
    let index = a.dir.join("index.html");
    if !index.is_file() {
        return Err(Error::input(format!(
            "--dir {}: no index.html there; build the site first with `bash scripts/build-web.sh`",
            a.dir.display()
        )));
    }
    let listener = TcpListener::bind(("127.0.0.1", a.port)).map_err(|e| {
        Error::input(format!(
            "--port {}: cannot listen on 127.0.0.1: {e}",
            a.port
        ))
    })?;
    let port = listener
        .local_addr()
        .map_err(|e| Error::Io(e.to_string()))?
        .port();
    outln!(
        "serving {} on http://127.0.0.1:{port}/ (Ctrl-C stops)",
        a.dir.display()
    );
    for stream in listener.incoming().flatten() {
        let root = a.dir.clone();
        // One thread per connection: a browser opens several at once.
        std::thread::spawn(move || {
            let _ = serve(stream, &root);
        });
    }
    Ok(())
}

/// Answers the requests of one connection (keep-alive, GET and HEAD only).
fn serve(stream: TcpStream, root: &Path) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut out = stream;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 {
            return Ok(());
        }
        // Skip the headers; nothing in them changes the answer.
        loop {
            let mut h = String::new();
            if reader.read_line(&mut h)? == 0 || h == "\r\n" || h == "\n" {
                break;
            }
        }
        let mut parts = line.split_whitespace();
        let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
        let file = resolve(root, target).filter(|p| p.is_file());
        let (status, kind, body) = match (method, file) {
            ("GET" | "HEAD", Some(p)) => match std::fs::read(&p) {
                Ok(b) => ("200 OK", content_type(&p), b),
                Err(_) => ("404 Not Found", "text/plain", b"not found\n".to_vec()),
            },
            ("GET" | "HEAD", None) => ("404 Not Found", "text/plain", b"not found\n".to_vec()),
            _ => (
                "405 Method Not Allowed",
                "text/plain",
                b"only GET and HEAD\n".to_vec(),
            ),
        };
        write!(
            out,
            "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\n\r\n",
            body.len()
        )?;
        if method != "HEAD" {
            out.write_all(&body)?;
        }
        out.flush()?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_map_inside_the_site_only() {
        let root = Path::new("dist");
        assert_eq!(resolve(root, "/"), Some(root.join("index.html")));
        assert_eq!(
            resolve(root, "/hexevo_bg.wasm?v=1"),
            Some(root.join("hexevo_bg.wasm"))
        );
        assert_eq!(resolve(root, "/a/b.js"), Some(root.join("a").join("b.js")));
        for bad in [
            "/../etc/passwd",
            "/a/../../x",
            "//etc/passwd",
            "relative",
            "/a\\..\\b",
        ] {
            assert_eq!(resolve(root, bad), None, "{bad}");
        }
        assert_eq!(content_type(Path::new("x.wasm")), "application/wasm");
        assert_eq!(
            content_type(Path::new("index.html")),
            "text/html; charset=utf-8"
        );
    }
}
