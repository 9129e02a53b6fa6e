//! Sharded benches for job arrays: `tmdopt bench --shard I/N` runs only its share of the
//! cells, in its own folder; `tmdopt bench merge` checks that the shards make one bench
//! and writes everything an unsharded bench writes.
//!
//! The rule: the cells `(problem, optimiser, run)` are numbered in config order (problem,
//! then optimiser, then run) from 0, and cell `k` belongs to shard `k mod N`. Round-robin
//! spreads an expensive problem over every shard. A cell's seed does not depend on the
//! shard ([`super::run_seed`]), so a shard's records are exactly those of the unsharded
//! bench. Shard `I` of `N` writes only under `OUT/shard-I-of-N/` (its `bench-config.json`,
//! with the shard and the config's hash, and its `runs.jsonl`): shards running at once
//! on a shared filesystem never write the same file, and `--resume` works per shard.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::config::{BenchPlan, RawBenchConfig};
use super::layout::{config_hash, MANIFEST, RECORDS};
use super::runner::{read_records, RunRecord};
use crate::error::InputError;
use crate::output::path_error;

/// Shard `index` of `count` (0-based: `0/3` is the first of three).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which shard, `0 <= index < count`.
    pub index: usize,
    /// How many shards the bench is split into.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| {
            format!(
                "expected I/N with 0 <= I < N (0/3 is the first of three shards), got {s:?}: {why}"
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(|| bad("no '/'"))?;
        let parse = |t: &str| t.trim().parse::<usize>().map_err(|_| bad("not integers"));
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 {
            return Err(bad("N must be at least 1"));
        }
        if index >= count {
            return Err(bad("I must be less than N"));
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The shard's own folder under the bench's `--out`.
    pub fn dir(&self, out: &Path) -> PathBuf {
        out.join(format!("shard-{}-of-{}", self.index, self.count))
    }

    /// Whether cell number `k` (config order) is this shard's.
    pub fn owns(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

/// Every cell of the plan in config order (problem, optimiser, run), as label triples.
fn all_cells(plan: &BenchPlan) -> Vec<(String, String, usize)> {
    let mut cells = Vec::new();
    for (p, _) in &plan.problems {
        for o in &plan.optimizers {
            for run in 0..plan.raw.runs {
                cells.push((p.label.clone(), o.label.clone(), run));
            }
        }
    }
    cells
}

fn cell_name((p, o, run): &(String, String, usize)) -> String {
    format!("{p} / {o} run {run}")
}

/// At most `max` cell names, then how many more.
fn some_cells(cells: &[&(String, String, usize)], max: usize) -> String {
    let mut s: Vec<String> = cells.iter().take(max).map(|c| cell_name(c)).collect();
    if cells.len() > max {
        s.push(format!("and {} more", cells.len() - max));
    }
    s.join(", ")
}

/// One shard folder as the merge reads it.
struct ShardFolder {
    dir: PathBuf,
    shard: Shard,
    config: serde_json::Value,
    hash: String,
    records: Vec<RunRecord>,
}

/// A shard folder's config record: its shard, config and the config's hash (the
/// records are not read).
fn read_manifest(dir: &Path) -> anyhow::Result<(Shard, serde_json::Value, String)> {
    let manifest = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&manifest).map_err(|e| {
        InputError::new(format!(
            "{}: not a shard of a tmdopt bench ({})",
            dir.display(),
            path_error("cannot read", &manifest, &e)
        ))
    })?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        InputError::new(format!(
            "{}: not a tmdopt bench record: {e}",
            manifest.display()
        ))
    })?;
    let shard = v
        .get("shard")
        .and_then(|s| serde_json::from_value::<Shard>(s.clone()).ok())
        .ok_or_else(|| {
            InputError::new(format!(
                "{}: records no shard: not written by `tmdopt bench --shard I/N`",
                manifest.display()
            ))
        })?;
    let config = v
        .get("config")
        .cloned()
        .ok_or_else(|| InputError::new(format!("{}: records no config", manifest.display())))?;
    let raw: RawBenchConfig = serde_json::from_value(config.clone()).map_err(|e| {
        InputError::new(format!(
            "{}: config cannot be read: {e}",
            manifest.display()
        ))
    })?;
    Ok((shard, config, config_hash(&raw)))
}

fn read_shard(dir: &Path) -> anyhow::Result<ShardFolder> {
    let (shard, config, hash) = read_manifest(dir)?;
    Ok(ShardFolder {
        dir: dir.to_path_buf(),
        shard,
        config,
        hash,
        records: read_records(&dir.join(RECORDS))?,
    })
}

