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

/// Where a designed TMD hangs, by the structure's name for it (`node` of a bridge,
/// `floor` of a building), as the JSON of `tmdopt design` writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum At {
    /// A bridge's 1-based node.
    Node(usize),
    /// A building's floor (1 = lowest).
    Floor(usize),
}

/// The JSON of `tmdopt design` for a structure with TMD places. Field names are a
/// public contract.
#[derive(Debug, serde::Serialize)]
pub struct TmdDesign {
    /// The rule (`den-hartog`).
    pub method: &'static str,
    /// Where it hangs.
    #[serde(flatten)]
    pub at: At,
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
    /// Mass ratio to the first mode's modal mass at the place.
    pub mu: f64,
    /// Frequency ratio f_TMD / f_1.
    pub f: f64,
    /// Damping ratio of the TMD.
    pub zeta: f64,
    /// Modal mass of the first mode at the place (kg).
    pub modal_mass: f64,
    /// First circular frequency (rad/s).
    pub omega: f64,
    /// tmdopt version.
    pub tmdopt_version: &'static str,
}
