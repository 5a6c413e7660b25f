//! The lab's bounds, in one place: every number a robot file, a scenario, a command-line flag
//! or a sheet cell may give is checked against these before any work starts, so that no input
//! can make a run allocate without bound, run for hours, or overflow to a NaN that the
//! simulation would then have to explain.
//!
//! | what | bound | why |
//! |---|---|---|
//! | links per robot | 1 ..= [`MAX_LINKS`] | any real serial arm; the workspace grows as n^3 |
//! | physics step | [`DT_MIN_S`] ..= [`DT_MAX_S`] | 10 us resolves the motors' electrical time; 10 ms the lab's |
//! | control period | the physics step ..= [`CONTROL_PERIOD_MAX_S`] | one sample at least every second |
//! | run length | ..= [`DURATION_MAX_S`] | ten minutes of lab time |
//! | physics steps per run | ..= [`MAX_STEPS_PER_RUN`] | about a minute of CPU natively |
//! | log rows | ..= [`MAX_LOG_ROWS`] | 600 s at 1 ms; about 90 MB for the SCARA |
//! | trace points | ..= [`MAX_TRACE_POINTS`] | the page draws them all |
//! | input files, scenario and robot text | ..= [`MAX_INPUT_BYTES`] | far above any real file |
//! | control-script text | ..= [`MAX_SCRIPT_BYTES`] | |
//! | path points | ..= [`MAX_PATH_POINTS`] | |
//! | natural frequency wn | (0, [`WN_MAX`]] rad/s | well above what a 1 ms sample can follow |
//! | PID gains Kp, Ki, Kd | [0, [`GAIN_MAX`]] | volts per unit of error |
//! | payload | [0, [`PAYLOAD_MAX_KG`]] kg | 50 times the pen |
//! | gravity magnitude | [0, [`G_MAX`]] m/s^2 | ten Earths |
//! | joint values | inside the link's `limits`; revolute ones within +-[`JOINT_ANGLE_MAX_RAD`] | |
//! | robot-file magnitudes | lengths <= [`LENGTH_MAX_M`], masses in [[`MASS_MIN_KG`], [`MASS_MAX_KG`]], motor constants <= [`MOTOR_VALUE_MAX`], resistance >= [`RESISTANCE_MIN_OHM`] | so that M, C, B and phi stay finite |

/// Most links (joints) of a robot.
pub const MAX_LINKS: usize = 32;
/// Smallest physics step, s.
pub const DT_MIN_S: f64 = 1e-5;
/// Largest physics step, s.
pub const DT_MAX_S: f64 = 0.01;
/// Largest control period, s.
pub const CONTROL_PERIOD_MAX_S: f64 = 1.0;
/// Longest run, s.
pub const DURATION_MAX_S: f64 = 600.0;
/// Most physics steps in one run (duration / dt).
pub const MAX_STEPS_PER_RUN: f64 = 10_000_000.0;
/// Most rows a log may keep.
pub const MAX_LOG_ROWS: usize = 600_002;
/// Most points a pen trace may keep.
pub const MAX_TRACE_POINTS: usize = 1_000_000;
/// Largest input file or text (robot file, scenario, path file), bytes.
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;
/// Largest control-script text, bytes.
pub const MAX_SCRIPT_BYTES: usize = 1024 * 1024;
/// Most points of a path.
pub const MAX_PATH_POINTS: usize = 100_000;
/// Largest natural frequency, rad/s.
pub const WN_MAX: f64 = 100.0;
/// Largest PID gain (V per rad, per rad s, per rad/s).
pub const GAIN_MAX: f64 = 1e4;
/// Largest payload, kg.
pub const PAYLOAD_MAX_KG: f64 = 5.0;
/// Largest gravity magnitude, m/s^2.
pub const G_MAX: f64 = 100.0;
/// Largest revolute joint value without limits, rad (about 16 turns).
pub const JOINT_ANGLE_MAX_RAD: f64 = 100.0;
/// Largest DH length (|a|, |d|) and centre-of-mass offset in a robot file, m.
pub const LENGTH_MAX_M: f64 = 100.0;
/// Smallest link mass in a robot file, kg.
pub const MASS_MIN_KG: f64 = 1e-9;
/// Largest link mass in a robot file, kg.
pub const MASS_MAX_KG: f64 = 1e5;
/// Largest motor constant (gear ratio, Km, Kb, Jm, Bm, V max, I max, Coulomb) in a robot file.
pub const MOTOR_VALUE_MAX: f64 = 1e6;
/// Smallest motor resistance, ohm.
pub const RESISTANCE_MIN_OHM: f64 = 1e-6;
/// Largest inertia entry, kg m^2.
pub const INERTIA_MAX: f64 = 1e6;

/// `lo <= v <= hi` and finite.
pub fn within(v: f64, lo: f64, hi: f64) -> bool {
    v.is_finite() && lo <= v && v <= hi
}
