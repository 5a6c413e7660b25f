//! The "Lab guide" panel (`#guide`): the guide's steps as buttons (`#guide-steps`), the current
//! step's what to do and what to watch (`#guide-do`, `#guide-watch`) and its checks, one row
//! each (`#guide-checks`: the check, the value measured on the student's own run, the
//! threshold, a note), green once passed. What the checks read is [`crate::guide::live`]'s; here
//! is only the DOM, the guide file (`?guide=URL` on the same origin, or `#guide-upload`) and
//! `localStorage`.
//!
//! Progress (the step, the checks passed) is saved under [`PROGRESS_KEY`] whenever it changes
//! and comes back after a reload; an uploaded guide's text is kept under [`FILE_KEY`]. A guide
//! file that is refused shows its message in `#guide-status` and the last good guide stays.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_script::check::measure::short_with_unit;
use idlab_script::check::DEFAULT_SEED;
use idlab_script::guide::Guide;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

use crate::browser::dom::{self, Listeners};
use crate::shell::ids::{Control, Output, Region};
use crate::shell::page::Page;

/// Where the progress is saved, followed by `:` and the guide's title (each guide its own).
pub const PROGRESS_KEY: &str = "idlab.guide.progress";
/// Where an uploaded guide's text is kept (the shipped guide is used without it).
pub const FILE_KEY: &str = "idlab.guide.file";
/// `#guide`'s attribute holding the guide version it shows.
const VERSION_ATTR: &str = "data-version";
/// A step button's attribute: its step, 1-based.
pub const STEP_ATTR: &str = "data-step";
/// A check row's attribute: the check's id.
pub const CHECK_ATTR: &str = "data-check";

fn storage() -> Option<web_sys::Storage> {
    dom::window()?.local_storage().ok().flatten()
}

fn save(key: &str, text: &str) {
    if let Some(s) = storage() {
        if let Err(e) = s.set_item(key, text) {
            dom::warn("cannot save the guide in localStorage", &e);
        }
    }
}

fn saved(key: &str) -> Option<String> {
    storage()?.get_item(key).ok().flatten()
}

/// The progress key of `guide`.
pub fn progress_key(guide: &Guide) -> String {
    format!("{PROGRESS_KEY}:{}", guide.title)
}

/// The guide and its saved progress, if any.
fn take(page: &mut Page, guide: Guide) {
    let key = progress_key(&guide);
    page.guide.set_guide(guide);
    if let Some(progress) = saved(&key) {
        page.guide.restore(&progress);
    }
}

/// The current step, 0-based (for a link that stores it).
pub fn step(page: &Page) -> usize {
    page.guide.step()
}

/// Makes step `n` (0-based) current, shows it and saves the progress; refused past the last.
pub fn set_step(document: &Document, page: &mut Page, n: usize) -> Result<(), String> {
    page.guide.set_step(n)?;
    show(document, page);
    Ok(())
}

fn status(document: &Document, message: &str, error: bool) {
    if let Ok(line) = dom::element(document, Output::GuideStatus) {
        line.set_text_content(Some(message));
        dom::set_class(&line, "error", error);
    }
}

/// A guide file's text to the page: the guide replaces the current one (progress starts
/// over, unless it is the same guide), or the message says why not and the last good one
/// stays.
pub fn load(document: &Document, page: &mut Page, source: &str, text: &str) -> Result<(), String> {
    match Guide::from_json(text) {
        Ok(guide) => {
            if guide != *page.guide.guide() {
                take(page, guide);
                page.regrade();
            }
            status(document, &format!("Guide loaded from {source}."), false);
            show(document, page);
            Ok(())
        }
        Err(e) => {
            let message = format!("{source}: {e} The guide shown stays.");
            status(document, &message, true);
            Err(message)
        }
    }
}

fn child(document: &Document, tag: &str, parent: &Element, text: &str) -> Option<Element> {
    let el = document.create_element(tag).ok()?;
    el.set_text_content(Some(text));
    parent.append_child(&el).ok()?;
    Some(el)
}

