//! The parameters the vehicle YAML gives a model, checked against what
//! the model declares before its `init` runs: the name is declared, the
//! value is a number or a table as declared, a table's axes are the
//! declared ones (names and units, in order) and its shape and numbers
//! are sound, and every table parameter is given.

use vehron_core::slots::ParamSpec;
use vehron_core::{ParamShape, ParamValue, Table};

use crate::slot::WitAdapter;

/// Why the given parameters do not fit a model's declarations: which
/// parameter, what kind of fault, and the message for people. Callers
/// that know where each value was written (a YAML key) locate it by
/// `name`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamProblem {
    pub name: String,
    pub kind: ParamProblemKind,
    pub message: String,
}

/// The kinds of [`ParamProblem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamProblemKind {
    /// The model declares no parameter of that name.
    Unknown,
    /// The same name given twice.
    Twice,
    /// A number for a table, a table for a number, wrong axes or shape, a
    /// non-finite number, or a table to a model whose WIT has none.
    Value,
    /// A required table not given.
    Missing,
}

impl ParamProblem {
    fn new(name: &str, kind: ParamProblemKind, message: String) -> Self {
        Self { name: name.to_string(), kind, message }
    }
}

/// Checks `given` against a model's declarations, as a load does before
/// `init` (`version`: the WIT version the model exports, as
/// [`crate::Inspection::version`] gives it).
pub fn check_params(specs: &[ParamSpec], given: &[(String, ParamValue)], version: &str) -> Result<(), ParamProblem> {
    let adapter = WitAdapter::for_version(version).ok_or_else(|| ParamProblem::new("", ParamProblemKind::Value, format!("unsupported WIT version {version}")))?;
    resolve(specs, given, adapter).map(|_| ())
}

/// The values `init` works with, in declaration order: the given ones,
/// scalars not given at their defaults (an optional table not given is
/// absent: the model uses its own). The guest itself is passed only the
/// given ones (`given`), as its WIT says.
pub(crate) fn resolve(specs: &[ParamSpec], given: &[(String, ParamValue)], adapter: WitAdapter) -> Result<Vec<(String, ParamValue)>, ParamProblem> {
    use ParamProblemKind::*;
    for (i, (name, value)) in given.iter().enumerate() {
        if matches!(value, ParamValue::Table(_)) && !adapter.has_tables() {
            return Err(ParamProblem::new(
                name,
                Value,
                format!("parameter `{name}` is a table; table parameters need a vehron:models@0.2.0 model (this one is built against {})", adapter.bound_version()),
            ));
        }
        if given[..i].iter().any(|(n, _)| n == name) {
            return Err(ParamProblem::new(name, Twice, format!("parameter `{name}` is given twice")));
        }
        let Some(spec) = specs.iter().find(|s| s.name == *name) else {
            if specs.is_empty() {
                return Err(ParamProblem::new(name, Unknown, format!("unknown parameter `{name}`; the model declares no parameters")));
            }
            let declared = specs.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ");
            return Err(ParamProblem::new(name, Unknown, format!("unknown parameter `{name}`; the model declares: {declared}")));
        };
        if let Some(m) = value_problem(spec, value) {
            return Err(ParamProblem::new(name, Value, m));
        }
    }
    let mut resolved = Vec::with_capacity(specs.len());
    for spec in specs {
        let value = match (given.iter().find(|(n, _)| *n == spec.name), spec.default_value) {
            (Some((_, v)), _) => v.clone(),
            (None, Some(d)) => ParamValue::Scalar(d),
            (None, None) if spec.required => {
                let m = format!("parameter `{}` ({}) is required: the model has no default for it, give it under `params:`", spec.name, shape_text(&spec.shape));
                return Err(ParamProblem::new(&spec.name, Missing, m));
            }
            (None, None) => continue,
        };
        resolved.push((spec.name.clone(), value));
    }
    Ok(resolved)
}

