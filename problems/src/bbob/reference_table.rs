//! Reading the reference tables of COCO's values that the suites' tests compare with
//! (`scripts/bbob_reference.py`, `scripts/coco_suites_reference.py`): comma-separated
//! rows keyed by `function,dim,instance`, vectors written `v1;v2;…`.

/// `(function, dim, instance)` of a row.
pub(crate) type Key = (u32, usize, u64);

/// The rows of a table (blank lines and `#` comments skipped), split at commas.
pub(crate) fn rows(text: &str) -> impl Iterator<Item = Vec<&str>> {
    text.lines()
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split(',').collect())
}

/// The key of a row: its first three fields.
pub(crate) fn key(fields: &[&str]) -> Key {
    (
        fields[0].parse().unwrap(),
        fields[1].parse().unwrap(),
        fields[2].parse().unwrap(),
    )
}

/// A vector field `v1;v2;…`.
pub(crate) fn parse_vec(s: &str) -> Vec<f64> {
    s.split(';').map(|t| t.parse().unwrap()).collect()
}
