//! The golden runs' hash and their file, shared by the core's test and the command line's
//! (`#[path]`-included by both): FNV-1a over a log's CSV bytes, looked up by run name in
//! `golden_runs.txt`.

/// The hashes, one `name hex` line per run.
pub const GOLDEN: &str = include_str!("../golden_runs.txt");

/// FNV-1a, 64 bits: enough to tell two logs apart, and no dependency.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The hash `golden_runs.txt` keeps for the run `name`.
pub fn golden(name: &str) -> u64 {
    let line = GOLDEN
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("golden_runs.txt has no line for {name}"));
    let hex = line
        .split_whitespace()
        .nth(1)
        .expect("a hash after the name");
    u64::from_str_radix(hex, 16).expect("a hexadecimal hash")
}
