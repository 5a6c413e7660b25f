//! Links that reopen a lab: the state that matters ([`LinkState`]) in the URL's fragment,
//! `#lab=v1.<data>`, where `<data>` is the state's JSON, zlib-compressed (miniz_oxide), then
//! the Adler-32 of those compressed bytes (4 bytes, big-endian), base64url-encoded without
//! padding. zlib's own checksum covers the JSON; the outer one covers every bit of the
//! compressed stream, the unused bits of its last byte included, so that every changed
//! character is refused. Pure and native: the page (`share.rs`, beside this file) and the tests use the same
//! code.
//!
//! # Versions
//! The number after `v` is the format's version, [`VERSION`]. Within a version the format only
//! grows: a new field is optional (`#[serde(default)]`), so an older link (without it) opens
//! with its default, and a newer link opened here has its unknown fields ignored and named
//! ([`Decoded::ignored`]). A change that an older reader would misread (a field whose meaning
//! changes, a value it must not ignore) takes the next version; a link of a version above
//! [`VERSION`] is refused with [`LinkError::Newer`], which says so.
//!
//! # Adding a field
//! Add it to [`LinkState`] (or to one of its parts) with `#[serde(default)]` and a default
//! that means "as before the field existed", add its key to [`FIELDS`] when it is top-level
//! (a test fails otherwise), capture it in [`crate::link::restore::capture`] and restore it in
//! [`crate::link::restore::restore`], checked as the page checks the same value typed.

use std::collections::BTreeMap;
use std::fmt;

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use miniz_oxide::inflate::core::{decompress, inflate_flags, DecompressorOxide};
use miniz_oxide::inflate::TINFLStatus;
use serde::{Deserialize, Serialize};

/// The fragment's key: `#lab=v1.<data>`.
pub const KEY: &str = "lab=";
/// The format version this idlab writes and reads.
pub const VERSION: u32 = 1;
/// Most bytes a link's JSON may unpack to (a script of a few thousand lines fits).
pub const MAX_JSON_BYTES: usize = 1 << 20;
/// zlib's level: the best compression (links are small; time does not matter).
const LEVEL: u8 = 9;

/// The top-level keys of a version-1 state this idlab knows; any other is ignored and named.
pub const FIELDS: [&str; 9] = [
    "rot_up_deg",
    "cells",
    "switches",
    "id",
    "script",
    "camera",
    "page",
    "guide_step",
    "compare_with",
];

/// Everything a link reopens: the sheet's setup, the controller, the script, the camera and
/// the page's own settings. The run itself (time, the arm's motion, the log, the trace) is not
/// carried: the lab reopens at rest and starts again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LinkState {
    /// RotUp's reference, deg: the hinge stands at rest there (0: horizontal, 90: vertical).
    pub rot_up_deg: f64,
    /// Every cell of the sheet by its page id (`wn-1`, `setpoint-x`, ...), in the unit the
    /// sheet shows; a cell missing keeps its default.
    pub cells: BTreeMap<String, f64>,
    /// Every switch by its page id (`vertical`, `gravity-only`, `friction`,
    /// `pid-critically-damped`); a switch missing keeps its default.
    pub switches: BTreeMap<String, bool>,
    /// Inverse dynamics: on or off, and the wn and set point in force.
    pub id: IdState,
    /// The control script: the editor's text and the applied one.
    pub script: ScriptState,
    /// The 3D view's camera; None keeps the home view.
    pub camera: Option<CameraState>,
    /// The page's own settings.
    pub page: PageState,
    /// The lab guide's current step, 1-based as `idlab.guideStep()`; None keeps the step
    /// this browser saved.
    pub guide_step: Option<usize>,
    /// The ghost run's controller (`#compare-with`); None: no ghost.
    pub compare_with: Option<CompareState>,
}

/// The ghost run's controller in a link.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CompareState {
    /// The `#compare-with` value: `pid`, `computed-torque`, `example:<id>` or `file`.
    pub controller: String,
    /// An uploaded script's file name (`file` only).
    pub name: Option<String>,
    /// An uploaded script's text (`file` only).
    pub text: Option<String>,
}

/// Inverse dynamics (the sheet's ID button).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IdState {
    /// ID on.
    pub on: bool,
    /// The wn in force (read at ID on or Change Ref), rad/s; None: the cells'.
    pub wn: Option<[f64; 3]>,
    /// The set point in force, m; None: the cells'.
    pub setpoint: Option<[f64; 3]>,
}

/// The control script panel.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ScriptState {
    /// The editor's text; None keeps the text this browser saved.
    pub text: Option<String>,
    /// The applied script's text; None: ID runs the built-in computed torque.
    pub applied: Option<String>,
}

