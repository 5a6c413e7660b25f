//! The page's tasks: `setup-web` (tools, each checked before it is installed), `build` (a
//! release `dist/` with relative paths), `serve` (that `dist/` on 127.0.0.1), and the browser
//! tests ([`web_tests`]).
//!
//! Offline machines reach only the package registries, so every tool comes from one:
//! crates.io (wasm-bindgen-cli, trunk, wasm-pack), npm (binaryen's wasm-opt) and Debian
//! (chromium, chromium-driver).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::process::Command;

use crate::{output, run};

/// Trunk: 0.22 needs a newer rustc than this workspace's toolchain.
const TRUNK_VERSION: &str = "0.21.14";
/// binaryen from npm (Debian's 108 is too old for wasm-bindgen's output); Trunk.toml pins
/// `wasm_opt = "version_132"` to match.
const BINARYEN_VERSION: &str = "132.0.0";
/// Where the npm binaryen lives, under the workspace's target dir.
const BINARYEN_DIR: &str = "target/tools/binaryen";
/// Debian's Chromium and its WebDriver.
const CHROMIUM: &str = "/usr/bin/chromium";
/// Debian's chromedriver.
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";
/// The release build's output.
const DIST: &str = "dist";
/// Default port of `cargo xtask serve`.
const DEFAULT_PORT: u16 = 8080;

/// The workspace root (xtask's parent directory).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The wasm-bindgen version the lock file pins; the CLI must match it exactly.
fn locked_version(package: &str) -> Option<String> {
    let lock = std::fs::read_to_string(root().join("Cargo.lock")).ok()?;
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == format!("name = \"{package}\"") {
            let version = lines.next()?.trim().strip_prefix("version = \"")?;
            return Some(version.trim_end_matches('"').to_string());
        }
    }
    None
}

/// The version word a tool prints for `--version` (`trunk 0.21.14` -> `0.21.14`).
fn tool_version(program: &str) -> Option<String> {
    let text = output(program, &["--version"])?;
    text.split_whitespace().nth(1).map(str::to_string)
}

/// `cargo install` of an exact version, first with the crate's own lock file; if that does
/// not resolve (the registry here lacks a few locked versions, e.g. webpki-roots 1.0.11 for
/// wasm-bindgen-cli 0.2.130), once more resolving afresh.
fn cargo_install(krate: &str, version: Option<&str>) -> Result<(), ()> {
    let mut args = vec!["install", krate];
    if let Some(v) = version {
        args.extend(["--version", v]);
    }
    let mut locked = args.clone();
    locked.push("--locked");
    if run("cargo", &locked).is_ok() {
        return Ok(());
    }
    eprintln!(
        "xtask: `cargo install {krate} --locked` failed; retrying without the crate's lock file"
    );
    run("cargo", &args)
}

