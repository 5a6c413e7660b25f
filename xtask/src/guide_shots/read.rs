//! What the guide shots read, without a browser: `idlab.state().guide` as steps and checks
//! (each verdict read again from its value, comparison and threshold), the shipped guide's
//! check ids, a screenshot's pixels (not blank) and where link 2's blue is drawn in it.

use serde_json::Value;

/// One check of `idlab.state().guide[k].checks`.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub id: String,
    pub passed: bool,
    /// Null until measured.
    pub value: Option<f64>,
    /// Null while a measured threshold (3e's) is not measured yet.
    pub threshold: Option<f64>,
    /// `<`, `<=` or `>=`.
    pub comparison: String,
    pub unit: String,
    pub note: String,
}

/// One step of `idlab.state().guide`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub title: String,
    pub current: bool,
    pub checks: Vec<Check>,
}

fn text(v: &Value, key: &str, at: &str) -> Result<String, String> {
    v[key]
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| format!("{at}.{key} is not a string: {}", v[key]))
}

fn flag(v: &Value, key: &str, at: &str) -> Result<bool, String> {
    v[key]
        .as_bool()
        .ok_or_else(|| format!("{at}.{key} is not a boolean: {}", v[key]))
}

/// A number, or None for null; anything else is an error.
fn maybe(v: &Value, key: &str, at: &str) -> Result<Option<f64>, String> {
    match &v[key] {
        Value::Null => Ok(None),
        n => n
            .as_f64()
            .map(Some)
            .ok_or_else(|| format!("{at}.{key} is neither a number nor null: {n}")),
    }
}

fn array<'a>(v: &'a Value, at: &str) -> Result<&'a Vec<Value>, String> {
    v.as_array()
        .ok_or_else(|| format!("{at} is not an array: {v}"))
}

/// `JSON.stringify(idlab.state().guide)` as steps; what is missing or of the wrong type is
/// named by its path (`guide[1].checks[0].passed`).
pub fn steps(json: &str) -> Result<Vec<Step>, String> {
    let all: Value = serde_json::from_str(json).map_err(|e| format!("guide: {e}"))?;
    let mut out = Vec::new();
    for (i, s) in array(&all, "guide")?.iter().enumerate() {
        let at = format!("guide[{i}]");
        let mut checks = Vec::new();
        for (j, c) in array(&s["checks"], &format!("{at}.checks"))?
            .iter()
            .enumerate()
        {
            let at = format!("{at}.checks[{j}]");
            checks.push(Check {
                id: text(c, "id", &at)?,
                passed: flag(c, "passed", &at)?,
                value: maybe(c, "value", &at)?,
                threshold: maybe(c, "threshold", &at)?,
                comparison: text(c, "comparison", &at)?,
                unit: text(c, "unit", &at)?,
                note: text(c, "note", &at)?,
            });
        }
        out.push(Step {
            title: text(s, "title", &at)?,
            current: flag(s, "current", &at)?,
            checks,
        });
    }
    Ok(out)
}

/// The check ids of each step of a guide file (`steps[k].checks[j].check`).
pub fn guide_checks(json: &str) -> Result<Vec<Vec<String>>, String> {
    let guide: Value = serde_json::from_str(json).map_err(|e| format!("guide file: {e}"))?;
    array(&guide["steps"], "steps")?
        .iter()
        .enumerate()
        .map(|(i, s)| {
            array(&s["checks"], &format!("steps[{i}].checks"))?
                .iter()
                .enumerate()
                .map(|(j, c)| text(c, "check", &format!("steps[{i}].checks[{j}]")))
                .collect()
        })
        .collect()
}

/// Whether `value comparison threshold` holds; None for an unknown comparison or a missing
/// number. A non-finite number never passes.
pub fn holds(check: &Check) -> Option<bool> {
    let (v, t) = (check.value?, check.threshold?);
    if !(v.is_finite() && t.is_finite()) {
        return Some(false);
    }
    match check.comparison.as_str() {
        "<" => Some(v < t),
        "<=" => Some(v <= t),
        ">=" => Some(v >= t),
        _ => None,
    }
}

