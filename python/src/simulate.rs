//! `tmdopt.simulate` and `tmdopt.design`: the CLI's commands as dicts, with the
//! histories of `simulate --out` as numpy arrays.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use tmdopt::design::DesignMethod;
use tmdopt::simulate as cli;
use tmdopt_problems::structure::{DesignRequest, OutputFile, SimulateFlags};

use crate::convert::{dict_to_table, json_to_py};
use crate::errors::input;

/// A flag's value as the CLI's text, parsed by the CLI's own parser (same messages).
fn text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyString>() {
        return v.extract();
    }
    Ok(v.str()?.to_string())
}

fn flag<T>(
    key: &str,
    v: &Bound<'_, PyAny>,
    parse: impl Fn(&str) -> Result<T, String>,
) -> PyResult<T> {
    parse(&text(v)?).map_err(|e| input(format!("{key}: {e}")))
}

/// The keyword overrides as the flags of `tmdopt simulate` (`speed=25.0`, `dense=True`,
/// `tmd=[(9, 680.0, 1.9e7, 1.1e4)]`, `speed_range="60:80:5"` or `(60, 80, 5)`).
fn flags(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<SimulateFlags> {
    let mut f = SimulateFlags::default();
    let Some(d) = overrides else {
        return Ok(f);
    };
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "design" => f.design = Some(v.extract::<PathBuf>()?),
            "speed" => f.speed = Some(v.extract()?),
            "dt" => f.dt = Some(flag(&key, &v, cli::parse_dt)?),
            "contact" => f.contact = Some(flag(&key, &v, cli::parse_contact)?),
            "smooth" => f.smooth = v.extract()?,
            "road_class" => f.road_class = Some(flag(&key, &v, cli::parse_road_class)?),
            "road_seed" => f.road_seed = Some(v.extract()?),
            "road_harmonics" => f.road_harmonics = Some(v.extract::<PathBuf>()?),
            "dense" => f.dense = v.extract()?,
            "modes" => f.modes = Some(flag(&key, &v, cli::parse_modes)?),
            "speed_range" => {
                let s = match v.extract::<(f64, f64, f64)>() {
                    Ok((a, b, c)) => format!("{a}:{b}:{c}"),
                    Err(_) => text(&v)?,
                };
                f.speed_range = Some(cli::parse_speed_range(&s).map_err(|e| input(format!("speed_range: {e}")))?);
            }
            "tmd" => {
                let list = v.cast::<PyList>().map_err(|_| {
                    input("tmd: expected a list of (node, mass, k, c) tuples")
                })?;
                for item in list.iter() {
                    let s = match item.extract::<(usize, f64, f64, f64)>() {
                        Ok((n, m, k, c)) => format!("{n}:{m}:{k}:{c}"),
                        Err(_) => text(&item)?,
                    };
                    f.tmd
                        .push(cli::parse_tmd(&s).map_err(|e| input(format!("tmd: {e}")))?);
                }
            }
            other => {
                return Err(input(format!(
                    "{other}: not a flag of simulate; known: design, speed, dt, contact, smooth, road_class, road_seed, road_harmonics, tmd, dense, modes, speed_range"
                )))
            }
        }
    }
    Ok(f)
}

/// A CSV file as a dict of columns (numbers as float64 arrays, other columns as lists
/// of strings).
fn columns<'py>(py: Python<'py>, name: &str, bytes: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    let mut r = csv::ReaderBuilder::new().from_reader(bytes);
    let headers: Vec<String> = r
        .headers()
        .map_err(|e| input(format!("{name}: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut cols: Vec<Vec<String>> = vec![Vec::new(); headers.len()];
    for rec in r.records() {
        let rec = rec.map_err(|e| input(format!("{name}: {e}")))?;
        for (c, field) in cols.iter_mut().zip(rec.iter()) {
            c.push(field.to_string());
        }
    }
    let d = PyDict::new(py);
    for (h, c) in headers.iter().zip(cols) {
        let numbers: Result<Vec<f64>, _> = c.iter().map(|s| s.parse::<f64>()).collect();
        match numbers {
            Ok(v) => d.set_item(h, PyArray1::from_vec(py, v))?,
            Err(_) => d.set_item(h, c)?,
        }
    }
    Ok(d)
}

/// `tmdopt.simulate` (see the Python docstring).
#[pyfunction]
#[pyo3(signature = (config = None, **overrides))]
pub fn simulate<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let flags = flags(overrides)?;
    let prepared = match config {
        None => cli::prepare(None, &flags),
        Some(c) => match c.cast::<PyDict>() {
            Ok(d) => {
                let table = dict_to_table(d, "")?;
                let text = toml::to_string(&table).map_err(|e| input(format!("config: {e}")))?;
                cli::prepare_text(&text, "<dict>", &flags)
            }
            Err(_) => {
                let path: PathBuf = c.extract().map_err(|_| {
                    input("config: expected a path or a dict of the simulate config")
                })?;
                cli::prepare(Some(&path), &flags)
            }
        },
    }
    .map_err(input)?;
    let notes = prepared.notes();
    let sim = prepared.run().map_err(input)?;
    let json: serde_json::Value = serde_json::from_str(&sim.json).map_err(input)?;
    let d = match json_to_py(py, &json)?.cast_into::<PyDict>() {
        Ok(d) => d,
        Err(_) => return Err(input("simulate: the report is not an object")),
    };
    let histories = PyDict::new(py);
    for f in &sim.files {
        if let OutputFile::Csv { name, bytes } = f {
            let stem = name.strip_suffix(".csv").unwrap_or(name);
            histories.set_item(stem, columns(py, name, bytes)?)?;
        }
    }
    d.set_item("histories", histories)?;
    let messages: Vec<String> = notes.into_iter().chain(sim.messages).collect();
    d.set_item("messages", messages)?;
    Ok(d)
}

/// `tmdopt.design` (see the Python docstring).
#[pyfunction]
#[pyo3(signature = (method = "den-hartog", mass = None, node = None, floor = None, config = None))]
pub fn design<'py>(
    py: Python<'py>,
    method: &str,
    mass: Option<f64>,
    node: Option<usize>,
    floor: Option<usize>,
    config: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    use clap::ValueEnum;
    let m = DesignMethod::from_str(method, true).map_err(|_| {
        input(format!(
            "method: expected den-hartog, warburton, sadek or tsai-lin, got \"{method}\""
        ))
    })?;
    let request = DesignRequest {
        method: m.rule(),
        mass,
        node,
        floor,
    };
    let outcome = tmdopt::design::design(&request, config.as_deref()).map_err(input)?;
    let json: serde_json::Value = serde_json::from_str(&outcome.json).map_err(input)?;
    let d = match json_to_py(py, &json)?.cast_into::<PyDict>() {
        Ok(d) => d,
        Err(_) => return Err(input("design: the report is not an object")),
    };
    d.set_item("warnings", outcome.warnings)?;
    Ok(d)
}
