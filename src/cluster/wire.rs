//! The bytes that travel between ranks: evaluation results (numbers, or an error's
//! message) in a flat little-endian encoding. f64 travel as their bits, so what rank 0
//! decodes is exactly what the other rank computed (NaN and infinities included).

use tmdopt_algorithms::EvalError;

/// The results of a command's items, in item order: each item's numbers, or why it failed.
pub(crate) type Items = Vec<Result<Vec<f64>, EvalError>>;

const OK: u8 = 0;
const ERR: u8 = 1;

/// Appends `r` to `out`: a tag, a length, then the numbers or the message's bytes.
pub(crate) fn put(out: &mut Vec<u8>, r: &Result<Vec<f64>, EvalError>) {
    match r {
        Ok(v) => {
            out.push(OK);
            out.extend_from_slice(&(v.len() as u32).to_le_bytes());
            for x in v {
                out.extend_from_slice(&x.to_bits().to_le_bytes());
            }
        }
        Err(e) => {
            out.push(ERR);
            out.extend_from_slice(&(e.message.len() as u32).to_le_bytes());
            out.extend_from_slice(e.message.as_bytes());
        }
    }
}

/// Every result in `bytes`, in order. A malformed message (which only a bug can produce)
/// is an error, never a wrong number.
pub(crate) fn take_all(bytes: &[u8]) -> Result<Items, String> {
    let mut out = Vec::new();
    let mut at = 0;
    let short = || "mpi: a result message was cut short".to_string();
    while at < bytes.len() {
        let tag = bytes[at];
        let len = bytes.get(at + 1..at + 5).ok_or_else(short)?;
        let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
        at += 5;
        match tag {
            OK => {
                let body = bytes.get(at..at + 8 * len).ok_or_else(short)?;
                out.push(Ok(body
                    .chunks_exact(8)
                    .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes"))))
                    .collect()));
                at += 8 * len;
            }
            ERR => {
                let body = bytes.get(at..at + len).ok_or_else(short)?;
                out.push(Err(EvalError::new(String::from_utf8_lossy(body))));
                at += len;
            }
            t => return Err(format!("mpi: unknown result tag {t}")),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_round_trip_bit_for_bit() {
        let items = vec![
            Ok(vec![1.5, -0.0, f64::NAN, f64::INFINITY, 1e-310]),
            Err(EvalError::new("tyre lost contact: ü")),
            Ok(vec![]),
        ];
        let mut bytes = Vec::new();
        for r in &items {
            put(&mut bytes, r);
        }
        let back = take_all(&bytes).unwrap();
        assert_eq!(back.len(), 3);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(back[0].as_ref().unwrap()),
            bits(items[0].as_ref().unwrap())
        );
        assert_eq!(
            back[1].as_ref().unwrap_err().message,
            "tyre lost contact: ü"
        );
        assert!(back[2].as_ref().unwrap().is_empty());
        assert!(take_all(&bytes[..bytes.len() - 3]).is_err());
    }
}
