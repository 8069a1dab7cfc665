//! The given parameters resolved: the scalars of `params.rs`, the optional
//! OCV and R0 tables and the `report_heat` switch. The SDK has already
//! checked names, kinds and table axes; this checks the values, and
//! repeats the name checks so the host tests can call it directly.

use crate::params::{EcmParams, PackSetup, param_infos};
use crate::tables::{EcmTables, Table1, Table2};

/// One table axis as the host passes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub unit: String,
    pub points: Vec<f64>,
}

/// A parameter value as the host passes it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Scalar(f64),
    Table { axes: Vec<Axis>, values: Vec<f64> },
}

/// The table parameters: name, unit of the values, axes (name, unit).
pub const OCV_TABLE: (&str, &str, &[(&str, &str)]) = ("ocv_table_v", "V", &[("soc", "1")]);
pub const R0_TABLE: (&str, &str, &[(&str, &str)]) =
    ("r0_table_ohm", "ohm", &[("temperature", "K"), ("soc", "1")]);
pub const REPORT_HEAT: &str = "report_heat";

pub const OCV_TABLE_DESCRIPTION: &str = "Optional OCV over SoC, linear between the points and \
    held at the end values outside them. Without it the OCV is the tanh curve of ocv_empty_v, \
    ocv_full_v and ocv_shape_gain.";
pub const R0_TABLE_DESCRIPTION: &str = "Optional series resistance R0 over pack temperature × \
    SoC, bilinear and held at the edges, looked up at the start of each step. Without it R0 is \
    r0_ohm. The RC resistances keep their scalar values (their defaults follow r0_ohm).";
pub const REPORT_HEAT_DESCRIPTION: &str = "1: report the internal loss power as the pack's heat \
    (heat-power-w), which the host's pack thermal model then uses; 0 (default): report none and \
    keep the host's estimate.";

/// Everything `init` resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub params: EcmParams,
    pub tables: EcmTables,
    pub report_heat: bool,
}

/// Every accepted name, in `describe` order.
pub fn accepted_names() -> Vec<&'static str> {
    let mut names: Vec<&str> = param_infos().iter().map(|p| p.name).collect();
    names.extend([REPORT_HEAT, OCV_TABLE.0, R0_TABLE.0]);
    names
}

/// Splits the given parameters into the scalars (resolved by
/// `EcmParams::resolve`), the tables and `report_heat`.
pub fn resolve(setup: &PackSetup, given: Vec<(String, Value)>) -> Result<Resolved, String> {
    let mut scalars = Vec::new();
    let mut tables = EcmTables::default();
    let mut report_heat = None;
    for (name, value) in given {
        match (name.as_str(), value) {
            (REPORT_HEAT, Value::Scalar(v)) => {
                if report_heat.is_some() {
                    return Err(format!("parameter '{name}' is given more than once"));
                }
                report_heat = Some(flag(v)?);
            }
            (n, Value::Table { axes, values }) if n == OCV_TABLE.0 => {
                check_axes(n, &axes, OCV_TABLE.2)?;
                let points = axes.into_iter().next().map(|a| a.points).unwrap_or_default();
                once(n, tables.ocv_v.is_some())?;
                tables.ocv_v = Some(Table1::new(n, "soc", points, values)?);
            }
            (n, Value::Table { axes, values }) if n == R0_TABLE.0 => {
                check_axes(n, &axes, R0_TABLE.2)?;
                let mut axes = axes.into_iter().map(|a| a.points);
                let (xs, ys) = (axes.next().unwrap_or_default(), axes.next().unwrap_or_default());
                once(n, tables.r0_ohm.is_some())?;
                tables.r0_ohm = Some(Table2::new(n, ["temperature", "soc"], xs, ys, values)?);
            }
            (n, Value::Table { .. }) if param_infos().iter().any(|p| p.name == n) || n == REPORT_HEAT => {
                return Err(format!("parameter '{n}' is a number, not a table"));
            }
            (n, Value::Scalar(_)) if n == OCV_TABLE.0 || n == R0_TABLE.0 => {
                return Err(format!("parameter '{n}' is a table, not a number"));
            }
            (n, Value::Table { .. }) => return Err(unknown(n)),
            (n, Value::Scalar(v)) => {
                if !param_infos().iter().any(|p| p.name == n) {
                    return Err(unknown(n));
                }
                scalars.push((name, v));
            }
        }
    }
    Ok(Resolved {
        params: EcmParams::resolve(setup, &scalars)?,
        tables,
        report_heat: report_heat.unwrap_or(false),
    })
}

fn flag(v: f64) -> Result<bool, String> {
    match v {
        0.0 => Ok(false),
        1.0 => Ok(true),
        _ => Err(format!("parameter '{REPORT_HEAT}' must be 0 or 1, got {v}")),
    }
}

fn once(name: &str, seen: bool) -> Result<(), String> {
    if seen {
        return Err(format!("parameter '{name}' is given more than once"));
    }
    Ok(())
}

fn unknown(name: &str) -> String {
    format!("unknown parameter '{name}'; accepted: {}", accepted_names().join(", "))
}

/// The host checks axes against the spec; this repeats it so a host that
/// did not is refused with a message, not misread.
fn check_axes(name: &str, axes: &[Axis], expected: &[(&str, &str)]) -> Result<(), String> {
    let got: Vec<(&str, &str)> = axes.iter().map(|a| (a.name.as_str(), a.unit.as_str())).collect();
    if got != expected {
        let show = |v: &[(&str, &str)]| {
            v.iter().map(|(n, u)| format!("{n} [{u}]")).collect::<Vec<_>>().join(" × ")
        };
        return Err(format!(
            "table '{name}' must be over {}, got {}",
            show(expected),
            show(&got)
        ));
    }
    Ok(())
}
