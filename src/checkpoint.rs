//! `run --checkpoint FILE`: the file that holds a run's state, and its integrity check.
//!
//! The file is JSON: `tmdopt_version`, `checksum` (`sha256:` and the hex SHA-256 of the
//! exact bytes of `payload` as they stand in the file) and `payload` (the run's config
//! and its [`tmdopt_algorithms::Checkpoint`]: optimiser state, generator, counters, best
//! point and trace). A file whose payload was edited (`"best_cost": -1.0`) or damaged (a
//! byte of the state changed) no longer matches its checksum and is refused, naming the
//! checkpoint; a resumed run could otherwise report a result no run produced.

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use sha2::{Digest, Sha256};

use crate::config::RawRunConfig;
use crate::error::{io_message, InputError};

/// What the checksum covers: the run's config and its checkpoint.
#[derive(Serialize, Deserialize)]
struct Payload {
    config: RawRunConfig,
    checkpoint: tmdopt_algorithms::Checkpoint,
}

/// The file as written: the payload kept as raw text, so that the checksum is over the
/// bytes that were written and not over a re-serialisation.
#[derive(Serialize, Deserialize)]
struct File<'a> {
    tmdopt_version: String,
    checksum: String,
    #[serde(borrow)]
    payload: &'a RawValue,
}

/// `sha256:` and the hex digest of `bytes`.
fn checksum(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    format!("sha256:{hex}")
}

/// The text of a checkpoint file for `config` and `checkpoint`.
pub fn to_text(
    config: &RawRunConfig,
    checkpoint: &tmdopt_algorithms::Checkpoint,
) -> serde_json::Result<String> {
    let payload = serde_json::to_string(&Payload {
        config: config.clone(),
        checkpoint: checkpoint.clone(),
    })?;
    let raw = RawValue::from_string(payload)?;
    serde_json::to_string(&File {
        tmdopt_version: crate::VERSION.into(),
        checksum: checksum(raw.get().as_bytes()),
        payload: &raw,
    })
}

/// Reads the checkpoint at `path` for a run of `config`: refused (naming the file) when
/// it cannot be read, is not a checkpoint, does not match its checksum or was written
/// for another config or seed.
pub fn read(
    path: &Path,
    config: &RawRunConfig,
) -> Result<tmdopt_algorithms::Checkpoint, InputError> {
    let name = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| {
        InputError::new(format!("--resume: cannot read {name}: {}", io_message(&e)))
    })?;
    parse(&text, &name.to_string(), config)
}

/// [`read`] of the text of a checkpoint file named `name`.
pub fn parse(
    text: &str,
    name: &str,
    config: &RawRunConfig,
) -> Result<tmdopt_algorithms::Checkpoint, InputError> {
    let not_ours = |e: serde_json::Error| {
        InputError::new(format!("--resume: {name}: not a tmdopt checkpoint: {e}"))
    };
    let file: File = serde_json::from_str(text).map_err(not_ours)?;
    if checksum(file.payload.get().as_bytes()) != file.checksum {
        return Err(InputError::new(format!(
            "--resume: {name}: the checkpoint does not match its checksum (edited or damaged); \
             it cannot be resumed"
        )));
    }
    let payload: Payload = serde_json::from_str(file.payload.get()).map_err(not_ours)?;
    let same = serde_json::to_value(&payload.config).ok() == serde_json::to_value(config).ok();
    if !same {
        return Err(InputError::new(format!(
            "--resume: {name} was written for another config or seed"
        )));
    }
    Ok(payload.checkpoint)
}
