//! The CSV tables a config may name, parsed from their text (the application reads the
//! files): road profiles (`harmonics_file`, `samples_file`) and train axles
//! (`axles_file`). Errors name the file and the line.

use tmdopt_structures::bridge::road::{Harmonics, Road};

use crate::error::ConfigError;

/// A road from a harmonics table: CSV with header `n,amplitude,phase` (cycle/m, m, rad).
/// `origin` (a file name) prefixes errors, with the line number.
pub fn harmonics_csv(text: &str, origin: &str) -> Result<Road, ConfigError> {
    let rows = parse_csv(text, origin, &["n", "amplitude", "phase"])?;
    let mut h = Harmonics::default();
    for (line, r) in rows {
        if r[0] < 0.0 {
            return Err(ConfigError::param(
                origin,
                format!("line {line}: n must be >= 0, got {}", r[0]),
            ));
        }
        if r[1] < 0.0 {
            return Err(ConfigError::param(
                origin,
                format!("line {line}: amplitude must be >= 0, got {}", r[1]),
            ));
        }
        h.n.push(r[0]);
        h.amplitude.push(r[1]);
        h.phase.push(r[2]);
    }
    Ok(Road::Harmonics(h))
}

/// A road from a samples table: CSV with header `x,elevation` (m, m), x strictly ascending.
pub fn samples_csv(text: &str, origin: &str) -> Result<Road, ConfigError> {
    let rows = parse_csv(text, origin, &["x", "elevation"])?;
    if rows.len() < 2 {
        return Err(ConfigError::param(
            origin,
            format!("needs at least 2 samples, got {}", rows.len()),
        ));
    }
    let mut x = Vec::new();
    let mut z = Vec::new();
    for (line, r) in rows {
        if let Some(&prev) = x.last() {
            if r[0] <= prev {
                return Err(ConfigError::param(
                    origin,
                    format!("line {line}: x must increase, got {} after {prev}", r[0]),
                ));
            }
        }
        x.push(r[0]);
        z.push(r[1]);
    }
    Ok(Road::Samples { x, z })
}

/// The axles of an axle table: CSV with header `position,load` (m behind the first axle, N),
/// one axle per line, positions ascending from 0 and loads positive. `origin` (a file
/// name) prefixes errors, with the line number.
pub fn axles_csv(text: &str, origin: &str) -> Result<Vec<(f64, f64)>, ConfigError> {
    let err =
        |line: usize, msg: String| ConfigError::param("", format!("{origin}: line {line}: {msg}"));
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| err(1, e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if header != ["position", "load"] {
        return Err(err(
            1,
            format!(
                "expected the header `position,load`, got `{}`",
                header.join(",")
            ),
        ));
    }
    let mut axles: Vec<(f64, f64)> = Vec::new();
    for (i, rec) in rd.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| err(line, e.to_string()))?;
        let num = |k: usize, name: &str| -> Result<f64, ConfigError> {
            let s = rec.get(k).unwrap_or("");
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(line, format!("{name} must be a finite number, got \"{s}\"")))
        };
        let (x, p) = (num(0, "position")?, num(1, "load")?);
        if p <= 0.0 {
            return Err(err(line, format!("load must be positive (N), got {p}")));
        }
        match axles.last() {
            None if x != 0.0 => {
                return Err(err(
                    line,
                    format!(
                        "the first axle's position must be 0 (m behind the first axle), got {x}"
                    ),
                ))
            }
            Some(&(prev, _)) if x < prev => {
                return Err(err(
                    line,
                    format!(
                        "positions must be ascending (m behind the first axle): {x} after {prev}"
                    ),
                ))
            }
            _ => {}
        }
        axles.push((x, p));
    }
    if axles.is_empty() {
        return Err(err(2, "no axles".into()));
    }
    Ok(axles)
}