/// Redraws the panel when the guide's state changed since it was last shown, and saves the
/// progress then.
pub fn show(document: &Document, page: &Page) {
    let Ok(panel) = dom::element(document, Region::Guide) else {
        return;
    };
    let version = format!("{}:{}", page.guide.version(), page.grade.version());
    if panel.get_attribute(VERSION_ATTR).as_deref() == Some(version.as_str()) {
        return;
    }
    dom::set_attribute(&panel, VERSION_ATTR, Some(&version));
    save(&progress_key(page.guide.guide()), &page.guide.save());
    let live = &page.guide;
    let guide = live.guide();
    dom::set_text(document, Output::GuideTitle, &guide.title);
    let current = live.step();
    if let Ok(list) = dom::element(document, Region::GuideSteps) {
        list.set_text_content(None);
        let mut k = 0;
        for (i, s) in guide.steps.iter().enumerate() {
            let states = &live.states()[k..k + s.checks.len()];
            k += s.checks.len();
            let passed = states.iter().filter(|c| c.passed).count();
            let Some(li) = child(document, "li", &list, "") else {
                continue;
            };
            let label = if s.checks.is_empty() {
                s.title.clone()
            } else {
                format!("{} ({passed}/{})", s.title, s.checks.len())
            };
            if let Some(b) = child(document, "button", &li, &label) {
                dom::set_attribute(&b, "type", Some("button"));
                dom::set_attribute(&b, STEP_ATTR, Some(&(i + 1).to_string()));
                dom::set_class(&b, "current", i == current);
                dom::set_class(&b, "done", !s.checks.is_empty() && passed == s.checks.len());
            }
        }
    }
    let Some(step) = guide.steps.get(current) else {
        return;
    };
    dom::set_text(document, Output::GuideGrade, &grade_text(page, current));
    dom::set_text(document, Output::GuideDo, &step.todo);
    dom::set_text(document, Output::GuideWatch, &step.watch);
    let Ok(table) = dom::element(document, Region::GuideChecks) else {
        return;
    };
    table.set_text_content(None);
    if step.checks.is_empty() {
        if let Some(tr) = child(document, "tr", &table, "") {
            child(
                document,
                "td",
                &tr,
                "Nothing to grade in this step: read, try, then go on.",
            );
        }
        return;
    }
    let first = guide.checks().take_while(|(i, _)| *i < current).count();
    for (c, state) in step.checks.iter().zip(&live.states()[first..]) {
        let Some(tr) = child(document, "tr", &table, "") else {
            continue;
        };
        let m = c.measure;
        dom::set_attribute(&tr, CHECK_ATTR, Some(m.id));
        let class = match (state.passed, state.value) {
            (true, _) => "passed",
            (false, Some(_)) => "failed",
            (false, None) => "pending",
        };
        dom::set_attribute(&tr, "class", Some(class));
        let name = c
            .name
            .clone()
            .unwrap_or_else(|| m.live_name(state.threshold.or(m.threshold).unwrap_or(f64::NAN)));
        child(document, "td", &tr, &name);
        let value = state
            .value
            .map_or_else(|| String::from("-"), |v| short_with_unit(v, m.unit));
        if let Some(td) = child(document, "td", &tr, &value) {
            dom::set_attribute(&td, "class", Some("guide-value"));
        }
        let threshold = state.threshold.map_or_else(
            || String::from("(the PIDs' run)"),
            |t| format!("{} {}", m.comparison.symbol(), short_with_unit(t, m.unit)),
        );
        if let Some(td) = child(document, "td", &tr, &threshold) {
            dom::set_attribute(&td, "class", Some("guide-threshold"));
        }
        if let Some(td) = child(document, "td", &tr, &state.note) {
            dom::set_attribute(&td, "class", Some("guide-note"));
        }
        let graded = match page.grade.result(m.id) {
            Some(r) if r.passed => "graded: pass",
            Some(_) => "graded: FAIL",
            None => "",
        };
        if let Some(td) = child(document, "td", &tr, graded) {
            dom::set_attribute(&td, "class", Some("guide-graded"));
        }
    }
}