fn ensure_wasm_target() -> Result<(), ()> {
    let installed = output("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    if installed
        .lines()
        .any(|l| l.trim() == "wasm32-unknown-unknown")
    {
        return Ok(());
    }
    run("rustup", &["target", "add", "wasm32-unknown-unknown"])
}

fn ensure_wasm_bindgen() -> Result<(), ()> {
    let Some(want) = locked_version("wasm-bindgen") else {
        eprintln!("xtask: no wasm-bindgen in Cargo.lock; run `cargo generate-lockfile`");
        return Err(());
    };
    match tool_version("wasm-bindgen") {
        Some(v) if v == want => Ok(()),
        have => {
            eprintln!(
                "xtask: wasm-bindgen CLI {} found, {want} needed",
                have.as_deref().unwrap_or("not")
            );
            cargo_install("wasm-bindgen-cli", Some(&want))
        }
    }
}

fn ensure_trunk() -> Result<(), ()> {
    if tool_version("trunk").as_deref() == Some(TRUNK_VERSION) {
        return Ok(());
    }
    cargo_install("trunk", Some(TRUNK_VERSION))
}

fn ensure_wasm_pack() -> Result<(), ()> {
    if tool_version("wasm-pack").is_some() {
        return Ok(());
    }
    // crates.io's wasm-pack (the npm package downloads a binary, which fails offline).
    cargo_install("wasm-pack", None)
}

/// The npm binaryen's bin directory (holding wasm-opt).
fn binaryen_bin() -> PathBuf {
    root().join(BINARYEN_DIR).join("node_modules").join(".bin")
}

fn ensure_binaryen() -> Result<(), ()> {
    let wasm_opt = binaryen_bin().join("wasm-opt");
    let major = BINARYEN_VERSION
        .split('.')
        .next()
        .unwrap_or(BINARYEN_VERSION);
    let have = output(&wasm_opt.to_string_lossy(), &["--version"]).unwrap_or_default();
    if have.contains(&format!("version {major}")) {
        return Ok(());
    }
    let dir = root().join(BINARYEN_DIR);
    if std::fs::create_dir_all(&dir).is_err() {
        eprintln!("xtask: cannot create {}", dir.display());
        return Err(());
    }
    let package = format!("binaryen@{BINARYEN_VERSION}");
    run(
        "npm",
        &[
            "install",
            "--prefix",
            &dir.to_string_lossy(),
            "--no-audit",
            "--no-fund",
            &package,
        ],
    )
    .inspect_err(|()| {
        eprintln!("xtask: wasm-opt comes from npm; install node and npm (`apt-get install npm`)")
    })
}

fn is_root() -> bool {
    output("id", &["-u"]).is_some_and(|u| u.trim() == "0")
}

/// Debian's chromium and chromium-driver, when /usr/bin/chromium is missing.
pub fn ensure_chromium() -> Result<(), ()> {
    if Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists() {
        return Ok(());
    }
    let apt = |args: &[&str]| {
        if is_root() {
            run("apt-get", args)
        } else {
            let mut with = vec!["apt-get"];
            with.extend_from_slice(args);
            run("sudo", &with)
        }
    };
    apt(&["update"])?;
    apt(&["install", "-y", "chromium", "chromium-driver"])
}

/// Everything the page's build needs (wasm target, wasm-bindgen CLI at the locked version,
/// Trunk, wasm-opt); with `browser`, also wasm-pack and Chromium for the browser tests.
pub fn setup_web(browser: bool) -> Result<(), ()> {
    ensure_wasm_target()?;
    ensure_wasm_bindgen()?;
    ensure_trunk()?;
    ensure_binaryen()?;
    if browser {
        ensure_wasm_pack()?;
        ensure_chromium()?;
    }
    Ok(())
}

/// PATH with the npm binaryen first, so Trunk finds wasm-opt 132 rather than Debian's.
fn path_with_binaryen() -> String {
    let old = std::env::var("PATH").unwrap_or_default();
    format!("{}:{old}", binaryen_bin().display())
}

/// `cargo xtask build`: a release `dist/` whose paths are relative (`--public-url ./`), so it
/// works from any sub-path (GitHub Pages) and requests nothing from other hosts.
pub fn build() -> Result<(), ()> {
    setup_web(false)?;
    let root = root();
    eprintln!("xtask: $ trunk build --release --public-url ./");
    let status = Command::new("trunk")
        .args(["build", "--release", "--public-url", "./"])
        .current_dir(&root)
        .env("PATH", path_with_binaryen())
        .status();
    match status {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("xtask: trunk build failed ({other:?})");
            return Err(());
        }
    }
    report_sizes(&root.join(DIST));
    Ok(())
}

