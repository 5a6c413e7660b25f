//! `cargo xtask link`, a stage of `cargo xtask test`: the lab's links on the served `dist/`
//! across two headless Chromium profiles. In the first, cells, switches, RotUp, a script and
//! ID are set and the camera is zoomed with the wheel; `#share-link`'s field must show
//! `idlab.link()`. A second browser with a fresh profile (no saved script) opens that link in
//! its address bar: before its first frame the lab is restored, so `idlab.state().setup`
//! (what a link carries), the cells and the script are the first page's. Then a link with one
//! character changed, a truncated one and one of a newer format are opened: each is refused
//! in `#link-status` with its reason, without the error banner, and the page starts with its
//! default lab.

use crate::webdriver::{Browser, PageStart};

/// The script the first page applies.
const SCRIPT: &str = "fn control(s) {\n    s.phi\n}\n";

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: link: {what}");
    Err(())
}

fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

/// The query every page is opened with (WebGL2: the backend headless Chromium always has).
const QUERY: &str = "?backend=webgl2";

/// Opens `query` and waits for the first frame; the error banner fails the stage.
fn start(browser: &Browser, query: &str) -> Result<(), ()> {
    browser.open(query)?;
    match browser.wait_for_start()? {
        PageStart::Ready { .. } => Ok(()),
        PageStart::Error(message) => fail(format!("{query:.60}: the error banner: {message}")),
    }
}

/// What the comparison reads from a page: the setup a link carries, the cells, ID, the
/// script's text and status.
const SNAPSHOT: &str = "JSON.stringify((() => { const s = idlab.state(); \
    return [s.setup, s.cells, s.id_on, s.script.status, idlab.script()]; })())";

/// The first page: a lab worked on; returns its link and its snapshot.
fn make_link() -> Result<(String, String), ()> {
    let browser = Browser::start()?;
    start(&browser, QUERY)?;
    let setup = format!(
        "idlab.setCell('wn-1', '7.5'); idlab.setCell('control-period', '20'); \
         idlab.setCell('rotup', '90'); idlab.press('rotup-set'); \
         document.getElementById('vertical').click(); \
         document.getElementById('friction').click(); \
         idlab.setScript({}); document.getElementById('script-apply').click(); \
         idlab.press('id-toggle'); idlab.setCell('wn-2', '9'); \
         const c = document.getElementById('view'); const r = c.getBoundingClientRect(); \
         c.dispatchEvent(new WheelEvent('wheel', {{ deltaY: 240, clientX: r.x + r.width / 2, \
            clientY: r.y + r.height / 2, bubbles: true, cancelable: true }})); \
         return '';",
        serde_json::Value::String(SCRIPT.to_string())
    );
    browser.run(&setup)?;
    // A frame or two, so that the view's zoomed camera is the page's.
    std::thread::sleep(std::time::Duration::from_millis(300));
    browser.click(&browser.find("#share-link")?)?;
    let shown = eval(&browser, "document.getElementById('share-link-url').value")?;
    let link = eval(&browser, "idlab.link()")?;
    let snapshot = eval(&browser, SNAPSHOT)?;
    if shown != link || !link.contains("#lab=v1.") {
        return fail(format!(
            "#share-link-url shows {shown:.80}, idlab.link() is {link:.80}"
        ));
    }
    let distance = eval(&browser, "idlab.state().setup.camera.distance_m")?;
    if distance
        .parse::<f64>()
        .map_or(true, |d| (d - 2.6).abs() < 1e-3)
    {
        return fail(format!(
            "the wheel did not zoom the camera: distance {distance}"
        ));
    }
    eprintln!(
        "xtask: link: {} characters; camera at {distance} m",
        link.len()
    );
    Ok((link, snapshot))
}

/// `link`'s fragment with one character of its data changed.
fn changed(fragment: &str) -> String {
    let mut bytes = fragment.as_bytes().to_vec();
    let at = bytes.len() / 2;
    bytes[at] = if bytes[at] == b'Q' { b'R' } else { b'Q' };
    String::from_utf8(bytes).unwrap_or_default()
}

/// `cargo xtask link`: the checks above, on the built `dist/`.
pub fn check() -> Result<(), ()> {
    let (link, snapshot) = make_link()?;
    let Some((_, fragment)) = link.split_once('#') else {
        return fail(format!("no fragment in {link}"));
    };
    // A fresh profile opens the link from its address bar.
    let browser = Browser::start()?;
    start(&browser, &format!("{QUERY}#{fragment}"))?;
    let status = eval(
        &browser,
        "document.getElementById('link-status').dataset.state",
    )?;
    let reopened = eval(&browser, SNAPSHOT)?;
    if status != "opened" || reopened != snapshot {
        return fail(format!(
            "the link reopened {status}:\n  {reopened}\nnot\n  {snapshot}"
        ));
    }
    eprintln!("xtask: link: a fresh profile reopened the same setup, cells and script");

    let cut = &fragment[..fragment.len() - 5];
    let cases = [
        (changed(fragment), "damaged"),
        (cut.to_string(), "cut short"),
        (
            "lab=v9.AAAA".to_string(),
            "newer idlab (format v9); this page reads v1",
        ),
    ];
    for (n, (bad, words)) in cases.iter().enumerate() {
        // Another query each time, so that the page loads anew.
        start(&browser, &format!("{QUERY}&try={n}#{bad}"))?;
        let state = eval(
            &browser,
            "document.getElementById('link-status').dataset.state",
        )?;
        let text = eval(
            &browser,
            "document.getElementById('link-status').textContent",
        )?;
        let hidden = eval(&browser, "document.getElementById('link-status').hidden")?;
        let wn = eval(&browser, "idlab.state().cells.wn.join(',')")?;
        if state != "refused" || hidden != "false" || !text.contains(words) || wn != "5,5,5" {
            return fail(format!(
                "a bad link ({words}) gave {state} (hidden {hidden}) {text:?}, wn {wn}"
            ));
        }
        eprintln!("xtask: link: refused: {text}");
    }
    browser.no_csp_violation("link")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_fragment_differs_in_one_character() {
        let a = "lab=v1.ABCDEFGH";
        let b = changed(a);
        assert_eq!(a.len(), b.len());
        assert_eq!(a.bytes().zip(b.bytes()).filter(|(x, y)| x != y).count(), 1);
    }
}