fn value_problem(spec: &ParamSpec, value: &ParamValue) -> Option<String> {
    let name = &spec.name;
    match (&spec.shape, value) {
        (ParamShape::Scalar, ParamValue::Scalar(x)) => (!x.is_finite()).then(|| format!("parameter `{name}` is {x}, expected a finite number")),
        (ParamShape::Scalar, ParamValue::Table(_)) => Some(format!("parameter `{name}` takes a number [{}], a table was given", spec.unit)),
        (ParamShape::Table(_), ParamValue::Scalar(_)) => Some(format!("parameter `{name}` takes {}, a number was given", shape_text(&spec.shape))),
        (ParamShape::Table(axes), ParamValue::Table(t)) => table_problem(name, axes, t),
    }
}

fn table_problem(name: &str, axes: &[vehron_core::AxisSpec], t: &Table) -> Option<String> {
    if t.axes.len() != axes.len() {
        return Some(format!("parameter `{name}` takes {}; the table given has {} axes", shape_text(&ParamShape::Table(axes.to_vec())), t.axes.len()));
    }
    for (i, (want, got)) in axes.iter().zip(&t.axes).enumerate() {
        if want.name != got.name || want.unit != got.unit {
            return Some(format!("parameter `{name}` axis {} is `{}` [{}]; the model declares `{}` [{}]", i + 1, got.name, got.unit, want.name, want.unit));
        }
    }
    t.shape_problem().map(|p| format!("parameter `{name}`: {p}"))
}

fn shape_text(shape: &ParamShape) -> String {
    match shape {
        ParamShape::Scalar => "a number".into(),
        ParamShape::Table(axes) => format!("a table over {}", axes.iter().map(|a| format!("{} [{}]", a.name, a.unit)).collect::<Vec<_>>().join(" × ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_core::{AxisSpec, TableAxis};

    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec {
                name: "r0_ohm".into(),
                unit: "ohm".into(),
                shape: ParamShape::Table(vec![AxisSpec { name: "soc".into(), unit: "1".into() }]),
                default_value: None,
                required: true,
                description: String::new(),
            },
            ParamSpec { name: "c1_f".into(), unit: "F".into(), shape: ParamShape::Scalar, default_value: Some(8000.0), required: false, description: String::new() },
            ParamSpec {
                name: "ocv_v".into(),
                unit: "V".into(),
                shape: ParamShape::Table(vec![AxisSpec { name: "soc".into(), unit: "1".into() }]),
                default_value: None,
                required: false,
                description: String::new(),
            },
        ]
    }

    fn table(axis: &str, points: &[f64], values: &[f64]) -> ParamValue {
        ParamValue::Table(Table { axes: vec![TableAxis { name: axis.into(), unit: "1".into(), points: points.to_vec() }], values: values.to_vec() })
    }

    #[test]
    fn defaults_fill_and_each_fault_is_named() {
        let good = table("soc", &[0.0, 1.0], &[0.1, 0.08]);
        let r = resolve(&specs(), &[("r0_ohm".into(), good.clone())], WitAdapter::V0_2).unwrap();
        assert_eq!(r, vec![("r0_ohm".to_string(), good.clone()), ("c1_f".to_string(), ParamValue::Scalar(8000.0))]);
        let err = |given: Vec<(String, ParamValue)>, adapter| resolve(&specs(), &given, adapter).unwrap_err().message;
        assert!(err(vec![], WitAdapter::V0_2).contains("`r0_ohm` (a table over soc [1]) is required"));
        assert!(err(vec![("nope".into(), ParamValue::Scalar(1.0))], WitAdapter::V0_2).contains("unknown parameter `nope`; the model declares: r0_ohm, c1_f, ocv_v"));
        assert!(err(vec![("r0_ohm".into(), ParamValue::Scalar(1.0))], WitAdapter::V0_2).contains("takes a table over soc [1], a number was given"));
        assert!(err(vec![("c1_f".into(), good.clone())], WitAdapter::V0_2).contains("takes a number [F], a table was given"));
        assert!(err(vec![("r0_ohm".into(), table("t", &[0.0, 1.0], &[1.0, 1.0]))], WitAdapter::V0_2).contains("axis 1 is `t` [1]; the model declares `soc` [1]"));
        assert!(err(vec![("r0_ohm".into(), table("soc", &[1.0, 0.0], &[1.0, 1.0]))], WitAdapter::V0_2).contains("not strictly increasing"));
        assert!(err(vec![("r0_ohm".into(), good)], WitAdapter::V0_1).contains("table parameters need a vehron:models@0.2.0 model"));
    }
}
