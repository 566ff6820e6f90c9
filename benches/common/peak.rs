//! The process's peak resident memory, for benchmarks that check a memory
//! target after their samples.

/// The process's peak resident memory \[KiB\] (`VmHWM`; None off Linux).
pub fn peak_kib() -> Option<u64> {
    std::fs::read_to_string("/proc/self/status")
        .ok()?
        .lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}
