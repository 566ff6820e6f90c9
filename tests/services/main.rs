//! Tests against real services: a one-node Slurm cluster and a headless
//! chromium. Each one that cannot find its service prints why and returns,
//! or fails under `CI=true` (tests/util/mod.rs); `sudo bash .ci/setup`
//! installs them (docs/testing.md).

#[path = "../util/mod.rs"]
mod util;

mod report_browser;
mod slurm;
