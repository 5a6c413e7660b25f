//! `cargo xtask serve`: the release `dist/` on 127.0.0.1, over tiny_http. Which file a request
//! names ([`resolve`], which refuses to leave `dist/`) and its type ([`content_type`]) are ours.

use std::fs::File;
use std::net::TcpListener;
use std::path::{Component, Path, PathBuf};

use tiny_http::{Header, Method, Request, Response, Server};

use crate::page::{build, built_dist};

/// Default port of `cargo xtask serve`.
const DEFAULT_PORT: u16 = 8080;

/// `cargo xtask serve [--port N] [--no-build]`: builds `dist/` and serves it on 127.0.0.1.
pub fn serve(args: &[String]) -> Result<(), ()> {
    let mut port = DEFAULT_PORT;
    let mut build_first = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--port" => match it.next().and_then(|p| p.parse().ok()) {
                Some(p) => port = p,
                None => {
                    eprintln!("xtask: --port needs a number");
                    return Err(());
                }
            },
            "--no-build" => build_first = false,
            other => {
                eprintln!("xtask: serve: unknown option `{other}` (try --port N, --no-build)");
                return Err(());
            }
        }
    }
    if build_first {
        build()?;
    }
    let dist = built_dist()?;
    let listener = match TcpListener::bind(("127.0.0.1", port)) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("xtask: cannot listen on 127.0.0.1:{port}: {e} (try --port N)");
            return Err(());
        }
    };
    println!(
        "idlab: serving {} at http://127.0.0.1:{port}/",
        dist.display()
    );
    serve_dir(listener, dist)
}

/// Answers requests on `listener` from the files under `dist`, one thread per request; does
/// not return unless the server cannot start.
pub fn serve_dir(listener: TcpListener, dist: PathBuf) -> Result<(), ()> {
    let server = Server::from_listener(listener, None)
        .map_err(|e| eprintln!("xtask: cannot serve {}: {e}", dist.display()))?;
    for request in server.incoming_requests() {
        let dist = dist.clone();
        std::thread::spawn(move || respond(request, &dist));
    }
    Ok(())
}

/// The Content-Type of a file under `dist/`, by its extension.
fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "csv" | "txt" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

/// The file under `dist` that a request path names, or None if it escapes `dist`.
fn resolve(dist: &Path, url_path: &str) -> Option<PathBuf> {
    let path = url_path.split(['?', '#']).next().unwrap_or("/");
    let mut out = dist.to_path_buf();
    for c in Path::new(path.trim_start_matches('/')).components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if out.is_dir() {
        out.push("index.html");
    }
    Some(out)
}

