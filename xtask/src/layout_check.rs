//! `cargo xtask layout`, a stage of `cargo xtask test`: the served `dist/` on phones, tablets
//! and zoomed desktops in headless Chromium. The viewport is set exactly through the Chrome
//! DevTools Protocol (`Emulation.setDeviceMetricsOverride`, as a device's width in CSS px):
//!
//! - at 360, 390, 768 and 1024 px wide, and at 640 px (a 1280 px window at 200 % zoom), the
//!   page must not scroll sideways (the document no wider than the viewport) and no visible
//!   element may reach past the viewport's right edge, which is printed if one does; on the
//!   narrow ones the 3D view comes first, the sheet's panels below it and the charts one per
//!   row below them;
//! - with touch emulated (`pointer: coarse`), every visible button, select and text cell is
//!   at least 44 x 44 CSS px (44 px tall for the cells);
//! - screenshots at 390 x 844, 768 x 1024 and 1400 x 900 on WebGL2 and WebGPU go to
//!   `artifacts/layout-<w>x<h>-<backend>.png`.

use std::path::PathBuf;

use serde_json::json;

use crate::axe_check::{frames, open_page};
use crate::root;
use crate::webdriver::Browser;

/// Widths (CSS px) that must not scroll sideways: phones, a tablet upright and on its side,
/// and a 1280 px window at 200 % zoom.
pub const WIDTHS: [u32; 5] = [360, 390, 640, 768, 1024];
/// Screenshots: (width, height) in CSS px.
pub const SHOTS: [(u32, u32); 3] = [(390, 844), (768, 1024), (1400, 900)];
/// Smallest tap target on a touch screen, CSS px (WCAG 2.5.5).
pub const TAP_PX: f64 = 44.0;

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: layout: {what}");
    Err(())
}

fn say(what: &str) {
    eprintln!("xtask: layout: {what}");
}

fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

/// The viewport `width` x `height` CSS px at device scale `scale`, touch or not.
fn viewport(browser: &Browser, width: u32, height: u32, scale: f64, touch: bool) -> Result<(), ()> {
    browser.cdp(
        "Emulation.setDeviceMetricsOverride",
        json!({ "width": width, "height": height, "deviceScaleFactor": scale, "mobile": touch }),
    )?;
    browser.cdp(
        "Emulation.setTouchEmulationEnabled",
        json!({ "enabled": touch, "maxTouchPoints": if touch { 5 } else { 1 } }),
    )?;
    frames(browser)?;
    // The charts resize on their ResizeObserver's next turn.
    std::thread::sleep(std::time::Duration::from_millis(300));
    frames(browser)
}

/// What sticks out: `scrollW|innerW|list of elements past the right edge`.
const OVERFLOW: &str = "(() => { const w = document.documentElement.clientWidth; \
    const past = [...document.querySelectorAll('body *')].filter(e => { \
        const r = e.getBoundingClientRect(); \
        if (r.width === 0 || r.height === 0 || r.right <= w + 1) return false; \
        for (let p = e.parentElement; p && p !== document.body; p = p.parentElement) { \
          const o = getComputedStyle(p).overflowX; \
          if (o !== 'visible' && p.getBoundingClientRect().right <= w + 1) return false; } \
        return true; }) \
      .slice(0, 8).map(e => (e.id ? '#' + e.id : e.tagName.toLowerCase() + '.' + e.className) \
        + ' to ' + Math.round(e.getBoundingClientRect().right)); \
    return document.documentElement.scrollWidth + '|' + w + '|' + past.join(', '); })()";

/// The page at `width` does not scroll sideways and nothing sticks out.
fn fits(browser: &Browser, width: u32, scale: f64) -> Result<(), ()> {
    viewport(browser, width, 800, scale, false)?;
    let text = eval(browser, OVERFLOW)?;
    let mut parts = text.splitn(3, '|');
    let scroll: f64 = parts.next().unwrap_or("").parse().unwrap_or(f64::NAN);
    let inner: f64 = parts.next().unwrap_or("").parse().unwrap_or(f64::NAN);
    let past = parts.next().unwrap_or("");
    if (inner - f64::from(width)).abs() > 20.0 {
        return fail(format!("asked for {width} px, the viewport is {inner} px"));
    }
    if scroll.is_nan() || scroll > inner || !past.is_empty() {
        return fail(format!(
            "at {width} px the page is {scroll} px wide (viewport {inner} px); past the edge: {past}"
        ));
    }
    say(&format!(
        "{width} px{}: no sideways scrolling (the page is {scroll} px wide)",
        if scale > 1.0 {
            " (1280 px at 200 %)"
        } else {
            ""
        }
    ));
    Ok(())
}

