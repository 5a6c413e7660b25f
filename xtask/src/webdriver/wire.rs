//! WebDriver's wire format: the JSON requests and replies (serde_json), the screenshot's
//! base64, and one HTTP request to a local chromedriver (ureq: plain HTTP, no proxy).

use std::path::Path;

use base64::engine::{DecodePaddingMode, GeneralPurpose, GeneralPurposeConfig};
use base64::Engine as _;
use serde_json::{json, Value};

use crate::tools::CHROMIUM;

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

/// The largest WebDriver reply read (a screenshot is a few MB of base64).
const REPLY_LIMIT: u64 = 256 << 20;

/// Screenshots' base64: the standard alphabet, padded or not.
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &base64::alphabet::STANDARD,
    GeneralPurposeConfig::new().with_decode_padding_mode(DecodePaddingMode::Indifferent),
);

/// The new-session request: headless Chromium with [`CHROMIUM_ARGS`] and its own profile.
pub fn capabilities(profile: &Path) -> Value {
    let mut args: Vec<String> = CHROMIUM_ARGS.iter().map(|a| a.to_string()).collect();
    args.push(format!("--user-data-dir={}", profile.display()));
    json!({"capabilities": {"alwaysMatch": {
        "browserName": "chrome",
        "timeouts": {"script": 120000},
        "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
    }}})
}

/// The new-session request for Firefox ESR (geckodriver makes a fresh profile): no calls
/// home, no first-run pages.
pub fn firefox_capabilities() -> Value {
    json!({"capabilities": {"alwaysMatch": {
        "browserName": "firefox",
        "timeouts": {"script": 120000},
        "moz:firefoxOptions": {
            "binary": crate::tools::FIREFOX,
            "args": ["-width", "1280", "-height", "800"],
            "prefs": {
                "app.update.auto": false,
                "browser.shell.checkDefaultBrowser": false,
                "browser.startup.homepage_override.mstone": "ignore",
                "datareporting.policy.dataSubmissionEnabled": false,
                "toolkit.telemetry.enabled": false,
                "network.captive-portal-service.enabled": false,
                "network.connectivity-service.enabled": false,
                "extensions.update.enabled": false,
                "browser.safebrowsing.malware.enabled": false,
                "browser.safebrowsing.phishing.enabled": false,
            },
        },
    }}})
}

/// The body of an execute command: `script` (a function body) without arguments.
pub fn script_body(script: &str) -> Value {
    json!({"script": script, "args": []})
}

/// The session id of a new-session reply (`value.sessionId`; older drivers put it on top).
pub fn session_id(reply: &Value) -> Option<&str> {
    reply["value"]["sessionId"]
        .as_str()
        .or_else(|| reply["sessionId"].as_str())
}

/// The string a script returned; else what to say: the browser's error message, or that the
/// script returned something else.
pub fn script_value(reply: &Value) -> Result<&str, String> {
    if let Some(v) = reply["value"].as_str() {
        return Ok(v);
    }
    match reply["value"]["message"].as_str() {
        Some(m) => Err(format!("script failed: {m}")),
        None => Err(format!("script returned no string: {reply}")),
    }
}

/// The key under which WebDriver sends an element reference.
pub const ELEMENT_KEY: &str = "element-6066-11e4-a52e-4f735466cecf";

/// The element reference of a reply (find element, or a script that returned an element);
/// else what to say.
pub fn element_id(reply: &Value) -> Result<&str, String> {
    if let Some(id) = reply["value"][ELEMENT_KEY].as_str() {
        return Ok(id);
    }
    match reply["value"]["message"].as_str() {
        Some(m) => Err(format!("no element: {m}")),
        None => Err(format!("no element in the reply: {reply}")),
    }
}

/// The PNG of a screenshot reply (`value`: base64).
pub fn screenshot_png(reply: &Value) -> Option<Vec<u8>> {
    BASE64.decode(reply["value"].as_str()?).ok()
}

/// One request to the local WebDriver; the reply's text whatever its status (WebDriver's
/// errors are JSON bodies too).
pub fn http(
    agent: &ureq::Agent,
    method: &str,
    url: &str,
    body: &Value,
) -> Result<String, ureq::Error> {
    let mut response = match method {
        "POST" => agent
            .post(url)
            .content_type("application/json")
            .send(body.to_string())?,
        "DELETE" => agent.delete(url).call()?,
        _ => agent.get(url).call()?,
    };
    response
        .body_mut()
        .with_config()
        .limit(REPLY_LIMIT)
        .read_to_string()
}