/// The orbit camera ([`idlab_render::Camera`]'s placement; its lens is the page's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraState {
    /// Angle about world z, rad.
    pub yaw_rad: f64,
    /// Elevation, rad.
    pub pitch_rad: f64,
    /// Eye-to-target distance, m.
    pub distance_m: f64,
    /// The point looked at (world frame), m.
    pub target: [f64; 3],
}

/// The page's own settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PageState {
    /// Simulated seconds per real second.
    pub speed: f64,
    /// False: the clock starts paused.
    pub running: bool,
    /// The view draws the DH frames.
    pub dh_frames: bool,
    /// The pen's colour, `#rrggbb`; None keeps the default.
    pub pen_color: Option<String>,
}

impl Default for PageState {
    fn default() -> PageState {
        PageState {
            speed: 1.0,
            running: true,
            dh_frames: false,
            pen_color: None,
        }
    }
}

impl Default for LinkState {
    /// The lab as the page opens it without a link.
    fn default() -> LinkState {
        LinkState {
            rot_up_deg: 0.0,
            cells: BTreeMap::new(),
            switches: BTreeMap::new(),
            id: IdState::default(),
            script: ScriptState::default(),
            camera: None,
            page: PageState::default(),
            guide_step: None,
            compare_with: None,
        }
    }
}

/// Why a link was not opened. Each says what is wrong in words a student can act on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkError {
    /// Made by a newer idlab, in a format version this one cannot read.
    Newer {
        /// The link's version.
        version: u32,
    },
    /// Not a lab link at all (no version, an unknown version), with what was found.
    Malformed(String),
    /// The link ends too early (part of it was not copied).
    Truncated,
    /// A character was changed or added: the data or its checksum does not match.
    Damaged(String),
    /// It unpacks to more than [`MAX_JSON_BYTES`].
    TooLarge,
    /// It unpacks, but not to a lab state (a field of the wrong type), with serde's reason.
    NotAState(String),
}

impl fmt::Display for LinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkError::Newer { version } => write!(
                f,
                "this link was made by a newer idlab (format v{version}); this page reads v{VERSION}"
            ),
            LinkError::Malformed(why) => write!(f, "this is not an idlab lab link ({why})"),
            LinkError::Truncated => f.write_str(
                "this link is cut short (truncated): copy the whole link, up to its last character",
            ),
            LinkError::Damaged(why) => write!(f, "this link is damaged ({why})"),
            LinkError::TooLarge => write!(
                f,
                "this link unpacks to more than {} KiB, more than any lab holds",
                MAX_JSON_BYTES / 1024
            ),
            LinkError::NotAState(why) => write!(f, "this link holds no lab state ({why})"),
        }
    }
}

impl std::error::Error for LinkError {}

/// A link read back: the state and the top-level fields it had that this idlab does not know.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// The state (unknown fields left out, missing ones at their defaults).
    pub state: LinkState,
    /// Top-level keys this version ignores (a newer idlab's additions).
    pub ignored: Vec<String>,
}

/// The fragment's value for `state`: `lab=v1.<data>` (put `#` before it).
pub fn encode(state: &LinkState) -> Result<String, LinkError> {
    let json = serde_json::to_vec(state).map_err(|e| LinkError::NotAState(e.to_string()))?;
    let mut packed = miniz_oxide::deflate::compress_to_vec_zlib(&json, LEVEL);
    let sum = adler2::adler32_slice(&packed);
    packed.extend_from_slice(&sum.to_be_bytes());
    Ok(format!(
        "{KEY}v{VERSION}.{}",
        URL_SAFE_NO_PAD.encode(packed)
    ))
}

/// The link in a URL fragment (with or without its `#`; `&`-separated parts allowed), or None
/// when the fragment holds none (the page then opens as usual).
pub fn find(fragment: &str) -> Option<&str> {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    fragment.split('&').find_map(|part| part.strip_prefix(KEY))
}

