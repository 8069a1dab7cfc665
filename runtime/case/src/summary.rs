//! `summary.json`: VEHRON 0.2.2's keys first, with the same meaning, then
//! the energy books, balance residuals, models, inputs and warnings.
//! Nothing here depends on the wall clock.

use crate::CaseInputs;
use serde_json::{json, Map, Value};
use sha2::{Digest, Sha256};
use vehron_core::{EnergyLedger, ZERO_C_K};
use vehron_engine::RunResult;

pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        use std::fmt::Write;
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// Distance rounded to 6 decimals, as VEHRON reports it.
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// JSON number, or null for a non-finite value (JSON has no NaN).
fn num(x: f64) -> Value {
    json!(x)
}

/// The energy terms in Wh, in the order of the breakdown
/// ([`ENERGY_TERMS`](crate::energy_terms::ENERGY_TERMS)).
pub fn energy_terms_wh(l: &EnergyLedger) -> Vec<(&'static str, f64)> {
    crate::energy_terms::ENERGY_TERMS.iter().map(|t| (t.key, t.wh(l))).collect()
}

/// Every warning of the run as text: configuration first, then the run's.
pub fn warnings(inputs: &CaseInputs, run: &RunResult) -> Vec<String> {
    inputs.vehicle.warnings.iter().chain(inputs.testcase.warnings.iter()).map(|d| d.to_string()).chain(run.warnings.iter().cloned()).collect()
}

pub fn summary_json(inputs: &CaseInputs, run: &RunResult) -> Value {
    let v = inputs.vehicle;
    let t = inputs.testcase;
    let last = run.last();
    let l = &run.ledger;
    let soc_final = last.soc;

    let mut m = Map::new();
    m.insert("vehicle_name".into(), json!(v.body.name));
    m.insert("testcase_name".into(), json!(t.identity.name));
    m.insert("route_mode".into(), json!(t.route.mode));
    m.insert("route_distance_km_target".into(), t.route.distance_km.map_or(Value::Null, num));
    m.insert("steps".into(), json!(run.steps));
    m.insert("sim_time_s".into(), num(run.sim_time_s()));
    m.insert("distance_km".into(), num(round6(run.distance_km())));
    m.insert("soc_initial".into(), num(run.soc_initial));
    m.insert("soc_final".into(), num(soc_final));
    m.insert("soc_drop".into(), num(run.soc_initial - soc_final));
    m.insert("energy_wh".into(), num(l.net_j() / vehron_core::J_PER_WH));
    m.insert("regen_wh".into(), num(l.regen_j / vehron_core::J_PER_WH));
    // Counted on every master step by the engine, whatever was recorded:
    // steps in which the charger delivered power, and standstill time as a
    // whole number of steps.
    m.insert("charge_steps".into(), json!(run.charge_steps));
    m.insert("idle_time_s".into(), num(run.idle_time_s()));
    m.insert("ambient_temp_c".into(), num(last.t_ambient_k - ZERO_C_K));
    m.insert("battery_temp_c".into(), num(last.t_batt_k - ZERO_C_K));
    m.insert("motor_temp_c".into(), num(last.t_motor_k - ZERO_C_K));
    m.insert("coolant_temp_c".into(), num(last.t_coolant_k - ZERO_C_K));
    m.insert("cabin_temp_c".into(), num(last.t_cabin_k - ZERO_C_K));

    // --- ours ---
    m.insert("kwh_per_100km".into(), num(run.kwh_per_100km()));
    m.insert("stop_reason".into(), json!(run.stop.as_str()));
    if let Some(p) = run.cycle_passes {
        m.insert("cycle_passes".into(), num(p));
    }
    if inputs.testcase.route.range_test {
        // The range test's answer: distance driven from soc_init down to
        // soc_min (null when the run hit its duration guard first).
        let reached = run.stop == vehron_engine::StopReason::SocMin;
        m.insert("range_km".into(), if reached { num(run.distance_km()) } else { Value::Null });
    }
    let mut e = Map::new();
    for (k, wh) in energy_terms_wh(l) {
        e.insert(k.into(), num(wh));
    }
    m.insert("energy_breakdown_wh".into(), Value::Object(e));
    let [road, dc] = l.balance_residuals();
    m.insert("balance".into(), json!({ "road_load_rel_residual": num(road), "dc_bus_rel_residual": num(dc) }));
    // The envelope's shortfall, and apart from it the traction the battery's
    // stated limit cut: two causes an engineer fixes differently.
    m.insert(
        "trace_shortfall".into(),
        json!({
            "seconds": num(l.traction_short_s),
            "wheel_energy_wh": num(l.traction_short_j / vehron_core::J_PER_WH),
            "battery_limited_seconds": num(l.traction_limited_s),
            "battery_limited_wheel_energy_wh": num(l.traction_limited_j / vehron_core::J_PER_WH),
            "overspeed_seconds": num(l.overspeed_short_s),
            "overspeed_wheel_energy_wh": num(l.overspeed_short_j / vehron_core::J_PER_WH),
        }),
    );
    m.insert("models".into(), Value::Array(run.modules.iter().map(module_json).collect()));
    m.insert("inputs".into(), Value::Array(all_inputs(inputs).map(input_json).collect()));
    m.insert("program_version".into(), json!(inputs.program_version));
    m.insert("dt_s".into(), num(run.dt_s));
    m.insert("record_stride".into(), json!(run.record_stride));
    m.insert("warnings".into(), json!(warnings(inputs, run)));
    // Energy at the wall (see `vehron_engine::plan::wall_energy_j`): what a
    // published WLTP figure measures, where energy_wh is at the terminals.
    let wall_j = vehron_engine::plan::wall_energy_j(v, l);
    m.insert("wall_energy_wh".into(), num(wall_j / vehron_core::J_PER_WH));
    let km = run.distance_km();
    m.insert("kwh_per_100km_wall".into(), num(if km > 0.0 { wall_j / 3.6e6 / km * 100.0 } else { 0.0 }));
    // Last, after every other key (see `crate::format`).
    m.insert("format_version".into(), json!(crate::format::SUMMARY_FORMAT));
    Value::Object(m)
}

