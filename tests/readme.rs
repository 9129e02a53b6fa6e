//! The README's commands, run as written, so that it cannot drift from the program again.
//!
//! Every command in a code block and every inline `tmdopt …` / `cargo run --release --
//! …` command is collected. Each is either run (its `--out` redirected into a temporary
//! folder; it must exit with 0) or listed below as a synopsis (placeholders such as FILE),
//! a mention of a subcommand, or a run of minutes that other tests cover on small
//! budgets. A new command in the README that is in none of these fails the test: it has
//! to be run or classified.

mod common;

use std::collections::BTreeSet;

/// Commands of minutes: covered by tests with small budgets (named after each).
const SLOW: &[&str] = &[
    "study paper",                                            // tests/study.rs (--quick)
    "run --config configs/paper-robust.toml",                 // tests/robust.rs
    "run --config configs/rail-hslm-tmd.toml",                // tests/rail_cli.rs
    "assess --config configs/designs/rail-hslm-optimum.toml", // tests/rail_cli.rs
    "assess --config configs/designs/paper-s1-optimum.toml",  // tests/bridge_cli.rs
    "bench --config configs/bench-classic.toml",              // tests/bench.rs
    "bench --config configs/bench-bbob-10d.toml",             // tests/bench.rs
    "bench --config configs/bench-bbob.toml",                 // tests/bench.rs
    "bench --config configs/bench-rw.toml",                   // tests/bench.rs (rw)
    "run --config configs/rail-hslm-mtmd.toml",               // problems' spread tests
    "assess --config configs/designs/rail-hslm-mtmd-optimum.toml", // tests/rail_cli.rs
    "study pareto",                                           // tests/study.rs (--quick)
    "study rail",                                             // tests/study.rs (--quick)
    "simulate --design study-paper/results.json",             // needs a study's output
    // 90 s: 16 speeds of interacting coaches; tests/declared_outputs.rs runs the config
    // at one speed, tests/rail_cli.rs and tests/bit_pins.rs the speed sweeps.
    "simulate --config configs/simulate/rail-interaction.toml --speed-range",
];

/// The program's name as the README writes it, then the arguments.
fn commands(readme: &str) -> BTreeSet<String> {
    let prefixes = [
        "cargo run --release -- ",
        "target/release/tmdopt ",
        "tmdopt ",
    ];
    let strip = |line: &str| -> Option<String> {
        let line = line.trim();
        let p = prefixes.iter().find(|p| line.starts_with(*p))?;
        let args = line[p.len()..].split('#').next().unwrap_or_default().trim();
        Some(args.to_string())
    };
    let mut out = BTreeSet::new();
    let mut in_block = false;
    for line in readme.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            out.extend(strip(line));
        } else {
            for (i, part) in line.split('`').enumerate() {
                if i % 2 == 1 {
                    out.extend(strip(part));
                }
            }
        }
    }
    out
}

/// A synopsis (`--config FILE`, `[--json]`, `ARGS`) or a bare subcommand named in prose.
fn is_synopsis(args: &str) -> bool {
    let placeholder = args.split_whitespace().any(|w| {
        let w = w.trim_matches(|c: char| "[]|.,".contains(c));
        !w.is_empty()
            && w.chars()
                .all(|c| c.is_ascii_uppercase() || c == '/' || c == '_')
            || w.ends_with(".toml") && w.chars().next().is_some_and(|c| c.is_ascii_uppercase())
            || w.ends_with(".csv") && w.chars().next().is_some_and(|c| c.is_ascii_uppercase())
    });
    let bare = !args.contains(' ') && ["run", "assess", "bench", "evaluate"].contains(&args);
    placeholder || args.contains('[') || bare
}

#[test]
fn every_readme_command_runs_or_is_classified() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let all = commands(&readme);
    assert!(all.len() >= 15, "the README's commands were found: {all:?}");
    let dir = tempfile::tempdir().unwrap();
    let mut ran = 0;
    for args in &all {
        if is_synopsis(args) || SLOW.iter().any(|s| args.starts_with(s)) {
            continue;
        }
        let mut words: Vec<String> = args.split_whitespace().map(String::from).collect();
        // `--out X` into the temporary folder, never into the checkout.
        for i in 0..words.len() {
            if words[i] == "--out" && i + 1 < words.len() {
                words[i + 1] = dir.path().join(&words[i + 1]).display().to_string();
            }
        }
        let refs: Vec<&str> = words.iter().map(String::as_str).collect();
        let o = common::tmdopt(&refs);
        assert!(
            o.status.success(),
            "README command `tmdopt {args}` failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        ran += 1;
    }
    assert!(ran >= 6, "only {ran} README commands ran");
    // Every slow entry still names a README command: the list cannot go stale.
    for s in SLOW {
        assert!(
            all.iter().any(|a| a.starts_with(s)),
            "SLOW lists `{s}`, which the README no longer has"
        );
    }
}

/// The README's table of the tmdopt-rw suite has a row for every member, with its IOH id,
/// dimension and best-known value (to the 6 digits it prints) as the suite records them.
#[test]
fn readme_lists_the_rw_suite_with_its_best_known_values() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for m in tmdopt_problems::rw::SUITE {
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", m.name)))
            .unwrap_or_else(|| panic!("README lacks a row for {}", m.name));
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        assert_eq!(cells[2], m.ioh_id.to_string(), "{row}");
        let best = tmdopt_problems::rw::best_known(m.name).unwrap().value;
        let printed: f64 = cells[5].parse().unwrap_or_else(|_| panic!("{row}"));
        assert!(
            ((printed - best) / best).abs() < 1e-5,
            "{}: README {printed}, best known {best}",
            m.name
        );
    }
}