/// Prints each .wasm in `dir` with its raw and gzipped (level 9) size.
fn report_sizes(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "wasm") {
            let raw = entry.metadata().map(|m| m.len()).unwrap_or(0);
            let gz = output(
                "sh",
                &["-c", &format!("gzip -9 -c '{}' | wc -c", path.display())],
            )
            .and_then(|s| s.trim().parse::<u64>().ok());
            let mb = |b: u64| b as f64 / 1_000_000.0;
            match gz {
                Some(gz) => eprintln!(
                    "xtask: {}: {:.2} MB raw, {:.2} MB gzipped",
                    path.display(),
                    mb(raw),
                    mb(gz)
                ),
                None => eprintln!("xtask: {}: {:.2} MB raw", path.display(), mb(raw)),
            }
        }
    }
}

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
    let dist = root().join(DIST);
    if !dist.join("index.html").exists() {
        eprintln!(
            "xtask: {} has no index.html; run `cargo xtask build`",
            dist.display()
        );
        return Err(());
    }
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
    serve_dir(listener, dist);
    Ok(())
}

/// Answers requests on `listener` from the files under `dist`, one thread per connection.
fn serve_dir(listener: TcpListener, dist: PathBuf) {
    for stream in listener.incoming().flatten() {
        let dist = dist.clone();
        std::thread::spawn(move || {
            let _ = respond(stream, &dist);
        });
    }
}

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

/// Answers one HTTP/1.1 GET or HEAD from `dist`, then closes the connection.
fn respond(stream: TcpStream, dist: &Path) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    // Skip the headers.
    let mut line = String::new();
    while reader.read_line(&mut line)? > 2 {
        line.clear();
    }
    let mut parts = request.split_whitespace();
    let method = parts.next().unwrap_or("");
    let target = parts.next().unwrap_or("/");
    let mut stream = stream;
    let (status, body, kind) = match (method, resolve(dist, target)) {
        ("GET" | "HEAD", Some(path)) => match std::fs::File::open(&path) {
            Ok(mut f) => {
                let mut body = Vec::new();
                f.read_to_end(&mut body)?;
                ("200 OK", body, content_type(&path))
            }
            Err(_) => ("404 Not Found", b"not found\n".to_vec(), "text/plain"),
        },
        ("GET" | "HEAD", None) => ("403 Forbidden", b"forbidden\n".to_vec(), "text/plain"),
        _ => (
            "405 Method Not Allowed",
            b"GET only\n".to_vec(),
            "text/plain",
        ),
    };
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    if method != "HEAD" {
        stream.write_all(&body)?;
    }
    stream.flush()
}

/// The browser tests of crates/web in headless Chromium, on WebGL2 and WebGPU
/// (crates/web/webdriver.json adds `--enable-unsafe-webgpu`). wasm-pack runs offline with
/// Debian's chromedriver and the installed wasm-bindgen CLI (its "failed to get wasm-pack
/// version" warning is harmless).
pub fn web_tests() -> Result<(), ()> {
    setup_web(true)?;
    let root = root();
    let args = [
        "test",
        "--headless",
        "--chrome",
        "--chromedriver",
        CHROMEDRIVER,
        "--mode",
        "no-install",
        "crates/web",
    ];
    eprintln!("xtask: $ wasm-pack {}", args.join(" "));
    let status = Command::new("wasm-pack")
        .args(args)
        .current_dir(&root)
        .env("WASM_BINDGEN_TEST_TIMEOUT", "120")
        .status();
    match status {
        Ok(s) if s.success() => Ok(()),
        other => {
            eprintln!("xtask: browser tests failed ({other:?})");
            Err(())
        }
    }
}

/// Chromium flags for headless runs on an offline machine: no calls home, a WebGPU adapter
/// (SwiftShader) whose canvas shows in screenshots.
const CHROMIUM_ARGS: [&str; 12] = [
    "--headless",
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--enable-unsafe-webgpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--use-angle=swiftshader",
    "--window-size=1280,800",
    "--hide-scrollbars",
];

/// One HTTP/1.1 request (Connection: close) to a local WebDriver; returns the response body.
fn http(port: u16, method: &str, path: &str, body: &str) -> std::io::Result<String> {
    let mut stream = TcpStream::connect(("127.0.0.1", port))?;
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )?;
    // Read the headers, then exactly Content-Length bytes: chromedriver may keep the
    // connection open whatever we ask.
    let mut reader = BufReader::new(stream);
    let mut length = 0usize;
    let mut line = String::new();
    loop {
        line.clear();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" {
            break;
        }
        if let Some((name, value)) = line.split_once(':') {
            if name.eq_ignore_ascii_case("content-length") {
                length = value.trim().parse().unwrap_or(0);
            }
        }
    }
    let mut body = vec![0u8; length];
    reader.read_exact(&mut body)?;
    Ok(String::from_utf8_lossy(&body).into_owned())
}

