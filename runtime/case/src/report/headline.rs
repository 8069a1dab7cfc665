//! The page's title and its headline figures: what a reader looks for
//! first, in README.md's units and decimals.

use super::fields::{figure, num, text, MISSING};
use crate::html::{Cell, Page};
use crate::readme::figure as f;
use serde_json::Value;

/// `vehicle · testcase`.
pub(super) fn title(s: &Value) -> String {
    format!("{} · {}", text(s, "vehicle_name"), text(s, "testcase_name"))
}

/// Which program wrote the package, and the summary's format version
/// when it carries one.
pub(super) fn written_by(s: &Value) -> String {
    let mut line = format!("Case package written by VEHRON-rs {}", text(s, "program_version"));
    if let Some(v) = s.get("format_version").filter(|v| !v.is_null()) {
        line += &format!(" (summary format {})", super::fields::literal(v));
    }
    line + "."
}

fn row(what: &str, value: String, unit: &str) -> Vec<Cell> {
    vec![Cell::Text(what.into()), Cell::Num(value), Cell::Text(unit.into())]
}

/// The route as run: its mode and target distance, if any.
fn route(s: &Value) -> String {
    match num(s, "route_distance_km_target") {
        Some(km) => format!("{}, target {} km", text(s, "route_mode"), f::km(km)),
        None => format!("{}, no target distance", text(s, "route_mode")),
    }
}

fn duration(s: &Value) -> String {
    let steps = s.get("steps").map_or_else(|| MISSING.to_string(), super::fields::literal);
    let dt = s.get("dt_s").map_or_else(|| MISSING.to_string(), super::fields::literal);
    format!("{} ({steps} steps of {dt} s)", figure(s, "sim_time_s", f::seconds))
}

pub(super) fn section(page: &mut Page, s: &Value) {
    page.h2("Headline figures");
    let mut rows = vec![
        vec![Cell::Text("Route".into()), Cell::Text(route(s)), Cell::Text(String::new())],
        row("Distance", figure(s, "distance_km", f::km), "km"),
        row("Duration (simulated)", duration(s), "s"),
        row("Consumption at the battery terminals", figure(s, "kwh_per_100km", f::kwh_per_100km), "kWh/100 km"),
        row("Consumption at the wall", figure(s, "kwh_per_100km_wall", f::kwh_per_100km), "kWh/100 km"),
        row("Net energy from the battery", figure(s, "energy_wh", f::wh), "Wh"),
        row("Energy at the wall", figure(s, "wall_energy_wh", f::wh), "Wh"),
        row("Regen stored", figure(s, "regen_wh", f::wh), "Wh"),
        row("SoC at the start", figure(s, "soc_initial", f::soc), "1"),
        row("SoC at the end", figure(s, "soc_final", f::soc), "1"),
        vec![Cell::Text("Stopped because".into()), Cell::Text(text(s, "stop_reason").replace('_', " ")), Cell::Text(String::new())],
    ];
    if s.get("cycle_passes").is_some() {
        rows.push(row("Drive-cycle passes", figure(s, "cycle_passes", f::passes), "1"));
    }
    if s.get("range_km").is_some() {
        // null: the duration guard stopped the range test before soc_min.
        let range = num(s, "range_km").map_or_else(|| "not reached".to_string(), f::km);
        rows.push(row("Range (down to soc_min)", range, "km"));
    }
    for (what, key) in [("battery", "battery_temp_c"), ("motor", "motor_temp_c"), ("coolant", "coolant_temp_c"), ("cabin", "cabin_temp_c"), ("ambient", "ambient_temp_c")] {
        rows.push(row(&format!("Final temperature, {what}"), figure(s, key, f::celsius), "°C"));
    }
    page.table(&["figure", "value", "unit"], &rows);
}

/// The summary keys this section shows, so the table of other figures
/// leaves them out.
pub(super) const SHOWN: &[&str] = &[
    "vehicle_name",
    "testcase_name",
    "program_version",
    "format_version",
    "route_mode",
    "route_distance_km_target",
    "distance_km",
    "sim_time_s",
    "steps",
    "dt_s",
    "kwh_per_100km",
    "kwh_per_100km_wall",
    "energy_wh",
    "wall_energy_wh",
    "regen_wh",
    "soc_initial",
    "soc_final",
    "stop_reason",
    "cycle_passes",
    "range_km",
    "battery_temp_c",
    "motor_temp_c",
    "coolant_temp_c",
    "cabin_temp_c",
    "ambient_temp_c",
];
