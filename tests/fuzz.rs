//! A bounded fuzzer of every reader of user files: each target starts from real inputs
//! (the shipped configs, CSV tables, records, a checkpoint) and feeds mutations of them
//! (bytes flipped, inserted, deleted; lines duplicated or dropped; numbers replaced by
//! `nan`, `inf`, `-1`, `0`, `1e308`, huge integers; tokens spliced in) to the same
//! functions the commands call. No input may panic, abort (an allocation failure ends
//! this process and fails the test) or take longer than [`SLOW`].
//!
//! Stable Rust has no libFuzzer (cargo-fuzz needs nightly), so this is a plain seeded
//! mutation loop: the same seed gives the same inputs. Each target runs for
//! `FUZZ_SECONDS` (default 2 s; CI runs longer) and prints its executions. Inputs that
//! found bugs live in `tests/data/fuzz/` and are replayed first, every run.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::time::{Duration, Instant};

use tmdopt::config::{parse_toml, RawRunConfig};
use tmdopt_problems::bridge::config::SimulateConfig;
use tmdopt_problems::building::config::SimulateBuildingConfig;
use tmdopt_problems::building::record::{parse_at2, parse_csv};
use tmdopt_problems::catalogue::NoFiles;
use tmdopt_problems::tables;

/// Longest one input may take: the slowest legitimate check here (a bridge of a few
/// hundred elements under the fuzzer's memory limit) takes well under a second.
const SLOW: Duration = Duration::from_secs(10);

/// xorshift64*: a seeded generator without a dependency.
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-320",
    "18446744073709551615",
    "9223372036854775807",
    "4294967296",
    "\"\"",
    "\"auto\"",
    "[]",
    "[[tmd]]",
    "[bridge]",
    "[problem]",
    "[[problem]]",
    "=",
    "\n",
    ",",
    "\"",
    "[",
    "]",
    "{",
    "}",
    "#",
    "true",
    "1e9",
    "2000000",
    "1e-9",
    ".",
    "-",
    "e",
    "\u{feff}",
    "\t",
    "\r\n",
    "é",
];

/// One mutation of `seed`, sometimes several stacked.
fn mutate(g: &mut Gen, seed: &str) -> String {
    let mut s: Vec<u8> = seed.as_bytes().to_vec();
    for _ in 0..=g.below(3) {
        let n = s.len();
        match g.below(7) {
            0 if n > 0 => {
                let i = g.below(n);
                s[i] ^= 1 << g.below(8);
            }
            1 => {
                let i = g.below(n + 1);
                let t = TOKENS[g.below(TOKENS.len())].as_bytes();
                s.splice(i..i, t.iter().copied());
            }
            2 if n > 0 => {
                let i = g.below(n);
                let len = g.below(16).min(n - i);
                s.drain(i..i + len);
            }
            3 | 4 => {
                // A number replaced by an extreme one.
                let text = String::from_utf8_lossy(&s).into_owned();
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|(i, c)| {
                        c.is_ascii_digit()
                            && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric())
                    })
                    .map(|(i, _)| i)
                    .collect();
                if starts.is_empty() {
                    continue;
                }
                let a = starts[g.below(starts.len())];
                let b = a + text[a..]
                    .find(|c: char| {
                        !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+')
                    })
                    .unwrap_or(text.len() - a);
                let t = TOKENS[g.below(12)];
                s = format!("{}{t}{}", &text[..a], &text[b..]).into_bytes();
            }
            5 => {
                let text = String::from_utf8_lossy(&s).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if lines.is_empty() {
                    continue;
                }
                let i = g.below(lines.len());
                if g.below(2) == 0 {
                    lines.insert(i, lines[i]);
                } else {
                    lines.remove(i);
                }
                s = lines.join("\n").into_bytes();
            }
            _ => {
                let i = g.below(n + 1);
                s.insert(i, g.next() as u8);
            }
        }
    }
    String::from_utf8_lossy(&s).into_owned()
}

/// What a reader answered, for counting distinct outcomes: `ok`, or its error up to the
/// first quote (which would quote the input), digits masked (`row #: expected #
/// columns`), cut to 100 characters.
fn outcome<T>(r: &Result<T, impl std::fmt::Display>) -> String {
    match r {
        Ok(_) => "ok".into(),
        Err(e) => e
            .to_string()
            .split(['`', '"', '\''])
            .next()
            .unwrap_or_default()
            .chars()
            .map(|c| if c.is_ascii_digit() { '#' } else { c })
            .take(100)
            .collect(),
    }
}

