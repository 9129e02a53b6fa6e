//! The memory a model may ask for, checked before it is allocated.
//!
//! An oversized input (a bridge of 2 000 000 elements, a 10⁵ s free-vibration tail, a
//! population of 10⁸) would otherwise abort the process with a bare allocation failure
//! (exit code 134) or swap for minutes. Each model estimates what it is about to
//! allocate and asks [`check`], which refuses anything above the limit with a message
//! naming the estimate and how to raise the limit.
//!
//! The limit is one per process: [`DEFAULT_LIMIT`] (8 GiB, the same on every machine,
//! so that a config is accepted or refused alike everywhere), or what the application
//! sets from `--max-memory` or the environment variable `TMDOPT_MAX_MEMORY`
//! ([`set_limit`]).

use std::sync::atomic::{AtomicU64, Ordering};

/// The limit unless set (bytes): 8 GiB.
pub const DEFAULT_LIMIT: u64 = 8 << 30;

static LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_LIMIT);

/// Sets the process's limit (bytes).
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes, Ordering::Relaxed);
}

/// The process's limit (bytes).
pub fn limit() -> u64 {
    LIMIT.load(Ordering::Relaxed)
}

/// `bytes` for a person: `10.8 GiB`, `512.0 MiB`, `3.2 KiB` (powers of 1024, as
/// [`parse_size`] reads them).
pub fn human(bytes: f64) -> String {
    let units = [
        (1_099_511_627_776.0, "TiB"),
        (1_073_741_824.0, "GiB"),
        (1_048_576.0, "MiB"),
        (1024.0, "KiB"),
    ];
    for (size, unit) in units {
        if bytes >= size {
            return format!("{:.1} {unit}", bytes / size);
        }
    }
    format!("{bytes:.0} B")
}

/// `Err(message)` when `bytes` (an estimate, f64 so that it cannot overflow) exceeds the
/// limit: "`what` needs ~10.1 GiB; the limit is 8.0 GiB (raise it with --max-memory or
/// TMDOPT_MAX_MEMORY)". The caller puts the field in front and says what to lower.
pub fn check(what: &str, bytes: f64) -> Result<(), String> {
    let limit = limit();
    if bytes.is_nan() || bytes > limit as f64 {
        return Err(format!(
            "{what} needs ~{}; the limit is {} (raise it with --max-memory or TMDOPT_MAX_MEMORY)",
            human(bytes),
            human(limit as f64)
        ));
    }
    Ok(())
}

/// [`check`] of a problem of `dim` variables (its bounds, a shift and a point: 32 bytes
/// a variable), refused before they are allocated; the error names `dim`.
pub fn check_dim(dim: usize) -> Result<(), crate::error::ModelError> {
    check(&format!("{dim} variables"), 32.0 * dim as f64)
        .map_err(|e| crate::error::ModelError::param("dim", e))
}

/// Parses a size: bytes (`1000000`), or a number with `k`, `M`, `G`, `T` (powers of 1024,
/// `B`/`iB` optional, any case: `16G`, `512MiB`, `1.5t`).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let lower = t.to_ascii_lowercase();
    let body = lower
        .strip_suffix("ib")
        .or_else(|| lower.strip_suffix('b'))
        .unwrap_or(&lower);
    let (number, scale) = match body.chars().last() {
        Some('k') => (&body[..body.len() - 1], 1u64 << 10),
        Some('m') => (&body[..body.len() - 1], 1 << 20),
        Some('g') => (&body[..body.len() - 1], 1 << 30),
        Some('t') => (&body[..body.len() - 1], 1 << 40),
        _ => (body, 1),
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v * (scale as f64) < u64::MAX as f64 => {
            Ok((v * scale as f64) as u64)
        }
        _ => Err(format!(
            "expected a size such as 16G, 512M or a number of bytes, got \"{s}\""
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_print() {
        assert_eq!(parse_size("16G").unwrap(), 16 << 30);
        assert_eq!(parse_size("512MiB").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5t").unwrap(), 3 << 39);
        assert_eq!(parse_size("1000").unwrap(), 1000);
        assert_eq!(parse_size("2 kB").unwrap(), 2048);
        for bad in ["", "G", "-1G", "0", "nan", "1e30T", "12X"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
        assert_eq!(human(1.08e10), "10.1 GiB");
        assert_eq!(human(1.28e14), "116.4 TiB");
        assert_eq!(human((8u64 << 30) as f64), "8.0 GiB");
        assert_eq!(human(999.0), "999 B");
    }

    #[test]
    fn the_check_refuses_above_the_limit_only() {
        assert!(check("x", 1e9).is_ok());
        let e = check("the history", 1.08e10).unwrap_err();
        assert_eq!(
            e,
            "the history needs ~10.1 GiB; the limit is 8.0 GiB (raise it with --max-memory or TMDOPT_MAX_MEMORY)"
        );
        assert!(check("x", f64::NAN).is_err());
        assert!(check("x", f64::INFINITY).is_err());
    }
}
