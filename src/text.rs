//! Plain-text output of results: every number with its name and unit.

use serde_json::{Map, Value};

/// The unit of an output field from its name's suffix (`_mm` → mm, `_m_s2` → m/s², `_n` →
/// N, `_n_m` → N/m, `_ns_m` → N·s/m, `_kg` → kg, `_hz` → Hz, `_s` → s); empty for dimensionless fields (DAF, ratios, counts).
pub fn unit_of(key: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 10] = [
        ("_mm", "mm"),
        ("_ns_m", "N·s/m"),
        ("_n_m", "N/m"),
        ("_kg", "kg"),
        ("_m_s2", "m/s²"),
        ("_kn", "kN"),
        ("_n", "N"),
        ("_hz", "Hz"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    if key == "max_acceleration" {
        return "m/s²";
    }
    SUFFIXES
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or("", |(_, u)| u)
}

pub use tmdopt_problems::text::number;

/// `value unit`, or a list of them, or the flag/string as it is.
fn value_text(key: &str, v: &Value) -> String {
    let unit = unit_of(key);
    let with_unit = |x: f64| match unit {
        "" => number(x),
        u => format!("{} {u}", number(x)),
    };
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), with_unit),
        Value::Array(items) => {
            let parts: Vec<String> = items
                .iter()
                .map(|i| match i.as_f64() {
                    Some(x) => number(x),
                    None => i.to_string(),
                })
                .collect();
            match unit {
                "" => format!("[{}]", parts.join(", ")),
                u => format!("[{}] {u}", parts.join(", ")),
            }
        }
        other => other.to_string(),
    }
}

/// Lines `name   value unit` for every field of `details` but its warnings and the
/// quantities that do not apply (null: a road-bridge code limit under a train), names
/// padded to one column.
pub fn detail_lines(details: &Map<String, Value>) -> Vec<String> {
    let shown = |(k, v): &(&String, &Value)| *k != "warnings" && !v.is_null();
    let width = details
        .iter()
        .filter(shown)
        .map(|(k, _)| k.len())
        .max()
        .unwrap_or(0);
    details
        .iter()
        .filter(shown)
        .map(|(k, v)| format!("{k:<width$}  {}", value_text(k, v)))
        .collect()
}

/// The `warnings` array of a problem's details.
pub fn warnings_of(details: &Map<String, Value>) -> Vec<String> {
    match details.get("warnings") {
        Some(Value::Array(w)) => w
            .iter()
            .filter_map(|v| v.as_str().map(String::from))
            .collect(),
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_carry_their_units() {
        assert_eq!(number(2.0144e7), "2.014e7");
        assert_eq!(number(0.383812), "0.3838");
        assert_eq!(number(1.22567), "1.226");
        assert_eq!(number(5020.3), "5020");
        assert_eq!(number(-0.0), "0");
        let d: Map<String, Value> = serde_json::from_str(
            r#"{"dynamic_max_mm": 0.38381, "daf": 1.2257, "min_contact_force_n": [2600.7, -3.2e4],
                "contact_lost": true, "code_limit_daf": null, "warnings": ["x"]}"#,
        )
        .unwrap();
        let lines = detail_lines(&d);
        assert!(
            lines.contains(&"dynamic_max_mm       0.3838 mm".to_string()),
            "{lines:?}"
        );
        assert!(
            lines.contains(&"daf                  1.226".to_string()),
            "{lines:?}"
        );
        assert!(
            lines.contains(&"min_contact_force_n  [2601, -32000] N".to_string()),
            "{lines:?}"
        );
        assert!(
            lines.contains(&"contact_lost         true".to_string()),
            "{lines:?}"
        );
        assert_eq!(lines.len(), 4);
        assert_eq!(warnings_of(&d), vec!["x".to_string()]);
    }
}