fn budget() -> Duration {
    let secs = std::env::var("FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(2.0);
    Duration::from_secs_f64(secs)
}

/// The texts of the repository's files `rels`: a target's seeds.
fn files(rels: &[&str]) -> Vec<String> {
    rels.iter().map(|p| read(p)).collect()
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap()
}

/// Runs `target` on the regression inputs named `name-*` in tests/data/fuzz, then on
/// mutations of `seeds` for the time budget; panics (with the input) on a panic or a
/// slow input.
fn fuzz(name: &str, seeds: &[String], target: impl Fn(&str) -> String) {
    let mut inputs: Vec<String> = Vec::new();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    if let Ok(entries) = std::fs::read_dir(&dir) {
        let mut files: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        files.sort();
        for p in files {
            if p.file_name()
                .is_some_and(|f| f.to_string_lossy().starts_with(&format!("{name}-")))
            {
                inputs.push(std::fs::read_to_string(&p).unwrap());
            }
        }
    }
    let replayed = inputs.len();
    let outcomes = std::cell::RefCell::new(std::collections::HashSet::new());
    let check = |input: &str| {
        let start = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| target(input)));
        assert!(outcome.is_ok(), "{name}: panicked on input:\n{input:?}");
        assert!(
            start.elapsed() < SLOW,
            "{name}: {:?} on input:\n{input:?}",
            start.elapsed()
        );
        if let Ok(o) = outcome {
            outcomes.borrow_mut().insert(o);
        }
    };
    for i in &inputs {
        check(i);
    }
    let mut g = Gen(0x9e37_79b9_7f4a_7c15 ^ name.len() as u64);
    let end = Instant::now() + budget();
    let mut runs = 0u64;
    for s in seeds {
        check(s);
    }
    while Instant::now() < end {
        let pick = g.below(seeds.len());
        let input = mutate(&mut g, &seeds[pick]);
        check(&input);
        runs += 1;
    }
    // The distinct outcomes (success, or each error message with its numbers masked): a
    // measure of how many of the readers' checks the mutations reach, where stable Rust
    // has no coverage instrumentation for a fuzzer.
    println!(
        "fuzz {name}: {runs} executions, {} distinct outcomes, {replayed} regression inputs",
        outcomes.borrow().len()
    );
}

/// Keeps checks cheap and bounded: 64 MiB per model, so that a mutated element count
/// or tail is refused by the guards rather than computed.
fn small_limit() {
    tmdopt_problems::memory::set_limit(64 << 20);
}

#[test]
fn fuzz_run_configs() {
    small_limit();
    let seeds = files(&[
        "configs/woa-f1.toml",
        "configs/paper-s1-woa.toml",
        "configs/cma-es-f9.toml",
        "configs/zdt1-nsga2.toml",
        "configs/building-sadek10.toml",
        "configs/lshade-f9.toml",
    ]);
    // A cheap budget: only the check runs (problems and optimisers built, none run).
    fuzz("run", &seeds, |text| {
        match parse_toml::<RawRunConfig>(text, "fuzz") {
            Ok(raw) => outcome(&raw.check().map(|_| ())),
            Err(e) => outcome::<()>(&Err(e)),
        }
    });
}

#[test]
fn fuzz_simulation_configs() {
    small_limit();
    let seeds: Vec<String> = [
        "configs/simulate/two-span-hslm.toml",
        "configs/simulate/convoy-two-trucks.toml",
        "configs/designs/paper-s1-optimum.toml",
        "configs/designs/rail-hslm-optimum.toml",
    ]
    .iter()
    .map(|p| read(p).replace("[assess]", "[extra]"))
    .collect();
    fuzz("simulate", &seeds, |text| {
        match parse_toml::<SimulateConfig>(text, "fuzz") {
            Ok(cfg) => match cfg.build(&NoFiles) {
                Ok((crossing, tmds)) => outcome(
                    &tmdopt_problems::bridge::model::timestep::check_time_step(&crossing, &tmds),
                ),
                Err(e) => outcome::<()>(&Err(e)),
            },
            Err(e) => outcome::<()>(&Err(e)),
        }
    });
    let buildings = files(&[
        "configs/simulate/building-sadek10.toml",
        "configs/simulate/building-records.toml",
    ]);
    fuzz("building", &buildings, |text| {
        match parse_toml::<SimulateBuildingConfig>(text, "fuzz") {
            Ok(cfg) => {
                outcome(&cfg.building.check()) + &outcome(&cfg.excitation.check(&NoFiles, cfg.seed))
            }
            Err(e) => outcome::<()>(&Err(e)),
        }
    });
}

