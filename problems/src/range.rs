//! `{ from, to }`: a range of whole numbers in a config (nodes, floors, numbers of TMDs),
//! the design variable's bounds. Its own type so that an untagged choice between one
//! value and a range still refuses unknown keys (`{ from, to, step }` is an error, not a
//! silently ignored step).

use serde::{Deserialize, Serialize};

/// `{ from, to }`, both ends included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndexRange {
    /// The first value.
    pub from: usize,
    /// The last value.
    pub to: usize,
}
