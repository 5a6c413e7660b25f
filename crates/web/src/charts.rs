//! The live time charts on their canvases (the numbers come from [`crate::chart_data`]), and
//! the exports: the log as CSV, the charts as one PNG.

use idlab_core::lab::Lab;
use idlab_core::sim::Log;
use idlab_core::JointKind;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Document, HtmlCanvasElement};

use crate::chart_data::{ChartData, VISIBLE_SAMPLES};
use crate::dom;
use crate::ids::Chart;

/// Joint colours.
pub const JOINT_COLORS: [&str; 3] = ["#e8892a", "#3b82d6", "#3fae5a"];
/// How long a CSV download's object URL lives before it is revoked, ms: long enough for the
/// browser to start the download (FileSaver.js waits as long), short of the page's life.
pub const OBJECT_URL_LIFE_MS: i32 = 40_000;

fn context(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// Draws `data` on `canvas`, sized to its CSS box at the device pixel ratio; just the
/// background while there is no data (an empty log).
pub fn draw(canvas: &HtmlCanvasElement, data: Option<&ChartData>) {
    let dpr = dom::device_pixel_ratio();
    let (w, h) = (
        (canvas.client_width().max(1) as f64 * dpr) as u32,
        (canvas.client_height().max(1) as f64 * dpr) as u32,
    );
    if canvas.width() != w || canvas.height() != h {
        canvas.set_width(w);
        canvas.set_height(h);
    }
    let Some(ctx) = context(canvas) else {
        return;
    };
    let (w, h) = (w as f64, h as f64);
    ctx.set_fill_style_str("#15171b");
    ctx.fill_rect(0.0, 0.0, w, h);
    let Some(data) = data else {
        return;
    };
    let (lo, hi) = data.padded();
    let left = 48.0 * dpr;
    let plot_w = (w - left - 6.0 * dpr).max(1.0);
    let x_of = |i: usize| left + plot_w * i as f64 / (VISIBLE_SAMPLES - 1) as f64;
    let y_of = |v: f64| h - (v - lo) / (hi - lo) * h;
    // Axis: zero line and the range.
    ctx.set_stroke_style_str("#3a3f47");
    ctx.set_line_width(dpr);
    if lo < 0.0 && hi > 0.0 {
        ctx.begin_path();
        ctx.move_to(left, y_of(0.0));
        ctx.line_to(w, y_of(0.0));
        ctx.stroke();
    }
    ctx.set_fill_style_str("#9aa1ab");
    ctx.set_font(&format!("{}px sans-serif", (11.0 * dpr).round()));
    for (text, y) in [
        (format!("{:.3}", data.hi), 12.0 * dpr),
        (format!("{:.3}", data.lo), h - 3.0 * dpr),
    ] {
        if let Err(e) = ctx.fill_text(&text, 2.0, y) {
            dom::warn("cannot label a chart", &e);
        }
    }
    for line in &data.lines {
        let dash = js_sys::Array::new();
        if line.dashed {
            dash.push(&(4.0 * dpr).into());
            dash.push(&(3.0 * dpr).into());
        }
        if let Err(e) = ctx.set_line_dash(&dash) {
            dom::warn("cannot dash a chart line", &e);
        }
        ctx.set_stroke_style_str(JOINT_COLORS[line.joint % JOINT_COLORS.len()]);
        ctx.set_line_width(if line.dashed { dpr } else { 1.5 * dpr });
        ctx.begin_path();
        for (i, &v) in line.values.iter().enumerate() {
            if i == 0 {
                ctx.move_to(x_of(i), y_of(v));
            } else {
                ctx.line_to(x_of(i), y_of(v));
            }
        }
        ctx.stroke();
    }
    if let Err(e) = ctx.set_line_dash(&js_sys::Array::new()) {
        dom::warn("cannot reset a chart's dash", &e);
    }
}

/// Redraws every chart from the lab's log (the units follow the model's joint kinds).
pub fn draw_all(document: &Document, lab: &Lab) {
    let kinds: Vec<JointKind> = lab
        .session()
        .model()
        .links()
        .iter()
        .map(|l| l.joint)
        .collect();
    for chart in Chart::ALL {
        let Ok(canvas) = dom::canvas(document, chart) else {
            continue;
        };
        let data = ChartData::new(chart, lab.session().log(), &kinds);
        draw(&canvas, data.as_ref());
    }
}

/// The charts stacked in one PNG, as a data URL.
pub fn png_data_url(document: &Document) -> Result<String, String> {
    let canvases: Vec<HtmlCanvasElement> = Chart::ALL
        .iter()
        .filter_map(|&chart| dom::canvas(document, chart).ok())
        .collect();
    let width = canvases
        .iter()
        .map(|c| c.width())
        .max()
        .ok_or("the page has no chart")?;
    let height: u32 = canvases.iter().map(|c| c.height()).sum();
    let sheet: HtmlCanvasElement = document
        .create_element("canvas")
        .ok()
        .and_then(|e| e.dyn_into().ok())
        .ok_or("cannot make a canvas")?;
    sheet.set_width(width.max(1));
    sheet.set_height(height.max(1));
    let ctx = context(&sheet).ok_or("no 2D context")?;
    let mut y = 0.0;
    for c in &canvases {
        ctx.draw_image_with_html_canvas_element(c, 0.0, y)
            .map_err(|_| "cannot copy a chart")?;
        y += c.height() as f64;
    }
    sheet
        .to_data_url_with_type("image/png")
        .map_err(|_| "cannot encode the PNG".to_string())
}

/// Offers `href` to the user as a download named `name`.
pub fn download(document: &Document, href: &str, name: &str) -> Result<(), String> {
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .ok()
        .and_then(|e| e.dyn_into().ok())
        .ok_or("cannot make a link")?;
    a.set_href(href);
    a.set_download(name);
    a.click();
    Ok(())
}

/// The log as a CSV download.
pub fn download_csv(document: &Document, log: &Log) -> Result<(), String> {
    download_text(document, &log.to_csv(), "text/csv", "idlab-run.csv")
}

/// `text` as a download named `name` of type `mime`. The object URL is revoked once the
/// download has had time to start ([`OBJECT_URL_LIFE_MS`]); revoking it at once can cancel
/// the download.
pub fn download_text(
    document: &Document,
    text: &str,
    mime: &str,
    name: &str,
) -> Result<(), String> {
    let parts = js_sys::Array::new();
    parts.push(&text.into());
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|_| format!("cannot make {name}"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|_| format!("cannot make a URL for {name}"))?;
    let clicked = download(document, &url, name);
    revoke_later(url);
    clicked
}

/// Revokes an object URL after [`OBJECT_URL_LIFE_MS`] (at once without a window).
fn revoke_later(url: String) {
    let revoke = {
        let url = url.clone();
        move || {
            if let Err(e) = web_sys::Url::revoke_object_url(&url) {
                dom::warn("cannot revoke a download's URL", &e);
            }
        }
    };
    let Some(window) = dom::window() else {
        revoke();
        return;
    };
    let callback = Closure::once_into_js(revoke);
    if let Err(e) = window.set_timeout_with_callback_and_timeout_and_arguments_0(
        callback.unchecked_ref(),
        OBJECT_URL_LIFE_MS,
    ) {
        dom::warn("cannot schedule a download URL's revocation", &e);
        if let Err(e) = web_sys::Url::revoke_object_url(&url) {
            dom::warn("cannot revoke a download's URL", &e);
        }
    }
}