/// The number with its unit (`0.0123 deg`), or `-` when not measured.
fn amount(x: Option<f64>, unit: &str) -> String {
    match x {
        Some(x) => format!("{x:.4} {unit}").trim_end().to_string(),
        None => String::from("-"),
    }
}

/// One line for the log: `2c-set-point passed: 0.0012 deg < 0.1000 deg (note)`.
pub fn line(c: &Check) -> String {
    let state = if c.passed { "passed" } else { "NOT passed" };
    let note = if c.note.is_empty() {
        String::new()
    } else {
        format!(" ({})", c.note)
    };
    format!(
        "{} {state}: {} {} {}{note}",
        c.id,
        amount(c.value, &c.unit),
        c.comparison,
        amount(c.threshold, &c.unit)
    )
}

/// What is wrong with a step that should be done: each check not passed, not measured, or
/// whose verdict its own numbers contradict.
pub fn problems(step: &Step) -> Vec<String> {
    step.checks
        .iter()
        .filter_map(|c| match (c.passed, holds(c)) {
            (true, Some(true)) => None,
            (false, _) => Some(line(c)),
            (true, None) => Some(format!("{} has no verdict of its own", line(c))),
            (true, Some(false)) => Some(format!("{} is passed against its numbers", line(c))),
        })
        .collect()
}

/// The largest change of joints 1 and 2 (deg) between two `JSON.stringify(idlab.state().q)`.
pub fn revolute_change_deg(before: &str, after: &str) -> Result<f64, String> {
    let q = |t: &str| -> Result<Vec<f64>, String> {
        serde_json::from_str::<Vec<f64>>(t).map_err(|e| format!("q {t:?}: {e}"))
    };
    let (a, b) = (q(before)?, q(after)?);
    if a.len() < 2 || b.len() < 2 {
        return Err(format!("q {before} -> {after}: fewer than two joints"));
    }
    Ok((0..2).map(|k| (b[k] - a[k]).abs()).fold(0.0, f64::max))
}

/// A screenshot's pixels, RGBA, row by row.
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

/// Decodes a PNG into RGBA 8-bit pixels.
pub fn decode(png_bytes: &[u8]) -> Result<Picture, String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(|e| format!("PNG: {e}"))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| "PNG: too large".to_string())?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("PNG: {e}"))?;
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0], p[1]])
            .collect(),
        _ => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
    };
    Ok(Picture {
        width: info.width,
        height: info.height,
        rgba,
    })
}

/// True when the picture has no pixel, or every pixel is the same.
pub fn blank(p: &Picture) -> bool {
    let mut px = p.rgba.chunks_exact(4);
    match px.next() {
        None => true,
        Some(first) => px.all(|q| q == first),
    }
}

/// Link 2's blue (the scene's `LINK2_COLOR`, 0.15, 0.45, 0.90, shaded): blue well above red
/// and green.
fn link2_blue(p: &[u8]) -> bool {
    let (r, g, b) = (f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
    b > 60.0 && b > 1.8 * r && b > 1.3 * g
}

/// Where link 2 is drawn inside `rect` (x, y, width, height, image px): of its blue pixels,
/// the one nearest their centroid (on the link even where the pen hides part of it); None
/// with fewer than `min` of them.
pub fn link2_pixel(p: &Picture, rect: [u32; 4], min: usize) -> Option<(u32, u32)> {
    let [x0, y0, w, h] = rect;
    let (x1, y1) = ((x0 + w).min(p.width), (y0 + h).min(p.height));
    let mut blue = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let i = 4 * (y as usize * p.width as usize + x as usize);
            if link2_blue(&p.rgba[i..i + 4]) {
                blue.push((x, y));
            }
        }
    }
    if blue.len() < min.max(1) {
        return None;
    }
    let n = blue.len() as f64;
    let cx = blue.iter().map(|b| f64::from(b.0)).sum::<f64>() / n;
    let cy = blue.iter().map(|b| f64::from(b.1)).sum::<f64>() / n;
    let d = |b: &(u32, u32)| (f64::from(b.0) - cx).powi(2) + (f64::from(b.1) - cy).powi(2);
    blue.into_iter().min_by(|a, b| d(a).total_cmp(&d(b)))
}
