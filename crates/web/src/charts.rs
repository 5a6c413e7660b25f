//! Live time charts of the log, one sample per control period: q and q_d, error, u, voltage
//! and current per joint; freeze, clear, and export as CSV (the log) or PNG (the charts).

use idlab_core::sim::{Log, LogColumn};
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Document, HtmlCanvasElement};

/// Samples visible in a chart (SimTwo keeps 400).
pub const VISIBLE_SAMPLES: usize = 500;
/// Joint colours.
pub const JOINT_COLORS: [&str; 3] = ["#e8892a", "#3b82d6", "#3fae5a"];

/// Which series a chart shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    /// q (solid) and q_d (dashed).
    Position,
    /// q - q_d.
    Error,
    /// Joint-side actuator torque.
    Torque,
    /// Motor voltage.
    Voltage,
    /// Motor current.
    Current,
}

/// The chart canvases by id.
pub const CHARTS: [(&str, Series); 5] = [
    ("chart-q", Series::Position),
    ("chart-error", Series::Error),
    ("chart-u", Series::Torque),
    ("chart-v", Series::Voltage),
    ("chart-i", Series::Current),
];

/// Revolute joints in degrees, the pen axis in mm, so that one axis reads for all three.
fn display(series: Series, joint: usize, v: f64) -> f64 {
    match series {
        Series::Position | Series::Error if joint < 2 => v.to_degrees(),
        Series::Position | Series::Error => v * 1000.0,
        _ => v,
    }
}

fn context(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// Draws one chart from the newest [`VISIBLE_SAMPLES`] rows of the log.
pub fn draw(canvas: &HtmlCanvasElement, series: Series, log: &Log) {
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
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
    let n_rows = log.len();
    let first = n_rows.saturating_sub(VISIBLE_SAMPLES);
    let columns: Vec<usize> = match series {
        Series::Position => vec![log.column(LogColumn::Q), log.column(LogColumn::QDesired)],
        Series::Error => vec![log.column(LogColumn::Q)],
        Series::Torque => vec![log.column(LogColumn::U)],
        Series::Voltage => vec![log.column(LogColumn::Voltage)],
        Series::Current => vec![log.column(LogColumn::Current)],
    };
    let q_d = log.column(LogColumn::QDesired);
    let value = |row: &[f64], col: usize, k: usize| -> f64 {
        let raw = if series == Series::Error {
            row[col + k] - row[q_d + k]
        } else {
            row[col + k]
        };
        display(series, k, raw)
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in first..n_rows {
        let row = log.row(i);
        for &col in &columns {
            for k in 0..3 {
                let v = value(row, col, k);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return;
    }
    if hi - lo < 1e-9 {
        lo -= 1.0;
        hi += 1.0;
    }
    let pad = 0.08 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let left = 48.0 * dpr;
    let plot_w = (w - left - 6.0 * dpr).max(1.0);
    let x_of = |i: usize| left + plot_w * (i - first) as f64 / (VISIBLE_SAMPLES - 1) as f64;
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
    let _ = ctx.fill_text(&format!("{:.3}", hi - pad), 2.0, 12.0 * dpr);
    let _ = ctx.fill_text(&format!("{:.3}", lo + pad), 2.0, h - 3.0 * dpr);
    for (c, &col) in columns.iter().enumerate() {
        let dashed = series == Series::Position && c == 1;
        let dash = js_sys::Array::new();
        if dashed {
            dash.push(&(4.0 * dpr).into());
            dash.push(&(3.0 * dpr).into());
        }
        let _ = ctx.set_line_dash(&dash);
        for k in 0..3 {
            ctx.set_stroke_style_str(JOINT_COLORS[k]);
            ctx.set_line_width(if dashed { dpr } else { 1.5 * dpr });
            ctx.begin_path();
            for i in first..n_rows {
                let (x, y) = (x_of(i), y_of(value(log.row(i), col, k)));
                if i == first {
                    ctx.move_to(x, y);
                } else {
                    ctx.line_to(x, y);
                }
            }
            ctx.stroke();
        }
    }
    let _ = ctx.set_line_dash(&js_sys::Array::new());
}

/// Redraws every chart.
pub fn draw_all(document: &Document, log: &Log) {
    for (id, series) in CHARTS {
        if let Some(canvas) = document
            .get_element_by_id(id)
            .and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
        {
            draw(&canvas, series, log);
        }
    }
}

/// The charts stacked in one PNG, as a data URL.
pub fn png_data_url(document: &Document) -> Option<String> {
    let canvases: Vec<HtmlCanvasElement> = CHARTS
        .iter()
        .filter_map(|(id, _)| document.get_element_by_id(id)?.dyn_into().ok())
        .collect();
    let width = canvases.iter().map(|c| c.width()).max()?;
    let height: u32 = canvases.iter().map(|c| c.height()).sum();
    let sheet: HtmlCanvasElement = document.create_element("canvas").ok()?.dyn_into().ok()?;
    sheet.set_width(width.max(1));
    sheet.set_height(height.max(1));
    let ctx = context(&sheet)?;
    let mut y = 0.0;
    for c in &canvases {
        ctx.draw_image_with_html_canvas_element(c, 0.0, y).ok()?;
        y += c.height() as f64;
    }
    sheet.to_data_url_with_type("image/png").ok()
}

/// Offers `href` to the user as a download named `name`.
pub fn download(document: &Document, href: &str, name: &str) -> Option<()> {
    let a: web_sys::HtmlAnchorElement = document.create_element("a").ok()?.dyn_into().ok()?;
    a.set_href(href);
    a.set_download(name);
    a.click();
    Some(())
}

/// The log as a CSV download.
pub fn download_csv(document: &Document, log: &Log) -> Option<()> {
    let parts = js_sys::Array::new();
    parts.push(&log.to_csv().into());
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("text/csv");
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options).ok()?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).ok()?;
    // The URL stays valid for the page's life: revoking it at once can cancel the download.
    download(document, &url, "idlab-run.csv")
}
