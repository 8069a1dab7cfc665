//! The columns of the result tables, fixed before any case runs.
//!
//! A table has the case's identity (`case_id`, `case_index`, `vehicle`,
//! `testcase`), one column per swept parameter, every scalar figure of
//! `summary.json` ([`SUMMARY_COLUMNS`], nested maps flattened to
//! `map.key`, the energy budget from [`vehron_case::ENERGY_TERMS`]), then
//! `status` and `error`. The set depends only on the sweep's parameters,
//! never on which cases ran or failed, so every shard writes the same
//! schema and a case without a figure has a null there.

use crate::case::ValueKind;
use serde_json::{json, Value};

/// The type of a column, in both tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Text,
    Float,
    Int,
    Bool,
}

impl Kind {
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Text => "text",
            Kind::Float => "float",
            Kind::Int => "int",
            Kind::Bool => "bool",
        }
    }

    fn parse(s: &str) -> Option<Kind> {
        [Kind::Text, Kind::Float, Kind::Int, Kind::Bool].into_iter().find(|k| k.as_str() == s)
    }

    fn of_value(v: ValueKind) -> Kind {
        match v {
            ValueKind::Number => Kind::Float,
            ValueKind::Text => Kind::Text,
            ValueKind::Bool => Kind::Bool,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    pub name: String,
    pub kind: Kind,
}

/// The scalar keys of `summary.json`, in its order, with their types.
/// `energy_breakdown_wh.*` is not here: it comes from
/// [`vehron_case::ENERGY_TERMS`]. A summary key missing from this list
/// fails the case with an internal error (and the drift test first).
pub const SUMMARY_COLUMNS: &[(&str, Kind)] = &[
    ("vehicle_name", Kind::Text),
    ("testcase_name", Kind::Text),
    ("route_mode", Kind::Text),
    ("route_distance_km_target", Kind::Float),
    ("steps", Kind::Int),
    ("sim_time_s", Kind::Float),
    ("distance_km", Kind::Float),
    ("soc_initial", Kind::Float),
    ("soc_final", Kind::Float),
    ("soc_drop", Kind::Float),
    ("energy_wh", Kind::Float),
    ("regen_wh", Kind::Float),
    ("charge_steps", Kind::Int),
    ("idle_time_s", Kind::Float),
    ("ambient_temp_c", Kind::Float),
    ("battery_temp_c", Kind::Float),
    ("motor_temp_c", Kind::Float),
    ("coolant_temp_c", Kind::Float),
    ("cabin_temp_c", Kind::Float),
    ("kwh_per_100km", Kind::Float),
    ("stop_reason", Kind::Text),
    // only in drive-cycle runs / range tests: null elsewhere
    ("cycle_passes", Kind::Float),
    ("range_km", Kind::Float),
    (ENERGY_BREAKDOWN, Kind::Float),
    ("balance.road_load_rel_residual", Kind::Float),
    ("balance.dc_bus_rel_residual", Kind::Float),
    ("trace_shortfall.seconds", Kind::Float),
    ("trace_shortfall.wheel_energy_wh", Kind::Float),
    ("trace_shortfall.battery_limited_seconds", Kind::Float),
    ("trace_shortfall.battery_limited_wheel_energy_wh", Kind::Float),
    ("trace_shortfall.overspeed_seconds", Kind::Float),
    ("trace_shortfall.overspeed_wheel_energy_wh", Kind::Float),
    ("dt_s", Kind::Float),
    ("record_stride", Kind::Int),
    // the run's warnings joined by "; " (null when there are none)
    ("warnings", Kind::Text),
    ("wall_energy_wh", Kind::Float),
    ("kwh_per_100km_wall", Kind::Float),
];

/// Where the energy terms go in [`SUMMARY_COLUMNS`].
pub const ENERGY_BREAKDOWN: &str = "energy_breakdown_wh";

/// Summary keys that are not figures of the case: the models and inputs
/// (lists; the inputs are in sweep.json), and the program and summary
/// format versions (the same for every case; in sweep.json).
pub const SUMMARY_SKIPPED: &[&str] = &["models", "inputs", "program_version", "format_version"];

/// Identity columns, before the parameters.
pub const CASE_ID: usize = 0;
pub const CASE_INDEX: usize = 1;
const IDENTITY: [(&str, Kind); 4] = [("case_id", Kind::Text), ("case_index", Kind::Int), ("vehicle", Kind::Text), ("testcase", Kind::Text)];

/// The columns of one sweep's tables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    pub columns: Vec<Column>,
    /// Number of swept parameters (columns 4 ..).
    pub n_params: usize,
}

