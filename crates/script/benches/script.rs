//! Benchmarks of the script engine (written next).

fn main() {}
