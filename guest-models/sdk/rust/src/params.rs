//! Typed parameters: what a model declares ([`ParamSpec`]) and what `init`
//! receives ([`Params`]), with the defaults applied and every given name
//! checked against the declaration.

use crate::table::{Table, TableAxis};

/// One parameter a model accepts from the vehicle YAML `params:` map.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// `[a-z0-9_]+`, unique within the model; put the unit in it (`r_ohm`).
    pub name: String,
    /// Unit of the value (of a table's values), `"1"` for dimensionless.
    pub unit: String,
    /// A number with its default, or a table over named axes.
    pub kind: ParamKind,
    /// Shown by `vehron model inspect`: what it is, and for an optional
    /// table what the model uses without it.
    pub description: String,
}

/// A number with its default, or a table over named axes.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamKind {
    /// A number.
    Scalar {
        /// Used when the vehicle leaves the parameter out.
        default: f64,
    },
    /// A table.
    Table {
        /// (name, unit) of each axis in order, one or two.
        axes: Vec<(String, String)>,
        /// Whether the vehicle must give it (an optional one may be left out).
        required: bool,
    },
}

impl ParamSpec {
    /// A number, `default` when the vehicle leaves it out.
    pub fn scalar(name: &str, unit: &str, default: f64, description: &str) -> Self {
        let kind = ParamKind::Scalar { default };
        Self { name: name.into(), unit: unit.into(), kind, description: description.into() }
    }

    /// A table over `axes` (name, unit), e.g. `&[("soc", "1"), ("temperature", "K")]`.
    pub fn table(name: &str, unit: &str, axes: &[(&str, &str)], required: bool, description: &str) -> Self {
        let axes = axes.iter().map(|(n, u)| ((*n).to_string(), (*u).to_string())).collect();
        let kind = ParamKind::Table { axes, required };
        Self { name: name.into(), unit: unit.into(), kind, description: description.into() }
    }
}

/// A value given for a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A number.
    Scalar(f64),
    /// A table.
    Table {
        /// The axes with their points, in the declared order.
        axes: Vec<TableAxis>,
        /// Row-major, as on [`Table`].
        values: Vec<f64>,
    },
}

/// A parameter as the host passes it to `init` (name and value).
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The name the model declared.
    pub name: String,
    /// The value the vehicle gave.
    pub value: ParamValue,
}

impl Param {
    /// The number `value` for the parameter `name`.
    pub fn scalar(name: &str, value: f64) -> Self {
        Self { name: name.into(), value: ParamValue::Scalar(value) }
    }
}

/// The parameters of one `init`, checked against the model's specs.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    specs: Vec<ParamSpec>,
    scalars: Vec<(String, f64)>,
    tables: Vec<(String, Table)>,
}

impl Params {
    /// Checks `given` against `specs`: every name declared and given once,
    /// scalars finite, tables over the declared axes (names and units, in
    /// order) with a valid shape, required tables present. The host checks
    /// the same before `init`; repeating it here gives a unit test calling
    /// `init` directly the same rules and messages.
    pub fn new(specs: &[ParamSpec], given: Vec<Param>) -> Result<Params, String> {
        let mut params = Params { specs: specs.to_vec(), scalars: Vec::new(), tables: Vec::new() };
        for Param { name, value } in given {
            let Some(spec) = specs.iter().find(|s| s.name == name) else {
                return Err(params.unknown(&name));
            };
            if params.scalars.iter().any(|(n, _)| *n == name) || params.tables.iter().any(|(n, _)| *n == name) {
                return Err(format!("parameter '{name}' is given more than once"));
            }
            match (&spec.kind, value) {
                (ParamKind::Scalar { .. }, ParamValue::Scalar(v)) => {
                    if !v.is_finite() {
                        return Err(format!("parameter '{name}' must be finite, got {v}"));
                    }
                    params.scalars.push((name, v));
                }
                (ParamKind::Table { axes: expected, .. }, ParamValue::Table { axes, values }) => {
                    let got: Vec<(&str, &str)> = axes.iter().map(|a| (a.name.as_str(), a.unit.as_str())).collect();
                    let want: Vec<(&str, &str)> = expected.iter().map(|(n, u)| (n.as_str(), u.as_str())).collect();
                    if got != want {
                        return Err(format!("table '{name}' must be over {}, got {}", show(&want), show(&got)));
                    }
                    let table = Table::new(&name, axes, values)?;
                    params.tables.push((name, table));
                }
                (ParamKind::Scalar { .. }, ParamValue::Table { .. }) => {
                    return Err(format!("parameter '{name}' is a number, not a table"));
                }
                (ParamKind::Table { .. }, ParamValue::Scalar(_)) => {
                    return Err(format!("parameter '{name}' is a table, not a number"));
                }
            }
        }
        for spec in specs {
            if let ParamKind::Table { axes, required: true } = &spec.kind
                && params.table(&spec.name).is_none()
            {
                let want: Vec<(&str, &str)> = axes.iter().map(|(n, u)| (n.as_str(), u.as_str())).collect();
                return Err(format!("parameter '{}' (a table over {}) is required", spec.name, show(&want)));
            }
        }
        Ok(params)
    }