impl Layout {
    /// The layout for these parameters. A parameter named like another
    /// column would make the tables ambiguous, so it is refused.
    pub fn new(param_names: &[String], param_kinds: &[ValueKind]) -> Result<Layout, String> {
        if param_names.len() != param_kinds.len() {
            return Err(format!("the case source names {} parameters but gives {} kinds", param_names.len(), param_kinds.len()));
        }
        let col = |n: &str, kind| Column { name: n.to_string(), kind };
        let mut columns: Vec<Column> = IDENTITY.iter().map(|&(n, k)| col(n, k)).collect();
        columns.extend(param_names.iter().zip(param_kinds).map(|(n, &k)| col(n, Kind::of_value(k))));
        for &(name, kind) in SUMMARY_COLUMNS {
            if name == ENERGY_BREAKDOWN {
                columns.extend(vehron_case::ENERGY_TERMS.iter().map(|t| col(&format!("{ENERGY_BREAKDOWN}.{}", t.key), kind)));
            } else {
                columns.push(col(name, kind));
            }
        }
        columns.push(col("status", Kind::Text));
        columns.push(col("error", Kind::Text));
        let layout = Layout { columns, n_params: param_names.len() };
        let mut seen = std::collections::HashSet::new();
        for c in &layout.columns {
            if !seen.insert(c.name.as_str()) {
                return Err(format!("the swept parameter `{}` has the name of a result column", c.name));
            }
        }
        Ok(layout)
    }

    pub fn len(&self) -> usize {
        self.columns.len()
    }

    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// First summary column.
    pub fn first_summary(&self) -> usize {
        IDENTITY.len() + self.n_params
    }

    pub fn status(&self) -> usize {
        self.columns.len() - 2
    }

    pub fn error(&self) -> usize {
        self.columns.len() - 1
    }

    /// As recorded in sweep.json and the journal: `[{name, type}]`.
    pub fn to_json(&self) -> Value {
        Value::Array(self.columns.iter().map(|c| json!({"name": c.name, "type": c.kind.as_str()})).collect())
    }

    /// Reads [`to_json`](Self::to_json) back (for merge and resume).
    pub fn from_json(v: &Value, n_params: usize) -> Option<Layout> {
        let columns = v.as_array()?.iter().map(|c| Some(Column { name: c.get("name")?.as_str()?.to_string(), kind: Kind::parse(c.get("type")?.as_str()?)? })).collect::<Option<Vec<_>>>()?;
        (columns.len() >= IDENTITY.len() + n_params + 2).then_some(Layout { columns, n_params })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_identity_params_summary_status() {
        let l = Layout::new(&["battery.capacity_kwh".into(), "hvac.mode".into()], &[ValueKind::Number, ValueKind::Text]).unwrap();
        let names: Vec<&str> = l.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(&names[..7], ["case_id", "case_index", "vehicle", "testcase", "battery.capacity_kwh", "hvac.mode", "vehicle_name"]);
        assert_eq!(&names[names.len() - 2..], ["status", "error"]);
        assert_eq!(l.columns[4].kind, Kind::Float);
        assert_eq!(l.columns[5].kind, Kind::Text);
        let terms = names.iter().filter(|n| n.starts_with("energy_breakdown_wh.")).count();
        assert_eq!(terms, vehron_case::ENERGY_TERMS.len());
        assert_eq!(Layout::from_json(&l.to_json(), 2), Some(l));
    }

    #[test]
    fn a_parameter_named_like_a_column_is_refused() {
        let e = Layout::new(&["dt_s".into()], &[ValueKind::Number]).unwrap_err();
        assert!(e.contains("`dt_s`"), "{e}");
    }
}