pub(crate) fn all_inputs<'a>(inputs: &CaseInputs<'a>) -> impl Iterator<Item = &'a vehron_config::InputFile> {
    inputs.vehicle.inputs.iter().chain(inputs.testcase.inputs.iter())
}

fn module_json(m: &vehron_engine::ModuleRecord) -> Value {
    let mut o = Map::new();
    o.insert("slot".into(), json!(m.slot));
    o.insert("name".into(), json!(m.info.name));
    o.insert("version".into(), json!(m.info.version));
    o.insert("kind".into(), json!(m.info.kind));
    o.insert("rate_divisor".into(), json!(m.rate_divisor));
    let mut p = Map::new();
    for (k, val) in &m.info.param_values {
        p.insert(k.clone(), param_json(val));
    }
    o.insert("params".into(), Value::Object(p));
    if let Some(pv) = &m.info.provenance {
        o.insert("provenance".into(), json!({ "author": pv.author, "license": pv.license, "url": pv.url }));
    }
    if let Some(src) = &m.info.source {
        o.insert("path".into(), json!(src.path));
        o.insert("size_bytes".into(), json!(src.size_bytes));
        o.insert("sha256".into(), json!(src.sha256));
        o.insert("wit_package".into(), json!(src.wit_package));
        o.insert("world".into(), json!(src.world));
        let signer = src.signer.as_ref().map(|s| json!({"fingerprint": s.fingerprint, "public_key": s.public_key, "valid": true}));
        o.insert("signer".into(), signer.unwrap_or(Value::Null));
    }
    Value::Object(o)
}

/// A parameter as the model received it: a number, or a table with its
/// axes (name, unit, points) and row-major values.
fn param_json(v: &vehron_core::ParamValue) -> Value {
    match v {
        vehron_core::ParamValue::Scalar(x) => num(*x),
        vehron_core::ParamValue::Table(t) => {
            let axes: Vec<Value> = t.axes.iter().map(|a| json!({ "name": a.name, "unit": a.unit, "points": a.points.iter().map(|x| num(*x)).collect::<Vec<_>>() })).collect();
            json!({ "axes": axes, "values": t.values.iter().map(|x| num(*x)).collect::<Vec<_>>() })
        }
    }
}

/// An input as recorded: its path relative to the root (or
/// `packaged:NAME`), so the bytes do not depend on where the study folder
/// is, and how it was found (a compatibility lookup is not silent).
fn input_json(f: &vehron_config::InputFile) -> Value {
    json!({
        "role": f.role,
        "path": f.path,
        "resolved_by": f.lookup.as_str(),
        "sha256": sha256_hex(&f.bytes),
        "size_bytes": f.bytes.len(),
    })
}

/// The summary as written: 2-space indent, no trailing newline (as VEHRON).
pub fn summary_bytes(inputs: &CaseInputs, run: &RunResult) -> Vec<u8> {
    serde_json::to_vec_pretty(&summary_json(inputs, run)).expect("a JSON value always serialises")
}
