//! The page's own controls, beside the lab's sheet: the clock (Pause/Run, Step, Reset, the
//! speed slider), the pen colour, the view's DH frames checkbox, and the charts' Freeze, Clear and exports. An export that
//! fails says so in the status line. (The view's Reset button belongs to the runner, which owns
//! the camera.)

use std::cell::RefCell;
use std::rc::Rc;

use web_sys::Document;

use crate::browser::dom::{self, Listeners};
use crate::browser::files;
use crate::charts::{self, panel::SharedCharts};
use crate::colour::{color_hex, parse_color};
use crate::format::speed_text;
use crate::shell::ids::{Control, Output};
use crate::shell::outputs;
use crate::shell::page::Page;

/// The slider is logarithmic: the speed is 10^value, value in [-1, 1].
fn speed_of_slider(value: f64) -> f64 {
    10f64.powf(value)
}

fn freeze_label(frozen: bool) -> &'static str {
    if frozen {
        "Unfreeze"
    } else {
        "Freeze"
    }
}

/// Writes the page's own settings into their controls: the speed, the pen colour, the charts'
/// freeze.
pub fn show_controls(document: &Document, page: &Page) -> Result<(), String> {
    dom::input(document, Control::Speed)?.set_value(&format!("{}", page.speed.log10()));
    dom::set_text(document, Output::SpeedValue, &speed_text(page.speed));
    dom::input(document, Control::PenColor)?.set_value(&color_hex(page.lab.session().pen_color()));
    dom::input(document, Control::DhFrames)?.set_checked(page.dh_frames);
    dom::set_text(
        document,
        Control::ChartFreeze,
        freeze_label(page.charts_frozen),
    );
    outputs::show_status(document, page);
    Ok(())
}

/// Runs one of the page's buttons.
pub fn click(document: &Document, page: &mut Page, charts: &SharedCharts, control: Control) {
    page.notice = None;
    match control {
        Control::RunToggle => page.toggle_running(),
        Control::StepOnce => page.step_once(dom::now_ms),
        Control::SimReset => page.reset(),
        Control::ChartFreeze => {
            page.charts_frozen = !page.charts_frozen;
            dom::set_text(document, control, freeze_label(page.charts_frozen));
        }
        Control::ChartClear => {
            page.lab.session_mut().clear_log();
            charts.borrow_mut().update(&page.lab, &page.ghost);
        }
        Control::ExportCsv => {
            if let Err(e) = charts::panel::download_csv(document, page.lab.session().log()) {
                page.notice = Some(format!("Export CSV failed: {e}."));
            }
        }
        Control::ExportPng => {
            let exported = charts
                .borrow()
                .png_data_url()
                .and_then(|url| files::download(document, &url, "idlab-charts.png"));
            if let Err(e) = exported {
                page.notice = Some(format!("Export PNG failed: {e}."));
            }
        }
        // Inputs, the view's button and checkbox (bound by the runner) and the script panel's controls
        // (bound by script::panel).
        Control::Speed
        | Control::PenColor
        | Control::ViewReset
        | Control::DhFrames
        | Control::ScriptApply
        | Control::ScriptStop
        | Control::ScriptExamples
        | Control::ScriptDownload
        | Control::ScriptUpload
        | Control::GuideUpload
        | Control::CompareWith
        | Control::CompareUpload
        | Control::ShareLink
        | Control::ScriptConsoleClear
        | Control::ScriptConsoleCopy
        | Control::ScriptPlot => {}
    }
    outputs::refresh_now(document, page);
}

/// Binds the page's own controls to `page`, after showing its settings in them.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    charts: &SharedCharts,
    listeners: &mut Listeners,
) -> Result<(), String> {
    show_controls(document, &page.borrow())?;
    for control in [
        Control::RunToggle,
        Control::StepOnce,
        Control::SimReset,
        Control::ChartFreeze,
        Control::ChartClear,
        Control::ExportCsv,
        Control::ExportPng,
    ] {
        let (page, doc, charts) = (page.clone(), document.clone(), charts.clone());
        listeners.on(document, control, "click", move |_| {
            click(&doc, &mut page.borrow_mut(), &charts, control);
        })?;
    }
    {
        let speed = dom::input(document, Control::Speed)?;
        let (page, doc, el) = (page.clone(), document.clone(), speed.clone());
        listeners.add(speed.as_ref(), "input", move |_| {
            if let Ok(v) = el.value().parse::<f64>() {
                let mut page = page.borrow_mut();
                page.set_speed(speed_of_slider(v));
                dom::set_text(&doc, Output::SpeedValue, &speed_text(page.speed));
            }
        })?;
    }
    {
        let frames = dom::input(document, Control::DhFrames)?;
        let (page, el) = (page.clone(), frames.clone());
        listeners.add(frames.as_ref(), "change", move |_| {
            page.borrow_mut().dh_frames = el.checked();
        })?;
    }
    {
        let color = dom::input(document, Control::PenColor)?;
        let (page, el) = (page.clone(), color.clone());
        listeners.add(color.as_ref(), "input", move |_| {
            if let Some(rgb) = parse_color(&el.value()) {
                page.borrow_mut().lab.set_pen_color(rgb);
            }
        })?;
    }
    Ok(())
}
