//! What a structure's simulation gives the application to print and write: the JSON
//! document, the plain text, stderr lines and the files of `--out DIR`, declared as data
//! (CSV bytes, figures as series) so that the application renders them without knowing
//! the structure.

/// One field of a structure's `simulate` document: its JSON name, unit and meaning,
/// declared once beside the struct that serialises it ([`super::Structure::outputs`]).
/// The tests check the declarations against the documents (same fields, same order) and
/// against docs/OUTPUTS.md (every field listed, with its unit).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quantity {
    /// JSON field name (`tmd_max_force_n`).
    pub name: &'static str,
    /// Unit (`N`; `–` for dimensionless numbers, flags and counts; `text`; `table` for a
    /// nested object described in docs/OUTPUTS.md).
    pub unit: &'static str,
    /// What it is, in one line.
    pub meaning: &'static str,
}

/// Shorthand for a [`Quantity`] in a declaration table.
pub const fn q(name: &'static str, unit: &'static str, meaning: &'static str) -> Quantity {
    Quantity {
        name,
        unit,
        meaning,
    }
}

/// One simulation's results.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The JSON document of `--json` and `result.json`, pretty-printed (its fields in
    /// their declared order; field names are a public contract, docs/OUTPUTS.md lists
    /// them).
    pub json: String,
    /// The plain-text report: one `name  value unit` line per quantity.
    pub text: String,
    /// Lines for stderr after the run (`warning: …`), in order.
    pub messages: Vec<String>,
    /// The files of `--out DIR` besides `result.json` (written last, from `json`).
    pub files: Vec<OutputFile>,
}

/// A file of `--out DIR`.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputFile {
    /// A CSV table, rendered.
    Csv {
        /// File name in the folder (`midspan.csv`).
        name: String,
        /// Its bytes.
        bytes: Vec<u8>,
    },
    /// An SVG line chart, drawn by the application.
    Figure(Figure),
}

/// A line chart of named series.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name in the folder (`midspan.svg`).
    pub name: String,
    /// Title.
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Y axis label, with its unit.
    pub y_label: String,
    /// The series: legend label and points (x, y).
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

impl Figure {
    /// A figure named `name` with its labels and no series yet.
    pub fn new(name: &str, title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
        }
    }

    /// With one more series.
    pub fn with(mut self, label: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push((label.into(), points));
        self
    }
}

/// The CSV of `rows` (one serialised struct each, header from its field names).
pub fn csv_bytes<T: serde::Serialize>(rows: &[T]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}
