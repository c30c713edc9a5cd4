//! Trial infos as Python dicts, one per trial or stacked per vector env as gymnasium stacks them.
//!
//! The keys are Rust's `Step::fields` (the trial's `TrialInfo::fields`, then the reward's terms), present only
//! where defined (no NaN). Stacked infos follow
//! `gymnasium.vector.VectorEnv._add_info`: an `int` key becomes an `int64` array, `float` a `float64` array,
//! `bool` a `bool` array, `str` an object array, a `(2,)` array a `(n, 2)` array, each with a boolean mask
//! `_key`, zeros (or `None`) where the mask is false.

use coachgym_env::session::{InfoValue as Value, Step};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One trial's info as a dict of Python scalars (and `(2,)` arrays).
pub fn dict<'py>(py: Python<'py>, step: &Step) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, value) in step.fields() {
        match value {
            Value::Int(v) => d.set_item(key, v)?,
            Value::Float(v) => d.set_item(key, v)?,
            Value::Bool(v) => d.set_item(key, v)?,
            Value::Str(v) => d.set_item(key, v)?,
            Value::Pair(v) => d.set_item(key, PyArray1::from_slice(py, &v))?,
        }
    }
    Ok(d)
}

/// A stacked column being filled.
enum Column {
    Int(Vec<i64>),
    Float(Vec<f64>),
    Bool(Vec<bool>),
    Str(Vec<Option<&'static str>>),
    Pair(Vec<f64>),
}

impl Column {
    fn new(value: Value, n: usize) -> Self {
        match value {
            Value::Int(_) => Column::Int(vec![0; n]),
            Value::Float(_) => Column::Float(vec![0.0; n]),
            Value::Bool(_) => Column::Bool(vec![false; n]),
            Value::Str(_) => Column::Str(vec![None; n]),
            Value::Pair(_) => Column::Pair(vec![0.0; 2 * n]),
        }
    }

    fn set(&mut self, i: usize, value: Value) {
        match (self, value) {
            (Column::Int(c), Value::Int(v)) => c[i] = v,
            (Column::Float(c), Value::Float(v)) => c[i] = v,
            (Column::Bool(c), Value::Bool(v)) => c[i] = v,
            (Column::Str(c), Value::Str(v)) => c[i] = Some(v),
            (Column::Pair(c), Value::Pair(v)) => c[2 * i..2 * i + 2].copy_from_slice(&v),
            // Every key has one type (see `Step::fields`).
            _ => unreachable!("info key changed type"),
        }
    }

    fn into_py<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match self {
            Column::Int(c) => PyArray1::from_vec(py, c).into_any(),
            Column::Float(c) => PyArray1::from_vec(py, c).into_any(),
            Column::Bool(c) => PyArray1::from_vec(py, c).into_any(),
            Column::Str(c) => {
                // One Python string per distinct value (the three trial kinds), shared by reference.
                let mut made: Vec<(&'static str, Py<PyAny>)> = Vec::new();
                let objects: Vec<Py<PyAny>> = c
                    .into_iter()
                    .map(|s| match s {
                        Some(s) => match made.iter().find(|(k, _)| *k == s) {
                            Some((_, o)) => o.clone_ref(py),
                            None => {
                                let o = pyo3::types::PyString::new(py, s).into_any().unbind();
                                made.push((s, o.clone_ref(py)));
                                o
                            }
                        },
                        None => py.None(),
                    })
                    .collect();
                PyArray1::from_vec(py, objects).into_any()
            }
            Column::Pair(c) => {
                let n = c.len() / 2;
                PyArray1::from_vec(py, c).reshape([n, 2])?.into_any()
            }
        })
    }
}

/// Adds the infos of sub-environments (`None` where a sub-environment has no info this step) to `d`, stacked
/// with their masks. Adds nothing when no sub-environment has an info.
pub fn stack_into(py: Python<'_>, d: &Bound<'_, PyDict>, infos: &[Option<&Step>]) -> PyResult<()> {
    let n = infos.len();
    let mut columns: Vec<(&'static str, Column, Vec<bool>)> = Vec::new();
    for (i, info) in infos.iter().enumerate() {
        let Some(info) = info else { continue };
        for (key, value) in info.fields() {
            let at = match columns.iter().position(|(k, _, _)| *k == key) {
                Some(at) => at,
                None => {
                    columns.push((key, Column::new(value, n), vec![false; n]));
                    columns.len() - 1
                }
            };
            let (_, column, mask) = &mut columns[at];
            column.set(i, value);
            mask[i] = true;
        }
    }
    for (key, column, mask) in columns {
        d.set_item(key, column.into_py(py)?)?;
        d.set_item(format!("_{key}"), PyArray1::from_vec(py, mask))?;
    }
    Ok(())
}
