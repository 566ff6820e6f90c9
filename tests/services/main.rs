//! Tests against real services: a one-node Slurm cluster, a headless
//! chromium and the Python package built and tested in a Python
//! environment. Each one that cannot find its service prints why and returns,
//! or fails under `CI=true` (tests/util/mod.rs); `sudo bash .ci/setup`
//! installs them (docs/testing.md).

#[path = "../util/mod.rs"]
mod util;

mod python;
mod report_browser;
mod slurm;