/// The shard folders among `dirs`: a folder with a shard's `bench-config.json` is one;
/// any other folder contributes its `shard-I-of-N` subfolders.
fn shard_dirs(dirs: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(InputError::new(format!("{}: no such folder", d.display())).into());
        }
        if read_manifest(d).is_ok() {
            found.push(d.clone());
            continue;
        }
        let mut subs: Vec<PathBuf> = std::fs::read_dir(d)
            .map_err(|e| path_error("cannot read", d, &e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.is_dir()
                    && p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("shard-") && n.contains("-of-"))
            })
            .collect();
        if subs.is_empty() {
            return Err(InputError::new(format!(
                "{}: holds no shard (no shard-I-of-N folder, and it is not one)",
                d.display()
            ))
            .into());
        }
        subs.sort();
        found.extend(subs);
    }
    Ok(found)
}

/// Reads the shards in `dirs` (or under `out` when `dirs` is empty), checks that they are
/// of one config and hold every cell exactly once, and returns that config's plan with
/// every record (in shard order).
pub(crate) fn gather(out: &Path, dirs: &[PathBuf]) -> anyhow::Result<(BenchPlan, Vec<RunRecord>)> {
    let given = if dirs.is_empty() {
        vec![out.to_path_buf()]
    } else {
        dirs.to_vec()
    };
    let folders = shard_dirs(&given)?
        .iter()
        .map(|d| read_shard(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = &folders[0];
    for f in &folders[1..] {
        if f.config != first.config {
            return Err(InputError::new(format!(
                "{}: shard {} is of another config (hash {}) than {} (shard {}, hash {}); merge the shards of one bench",
                f.dir.display(),
                f.shard,
                f.hash,
                first.dir.display(),
                first.shard,
                first.hash
            ))
            .into());
        }
    }
    let raw: RawBenchConfig = serde_json::from_value(first.config.clone())?;
    let plan = raw
        .check()
        .map_err(|e| InputError::new(format!("{}: {e}", first.dir.join(MANIFEST).display())))?;
    let cells = all_cells(&plan);
    // Where every record came from, by cell.
    let mut seen: BTreeMap<(String, String, usize), Vec<usize>> = BTreeMap::new();
    for (fi, f) in folders.iter().enumerate() {
        for r in &f.records {
            seen.entry((r.problem.clone(), r.label.clone(), r.run))
                .or_default()
                .push(fi);
        }
    }
    let doubled: Vec<&(String, String, usize)> = cells
        .iter()
        .filter(|c| seen.get(*c).is_some_and(|v| v.len() > 1))
        .collect();
    if let Some(c) = doubled.first() {
        let dirs: Vec<String> = seen[*c]
            .iter()
            .map(|&fi| folders[fi].dir.display().to_string())
            .collect();
        return Err(InputError::new(format!(
            "{} cells are held more than once: {} (in {}); merge each shard once",
            doubled.len(),
            some_cells(&doubled, 5),
            dirs.join(" and ")
        ))
        .into());
    }
    let count = first.shard.count;
    if folders.iter().all(|f| f.shard.count == count) {
        let have: Vec<usize> = folders.iter().map(|f| f.shard.index).collect();
        let missing: Vec<String> = (0..count)
            .filter(|i| !have.contains(i))
            .map(|i| format!("{i}/{count}"))
            .collect();
        if !missing.is_empty() {
            return Err(InputError::new(format!(
                "missing shard {}: {} of {count} shards found (run `tmdopt bench --config FILE --out DIR --shard I/N` for each, then merge)",
                missing.join(", "),
                folders.len()
            ))
            .into());
        }
    }
    let missing: Vec<&(String, String, usize)> =
        cells.iter().filter(|c| !seen.contains_key(*c)).collect();
    if !missing.is_empty() {
        let shards: Vec<String> = folders
            .iter()
            .filter(|f| {
                cells
                    .iter()
                    .enumerate()
                    .any(|(k, c)| f.shard.owns(k) && !seen.contains_key(c))
            })
            .map(|f| format!("{} ({})", f.shard, f.dir.display()))
            .collect();
        return Err(InputError::new(format!(
            "{} of {} cells are missing: {}; unfinished shards: {} (finish each with `tmdopt bench --shard I/N --resume`)",
            missing.len(),
            cells.len(),
            some_cells(&missing, 5),
            if shards.is_empty() { "none".to_string() } else { shards.join(", ") }
        ))
        .into());
    }
    let known: BTreeSet<&(String, String, usize)> = cells.iter().collect();
    if let Some(extra) = seen.keys().find(|c| !known.contains(c)) {
        return Err(InputError::new(format!(
            "{}: a record of {} is not a cell of the bench's config",
            folders[seen[extra][0]].dir.display(),
            cell_name(extra)
        ))
        .into());
    }
    let records = folders.into_iter().flat_map(|f| f.records).collect();
    Ok((plan, records))
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_parse_and_refuse_what_is_not_a_shard() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["3/3", "0/0", "1", "a/3", "-1/3", "1/"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn every_cell_has_exactly_one_shard() {
        for count in 1..6 {
            for k in 0..40 {
                let owners = (0..count)
                    .filter(|&index| Shard { index, count }.owns(k))
                    .count();
                assert_eq!(owners, 1);
            }
        }
    }
}