/// The HTTP client for chromedriver: error statuses are replies to read (WebDriver's errors
/// are JSON bodies), and 127.0.0.1 goes through no proxy whatever HTTP_PROXY says.
pub fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .proxy(None)
        .build()
        .new_agent()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Value {
        serde_json::from_str(text).expect("JSON")
    }

    #[test]
    fn base64_decodes_known_texts_padded_or_not() {
        let png = |b64: &str| screenshot_png(&json!({ "value": b64 }));
        assert_eq!(png("aWRsYWI=").as_deref(), Some(&b"idlab"[..]));
        assert_eq!(png("aWRsYWI").as_deref(), Some(&b"idlab"[..]));
        assert_eq!(png("aWRsYWIh").as_deref(), Some(&b"idlab!"[..]));
        assert_eq!(png("not base64!"), None);
        assert_eq!(screenshot_png(&json!({ "value": null })), None);
    }

    #[test]
    fn base64_round_trips_every_byte_through_a_screenshot_reply() {
        let bytes: Vec<u8> = (0..=255u8).cycle().take(1000).collect();
        let text = json!({ "value": base64::engine::general_purpose::STANDARD.encode(&bytes) })
            .to_string();
        assert_eq!(screenshot_png(&parse(&text)), Some(bytes));
    }

    #[test]
    fn script_replies_keep_their_escapes() {
        let reply = parse(r#"{"value":"a\/b"}"#);
        assert_eq!(script_value(&reply), Ok("a/b"));
        let reply = parse(r#"{"value":"say \"hi\"\\n\n\t\u00e9\ud83e\udd16 |ready|"}"#);
        assert_eq!(
            script_value(&reply),
            Ok("say \"hi\"\\n\n\t\u{e9}\u{1f916} |ready|")
        );
    }

    #[test]
    fn script_errors_say_the_browsers_message() {
        let reply = parse(
            r#"{"value":{"error":"javascript error","message":"idlab is not defined: \"x\"","stacktrace":""}}"#,
        );
        assert_eq!(
            script_value(&reply),
            Err("script failed: idlab is not defined: \"x\"".to_string())
        );
        assert_eq!(
            script_value(&parse(r#"{"value":42}"#)),
            Err(r#"script returned no string: {"value":42}"#.to_string())
        );
    }

    #[test]
    fn the_session_id_is_read_from_either_place() {
        let w3c =
            parse(r#"{"value":{"capabilities":{"browserName":"chrome"},"sessionId":"5f\"e"}}"#);
        assert_eq!(session_id(&w3c), Some("5f\"e"));
        assert_eq!(
            session_id(&parse(r#"{"sessionId":"ab","status":0}"#)),
            Some("ab")
        );
        assert_eq!(
            session_id(&parse(r#"{"value":{"error":"session not created"}}"#)),
            None
        );
    }

    #[test]
    fn scripts_cross_to_the_browser_unchanged() {
        let script = "const s = \"a\\\\b\"; // quote \" backslash \\ \n\ttab \u{1} </script> é";
        let sent = script_body(script).to_string();
        assert!(!sent.contains('\n') && !sent.contains('\u{1}'), "{sent}");
        let back = parse(&sent);
        assert_eq!(back["script"].as_str(), Some(script));
        assert_eq!(back["args"], json!([]));
    }

    /// A stand-in for chromedriver on a free port: answers each request with its method,
    /// content type and body, as JSON, under status 404 for `/missing`.
    fn fake_driver() -> u16 {
        let server = tiny_http::Server::http("127.0.0.1:0").expect("listen");
        let port = server.server_addr().to_ip().expect("an IP address").port();
        std::thread::spawn(move || {
            for mut request in server.incoming_requests() {
                let mut body = String::new();
                let _ = request.as_reader().read_to_string(&mut body);
                let kind = request
                    .headers()
                    .iter()
                    .find(|h| h.field.equiv("Content-Type"))
                    .map(|h| h.value.to_string());
                let reply = json!({"value": {
                    "method": request.method().as_str(),
                    "type": kind,
                    "body": body,
                    "message": "no such element",
                }});
                let code = if request.url() == "/missing" {
                    404
                } else {
                    200
                };
                let _ = request.respond(
                    tiny_http::Response::from_string(reply.to_string()).with_status_code(code),
                );
            }
        });
        port
    }

    #[test]
    fn http_sends_json_and_reads_replies_whatever_their_status() {
        let port = fake_driver();
        let agent = agent();
        let url = |path: &str| format!("http://127.0.0.1:{port}{path}");
        let sent = script_body("return \"é\\n\";");
        let reply =
            parse(&http(&agent, "POST", &url("/session/1/execute/sync"), &sent).expect("POST"));
        assert_eq!(reply["value"]["method"], "POST");
        assert_eq!(reply["value"]["type"], "application/json");
        assert_eq!(parse(reply["value"]["body"].as_str().expect("body")), sent);
        let reply = parse(&http(&agent, "GET", &url("/missing"), &Value::Null).expect("GET"));
        assert_eq!(reply["value"]["method"], "GET");
        assert_eq!(
            script_value(&reply),
            Err("script failed: no such element".to_string())
        );
        let reply =
            parse(&http(&agent, "DELETE", &url("/session/1"), &Value::Null).expect("DELETE"));
        assert_eq!(reply["value"]["method"], "DELETE");
        assert_eq!(reply["value"]["body"], "");
    }

    #[test]
    fn element_references_are_read_and_errors_said() {
        let reply = json!({"value": {ELEMENT_KEY: "f.1.2"}});
        assert_eq!(element_id(&reply), Ok("f.1.2"));
        let reply = json!({"value": {"error": "no such element", "message": "#x not found"}});
        assert_eq!(
            element_id(&reply),
            Err("no element: #x not found".to_string())
        );
        assert!(element_id(&json!({"value": null})).is_err());
    }

    #[test]
    fn capabilities_carry_the_flags_and_the_profile() {
        let caps = parse(&capabilities(Path::new("/tmp/a \"b\"")).to_string());
        let options = &caps["capabilities"]["alwaysMatch"]["goog:chromeOptions"];
        assert_eq!(options["binary"].as_str(), Some(CHROMIUM));
        let args: Vec<&str> = options["args"]
            .as_array()
            .expect("args")
            .iter()
            .filter_map(Value::as_str)
            .collect();
        assert_eq!(&args[..CHROMIUM_ARGS.len()], &CHROMIUM_ARGS[..]);
        assert_eq!(args.last(), Some(&"--user-data-dir=/tmp/a \"b\""));
        assert_eq!(
            caps["capabilities"]["alwaysMatch"]["timeouts"]["script"],
            json!(120000)
        );
    }
}
