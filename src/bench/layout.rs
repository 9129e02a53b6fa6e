//! The names of what a bench folder holds, and the hash that ties a folder (or a shard
//! of it) to its config: shared by the folder's preparation (`folder`) and by the
//! shards and their merge (`shard`).

use super::config::{fnv, RawBenchConfig};

/// The config record of a bench folder.
pub(crate) const MANIFEST: &str = "bench-config.json";
/// The records of a bench folder.
pub(crate) const RECORDS: &str = "runs.jsonl";

/// The hash of a bench config that shards and merged benches record: FNV-1a (64 bit)
/// of its canonical JSON (keys sorted), in hex. An identity check between the shards of
/// one bench, not a security measure (the merge compares the configs themselves too).
pub(crate) fn config_hash(raw: &RawBenchConfig) -> String {
    let canonical = serde_json::to_value(raw)
        .map(|v| v.to_string())
        .unwrap_or_default();
    format!("{:016x}", fnv(&canonical))
}
