//! A WebDriver client for headless Chromium: Debian's chromedriver on a free local port,
//! spoken to over ureq (plain HTTP to 127.0.0.1) with serde_json bodies, and the served
//! `dist/` on another port.

use std::net::TcpListener;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::page::built_dist;
use crate::serve::serve_dir;
use crate::tools::{ensure_chromium, ensure_firefox, CHROMEDRIVER};

mod wire;
use wire::{
    agent, capabilities, element_id, firefox_capabilities, http, screenshot_png, script_body,
    script_value, session_id,
};

/// How long the page may take to its first frame (or its error banner).
const FIRST_FRAME_TIMEOUT: Duration = Duration::from_secs(60);
/// What a page that has not started is doing: the document's state, whether the wasm's API
/// is there, the body's data attributes and the resources loaded so far with their times.
const START_DIAGNOSTIC: &str = "return JSON.stringify({ \
    ready: document.readyState, idlab: typeof window.idlab, \
    body: document.body ? Object.assign({}, document.body.dataset) : null, \
    resources: performance.getEntriesByType('resource').map(r => \
        r.name.split('/').pop() + ' ' + Math.round(r.startTime) + '+' + Math.round(r.duration) + 'ms'), \
    csp: window.idlabCspViolations || null });";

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

fn free_port() -> Option<u16> {
    TcpListener::bind(("127.0.0.1", 0))
        .ok()?
        .local_addr()
        .ok()
        .map(|a| a.port())
}

/// A headless Chromium driven through Debian's chromedriver (WebDriver over HTTP), with
/// `dist/` served on a free local port and a fresh profile. Dropping it ends the session,
/// stops chromedriver and removes the profile.
pub struct Browser {
    driver: Child,
    agent: ureq::Agent,
    driver_port: u16,
    site_port: u16,
    session: String,
    profile: PathBuf,
    /// The query of the last [`Browser::open`], for the one reload of [`Browser::wait_for_start`].
    last_query: std::cell::RefCell<String>,
    /// The driver leads a process group of its own (Firefox's), ended whole.
    group: bool,
}

/// Which browser: Debian's Chromium, or Firefox ESR through this geckodriver.
enum Engine {
    Chromium,
    Firefox(PathBuf),
}

impl Browser {
    /// Serves `dist/` (which must have been built), starts chromedriver and a session.
    pub fn start() -> Result<Browser, ()> {
        Browser::serving(built_dist()?)
    }

    /// Serves the folder `dist`, starts chromedriver and a session.
    pub fn serving(dist: PathBuf) -> Result<Browser, ()> {
        ensure_chromium()?;
        Browser::launch(Engine::Chromium, dist)
    }

    /// Serves `dist/` (built), starts geckodriver in a virtual X server and a session of
    /// Firefox ESR with a fresh profile (installing them first if missing).
    pub fn start_firefox() -> Result<Browser, ()> {
        let dist = built_dist()?;
        let geckodriver = ensure_firefox()?;
        Browser::launch(Engine::Firefox(geckodriver), dist)
    }

