//! Typed sections from a config file's TOML text, with errors that name the file, the
//! line and the key (`sim.toml:3: bridge.span: invalid type: …`). The application reads
//! every config through [`parse_toml`], so a structure's sections fail the same way.

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::InputError;

/// Parses `text` (from `origin`, a file name) into `T`.
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, InputError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let line = inner
            .span()
            .map(|s| {
                format!(
                    ":{}",
                    text[..s.start.min(text.len())].matches('\n').count() + 1
                )
            })
            .unwrap_or_default();
        let msg = inner.message().trim().replace('\n', " ");
        if path == "." || path.is_empty() {
            InputError::new(format!("{origin}{line}: {msg}"))
        } else {
            InputError::new(format!("{origin}{line}: {path}: {msg}"))
        }
    })
}

/// `T` from `text` with its top-level table `key` taken out first (an `[assess]` section
/// that `simulate` does not read), and that table. Without `key` the file is parsed as
/// written, so errors keep their lines; with it the rest is re-serialised and errors name
/// no line (it would not point into the user's file).
pub fn parse_without<T: DeserializeOwned>(
    text: &str,
    origin: &str,
    key: &str,
) -> Result<(T, Option<toml::Value>), InputError> {
    let mut table: toml::Table = parse_toml(text, origin)?;
    let Some(section) = table.remove(key) else {
        return Ok((parse_toml(text, origin)?, None));
    };
    let rest = toml_text(&table, origin)?;
    let cfg = parse_toml(&rest, origin).map_err(without_line(origin))?;
    Ok((cfg, Some(section)))
}

/// Line numbers of a re-serialised section do not point into the user's file: drop them
/// (`f.toml:3: key: …` → `f.toml: key: …`).
pub fn without_line(origin: &str) -> impl Fn(InputError) -> InputError + '_ {
    move |e| {
        let msg = e.to_string();
        let rest = msg.strip_prefix(origin).and_then(|r| r.strip_prefix(':'));
        match rest.map(|r| r.trim_start_matches(|c: char| c.is_ascii_digit())) {
            Some(r) if r.starts_with(':') => InputError::new(format!("{origin}{r}")),
            _ => e,
        }
    }
}

/// TOML text of a table or value, for re-parsing into a typed section.
pub fn toml_text<T: Serialize>(v: &T, origin: &str) -> Result<String, InputError> {
    toml::to_string(v).map_err(|e| InputError::new(format!("{origin}: {e}")))
}

/// The table `key` of a simulate config, or of the `[problem]` of a run config, as TOML
/// text with the name errors in it carry (`f.toml: problem.bridge`) and the section that
/// holds it (`""` or `"problem"`); `None` if the file has none.
pub fn section_text(
    table: &toml::Table,
    origin: &str,
    key: &str,
) -> Result<Option<(String, String, &'static str)>, InputError> {
    let (section, parent) = match table.get("problem") {
        Some(p) => (p.get(key), "problem"),
        None => (table.get(key), ""),
    };
    let Some(section) = section else {
        return Ok(None);
    };
    let field = if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    };
    let text = toml_text(section, origin)?;
    Ok(Some((text, format!("{origin}: {field}"), parent)))
}