/// Reads a link's value (what follows `lab=`): the version, then the data; every failure is a
/// [`LinkError`], never a panic.
pub fn decode(value: &str) -> Result<Decoded, LinkError> {
    let rest = value.strip_prefix('v').ok_or_else(|| {
        LinkError::Malformed("it does not start with a version such as v1.".into())
    })?;
    let Some((version, data)) = rest.split_once('.') else {
        return Err(if rest.chars().all(|c| c.is_ascii_digit()) {
            LinkError::Truncated
        } else {
            LinkError::Malformed("its version is not followed by a dot".into())
        });
    };
    let version: u32 = match version.parse() {
        Ok(v) if !version.starts_with('+') => v,
        _ => {
            return Err(LinkError::Malformed(format!(
                "{:?} is not a version number",
                version.chars().take(12).collect::<String>()
            )))
        }
    };
    if version > VERSION {
        return Err(LinkError::Newer { version });
    }
    if version != VERSION {
        return Err(LinkError::Malformed(format!(
            "there is no format v{version}"
        )));
    }
    if data.is_empty() {
        return Err(LinkError::Truncated);
    }
    let bytes = URL_SAFE_NO_PAD
        .decode(data)
        .map_err(|e| base64_error(data, &e))?;
    let Some(split) = bytes.len().checked_sub(4).filter(|n| *n > 0) else {
        return Err(LinkError::Truncated);
    };
    let (packed, sum) = bytes.split_at(split);
    if adler2::adler32_slice(packed).to_be_bytes() != sum {
        return Err(mismatch(&bytes));
    }
    let json = match inflate(packed)? {
        (json, 0) => json,
        _ => return Err(LinkError::Damaged("it goes on after its data's end".into())),
    };
    let text = std::str::from_utf8(&json)
        .map_err(|_| LinkError::Damaged("its content is not text".into()))?;
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| LinkError::NotAState(e.to_string()))?;
    let ignored = match &value {
        serde_json::Value::Object(map) => map
            .keys()
            .filter(|k| !FIELDS.contains(&k.as_str()))
            .cloned()
            .collect(),
        _ => return Err(LinkError::NotAState("its content is not an object".into())),
    };
    let state = serde_json::from_value(value).map_err(|e| LinkError::NotAState(e.to_string()))?;
    Ok(Decoded { state, ignored })
}

/// base64's refusal in the link's words: a missing character is a truncation.
fn base64_error(data: &str, e: &base64::DecodeError) -> LinkError {
    let at = match e {
        base64::DecodeError::InvalidLength(_) => return LinkError::Truncated,
        base64::DecodeError::InvalidPadding => {
            return LinkError::Damaged("its data ends with padding it never has".into())
        }
        // The last symbol carries bits no whole link leaves: where the data ends, a cut
        // (or a change of that one character).
        base64::DecodeError::InvalidLastSymbol { offset, .. } if *offset + 1 == data.len() => {
            return LinkError::Damaged(
                "its last character does not end the data: it was cut short, or that character \
                 was changed"
                    .into(),
            )
        }
        base64::DecodeError::InvalidByte(at, _)
        | base64::DecodeError::InvalidLastSymbol { offset: at, .. } => *at,
    };
    let shown = data
        .get(at..)
        .and_then(|s| s.chars().next())
        .map_or_else(|| "a character".to_string(), |c| format!("{c:?}"));
    LinkError::Damaged(format!(
        "character {} of its data, {shown}, does not belong there",
        at + 1
    ))
}

/// Why the outer checksum of `bytes` did not match: a complete zlib stream followed by less
/// than a whole checksum was cut short; a stream that stops early was cut short or changed;
/// anything else was changed.
fn mismatch(bytes: &[u8]) -> LinkError {
    match inflate(bytes) {
        Ok((_, left)) if left < 4 => LinkError::Truncated,
        Err(LinkError::Truncated) => LinkError::Damaged(
            "its checksum does not match: it was cut short, or a character was changed".into(),
        ),
        _ => LinkError::Damaged(
            "its checksum does not match: a character was changed or added".into(),
        ),
    }
}

/// Unpacks a zlib stream from the start of `input`, to at most [`MAX_JSON_BYTES`]: the data and
/// how many bytes of `input` follow the stream.
fn inflate(mut input: &[u8]) -> Result<(Vec<u8>, usize), LinkError> {
    let flags = inflate_flags::TINFL_FLAG_PARSE_ZLIB_HEADER
        | inflate_flags::TINFL_FLAG_USING_NON_WRAPPING_OUTPUT_BUF;
    let mut out = vec![0u8; (input.len() * 4).clamp(64, MAX_JSON_BYTES)];
    let mut at = 0;
    let mut state = Box::<DecompressorOxide>::default();
    loop {
        let (status, used, written) = decompress(&mut state, input, &mut out, at, flags);
        at += written;
        input = input.get(used..).unwrap_or_default();
        match status {
            TINFLStatus::Done => {
                out.truncate(at);
                return Ok((out, input.len()));
            }
            TINFLStatus::HasMoreOutput if out.len() < MAX_JSON_BYTES => {
                let more = (out.len() * 2).min(MAX_JSON_BYTES);
                out.resize(more, 0);
            }
            TINFLStatus::HasMoreOutput => return Err(LinkError::TooLarge),
            TINFLStatus::FailedCannotMakeProgress | TINFLStatus::NeedsMoreInput => {
                return Err(LinkError::Truncated)
            }
            TINFLStatus::Adler32Mismatch => {
                return Err(LinkError::Damaged(
                    "its checksum does not match: a character was changed".into(),
                ))
            }
            _ => {
                return Err(LinkError::Damaged(
                    "its compressed data is invalid: a character was changed".into(),
                ))
            }
        }
    }
}

// Native only: proptest is a native dev-dependency.
#[cfg(all(test, not(target_arch = "wasm32")))]
#[allow(clippy::unwrap_used)]
#[path = "codec_tests.rs"]
mod tests;
