//! Values between Python and the engine: dicts in (as the JSON tree the
//! YAML writer takes), summaries and parsed YAML out.

use crate::errors;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};
use vehron_config::yaml::{Node, Value as Yaml};

/// Deepest nesting a dict may have: the loader's own bound is lower, so
/// this only stops a self-referencing dict from recursing forever.
const MAX_DEPTH: usize = 64;

/// A dict of str keys and YAML-like values (dict, list, tuple, str, int,
/// float, bool, None) as a JSON tree; anything else is refused naming
/// its dotted path.
pub fn dict_to_json(d: &Bound<'_, PyDict>, what: &str) -> PyResult<Value> {
    value(d.as_any(), what, "", 0)
}

fn value(obj: &Bound<'_, PyAny>, what: &str, path: &str, depth: usize) -> PyResult<Value> {
    let py = obj.py();
    let refuse = |why: String| errors::bad_argument(py, what, if path.is_empty() { why } else { format!("{path}: {why}") }, "values must be dicts, lists, str, int, float, bool or None");
    if depth > MAX_DEPTH {
        return Err(refuse(format!("nested deeper than {MAX_DEPTH} levels")));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    // bool before int: True is an int in Python.
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::Number(i.into()));
        }
        return Err(refuse("an integer too large for the engine".into()));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        let x = f.value();
        return Number::from_f64(x).map(Value::Number).ok_or_else(|| refuse(format!("{x} is not a finite number")));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut m = Map::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.cast::<PyString>() else { return Err(refuse(format!("key {} is not a str", k.repr().map_or_else(|_| "?".into(), |r| r.to_string())))) };
            let k = k.to_cow()?.into_owned();
            let child = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
            let v = value(&v, what, &child, depth + 1)?;
            m.insert(k, v);
        }
        return Ok(Value::Object(m));
    }
    let items: Option<Vec<Bound<'_, PyAny>>> = if let Ok(l) = obj.cast::<PyList>() { Some(l.iter().collect()) } else { obj.cast::<PyTuple>().ok().map(|t| t.iter().collect()) };
    if let Some(items) = items {
        return items.iter().enumerate().map(|(i, v)| value(v, what, &format!("{path}[{i}]"), depth + 1)).collect::<PyResult<Vec<_>>>().map(Value::Array);
    }
    // numpy scalars and the like: anything float() accepts.
    if let Ok(x) = obj.extract::<f64>() {
        return Number::from_f64(x).map(Value::Number).ok_or_else(|| refuse(format!("{x} is not a finite number")));
    }
    Err(refuse(format!("a {} cannot be written as YAML", obj.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string()))))
}

/// A JSON tree as Python objects (dicts keep their order).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => PyList::new(py, items.iter().map(|i| json_to_py(py, i)).collect::<PyResult<Vec<_>>>()?)?.into_any(),
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, v) in m {
                d.set_item(k, json_to_py(py, v)?)?;
            }
            d.into_any()
        }
    })
}

/// A parsed YAML tree as Python objects: whole numbers become `int`
/// (the loader reads every number as a float, so nothing changes when
/// the dict is run).
pub fn yaml_to_py<'py>(py: Python<'py>, n: &Node) -> PyResult<Bound<'py, PyAny>> {
    Ok(match &n.value {
        Yaml::Null => py.None().into_bound(py),
        Yaml::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Yaml::Number(x) if x.fract() == 0.0 && x.abs() < 9.0e15 => (*x as i64).into_pyobject(py)?.into_any(),
        Yaml::Number(x) => PyFloat::new(py, *x).into_any(),
        Yaml::Str { text, .. } => PyString::new(py, text).into_any(),
        Yaml::Seq(items) => PyList::new(py, items.iter().map(|i| yaml_to_py(py, i)).collect::<PyResult<Vec<_>>>()?)?.into_any(),
        Yaml::Map(entries) => {
            let d = PyDict::new(py);
            for (k, v) in entries {
                d.set_item(&k.name, yaml_to_py(py, v)?)?;
            }
            d.into_any()
        }
    })
}