/// `#guide-grade`: the applied script's grade at step `current` (0-based), as `idlab check`
/// gives it, with the hint of each check that fails.
pub fn grade_text(page: &Page, current: usize) -> String {
    let guide = page.guide.guide();
    let Some(step) = guide.steps.get(current) else {
        return String::new();
    };
    let graded: Vec<_> = step
        .checks
        .iter()
        .filter(|c| !c.measure.kind.gravity_only())
        .collect();
    if graded.is_empty() {
        return if step.checks.is_empty() {
            String::new()
        } else {
            String::from("These checks are read on your own run (a gravity-only script or the Gravity only switch, and a push).")
        };
    }
    if let Some(p) = page.grade.progress() {
        return format!(
            "Grading your script as idlab check does (seed {DEFAULT_SEED}): {:.0} %",
            p * 100.0
        );
    }
    let Some(report) = page.grade.report() else {
        return String::from("Apply your script to have it graded here as idlab check grades it.");
    };
    let results: Vec<_> = graded
        .iter()
        .filter_map(|c| report.results.iter().find(|r| r.id == c.measure.id))
        .collect();
    let passed = results.iter().filter(|r| r.passed).count();
    let mut text = format!(
        "Your script, graded as idlab check grades it (seed {}): {passed} of {} checks of this step pass.",
        report.conditions.seed,
        results.len()
    );
    for r in results.iter().filter(|r| !r.passed) {
        if let Some(h) = &r.hint {
            text.push_str(&format!(" {}: {}", r.id, h.text));
        }
    }
    text
}

/// `?guide=URL`: the URL if the query names one.
fn query_url(search: &str) -> Option<String> {
    let params = web_sys::UrlSearchParams::new_with_str(search).ok()?;
    params.get("guide").filter(|u| !u.is_empty())
}

/// Fetches a guide from `url` (same origin only, as the page's CSP allows) and loads it.
async fn fetch_guide(document: Document, page: Rc<RefCell<Page>>, url: String) {
    let source = format!("?guide={url}");
    let text = async {
        let window = dom::window().ok_or("no window")?;
        let base = window.location().href().map_err(|_| "no location")?;
        let resolved =
            web_sys::Url::new_with_base(&url, &base).map_err(|_| String::from("not a URL"))?;
        let origin = window.location().origin().map_err(|_| "no origin")?;
        if resolved.origin() != origin {
            return Err(format!(
                "only a guide on this site ({origin}) can be loaded, not {}",
                resolved.origin()
            ));
        }
        let response =
            wasm_bindgen_futures::JsFuture::from(window.fetch_with_str(&resolved.href()))
                .await
                .map_err(|_| String::from("cannot fetch it"))?;
        let response: web_sys::Response = response.dyn_into().map_err(|_| "not a response")?;
        if !response.ok() {
            return Err(format!("the server answered {}", response.status()));
        }
        let text = response.text().map_err(|_| "no text")?;
        let text = wasm_bindgen_futures::JsFuture::from(text)
            .await
            .map_err(|_| String::from("cannot read it"))?;
        Ok::<String, String>(text.as_string().unwrap_or_default())
    }
    .await;
    let mut page = page.borrow_mut();
    match text {
        Ok(t) => {
            // A refusal shows in the status line; the guide shown stays.
            load(&document, &mut page, &source, &t).ok();
        }
        Err(e) => status(
            &document,
            &format!("{source}: {e}. The guide shown stays."),
            true,
        ),
    }
}

/// The chosen file as the guide (kept in `localStorage` when good).
fn upload(document: &Document, page: &Rc<RefCell<Page>>, input: &HtmlInputElement) {
    let (document, page) = (document.clone(), page.clone());
    dom::read_upload(input, "cannot read the guide file", move |name, text| {
        if load(&document, &mut page.borrow_mut(), &name, &text).is_ok() {
            save(FILE_KEY, &text);
        }
    });
}