/// The string after `"key":"` in a JSON text, up to its closing quote (escapes dropped).
fn json_string(text: &str, key: &str) -> Option<String> {
    let start = text.find(&format!("\"{key}\":\""))? + key.len() + 4;
    let mut out = String::new();
    let mut chars = text[start..].chars();
    while let Some(c) = chars.next() {
        match c {
            '"' => return Some(out),
            '\\' => out.extend(chars.next()),
            c => out.push(c),
        }
    }
    None
}

fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let digits: Vec<u8> = text
        .bytes()
        .filter(|&c| c != b'=')
        .map(value)
        .collect::<Option<_>>()?;
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let mut n = 0u32;
        for (i, d) in chunk.iter().enumerate() {
            n |= u32::from(*d) << (18 - 6 * i);
        }
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Some(out)
}

fn free_port() -> Option<u16> {
    TcpListener::bind(("127.0.0.1", 0))
        .ok()?
        .local_addr()
        .ok()
        .map(|a| a.port())
}

/// `cargo xtask screenshot [--backend webgl2|webgpu] [--out FILE] [--no-build]`: serves
/// `dist/` on a free local port, opens it in headless Chromium through chromedriver, waits for
/// the first rendered frame (or the error banner), prints the time to it, and saves a PNG
/// (default `artifacts/page-<backend>.png`).
pub fn screenshot(args: &[String]) -> Result<(), ()> {
    let mut backend = String::from("webgl2");
    let mut out = None;
    let mut build_first = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.clone().next()) {
            ("--backend", Some(b)) => {
                backend = b.clone();
                it.next();
            }
            ("--out", Some(o)) => {
                out = Some(PathBuf::from(o));
                it.next();
            }
            ("--no-build", _) => build_first = false,
            (other, _) => {
                eprintln!("xtask: screenshot: bad option `{other}` (--backend webgl2|webgpu, --out FILE, --no-build)");
                return Err(());
            }
        }
    }
    let out = out.unwrap_or_else(|| root().join("artifacts").join(format!("page-{backend}.png")));
    ensure_chromium()?;
    if build_first {
        build()?;
    }
    let dist = root().join(DIST);
    let Ok(listener) = TcpListener::bind(("127.0.0.1", 0)) else {
        eprintln!("xtask: cannot listen on 127.0.0.1");
        return Err(());
    };
    let Ok(site_port) = listener.local_addr().map(|a| a.port()) else {
        return Err(());
    };
    std::thread::spawn(move || serve_dir(listener, dist));
    let Some(driver_port) = free_port() else {
        eprintln!("xtask: no free port for chromedriver");
        return Err(());
    };
    let mut driver = match Command::new(CHROMEDRIVER)
        .arg(format!("--port={driver_port}"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        Ok(d) => d,
        Err(e) => {
            eprintln!("xtask: cannot start {CHROMEDRIVER}: {e}");
            return Err(());
        }
    };
    let result = drive(driver_port, site_port, &backend, &out);
    let _ = driver.kill();
    let _ = driver.wait();
    result
}

