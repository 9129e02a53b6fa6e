//! Helpers shared by the end-to-end tests: running the binary from the repository root.

#![allow(dead_code)] // each test file uses the helpers it needs

use std::process::{Command, Output};

/// `tmdopt ARGS` run from the repository root (so `configs/...` resolves).
pub fn tmdopt(args: &[&str]) -> Output {
    command().args(args).output().expect("binary runs")
}

/// `tmdopt` as a command to configure further (environment, stdin), from the repository
/// root.
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tmdopt"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}
