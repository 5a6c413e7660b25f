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
    if output("npm", &["--version"]).is_none() {
        eprintln!(
            "xtask: npm not found (wasm-opt comes from npm's binaryen); installing Debian's npm"
        );
        apt_install(&["npm"], false)?;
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

/// `apt-get update` then `apt-get install -y packages` (through sudo unless root), with the
/// packages' recommendations or without.
fn apt_install(packages: &[&str], recommends: bool) -> Result<(), ()> {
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
    let mut args = vec!["install", "-y"];
    if !recommends {
        args.push("--no-install-recommends");
    }
    args.extend_from_slice(packages);
    apt(&args)
}

/// Debian's chromium and chromium-driver, when /usr/bin/chromium is missing.
pub fn ensure_chromium() -> Result<(), ()> {
    if Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists() {
        return Ok(());
    }
    // With recommendations: fonts-liberation for the page's text in screenshots.
    apt_install(&["chromium", "chromium-driver"], true)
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

/// Each .wasm in `dir` with its raw and gzipped (level 9) size in bytes.
pub fn wasm_sizes(dir: &Path) -> Vec<(PathBuf, u64, Option<u64>)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "wasm") {
            let raw = entry.metadata().map(|m| m.len()).unwrap_or(0);
            let gz = output(
                "sh",
                &["-c", &format!("gzip -9 -c '{}' | wc -c", path.display())],
            )
            .and_then(|s| s.trim().parse::<u64>().ok());
            out.push((path, raw, gz));
        }
    }
    out
}