fn drive(driver_port: u16, site_port: u16, backend: &str, out: &Path) -> Result<(), ()> {
    let fail = |what: &str| {
        eprintln!("xtask: screenshot: {what}");
    };
    let profile = std::env::temp_dir().join(format!("idlab-chromium-{}", std::process::id()));
    let mut flags: Vec<String> = CHROMIUM_ARGS.iter().map(|a| format!("\"{a}\"")).collect();
    flags.push(format!("\"--user-data-dir={}\"", profile.display()));
    let caps = format!(
        "{{\"capabilities\":{{\"alwaysMatch\":{{\"browserName\":\"chrome\",\"goog:chromeOptions\":{{\"binary\":\"{CHROMIUM}\",\"args\":[{}]}}}}}}}}",
        flags.join(",")
    );
    // chromedriver takes a moment to listen.
    let mut session = None;
    for _ in 0..50 {
        if let Ok(body) = http(driver_port, "POST", "/session", &caps) {
            session = json_string(&body, "sessionId");
            if session.is_none() {
                fail(&format!("no session: {body}"));
                return Err(());
            }
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let Some(id) = session else {
        fail("chromedriver did not answer");
        return Err(());
    };
    let url = format!("http://127.0.0.1:{site_port}/?backend={backend}");
    let result = (|| {
        let started = std::time::Instant::now();
        http(
            driver_port,
            "POST",
            &format!("/session/{id}/url"),
            &format!("{{\"url\":\"{url}\"}}"),
        )
        .map_err(|e| fail(&format!("navigate: {e}")))?;
        let probe = r#"{"script":"const b=document.body; const e=document.getElementById('error-banner'); if (e && !e.hidden) return 'error|' + e.textContent; if (b.dataset.firstFrameMs) return 'ready|' + b.dataset.backend + '|' + b.dataset.firstFrameMs; return 'wait';","args":[]}"#;
        loop {
            let body = http(
                driver_port,
                "POST",
                &format!("/session/{id}/execute/sync"),
                probe,
            )
            .map_err(|e| fail(&format!("probe: {e}")))?;
            let state = json_string(&body, "value").unwrap_or_default();
            if let Some(rest) = state.strip_prefix("ready|") {
                let (name, ms) = rest.split_once('|').unwrap_or((rest, "?"));
                eprintln!("xtask: first frame on {name} after {ms} ms from navigation start");
                break;
            }
            if let Some(msg) = state.strip_prefix("error|") {
                fail(&format!("the page shows an error: {msg}"));
                // Still take the picture: it shows the banner.
                break;
            }
            if started.elapsed() > std::time::Duration::from_secs(60) {
                fail("no frame within 60 s");
                return Err(());
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        // A few more frames so that the canvas has been presented.
        std::thread::sleep(std::time::Duration::from_millis(300));
        let body = http(driver_port, "GET", &format!("/session/{id}/screenshot"), "")
            .map_err(|e| fail(&format!("screenshot: {e}")))?;
        let png = json_string(&body, "value")
            .and_then(|b| base64_decode(&b))
            .ok_or_else(|| fail("no image in the screenshot answer"))?;
        if let Some(dir) = out.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        std::fs::write(out, &png).map_err(|e| fail(&format!("write {}: {e}", out.display())))?;
        eprintln!("xtask: wrote {} ({} bytes)", out.display(), png.len());
        Ok(())
    })();
    let _ = http(driver_port, "DELETE", &format!("/session/{id}"), "");
    let _ = std::fs::remove_dir_all(&profile);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_a_known_text() {
        assert_eq!(base64_decode("aWRsYWI=").as_deref(), Some(&b"idlab"[..]));
        assert_eq!(base64_decode("aWRsYWIh").as_deref(), Some(&b"idlab!"[..]));
        assert_eq!(
            json_string(r#"{"value":"a\/b"}"#, "value").as_deref(),
            Some("a/b")
        );
    }

    #[test]
    fn request_paths_stay_inside_dist() {
        let dist = Path::new("/srv/dist");
        assert_eq!(
            resolve(dist, "/a/b.js?v=1"),
            Some(PathBuf::from("/srv/dist/a/b.js"))
        );
        assert_eq!(resolve(dist, "/../etc/passwd"), None);
        assert_eq!(resolve(dist, "/a/../../x"), None);
    }

    #[test]
    fn wasm_is_served_as_application_wasm() {
        assert_eq!(content_type(Path::new("x_bg.wasm")), "application/wasm");
    }
}