#[test]
fn fuzz_bench_configs() {
    small_limit();
    let seeds = files(&["configs/bench-zdt.toml", "configs/bench-classic.toml"]);
    fuzz("bench", &seeds, |text| {
        match parse_toml::<tmdopt::bench::config::RawBenchConfig>(text, "fuzz") {
            Ok(raw) => outcome(&raw.check().map(|_| ())),
            Err(e) => outcome::<()>(&Err(e)),
        }
    });
}

#[test]
fn fuzz_tables_and_records() {
    small_limit();
    let samples = vec![
        "x,elevation\n0,0\n0.01,0.001\n0.02,-0.002\n0.03,0.0005\n".to_string(),
        "x, elevation\n0.0, 0.0\n1.0, 1e-3\n2.0, -2e-3\n".to_string(),
    ];
    fuzz("samples", &samples, |t| {
        let r = tables::samples_csv(t, "fuzz");
        if let Ok(road) = &r {
            let _ = road.at(0.5);
            let _ = road.clone().averaged(0.24).at(0.01);
        }
        outcome(&r)
    });
    let harmonics = vec!["n,amplitude,phase\n1,0.001,0.5\n2,0.0005,1.0\n".to_string()];
    fuzz("harmonics", &harmonics, |t| {
        let r = tables::harmonics_csv(t, "fuzz");
        if let Ok(road) = &r {
            let _ = road.at(3.0);
        }
        outcome(&r)
    });
    let axles = vec!["position,load\n0,170000\n3,170000\n14.5,170000\n17.5,170000\n".to_string()];
    fuzz("axles", &axles, |t| outcome(&tables::axles_csv(t, "fuzz")));
    let records = vec![
        "t,a\n0,0\n0.01,0.5\n0.02,-0.3\n0.03,0.1\n".to_string(),
        "0.0\n1.5\n-2.0\n".to_string(),
    ];
    fuzz("record", &records, |t| {
        outcome(&parse_csv(t, None)) + &outcome(&parse_csv(t, Some(0.01)))
    });
    let at2 = vec![
        "PEER NGA STRONG MOTION DATABASE RECORD\nTEST 1/1/2000, STATION, 000\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    4, DT=   .0050 SEC\n  .1E-02  .2E-02 -.1E-02  .5E-03\n".to_string(),
    ];
    fuzz("at2", &at2, |t| outcome(&parse_at2(t)));
}

#[test]
fn fuzz_points_checkpoints_and_designs() {
    small_limit();
    let raw: RawRunConfig = parse_toml(
        "seed = 1\n[problem]\nname = \"f1\"\ndim = 2\n[optimizer]\nname = \"woa\"\npopulation = 5\n[budget]\nmax_iterations = 3\n",
        "fuzz",
    )
    .unwrap();
    let cfg = raw.clone().check().unwrap();
    let points = vec!["x1,x2\n1,2\n-3.5,4e1\n".to_string(), "0,0\n".to_string()];
    fuzz("points", &points, |t| {
        outcome(&tmdopt::evaluate::parse_points(
            t,
            "fuzz",
            cfg.problem.as_ref(),
        ))
    });
    // A real checkpoint of that run.
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("ck.json");
    let cfg_path = dir.path().join("c.toml");
    std::fs::write(&cfg_path, toml_of(&raw)).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_tmdopt"))
        .args(["run", "--config"])
        .arg(&cfg_path)
        .arg("--checkpoint")
        .arg(&ck)
        .args(["--checkpoint-every", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let seeds = vec![std::fs::read_to_string(&ck).unwrap()];
    fuzz("checkpoint", &seeds, |t| {
        outcome(&tmdopt::checkpoint::parse(t, "fuzz", &raw))
    });
    let designs = vec![
        "[[tmd]]\nnode = 18\nmass = 4498.2\nk = 2.0e7\nc = 5.0e3\n".to_string(),
        read("configs/designs/paper-s1-optimum.toml"),
    ];
    let file = dir.path().join("design.toml");
    fuzz("design", &designs, |t| {
        std::fs::write(&file, t).unwrap();
        outcome(&tmdopt_problems::bridge::simulate::design_file::read(
            &file,
            &tmdopt::registry::DiskFiles,
        ))
    });
}

fn toml_of(raw: &RawRunConfig) -> String {
    toml::to_string(raw).unwrap()
}
