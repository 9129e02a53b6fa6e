//! Every number of a set of representative commands, pinned bit for bit: a refactoring
//! that changes any of them in any digit fails here (the one this file was written after
//! reordered a product in the moving forces' positions and changed trains' results in the
//! 16th digit, which no tolerance-based test saw).
//!
//! The pins are the outputs of the build that wrote `tests/data/bit_pins.json`, not
//! reference values: correctness is the other tests' job (closed forms, VBI-2D, COCO,
//! OpenSees). A change that is meant to change numbers regenerates them with
//! `UPDATE_PINS=1 cargo test --release --test bit_pins` and says so in the CHANGELOG.
//! Wall times and the version are left out; every other number is compared by its bits.

mod common;

use std::collections::BTreeMap;

use common::tmdopt;
use serde_json::Value;

/// The commands: bridges on tyres and under trains (a sweep), a convoy, a walker, both
/// building domains, the oscillator, classical designs, and runs of a single-objective,
/// a multi-objective and a structural problem.
const COMMANDS: &[&[&str]] = &[
    &["simulate", "--json"],
    &[
        "simulate",
        "--json",
        "--tmd",
        "9:1000:4e5:3000",
        "--road-class",
        "B",
    ],
    &[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/two-span-hslm.toml",
        "--speed-range",
        "60:70:5",
    ],
    &[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/convoy-two-trucks.toml",
    ],
    &[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/building-records.toml",
    ],
    &[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/building-sadek10.toml",
    ],
    &[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/oscillator.toml",
    ],
    &["design", "--json"],
    &[
        "design",
        "--json",
        "--config",
        "configs/simulate/building-sadek10.toml",
        "--method",
        "sadek",
    ],
    &["run", "--json", "--config", "configs/lshade-f9.toml"],
    &["run", "--json", "--config", "configs/zdt1-nsga2.toml"],
    &["run", "--json", "--config", "configs/sdof-tmd-cma-es.toml"],
    &["run", "--json", "--config", "configs/building-sadek10.toml"],
];

/// Keys whose values change from run to run.
const UNPINNED: &[&str] = &[
    "wall_s",
    "elapsed_s",
    "seconds",
    "wall_seconds",
    "evaluations_per_second",
    "seconds_per_evaluation",
    "tmdopt_version",
];

/// Every number of `v` by its path, as its bits (hex).
fn numbers(v: &Value, path: &str, out: &mut BTreeMap<String, String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if !UNPINNED.contains(&k.as_str()) {
                    numbers(x, &format!("{path}.{k}"), out);
                }
            }
        }
        // A long list of numbers (a front, a trace) is pinned by its length and a hash
        // of every element's bits (FNV-1a): any digit of any element still shows.
        Value::Array(a) if a.len() > 16 => {
            let mut all = BTreeMap::new();
            for (i, x) in a.iter().enumerate() {
                numbers(x, &format!("[{i}]"), &mut all);
            }
            let mut h: u64 = 0xcbf2_9ce4_8422_2325;
            for (k, bits) in &all {
                for b in k.bytes().chain(bits.bytes()) {
                    h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
                }
            }
            out.insert(
                path.to_string(),
                format!("{} numbers, fnv {h:016x}", all.len()),
            );
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, &format!("{path}[{i}]"), out);
            }
        }
        Value::Number(n) => {
            let bits = n
                .as_f64()
                .map_or_else(|| n.to_string(), |f| format!("{:016x}", f.to_bits()));
            out.insert(path.to_string(), bits);
        }
        _ => {}
    }
}

#[test]
fn every_pinned_number_is_bit_for_bit_the_same() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bit_pins.json");
    let mut now: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for args in COMMANDS {
        let o = tmdopt(args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
        let mut m = BTreeMap::new();
        numbers(&v, "", &mut m);
        now.insert(args.join(" "), m);
    }
    if std::env::var_os("UPDATE_PINS").is_some() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        return;
    }
    let pinned: BTreeMap<String, BTreeMap<String, String>> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut diffs = Vec::new();
    for (cmd, m) in &now {
        let Some(p) = pinned.get(cmd) else {
            diffs.push(format!("{cmd}: not pinned (UPDATE_PINS=1 to add it)"));
            continue;
        };
        for (k, bits) in m {
            match p.get(k) {
                Some(b) if b == bits => {}
                Some(b) => diffs.push(format!("{cmd}: {k}: pinned {b}, now {bits}")),
                None => diffs.push(format!("{cmd}: {k}: new number {bits}")),
            }
        }
        for k in p.keys().filter(|k| !m.contains_key(*k)) {
            diffs.push(format!("{cmd}: {k}: pinned, now missing"));
        }
    }
    assert!(
        diffs.is_empty(),
        "{} numbers differ from tests/data/bit_pins.json:\n{}",
        diffs.len(),
        diffs[..diffs.len().min(30)].join("\n")
    );
}