/// What a request gets.
#[derive(Debug)]
enum Reply {
    /// 200 with this file, of this type.
    File(File, &'static str),
    /// An error status with a short text.
    Status(u16, &'static str),
}

/// The reply to `method url`: a file under `dist`, 404 when there is none, 403 for a path out
/// of `dist`, 405 for anything but GET and HEAD.
fn reply(method: &Method, url: &str, dist: &Path) -> Reply {
    if !matches!(method, Method::Get | Method::Head) {
        return Reply::Status(405, "GET only\n");
    }
    match resolve(dist, url) {
        Some(path) => match File::open(&path) {
            Ok(file) => Reply::File(file, content_type(&path)),
            Err(_) => Reply::Status(404, "not found\n"),
        },
        None => Reply::Status(403, "forbidden\n"),
    }
}

fn header(field: &str, value: &str) -> Header {
    Header::from_bytes(field, value).expect("an ASCII header")
}

/// Answers one request from `dist` (tiny_http leaves out the body for HEAD).
fn respond(request: Request, dist: &Path) {
    let no_cache = header("Cache-Control", "no-cache");
    let _ = match reply(request.method(), request.url(), dist) {
        Reply::File(file, kind) => request.respond(
            Response::from_file(file)
                .with_header(header("Content-Type", kind))
                .with_header(no_cache),
        ),
        Reply::Status(code, text) => request.respond(
            Response::from_string(text)
                .with_status_code(code)
                .with_header(header("Content-Type", "text/plain"))
                .with_header(no_cache),
        ),
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Read, Write};

    #[test]
    fn request_paths_stay_inside_dist() {
        let dist = Path::new("/srv/dist");
        assert_eq!(
            resolve(dist, "/a/b.js?v=1"),
            Some(PathBuf::from("/srv/dist/a/b.js"))
        );
        assert_eq!(
            resolve(dist, "/./a/b.js#top"),
            Some(PathBuf::from("/srv/dist/a/b.js"))
        );
        assert_eq!(resolve(dist, "/../etc/passwd"), None);
        assert_eq!(resolve(dist, "/a/../../x"), None);
        assert_eq!(resolve(dist, "/a/.."), None);
        assert_eq!(resolve(dist, ".."), None);
        // A leading run of slashes does not make an absolute path.
        assert_eq!(
            resolve(dist, "//etc/passwd"),
            Some(PathBuf::from("/srv/dist/etc/passwd"))
        );
    }

    #[test]
    fn wasm_is_served_as_application_wasm() {
        assert_eq!(content_type(Path::new("x_bg.wasm")), "application/wasm");
    }

    #[test]
    fn content_types_follow_the_extension() {
        let cases = [
            ("index.html", "text/html; charset=utf-8"),
            ("x.js", "text/javascript; charset=utf-8"),
            ("x.mjs", "text/javascript; charset=utf-8"),
            ("style.css", "text/css; charset=utf-8"),
            ("robot.json", "application/json"),
            ("logo.svg", "image/svg+xml"),
            ("page.png", "image/png"),
            ("favicon.ico", "image/x-icon"),
            ("log.csv", "text/plain; charset=utf-8"),
            ("notes.txt", "text/plain; charset=utf-8"),
            ("archive.tar", "application/octet-stream"),
            ("Makefile", "application/octet-stream"),
        ];
        for (file, kind) in cases {
            assert_eq!(content_type(Path::new(file)), kind, "{file}");
        }
    }

    /// A `dist/` with an index.html and a .wasm, removed on drop.
    struct Dist(PathBuf);

    impl Dist {
        fn new(name: &str) -> Dist {
            let dir = std::env::temp_dir()
                .join(format!("idlab-xtask-serve-{name}-{}", std::process::id()));
            std::fs::create_dir_all(dir.join("sub")).expect("temp dir");
            std::fs::write(dir.join("index.html"), "<!doctype html>").expect("write");
            std::fs::write(dir.join("app_bg.wasm"), b"\0asm").expect("write");
            Dist(dir)
        }
    }

    impl Drop for Dist {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn replies_are_files_or_the_right_status() {
        let dist = Dist::new("reply");
        let kind = |r: Reply| match r {
            Reply::File(_, kind) => Ok(kind),
            Reply::Status(code, _) => Err(code),
        };
        assert_eq!(
            kind(reply(&Method::Get, "/", &dist.0)),
            Ok("text/html; charset=utf-8")
        );
        assert_eq!(
            kind(reply(&Method::Head, "/app_bg.wasm", &dist.0)),
            Ok("application/wasm")
        );
        assert_eq!(kind(reply(&Method::Get, "/missing.js", &dist.0)), Err(404));
        assert_eq!(kind(reply(&Method::Get, "/sub/", &dist.0)), Err(404));
        assert_eq!(
            kind(reply(&Method::Get, "/../index.html", &dist.0)),
            Err(403)
        );
        assert_eq!(kind(reply(&Method::Post, "/", &dist.0)), Err(405));
    }

    /// One request with `Connection: close`; the whole answer.
    fn ask(port: u16, request_line: &str) -> String {
        let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).expect("connect");
        write!(
            s,
            "{request_line} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
        )
        .expect("send");
        let mut answer = String::new();
        s.read_to_string(&mut answer).expect("read");
        answer
    }

    #[test]
    fn the_server_answers_with_types_lengths_and_refusals() {
        let dist = Dist::new("http");
        let listener = TcpListener::bind(("127.0.0.1", 0)).expect("listen");
        let port = listener.local_addr().expect("port").port();
        let root = dist.0.clone();
        std::thread::spawn(move || serve_dir(listener, root));

        let wasm = ask(port, "GET /app_bg.wasm");
        assert!(wasm.starts_with("HTTP/1.1 200"), "{wasm}");
        assert!(
            wasm.contains("Content-Type: application/wasm\r\n"),
            "{wasm}"
        );
        assert!(wasm.contains("Content-Length: 4\r\n"), "{wasm}");
        assert!(wasm.ends_with("\r\n\r\n\0asm"), "{wasm:?}");

        let head = ask(port, "HEAD /index.html");
        assert!(head.starts_with("HTTP/1.1 200"), "{head}");
        assert!(head.ends_with("\r\n\r\n"), "HEAD has no body: {head:?}");

        assert!(ask(port, "GET /../etc/passwd").starts_with("HTTP/1.1 403"));
        assert!(ask(port, "GET /nothing.js").starts_with("HTTP/1.1 404"));
        assert!(ask(port, "DELETE /index.html").starts_with("HTTP/1.1 405"));
    }
}