    fn launch(engine: Engine, dist: PathBuf) -> Result<Browser, ()> {
        let Ok(listener) = TcpListener::bind(("127.0.0.1", 0)) else {
            eprintln!("xtask: cannot listen on 127.0.0.1");
            return Err(());
        };
        let Ok(site_port) = listener.local_addr().map(|a| a.port()) else {
            return Err(());
        };
        std::thread::spawn(move || serve_dir(listener, dist));
        let Some(driver_port) = free_port() else {
            eprintln!("xtask: no free port for the WebDriver");
            return Err(());
        };
        let driver = match &engine {
            Engine::Chromium => Command::new(CHROMEDRIVER)
                .arg(format!("--port={driver_port}"))
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .map_err(|e| eprintln!("xtask: cannot start {CHROMEDRIVER}: {e}"))?,
            // In a virtual X server with Mesa's software GL: Firefox's -headless finds no GL
            // driver here (the page would show its no-WebGL2 banner). Its own process group,
            // so that Drop ends xvfb-run, Xvfb, geckodriver and Firefox together.
            Engine::Firefox(geckodriver) => Command::new("xvfb-run")
                .args(["-a", "-s", "-screen 0 1280x1024x24"])
                .arg(geckodriver)
                .arg(format!("--port={driver_port}"))
                .env("LIBGL_ALWAYS_SOFTWARE", "1")
                .env_remove("MOZ_HEADLESS")
                .process_group(0)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .map_err(|e| eprintln!("xtask: cannot start xvfb-run geckodriver: {e}"))?,
        };
        static SESSIONS: AtomicU32 = AtomicU32::new(0);
        let n = SESSIONS.fetch_add(1, Ordering::Relaxed);
        let profile =
            std::env::temp_dir().join(format!("idlab-chromium-{}-{n}", std::process::id()));
        let mut browser = Browser {
            driver,
            agent: agent(),
            driver_port,
            site_port,
            session: String::new(),
            profile,
            last_query: std::cell::RefCell::new(String::new()),
            group: matches!(engine, Engine::Firefox(_)),
        };
        let caps = match engine {
            Engine::Chromium => capabilities(&browser.profile),
            Engine::Firefox(_) => firefox_capabilities(),
        };
        let url = format!("http://127.0.0.1:{driver_port}/session");
        // The driver takes a moment to listen (xvfb-run and geckodriver a few seconds).
        for _ in 0..300 {
            if let Ok(body) = http(&browser.agent, "POST", &url, &caps) {
                let reply: Value = serde_json::from_str(&body).unwrap_or(Value::Null);
                match session_id(&reply) {
                    Some(id) => {
                        browser.session = id.to_string();
                        return Ok(browser);
                    }
                    None => {
                        eprintln!("xtask: the WebDriver gave no session: {body}");
                        return Err(());
                    }
                }
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        eprintln!("xtask: the WebDriver did not answer on port {driver_port}");
        Err(())
    }

    /// One WebDriver command of this session (`suffix` after `/session/{id}`); its reply.
    fn command(&self, method: &str, suffix: &str, body: &Value) -> Result<Value, ()> {
        let url = format!(
            "http://127.0.0.1:{}/session/{}{suffix}",
            self.driver_port, self.session
        );
        let text = http(&self.agent, method, &url, body)
            .map_err(|e| eprintln!("xtask: webdriver {method} {suffix}: {e}"))?;
        serde_json::from_str(&text)
            .map_err(|e| eprintln!("xtask: webdriver {method} {suffix}: {e}: {text}"))
    }

    /// Navigates to the served page with `query` (e.g. `?backend=webgl2`).
    pub fn open(&self, query: &str) -> Result<(), ()> {
        *self.last_query.borrow_mut() = query.to_string();
        let url = format!("http://127.0.0.1:{}/{query}", self.site_port);
        self.command("POST", "/url", &json!({ "url": url }))
            .map(|_| ())
    }

    fn script(&self, suffix: &str, script: &str) -> Result<String, ()> {
        let reply = self.command("POST", suffix, &script_body(script))?;
        script_value(&reply)
            .map(str::to_string)
            .map_err(|msg| eprintln!("xtask: {msg}"))
    }

    /// Runs `script` (a function body) in the page; it must return a string.
    pub fn run(&self, script: &str) -> Result<String, ()> {
        self.script("/execute/sync", script)
    }

    /// Runs `script` in the page; it finishes by calling its last argument with a string.
    pub fn run_async(&self, script: &str) -> Result<String, ()> {
        self.script("/execute/async", script)
    }

    /// The element a script (a function body) returns, as a WebDriver reference; this also
    /// reaches into shadow roots (`return host.shadowRoot.querySelector(...)`).
    pub fn element_by_script(&self, script: &str) -> Result<String, ()> {
        let reply = self.command("POST", "/execute/sync", &script_body(script))?;
        element_id(&reply)
            .map(str::to_string)
            .map_err(|msg| eprintln!("xtask: {msg}"))
    }

    /// The first element matching the CSS selector `css`.
    pub fn find(&self, css: &str) -> Result<String, ()> {
        let body = json!({"using": "css selector", "value": css});
        let reply = self.command("POST", "/element", &body)?;
        element_id(&reply)
            .map(str::to_string)
            .map_err(|msg| eprintln!("xtask: {css}: {msg}"))
    }

    /// Clicks the element, as a user would (WebDriver scrolls it into view first).
    pub fn click(&self, element: &str) -> Result<(), ()> {
        let reply = self.command("POST", &format!("/element/{element}/click"), &json!({}))?;
        ok_or_say(&reply, "click")
    }

    /// Types `keys` into the element as key presses (WebDriver's key codes: `\u{E007}` Enter,
    /// `\u{E009}` Control held until `\u{E000}`).
    pub fn type_keys(&self, element: &str, keys: &str) -> Result<(), ()> {
        let reply = self.command(
            "POST",
            &format!("/element/{element}/value"),
            &json!({ "text": keys }),
        )?;
        ok_or_say(&reply, "typing")
    }

    /// Resizes the window to `width` x `height` CSS px (a tall one shows the whole page).
    pub fn set_window_size(&self, width: u32, height: u32) -> Result<(), ()> {
        let body = json!({ "width": width, "height": height });
        let reply = self.command("POST", "/window/rect", &body)?;
        ok_or_say(&reply, "resizing the window")
    }

    /// Performs WebDriver actions of one mouse (`pointerMove`, `pointerDown`, `pointerUp`, ...
    /// as JSON); a button pressed stays down until an action lifts it.
    pub fn mouse(&self, actions: Value) -> Result<(), ()> {
        let body = json!({"actions": [{
            "type": "pointer", "id": "mouse",
            "parameters": {"pointerType": "mouse"},
            "actions": actions,
        }]});
        let reply = self.command("POST", "/actions", &body)?;
        ok_or_say(&reply, "mouse actions")
    }

    /// Presses a chord of keys on whatever has the focus, as a user does: each key down in
    /// order, then up in reverse (WebDriver's key codes: `\u{E004}` Tab, `\u{E008}` Shift,
    /// `\u{E00A}` Alt, `\u{E00C}` Escape, or a character).
    pub fn press_keys(&self, chord: &[&str]) -> Result<(), ()> {
        let mut actions: Vec<Value> = chord
            .iter()
            .map(|k| json!({"type": "keyDown", "value": k}))
            .collect();
        actions.extend(
            chord
                .iter()
                .rev()
                .map(|k| json!({"type": "keyUp", "value": k})),
        );
        let body = json!({"actions": [{"type": "key", "id": "keyboard", "actions": actions}]});
        let reply = self.command("POST", "/actions", &body)?;
        ok_or_say(&reply, "key presses")
    }

    /// Sends a Chrome DevTools Protocol command through chromedriver (`goog/cdp/execute`),
    /// e.g. `Emulation.setEmulatedMedia` for a colour scheme or reduced motion.
    pub fn cdp(&self, cmd: &str, params: Value) -> Result<(), ()> {
        let body = json!({ "cmd": cmd, "params": params });
        let reply = self.command("POST", "/goog/cdp/execute", &body)?;
        ok_or_say(&reply, cmd)
    }

    /// Waits until the page has drawn its first frame or shows its error banner; after
    /// [`FIRST_FRAME_TIMEOUT`] without either, prints what the page was doing and loads it
    /// once more; Err if the second load does not start either.
    pub fn wait_for_start(&self) -> Result<PageStart, ()> {
        match self.wait_once()? {
            Some(start) => Ok(start),
            None => {
                // Seen on a loaded two-core machine, about one start in four since the page
                // grew its script engine and bundles, never reproduced on a quiet one: say
                // what the page was doing, then load it once more, so a flake is visible in
                // the log without failing the run, and a page that never starts still fails.
                eprintln!(
                    "xtask: the page drew no frame within {} s; its state: {}",
                    FIRST_FRAME_TIMEOUT.as_secs(),
                    self.run(START_DIAGNOSTIC).unwrap_or_default()
                );
                eprintln!("xtask: loading the page once more");
                let query = self.last_query.borrow().clone();
                self.open(&query)?;
                self.wait_once()?.ok_or_else(|| {
                    eprintln!(
                        "xtask: the page drew no frame within {} s again; its state: {}",
                        FIRST_FRAME_TIMEOUT.as_secs(),
                        self.run(START_DIAGNOSTIC).unwrap_or_default()
                    );
                })
            }
        }
    }

    /// One wait of [`Browser::wait_for_start`]: None when the time ran out.
    fn wait_once(&self) -> Result<Option<PageStart>, ()> {
        let probe = "const b = document.body; const e = document.getElementById('error-banner'); \
            if (e && !e.hidden) return 'error|' + e.textContent; \
            if (b && b.dataset.firstFrameMs) return 'ready|' + b.dataset.backend + '|' + b.dataset.firstFrameMs; \
            return 'wait';";
        let started = Instant::now();
        loop {
            let state = self.run(probe)?;
            if let Some(rest) = state.strip_prefix("ready|") {
                let (backend, ms) = rest.split_once('|').unwrap_or((rest, ""));
                return Ok(Some(PageStart::Ready {
                    backend: backend.to_string(),
                    first_frame_ms: ms.parse().unwrap_or(f64::NAN),
                }));
            }
            if let Some(msg) = state.strip_prefix("error|") {
                return Ok(Some(PageStart::Error(msg.to_string())));
            }
            if started.elapsed() > FIRST_FRAME_TIMEOUT {
                return Ok(None);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// The Content-Security-Policy violations the page collected (`web/csp-watch.js`, loaded
    /// first), one `directive blocked` text each; Err if the page has no collector.
    pub fn csp_violations(&self) -> Result<Vec<String>, ()> {
        let text = self.run(
            "return Array.isArray(window.idlabCspViolations) \
                ? JSON.stringify(window.idlabCspViolations) : 'none';",
        )?;
        if text == "none" {
            eprintln!("xtask: the page has no CSP violation collector (web/csp-watch.js)");
            return Err(());
        }
        serde_json::from_str(&text).map_err(|e| eprintln!("xtask: CSP violations {text}: {e}"))
    }

    /// Err, the violations printed under `stage`'s name, unless the page has had none.
    pub fn no_csp_violation(&self, stage: &str) -> Result<(), ()> {
        let violations = self.csp_violations()?;
        if violations.is_empty() {
            return Ok(());
        }
        eprintln!("xtask: {stage}: CSP violations: {violations:?}");
        Err(())
    }

    /// Saves a PNG of the window to `out`; returns its size in bytes.
    pub fn screenshot(&self, out: &Path) -> Result<usize, ()> {
        let reply = self.command("GET", "/screenshot", &Value::Null)?;
        let png = screenshot_png(&reply)
            .ok_or_else(|| eprintln!("xtask: no image in the screenshot answer"))?;
        if let Some(dir) = out.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        std::fs::write(out, &png).map_err(|e| eprintln!("xtask: write {}: {e}", out.display()))?;
        Ok(png.len())
    }
}

/// Ok for a reply whose value is null (success), else the browser's message.
fn ok_or_say(reply: &Value, what: &str) -> Result<(), ()> {
    match reply["value"]["message"].as_str() {
        Some(m) => {
            eprintln!("xtask: {what} failed: {m}");
            Err(())
        }
        None => Ok(()),
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = self.command("DELETE", "", &Value::Null);
        }
        if self.group {
            // The group this Browser started (xvfb-run, Xvfb, geckodriver), by its id.
            let _ = Command::new("kill")
                .args(["-s", "TERM", "--", &format!("-{}", self.driver.id())])
                .status();
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}