    /// Scalars only, for unit tests: `Params::scalars(&specs, &[("r_ohm", 0.1)])`.
    pub fn scalars(specs: &[ParamSpec], given: &[(&str, f64)]) -> Result<Params, String> {
        Params::new(specs, given.iter().map(|(n, v)| Param::scalar(n, *v)).collect())
    }

    /// The scalar `name`: the given value, else its declared default. NaN
    /// for a name not declared as a scalar (a mistake in the model, which
    /// the host then reports as a non-finite output).
    pub fn scalar(&self, name: &str) -> f64 {
        if let Some(v) = self.given(name) {
            return v;
        }
        match self.specs.iter().find(|s| s.name == name).map(|s| &s.kind) {
            Some(ParamKind::Scalar { default }) => *default,
            _ => f64::NAN,
        }
    }

    /// The scalar `name` if the vehicle gave it (for defaults derived
    /// from the setup).
    pub fn given(&self, name: &str) -> Option<f64> {
        self.scalars.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// The table `name` if the vehicle gave it.
    pub fn table(&self, name: &str) -> Option<&Table> {
        self.tables.iter().find(|(n, _)| n == name).map(|(_, t)| t)
    }

    fn unknown(&self, name: &str) -> String {
        let accepted: Vec<&str> = self.specs.iter().map(|s| s.name.as_str()).collect();
        if accepted.is_empty() {
            return format!("unknown parameter '{name}'; this model takes no parameters");
        }
        format!("unknown parameter '{name}'; accepted: {}", accepted.join(", "))
    }
}

fn show(axes: &[(&str, &str)]) -> String {
    axes.iter().map(|(n, u)| format!("{n} [{u}]")).collect::<Vec<_>>().join(" × ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec::scalar("r_ohm", "ohm", 0.05, "series resistance"),
            ParamSpec::table("ocv_v", "V", &[("soc", "1")], false, "OCV over SoC"),
            ParamSpec::table("k", "1", &[("x", "m"), ("y", "s")], true, "required map"),
        ]
    }

    fn table(axes: &[(&str, &str, &[f64])], values: &[f64]) -> ParamValue {
        let axes = axes.iter().map(|(n, u, p)| TableAxis { name: (*n).into(), unit: (*u).into(), points: p.to_vec() }).collect();
        ParamValue::Table { axes, values: values.to_vec() }
    }

    fn k() -> Param {
        Param { name: "k".into(), value: table(&[("x", "m", &[0.0, 1.0]), ("y", "s", &[0.0, 1.0])], &[1.0; 4]) }
    }

    #[test]
    fn defaults_apply_and_given_values_win() {
        let p = Params::new(&specs(), vec![k()]).unwrap();
        assert_eq!(p.scalar("r_ohm"), 0.05);
        assert_eq!(p.given("r_ohm"), None);
        assert!(p.table("ocv_v").is_none());
        assert_eq!(p.table("k").unwrap().at2(0.5, 0.5), 1.0);
        assert!(p.scalar("nope").is_nan());
        let p = Params::new(&specs(), vec![Param::scalar("r_ohm", 0.2), k()]).unwrap();
        assert_eq!((p.scalar("r_ohm"), p.given("r_ohm")), (0.2, Some(0.2)));
    }

    #[test]
    fn refuses_what_the_host_refuses() {
        let s = specs();
        let e = Params::new(&s, vec![Param::scalar("x", 1.0), k()]).unwrap_err();
        assert_eq!(e, "unknown parameter 'x'; accepted: r_ohm, ocv_v, k");
        let e = Params::new(&s, vec![Param::scalar("r_ohm", 1.0), Param::scalar("r_ohm", 2.0), k()]).unwrap_err();
        assert!(e.contains("more than once"), "{e}");
        let e = Params::new(&s, vec![Param::scalar("ocv_v", 1.0), k()]).unwrap_err();
        assert!(e.contains("is a table, not a number"), "{e}");
        let v = Param { name: "r_ohm".into(), value: table(&[("soc", "1", &[0.0, 1.0])], &[1.0, 2.0]) };
        assert!(Params::new(&s, vec![v, k()]).unwrap_err().contains("is a number, not a table"));
        let v = Param { name: "ocv_v".into(), value: table(&[("soc", "%", &[0.0, 1.0])], &[1.0, 2.0]) };
        let e = Params::new(&s, vec![v, k()]).unwrap_err();
        assert_eq!(e, "table 'ocv_v' must be over soc [1], got soc [%]");
        let e = Params::new(&s, vec![]).unwrap_err();
        assert_eq!(e, "parameter 'k' (a table over x [m] × y [s]) is required");
        let e = Params::new(&s, vec![Param::scalar("r_ohm", f64::INFINITY), k()]).unwrap_err();
        assert!(e.contains("finite"), "{e}");
        let e = Params::scalars(&[], &[("a", 1.0)]).unwrap_err();
        assert!(e.contains("takes no parameters"), "{e}");
    }
}