fn parse_csv(
    text: &str,
    origin: &str,
    header: &[&str],
) -> Result<Vec<(usize, Vec<f64>)>, ConfigError> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let got: Vec<String> = rdr
        .headers()
        .map_err(|e| ConfigError::param(origin, format!("line 1: {e}")))?
        .iter()
        .map(|s| s.to_string())
        .collect();
    if got != header {
        return Err(ConfigError::param(
            origin,
            format!(
                "line 1: header must be `{}`, got `{}`",
                header.join(","),
                got.join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| ConfigError::param(origin, format!("line {line}: {e}")))?;
        let mut vals = Vec::with_capacity(header.len());
        for (j, cell) in rec.iter().enumerate() {
            let v: f64 = cell.parse().map_err(|_| {
                ConfigError::param(
                    origin,
                    format!("line {line}: {} is not a number: \"{cell}\"", header[j]),
                )
            })?;
            if !v.is_finite() {
                return Err(ConfigError::param(
                    origin,
                    format!("line {line}: {} must be finite, got {v}", header[j]),
                ));
            }
            vals.push(v);
        }
        rows.push((line, vals));
    }
    if rows.is_empty() {
        return Err(ConfigError::param(origin, "no data rows"));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use tmdopt_structures::bridge::road::IsoProfile;

    #[test]
    fn axle_tables_are_checked() {
        let ok = axles_csv("position,load\n0,1e5\n2.5,1e5\n", "a.csv").unwrap();
        assert_eq!(ok, vec![(0.0, 1e5), (2.5, 1e5)]);
        for (text, msg) in [
            (
                "position,load\n0,-1\n",
                "a.csv: line 2: load must be positive",
            ),
            (
                "position,load\n0,1\n3,1\n2,1\n",
                "a.csv: line 4: positions must be ascending",
            ),
            (
                "position,load\n1,1\n",
                "a.csv: line 2: the first axle's position must be 0",
            ),
            ("x,p\n0,1\n", "a.csv: line 1: expected the header"),
            ("position,load\n", "a.csv: line 2: no axles"),
            (
                "position,load\n0,abc\n",
                "a.csv: line 2: load must be a finite number",
            ),
        ] {
            let e = axles_csv(text, "a.csv").unwrap_err().to_string();
            assert!(e.starts_with(msg), "{e}");
        }
    }

    /// A harmonics table written with full precision reproduces r(x) bit for bit.
    #[test]
    fn harmonics_file_reproduces_the_profile() {
        let road = IsoProfile::class('D', 3).unwrap().generate().unwrap();
        let Road::Harmonics(h) = &road else {
            unreachable!()
        };
        let mut text = String::from("n,amplitude,phase\n");
        for k in 0..h.n.len() {
            text.push_str(&format!("{},{},{}\n", h.n[k], h.amplitude[k], h.phase[k]));
        }
        let back = harmonics_csv(&text, "road.csv").unwrap();
        for x in [-3.0, 0.0, 1.234, 17.0, 250.5] {
            assert_eq!(road.at(x), back.at(x));
        }
        let err = |t: &str| harmonics_csv(t, "road.csv").unwrap_err().to_string();
        assert_eq!(
            err("n,amp,phase\n0.1,0.01,0\n"),
            "road.csv: line 1: header must be `n,amplitude,phase`, got `n,amp,phase`"
        );
        assert_eq!(
            err("n,amplitude,phase\n0.1,x,0\n"),
            "road.csv: line 2: amplitude is not a number: \"x\""
        );
        assert_eq!(
            err("n,amplitude,phase\n0.1,0.01,0\n0.2,-0.01,0\n"),
            "road.csv: line 3: amplitude must be >= 0, got -0.01"
        );
        assert!(err("n,amplitude,phase\n0.1,0.01\n").starts_with("road.csv: line 2"));
        let s = samples_csv("x,elevation\n0,0\n1,0.01\n", "s.csv").unwrap();
        assert_eq!(s.at(0.5), (0.005, 0.01));
        assert!(samples_csv("x,elevation\n0,0\n0,0.01\n", "s.csv").is_err());
    }
}