/// On a narrow screen, the order down the page: the view, then the sheet, then the charts,
/// the charts one per row.
fn stacked(browser: &Browser) -> Result<(), ()> {
    let text = eval(
        browser,
        "(() => { const t = (id) => document.getElementById(id).getBoundingClientRect(); \
          const v = t('view'), s = t('sheet'), c = t('charts'); \
          const lefts = new Set([...document.querySelectorAll('#charts > .chart')] \
            .map(e => Math.round(e.getBoundingClientRect().left))); \
          return [v.bottom <= s.top + 1, s.bottom <= c.top + 1, lefts.size].join(','); })()",
    )?;
    if text != "true,true,1" {
        return fail(format!(
            "at 390 px the view, sheet and charts are not stacked with one chart per row \
             (view above sheet, sheet above charts, chart columns: {text})"
        ));
    }
    say("390 px: the view first, the panels below, the charts one per row");
    Ok(())
}

/// With touch, every visible control is big enough to tap.
fn tappable(browser: &Browser) -> Result<(), ()> {
    viewport(browser, 390, 844, 1.0, true)?;
    if eval(browser, "matchMedia('(pointer: coarse)').matches")? != "true" {
        return fail("touch emulation did not make the pointer coarse".to_string());
    }
    let js = format!(
        "(() => {{ const small = [...document.querySelectorAll('button, select, input.cell')] \
          .filter(e => e.getClientRects().length > 0 && !e.closest('[hidden]')) \
          .filter(e => {{ const r = e.getBoundingClientRect(); \
            return r.height < {TAP_PX} - 0.5 || (e.tagName === 'BUTTON' && r.width < {TAP_PX} - 0.5); }}) \
          .map(e => '#' + (e.id || e.className) + ' ' + Math.round(e.getBoundingClientRect().width) \
            + 'x' + Math.round(e.getBoundingClientRect().height)); \
          return document.querySelectorAll('button, select, input.cell').length + '|' + small.join(', '); }})()"
    );
    let text = eval(browser, &js)?;
    let (count, small) = text.split_once('|').unwrap_or((&text, ""));
    if !small.is_empty() {
        return fail(format!("too small to tap (under {TAP_PX} px): {small}"));
    }
    say(&format!(
        "touch: all {count} buttons, selects and cells at least {TAP_PX} px"
    ));
    Ok(())
}

/// Where a screenshot goes: `artifacts/layout-<w>x<h>-<backend>.png`.
pub fn shot_path(width: u32, height: u32, backend: &str) -> PathBuf {
    root()
        .join("artifacts")
        .join(format!("layout-{width}x{height}-{backend}.png"))
}

/// `cargo xtask layout`: the widths, the stacking, the tap targets, the screenshots.
pub fn check() -> Result<(), ()> {
    let browser = Browser::start()?;
    open_page(&browser, "?backend=webgl2")?;
    for width in WIDTHS {
        // 640 px is a 1280 px window at 200 % zoom: twice the device pixels per CSS px.
        let scale = if width == 640 { 2.0 } else { 1.0 };
        fits(&browser, width, scale)?;
        if width == 390 {
            stacked(&browser)?;
        }
    }
    tappable(&browser)?;
    for backend in ["webgl2", "webgpu"] {
        open_page(&browser, &format!("?backend={backend}"))?;
        for (w, h) in SHOTS {
            viewport(&browser, w, h, 1.0, w < 1024)?;
            let out = shot_path(w, h, backend);
            let bytes = browser.screenshot(&out)?;
            say(&format!("wrote {} ({bytes} bytes)", out.display()));
        }
    }
    browser.no_csp_violation("layout")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_issues_widths_and_shots_are_all_there() {
        for w in [360, 390, 768] {
            assert!(WIDTHS.contains(&w), "{w}");
        }
        assert_eq!(SHOTS, [(390, 844), (768, 1024), (1400, 900)]);
        assert!(shot_path(390, 844, "webgpu").ends_with("artifacts/layout-390x844-webgpu.png"));
    }
}
