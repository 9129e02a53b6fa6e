//! The bench's output folder: which bench it already holds, and what `--resume` and
//! `--force` do with it.
//!
//! A bench records its config in `bench-config.json` before its first run. A folder
//! holds *another* bench when that record's config differs from the current one, cannot
//! be read as one, or is missing while `runs.jsonl` has runs. Such a folder is refused
//! unless `--force` (its old results are removed and the bench starts afresh); `--resume`
//! continues only the same config. A folder holding runs of the same config is refused
//! too unless `--resume` (continue) or `--force` (start afresh): hours of finished runs
//! are never thrown away by a forgotten flag.

use std::path::Path;

use super::config::RawBenchConfig;
use super::layout::{config_hash, MANIFEST, RECORDS};
use super::runner::{read_records, RunRecord};
use super::shard::Shard;
use crate::error::InputError;
use crate::output::{path_error, write_atomic};

/// What a folder holds.
enum Held {
    /// No bench.
    Nothing,
    /// A bench of the same config.
    Same,
    /// Another bench; why we think so.
    Other { why: String, config_differs: bool },
}

fn held(out: &Path, raw: &RawBenchConfig, shard: Option<Shard>) -> anyhow::Result<Held> {
    let manifest = out.join(MANIFEST);
    let records = out.join(RECORDS);
    match std::fs::read_to_string(&manifest) {
        Ok(text) => {
            let old: Option<serde_json::Value> = serde_json::from_str(&text).ok();
            let old_shard = old
                .as_ref()
                .and_then(|o| o.get("shard"))
                .and_then(|s| serde_json::from_value::<Shard>(s.clone()).ok());
            Ok(match old.as_ref().and_then(|o| o.get("config")) {
                Some(_) if old_shard != shard => Held::Other {
                    why: format!(
                        "{} records {}",
                        manifest.display(),
                        old_shard
                            .map_or("an unsharded bench".to_string(), |s| format!("shard {s}"))
                    ),
                    config_differs: false,
                },
                Some(c) if *c == serde_json::to_value(raw)? => Held::Same,
                Some(_) => Held::Other {
                    why: format!("{} records a different config", manifest.display()),
                    config_differs: true,
                },
                None => Held::Other {
                    why: format!("{} is not a tmdopt bench record", manifest.display()),
                    config_differs: false,
                },
            })
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if read_records(&records)?.is_empty() {
                Ok(Held::Nothing)
            } else {
                Ok(Held::Other {
                    why: format!(
                        "{} has runs but there is no {MANIFEST} saying of which config",
                        records.display()
                    ),
                    config_differs: false,
                })
            }
        }
        Err(e) => Err(path_error("cannot read", &manifest, &e).into()),
    }
}

/// Files a bench writes besides its config record: removed by `--force`.
fn is_bench_output(name: &str) -> bool {
    matches!(
        name,
        RECORDS | "runs.csv" | "summary.csv" | "summary.md" | "ert.csv" | "report.html"
    ) || (name.ends_with(".svg")
        && (name.starts_with("convergence_")
            || name.starts_with("final_")
            || name.starts_with("ecdf_")))
}

fn remove_old_outputs(out: &Path) -> anyhow::Result<()> {
    let entries = std::fs::read_dir(out).map_err(|e| path_error("cannot read", out, &e))?;
    for entry in entries {
        let path = entry
            .map_err(|e| path_error("cannot read", out, &e))?
            .path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_file() && is_bench_output(name) {
            std::fs::remove_file(&path).map_err(|e| path_error("cannot remove", &path, &e))?;
        }
        if path.is_dir() && (name == super::ioh::IOH_DIR || name == super::coco::COCO_DIR) {
            std::fs::remove_dir_all(&path).map_err(|e| path_error("cannot remove", &path, &e))?;
        }
    }
    Ok(())
}

/// Makes `out` ready for the bench of `raw` (see the module doc): refuses another bench
/// unless `force`, writes the config record and returns the runs already done that the
/// bench keeps (those of the same config with `resume`, else none).
pub(crate) fn prepare(
    out: &Path,
    raw: &RawBenchConfig,
    shard: Option<Shard>,
    resume: bool,
    force: bool,
) -> anyhow::Result<Vec<RunRecord>> {
    let records = out.join(RECORDS);
    let done = match held(out, raw, shard)? {
        Held::Nothing => Vec::new(),
        Held::Same if resume => read_records(&records)?,
        Held::Same => {
            let n = read_records(&records)?.len();
            if n > 0 && !force {
                return Err(InputError::new(format!(
                    "--out: {} already holds {n} runs of this bench; use --resume to continue it, or --force to start afresh",
                    out.display()
                ))
                .into());
            }
            remove_old_outputs(out)?;
            Vec::new()
        }
        Held::Other { .. } if force => {
            remove_old_outputs(out)?;
            Vec::new()
        }
        Held::Other {
            why,
            config_differs,
        } => {
            let what = if config_differs {
                "another config"
            } else {
                "a bench whose config is unknown"
            };
            return Err(InputError::new(if resume {
                format!(
                    "--resume: {} holds the results of {what} ({why}); --resume continues only the same config: use --force to start afresh there, or a new --out",
                    out.display()
                )
            } else {
                format!(
                    "--out: {} already holds the results of {what} ({why}); use --force to overwrite them, or a new --out",
                    out.display()
                )
            })
            .into());
        }
    };
    write_manifest(out, raw, shard)?;
    // Rewrite the kept records cleanly (drops a line cut short by an interruption).
    write_records(&records, &done)?;
    Ok(done)
}

/// The config record: version, config, its hash, and the shard of a sharded bench.
fn write_manifest(out: &Path, raw: &RawBenchConfig, shard: Option<Shard>) -> anyhow::Result<()> {
    let mut m = serde_json::json!({
        "tmdopt_version": crate::VERSION,
        "config": raw,
        "config_hash": config_hash(raw),
    });
    if let Some(s) = shard {
        m["shard"] = serde_json::to_value(s)?;
    }
    let text = serde_json::to_string_pretty(&m)?;
    write_atomic(&out.join(MANIFEST), text.as_bytes())?;
    Ok(())
}

fn write_records(path: &Path, records: &[RunRecord]) -> anyhow::Result<()> {
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())?;
    Ok(())
}

/// Makes `out` the merged bench of `raw` with `records`: refuses a folder holding another
/// (unsharded) bench's runs; writes the config record and `runs.jsonl`. The shards'
/// folders inside `out` are left as they are.
pub(crate) fn prepare_merge(
    out: &Path,
    raw: &RawBenchConfig,
    records: &[RunRecord],
) -> anyhow::Result<()> {
    if let Held::Other { why, .. } = held(out, raw, None)? {
        return Err(InputError::new(format!(
            "--out: {} already holds the results of another bench ({why}); merge into a new --out",
            out.display()
        ))
        .into());
    }
    write_manifest(out, raw, None)?;
    write_records(&out.join(RECORDS), records)
}