/// Prints each .wasm in `dir` with its raw and gzipped (level 9) size.
fn report_sizes(dir: &Path) {
    let mb = |b: u64| b as f64 / 1_000_000.0;
    for (path, raw, gz) in wasm_sizes(dir) {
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

/// `text` as a JSON string literal (quotes included).
fn json_quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if u32::from(c) < 0x20 => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn free_port() -> Option<u16> {
    TcpListener::bind(("127.0.0.1", 0))
        .ok()?
        .local_addr()
        .ok()
        .map(|a| a.port())
}

/// How long the page may take to its first frame (or its error banner).
const FIRST_FRAME_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// How the served page started.
#[derive(Debug, Clone, PartialEq)]
pub enum PageStart {
    /// It drew its first frame: the backend it shows and `<body data-first-frame-ms>`.
    Ready {
        /// "WebGPU" or "WebGL2", from `<body data-backend>`.
        backend: String,
        /// ms from navigation start to the first rendered frame.
        first_frame_ms: f64,
    },
    /// It shows its error banner, with this text.
    Error(String),
}

/// A headless Chromium driven through Debian's chromedriver (WebDriver over HTTP), with
/// `dist/` served on a free local port and a fresh profile. Dropping it ends the session,
/// stops chromedriver and removes the profile.
pub struct Browser {
    driver: std::process::Child,
    driver_port: u16,
    site_port: u16,
    session: String,
    profile: PathBuf,
}

impl Browser {
    /// Serves `dist/` (which must have been built), starts chromedriver and a session.
    pub fn start() -> Result<Browser, ()> {
        ensure_chromium()?;
        let dist = root().join(DIST);
        if !dist.join("index.html").exists() {
            eprintln!(
                "xtask: {} has no index.html; run `cargo xtask build`",
                dist.display()
            );
            return Err(());
        }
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
        let driver = Command::new(CHROMEDRIVER)
            .arg(format!("--port={driver_port}"))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .map_err(|e| eprintln!("xtask: cannot start {CHROMEDRIVER}: {e}"))?;
        static SESSIONS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
        let n = SESSIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let profile =
            std::env::temp_dir().join(format!("idlab-chromium-{}-{n}", std::process::id()));
        let mut browser = Browser {
            driver,
            driver_port,
            site_port,
            session: String::new(),
            profile,
        };
        let mut flags: Vec<String> = CHROMIUM_ARGS.iter().map(|a| json_quote(a)).collect();
        flags.push(json_quote(&format!(
            "--user-data-dir={}",
            browser.profile.display()
        )));
        let caps = format!(
            "{{\"capabilities\":{{\"alwaysMatch\":{{\"browserName\":\"chrome\",\"timeouts\":{{\"script\":120000}},\"goog:chromeOptions\":{{\"binary\":{},\"args\":[{}]}}}}}}}}",
            json_quote(CHROMIUM),
            flags.join(",")
        );
        // chromedriver takes a moment to listen.
        for _ in 0..100 {
            if let Ok(body) = http(driver_port, "POST", "/session", &caps) {
                match json_string(&body, "sessionId") {
                    Some(id) => {
                        browser.session = id;
                        return Ok(browser);
                    }
                    None => {
                        eprintln!("xtask: chromedriver gave no session: {body}");
                        return Err(());
                    }
                }
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        eprintln!("xtask: chromedriver did not answer on port {driver_port}");
        Err(())
    }

    /// One WebDriver command of this session (`suffix` after `/session/{id}`).
    fn command(&self, method: &str, suffix: &str, body: &str) -> Result<String, ()> {
        let path = format!("/session/{}{suffix}", self.session);
        http(self.driver_port, method, &path, body)
            .map_err(|e| eprintln!("xtask: webdriver {method} {suffix}: {e}"))
    }

    /// Navigates to the served page with `query` (e.g. `?backend=webgl2`).
    pub fn open(&self, query: &str) -> Result<(), ()> {
        let url = format!("http://127.0.0.1:{}/{query}", self.site_port);
        let body = format!("{{\"url\":{}}}", json_quote(&url));
        self.command("POST", "/url", &body).map(|_| ())
    }

    /// The string a script returns; Err (with the browser's message) if it throws or returns
    /// something else.
    fn value(body: &str) -> Result<String, ()> {
        if let Some(v) = json_string(body, "value") {
            return Ok(v);
        }
        match json_string(body, "message") {
            Some(m) => eprintln!("xtask: script failed: {m}"),
            None => eprintln!("xtask: script returned no string: {body}"),
        }
        Err(())
    }

    /// Runs `script` (a function body) in the page; it must return a string.
    pub fn run(&self, script: &str) -> Result<String, ()> {
        let body = format!("{{\"script\":{},\"args\":[]}}", json_quote(script));
        Self::value(&self.command("POST", "/execute/sync", &body)?)
    }

    /// Runs `script` in the page; it finishes by calling its last argument with a string.
    pub fn run_async(&self, script: &str) -> Result<String, ()> {
        let body = format!("{{\"script\":{},\"args\":[]}}", json_quote(script));
        Self::value(&self.command("POST", "/execute/async", &body)?)
    }

    /// Waits until the page has drawn its first frame or shows its error banner; Err after
    /// [`FIRST_FRAME_TIMEOUT`] without either.
    pub fn wait_for_start(&self) -> Result<PageStart, ()> {
        let probe = "const b = document.body; const e = document.getElementById('error-banner'); \
            if (e && !e.hidden) return 'error|' + e.textContent; \
            if (b && b.dataset.firstFrameMs) return 'ready|' + b.dataset.backend + '|' + b.dataset.firstFrameMs; \
            return 'wait';";
        let started = std::time::Instant::now();
        loop {
            let state = self.run(probe)?;
            if let Some(rest) = state.strip_prefix("ready|") {
                let (backend, ms) = rest.split_once('|').unwrap_or((rest, ""));
                return Ok(PageStart::Ready {
                    backend: backend.to_string(),
                    first_frame_ms: ms.parse().unwrap_or(f64::NAN),
                });
            }
            if let Some(msg) = state.strip_prefix("error|") {
                return Ok(PageStart::Error(msg.to_string()));
            }
            if started.elapsed() > FIRST_FRAME_TIMEOUT {
                eprintln!(
                    "xtask: the page drew no frame within {} s",
                    FIRST_FRAME_TIMEOUT.as_secs()
                );
                return Err(());
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    }

    /// Saves a PNG of the window to `out`; returns its size in bytes.
    pub fn screenshot(&self, out: &Path) -> Result<usize, ()> {
        let body = self.command("GET", "/screenshot", "")?;
        let png = json_string(&body, "value")
            .and_then(|b| base64_decode(&b))
            .ok_or_else(|| eprintln!("xtask: no image in the screenshot answer"))?;
        if let Some(dir) = out.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        std::fs::write(out, &png).map_err(|e| eprintln!("xtask: write {}: {e}", out.display()))?;
        Ok(png.len())
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = self.command("DELETE", "", "");
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

/// `cargo xtask screenshot [--backend webgl2|webgpu] [--out FILE] [--no-build]`: builds
/// `dist/`, then [`shoot`]s it.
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
    let out = out.unwrap_or_else(|| screenshot_path(&backend));
    if build_first {
        build()?;
    }
    shoot(&backend, &out).map(|_| ())
}

/// Where the screenshot of `backend` goes by default: `artifacts/page-<backend>.png`.
pub fn screenshot_path(backend: &str) -> PathBuf {
    root().join("artifacts").join(format!("page-{backend}.png"))
}

/// Opens the served `dist/` on `backend` (`webgl2` or `webgpu`) in headless Chromium, waits
/// for the first rendered frame, prints the time to it and saves a PNG to `out`. Fails if the
/// page shows its error banner (the PNG, showing it, is still written), draws no frame within
/// a minute, or starts on another backend than asked. Returns the ms to the first frame.
pub fn shoot(backend: &str, out: &Path) -> Result<f64, ()> {
    let browser = Browser::start()?;
    browser.open(&format!("?backend={backend}"))?;
    let start = browser.wait_for_start()?;
    // A few more frames so that the canvas has been presented.
    std::thread::sleep(std::time::Duration::from_millis(300));
    let bytes = browser.screenshot(out)?;
    eprintln!("xtask: wrote {} ({bytes} bytes)", out.display());
    match start {
        PageStart::Ready {
            backend: shown,
            first_frame_ms,
        } => {
            eprintln!(
                "xtask: first frame on {shown} after {first_frame_ms} ms from navigation start"
            );
            if !shown.eq_ignore_ascii_case(backend) {
                eprintln!("xtask: screenshot: asked for {backend}, the page runs {shown}");
                return Err(());
            }
            Ok(first_frame_ms)
        }
        PageStart::Error(msg) => {
            eprintln!("xtask: screenshot: the page shows its error banner: {msg}");
            Err(())
        }
    }
}

/// One backend's page budgets, measured in headless Chromium.
#[derive(Debug, Default, Clone)]
pub struct PageBudgets {
    /// ms from navigation start to the first rendered frame (fresh profile, cold cache).
    pub first_frame_ms: f64,
    /// Mean interval between the page's animation frames, ms.
    pub frame_interval_ms: f64,
    /// Main-thread ms of the page's animation-frame callback (step, sheet, charts, draw):
    /// mean, 95th percentile and max over the measured frames.
    pub frame_ms: [f64; 3],
    /// Frames measured.
    pub frames: usize,
    /// `idlab.stepsPerSecond()` after `idlab.step(20)`.
    pub steps_per_second: f64,
    /// Simulated seconds per real second during `idlab.step(20)`.
    pub step_speed: f64,
}

/// Frames the frame-time measurement waits for.
const MEASURED_FRAMES: usize = 120;

/// Measures the page on `backend`: first frame, the page's own animation-frame callback
/// (timed by wrapping `window.requestAnimationFrame`, which the page calls every frame) over
/// [`MEASURED_FRAMES`] frames, then `idlab.step(20)` and `idlab.stepsPerSecond()`.
pub fn measure_page(backend: &str) -> Result<PageBudgets, ()> {
    let browser = Browser::start()?;
    browser.open(&format!("?backend={backend}"))?;
    let first_frame_ms = match browser.wait_for_start()? {
        PageStart::Ready {
            backend: shown,
            first_frame_ms,
        } => {
            if !shown.eq_ignore_ascii_case(backend) {
                eprintln!("xtask: bench: asked for {backend}, the page runs {shown}");
                return Err(());
            }
            first_frame_ms
        }
        PageStart::Error(msg) => {
            eprintln!("xtask: bench: the page shows its error banner: {msg}");
            return Err(());
        }
    };
    let frames_script = format!(
        r#"const done = arguments[arguments.length - 1];
const n = {MEASURED_FRAMES};
const original = window.requestAnimationFrame;
const busy = [], gaps = [];
let last = null;
window.requestAnimationFrame = function (cb) {{
  return original.call(window, function (ts) {{
    const t0 = performance.now();
    try {{ cb(ts); }} finally {{
      if (busy.length < n) {{
        busy.push(performance.now() - t0);
        if (last !== null) gaps.push(ts - last);
        last = ts;
      }}
    }}
  }});
}};
const started = performance.now();
(function poll() {{
  if (busy.length >= n || performance.now() - started > 20000) {{
    window.requestAnimationFrame = original;
    if (busy.length === 0) {{ done('none'); return; }}
    const mean = a => a.reduce((s, x) => s + x, 0) / Math.max(a.length, 1);
    const sorted = busy.slice().sort((a, b) => a - b);
    const p95 = sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * 0.95))];
    done([busy.length, mean(gaps), mean(busy), p95, sorted[sorted.length - 1]].join('|'));
  }} else setTimeout(poll, 50);
}})();"#
    );
    let frames = browser.run_async(&frames_script)?;
    if frames == "none" {
        eprintln!("xtask: bench: the page requested no animation frame in 20 s");
        return Err(());
    }
    let f: Vec<f64> = frames.split('|').filter_map(|x| x.parse().ok()).collect();
    if f.len() != 5 {
        eprintln!("xtask: bench: unexpected frame measurement `{frames}`");
        return Err(());
    }
    let steps = browser.run(
        "const t0 = performance.now(); idlab.step(20); const ms = performance.now() - t0; \
         return [idlab.stepsPerSecond(), 20000 / ms].join('|');",
    )?;
    let s: Vec<f64> = steps.split('|').filter_map(|x| x.parse().ok()).collect();
    if s.len() != 2 {
        eprintln!("xtask: bench: unexpected step measurement `{steps}`");
        return Err(());
    }
    Ok(PageBudgets {
        first_frame_ms,
        frame_interval_ms: f[1],
        frame_ms: [f[2], f[3], f[4]],
        frames: f[0] as usize,
        steps_per_second: s[0],
        step_speed: s[1],
    })
}

/// `cargo xtask bench --page [--no-build]`: builds `dist/`, measures it on WebGL2 and WebGPU
/// and prints the page's budgets as a table.
pub fn bench_page(build_first: bool) -> Result<(), ()> {
    if build_first {
        build()?;
    }
    let sizes = wasm_sizes(&root().join(DIST));
    let Some(&(_, raw, gz)) = sizes.first() else {
        eprintln!("xtask: bench: no .wasm in dist/; run `cargo xtask build`");
        return Err(());
    };
    let backends = ["webgl2", "webgpu"];
    let mut measured = Vec::new();
    for b in backends {
        eprintln!("xtask: bench: measuring the page on {b}");
        measured.push(measure_page(b)?);
    }
    let mb = |b: u64| format!("{:.2} MB", b as f64 / 1_000_000.0);
    let mut rows: Vec<(String, String, String, String)> = vec![
        (
            "release .wasm, raw".into(),
            mb(raw),
            "(the same file)".into(),
            String::new(),
        ),
        (
            "release .wasm, gzip -9".into(),
            gz.map_or_else(|| "?".into(), mb),
            "(the same file)".into(),
            "< 1.5 MB".into(),
        ),
    ];
    let per = |f: &dyn Fn(&PageBudgets) -> String| -> (String, String) {
        (f(&measured[0]), f(&measured[1]))
    };
    let mut row = |name: &str, f: &dyn Fn(&PageBudgets) -> String, aim: &str| {
        let (a, b) = per(f);
        rows.push((name.to_string(), a, b, aim.to_string()));
    };
    row(
        "navigation to first frame",
        &|m| format!("{:.0} ms", m.first_frame_ms),
        "",
    );
    row(
        "frame interval (mean)",
        &|m| {
            format!(
                "{:.1} ms = {:.0} fps",
                m.frame_interval_ms,
                1000.0 / m.frame_interval_ms
            )
        },
        "16.7 ms = 60 fps",
    );
    row("frames measured", &|m| m.frames.to_string(), "");
    row(
        "main-thread ms/frame mean",
        &|m| format!("{:.2} ms", m.frame_ms[0]),
        "< 16.7 ms",
    );
    row(
        "main-thread ms/frame p95, max",
        &|m| format!("{:.1}, {:.1} ms", m.frame_ms[1], m.frame_ms[2]),
        "",
    );
    row(
        "sim steps/s (stepsPerSecond)",
        &|m| format!("{:.0}", m.steps_per_second),
        "1000 = 1x, 10000 = 10x",
    );
    row(
        "idlab.step(20) speed",
        &|m| format!("{:.1}x real time", m.step_speed),
        "",
    );
    let widths = [30, 22, 22, 18];
    let line = |c: [&str; 4]| {
        println!(
            "{:<w0$} {:>w1$} {:>w2$}   {:<w3$}",
            c[0],
            c[1],
            c[2],
            c[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2],
            w3 = widths[3]
        );
    };
    println!();
    println!("page budgets (headless Chromium, SwiftShader; {MEASURED_FRAMES} frames at the lab's start, running at 1x)");
    line(["budget", "WebGL2", "WebGPU", "aim"]);
    line([
        "-".repeat(30).as_str(),
        &"-".repeat(22),
        &"-".repeat(22),
        &"-".repeat(18),
    ]);
    for (name, a, b, aim) in &rows {
        line([name, a, b, aim]);
    }
    Ok(())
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