/// Binds the panel to `page`: the guide (`?guide=URL`, else an uploaded one kept, else the
/// shipped one), the saved progress, the step buttons and the file input.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    let search = dom::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    {
        let mut p = page.borrow_mut();
        let guide = saved(FILE_KEY)
            .and_then(|text| Guide::from_json(&text).ok())
            .unwrap_or_else(Guide::lab);
        take(&mut p, guide);
    }
    if let Some(url) = query_url(&search) {
        wasm_bindgen_futures::spawn_local(fetch_guide(document.clone(), page.clone(), url));
    }
    {
        let list = dom::element(document, Region::GuideSteps)?;
        let (doc, page) = (document.clone(), page.clone());
        listeners.add(list.as_ref(), "click", move |event| {
            let step = event
                .target()
                .and_then(|t| t.dyn_into::<Element>().ok())
                .and_then(|el| el.get_attribute(STEP_ATTR))
                .and_then(|s| s.parse::<usize>().ok());
            if let Some(n) = step.filter(|n| *n >= 1) {
                set_step(&doc, &mut page.borrow_mut(), n - 1).ok();
            }
        })?;
    }
    {
        let input = dom::input(document, Control::GuideUpload)?;
        let (doc, page, el) = (document.clone(), page.clone(), input.clone());
        listeners.add(input.as_ref(), "change", move |_| upload(&doc, &page, &el))?;
    }
    show(document, &page.borrow());
    Ok(())
}

/// One check in `idlab.state().guide`.
#[derive(serde::Serialize)]
pub struct CheckSnapshot {
    id: &'static str,
    name: String,
    passed: bool,
    /// Null until measured.
    value: Option<f64>,
    /// Null while a measured threshold (3e's) is not measured yet.
    threshold: Option<f64>,
    comparison: &'static str,
    unit: &'static str,
    note: String,
    /// The applied script's grade of this check, as `idlab check` gives it (null until graded,
    /// and for the checks read on the student's own run only).
    graded: Option<bool>,
    /// Its hint when it fails.
    hint: Option<String>,
    /// The mistake the hint names, by id.
    cause: Option<&'static str>,
}

/// One step in `idlab.state().guide`.
#[derive(serde::Serialize)]
pub struct StepSnapshot {
    title: String,
    current: bool,
    checks: Vec<CheckSnapshot>,
    /// The applied script's grade of the step: every graded check passed (null until graded).
    graded: Option<bool>,
    /// The first failed check's hint.
    hint: Option<String>,
}

/// `idlab.state().guide`: the steps in order, each with its checks.
pub fn snapshot(page: &Page) -> Vec<StepSnapshot> {
    let live = &page.guide;
    let mut states = live.states().iter();
    live.guide()
        .steps
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let graded: Vec<_> = s
                .checks
                .iter()
                .filter_map(|c| page.grade.result(c.measure.id))
                .collect();
            StepSnapshot {
                title: s.title.clone(),
                current: i == live.step(),
                graded: (!graded.is_empty()).then(|| graded.iter().all(|r| r.passed)),
                hint: graded
                    .iter()
                    .find(|r| !r.passed)
                    .and_then(|r| r.hint.as_ref())
                    .map(|h| h.text.clone()),
                checks: s
                    .checks
                    .iter()
                    .zip(states.by_ref())
                    .map(|(c, st)| {
                        let m = c.measure;
                        let r = page.grade.result(m.id);
                        CheckSnapshot {
                            id: m.id,
                            name: c.name.clone().unwrap_or_else(|| {
                                m.live_name(st.threshold.or(m.threshold).unwrap_or(f64::NAN))
                            }),
                            passed: st.passed,
                            value: st.value,
                            threshold: st.threshold,
                            comparison: m.comparison.symbol(),
                            unit: m.unit,
                            note: st.note.clone(),
                            graded: r.map(|r| r.passed),
                            hint: r.and_then(|r| r.hint.as_ref()).map(|h| h.text.clone()),
                            cause: r
                                .and_then(|r| r.hint.as_ref())
                                .and_then(|h| h.cause)
                                .map(|c| c.id()),
                        }
                    })
                    .collect(),
            }
        })
        .collect()
}
