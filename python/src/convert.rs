//! Python values ↔ TOML tables (config sections) and JSON (reports), and arrays of
//! points.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::input;

/// A Python value as a TOML value; `path` (`problem.tmd[1].mass`) names it in errors.
pub fn to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| input(format!("{path}: integer {v} does not fit in 64 bits")))?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_table(d, path)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .enumerate()
            .map(|(i, x)| to_toml(&x?, &format!("{path}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // numpy scalars and arrays, os.PathLike.
    if v.hasattr("tolist")? {
        return to_toml(&v.call_method0("tolist")?, path);
    }
    if v.hasattr("__fspath__")? {
        return to_toml(&v.call_method0("__fspath__")?, path);
    }
    Err(input(format!(
        "{path}: {} is not a config value (give a number, string, bool, list or dict)",
        v.get_type().name()?
    )))
}

/// A dict of config keys as a TOML table; `section` is put in front of keys in errors.
pub fn dict_to_table(d: &Bound<'_, PyDict>, section: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| input(format!("{section}: keys must be strings, got {k}")))?;
        let path = if section.is_empty() {
            key.clone()
        } else {
            format!("{section}.{key}")
        };
        t.insert(key, to_toml(&v, &path)?);
    }
    Ok(t)
}

/// A JSON value as a Python object (objects as dicts, arrays as lists).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        serde_json::Value::Null => py.None().into_bound(py),
        serde_json::Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        serde_json::Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        serde_json::Value::String(s) => PyString::new(py, s).into_any(),
        serde_json::Value::Array(items) => {
            let l = PyList::empty(py);
            for x in items {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        serde_json::Value::Object(m) => map_to_py(py, m)?.into_any(),
    })
}

/// A JSON object as a dict.
pub fn map_to_py<'py>(
    py: Python<'py>,
    m: &serde_json::Map<String, serde_json::Value>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, x) in m {
        d.set_item(k, json_to_py(py, x)?)?;
    }
    Ok(d)
}

/// Points as rows: `x` of shape (n, dim) or (dim,) (any array-like of floats). The flag
/// says whether one point was given as (dim,).
pub fn points(x: &Bound<'_, PyAny>, dim: usize, what: &str) -> PyResult<(Vec<Vec<f64>>, bool)> {
    let np = x.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (x, "float64"))
        .map_err(|e| input(format!("{what}: not an array of numbers: {e}")))?;
    let arr: PyReadonlyArrayDyn<'_, f64> = arr.extract()?;
    let shape = arr.shape().to_vec();
    let view = arr.as_array();
    match shape.as_slice() {
        [d] if *d == dim => Ok((vec![view.iter().copied().collect()], true)),
        [_, d] if *d == dim => Ok((
            view.rows()
                .into_iter()
                .map(|r| r.iter().copied().collect())
                .collect(),
            false,
        )),
        _ => Err(input(format!(
            "{what}: expected shape (n, {dim}) or ({dim},), got {shape:?}"
        ))),
    }
}

/// Rows as a 2-D array (`cols` columns, also when there are no rows).
pub fn matrix<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), cols])
}
