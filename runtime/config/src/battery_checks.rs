//! Cross-field checks of `battery:` that the section reader cannot make
//! alone: the terminal voltage window, stated per pack or per cell, and
//! the tables a native pack reads from `battery.params`, and the lumped
//! pack's thermal keys.

use crate::choice::BatteryKind;
use crate::diag::Diags;
use crate::params::ParamValue;
use crate::schema::compact;
use crate::vehicle::{Battery, BatteryThermalKind, Thermal};
use crate::yaml::Node;

/// A cell limit needs the cell count; a side is stated per pack or per
/// cell, not both; the window is not empty; a wasm pack ignores it.
pub(crate) fn check_voltage_window(b: &Battery, d: &mut Diags, node: Option<&Node>) {
    let pos = |k| crate::key_pos(node, k);
    let sides = [("max_voltage_v", b.max_voltage_v, "max_cell_voltage_v", b.max_cell_voltage_v), ("min_voltage_v", b.min_voltage_v, "min_cell_voltage_v", b.min_cell_voltage_v)];
    for (pack_key, pack, cell_key, cell) in sides {
        if cell.is_none() {
            continue;
        }
        if pack.is_some() {
            d.error(
                pos(cell_key),
                &format!("battery.{cell_key}"),
                format!("is given together with battery.{pack_key}; state the limit once"),
                Some(format!("remove one of `{pack_key}` and `{cell_key}`")),
            );
        } else if b.cells_in_series.is_none() {
            d.error(
                pos(cell_key),
                &format!("battery.{cell_key}"),
                "needs battery.cells_in_series to give the pack limit",
                Some(format!("add `cells_in_series: N`, or state the pack limit as `{pack_key}`")),
            );
        }
    }
    let per_pack = |pack: Option<f64>, cell: Option<f64>| pack.or_else(|| Some(cell? * f64::from(b.cells_in_series?)));
    let (hi, lo) = (per_pack(b.max_voltage_v, b.max_cell_voltage_v), per_pack(b.min_voltage_v, b.min_cell_voltage_v));
    if let (Some(hi), Some(lo)) = (hi, lo) {
        if lo >= hi {
            let at = pos("min_voltage_v").or(pos("min_cell_voltage_v"));
            d.error(
                at,
                "battery.min_voltage_v",
                format!("the pack window is empty: minimum {} V is not below maximum {} V", compact(lo), compact(hi)),
                Some("the terminal voltage window is min_voltage_v < max_voltage_v".into()),
            );
        }
    }
    if matches!(b.model, BatteryKind::Wasm | BatteryKind::External) {
        for key in ["max_voltage_v", "min_voltage_v", "max_cell_voltage_v", "min_cell_voltage_v"] {
            if pos(key).is_some() {
                d.warn(
                    pos(key),
                    &format!("battery.{key}"),
                    format!("only affects the native rint and ecm_2rc models; this battery is `{}`", b.model),
                    Some("a wasm model states its own limits".into()),
                );
            }
        }
    }
}

/// The tables a native pack reads from `battery.params`, with the models
/// that read each and whether its values must be positive (else only not
/// negative). The names are the example wasm ECM's, so one file can
/// switch between the native and the wasm model.
pub const NATIVE_TABLES: &[(&str, &[BatteryKind], bool)] = &[
    ("ocv_table_v", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], true),
    ("r0_table_ohm", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], true),
    ("r1_table_ohm", &[BatteryKind::Ecm2Rc], true),
    ("c1_table_f", &[BatteryKind::Ecm2Rc], true),
    ("r2_table_ohm", &[BatteryKind::Ecm2Rc], true),
    ("c2_table_f", &[BatteryKind::Ecm2Rc], true),
    ("max_charge_power_table_w", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], false),
    ("max_discharge_power_table_w", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], false),
    ("max_charge_current_table_a", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], false),
    ("max_discharge_current_table_a", &[BatteryKind::Rint, BatteryKind::Ecm2Rc], false),
];

/// The axis layouts a native table may have, as (name, unit) lists.
const LAYOUTS: &[&[(&str, &str)]] = &[&[("soc", "1")], &[("temperature", "K")], &[("temperature", "K"), ("soc", "1")]];
const LAYOUT_RULE: &str = "axes `soc` [\"1\"], `temperature` [\"K\"], or `temperature` [\"K\"] then `soc` [\"1\"]";
const LAYOUT_HINT: &str = "the pack reads a table at its temperature in kelvin (°C + 273.15) and its SoC as a fraction, held at the grid's edges";

/// Each `battery.params` entry of a native pack names a table it reads,
/// over one of the [`LAYOUTS`], with values of the right sign.
pub(crate) fn check_native_tables(b: &Battery, d: &mut Diags, node: Option<&Node>) {
    if !matches!(b.model, BatteryKind::Rint | BatteryKind::Ecm2Rc) {
        return;
    }
    for (name, value) in &b.params {
        let path = format!("battery.params.{name}");
        let pos = node.and_then(|n| crate::entry(n, &["params", name])).map(|(p, _)| p);
        let Some(&(_, readers, positive)) = NATIVE_TABLES.iter().find(|(n, ..)| n == name) else {
            let names = NATIVE_TABLES.iter().map(|(n, ..)| *n);
            let hint = crate::diag::did_you_mean(name, names.clone())
                .map_or_else(|| format!("the native tables are {}", crate::schema::quote_list(&names.collect::<Vec<_>>())), |s| format!("did you mean `{s}`?"));
            d.error(pos, &path, format!("is not a table the native `{}` model reads", b.model), Some(hint));
            continue;
        };
        if !readers.contains(&b.model) {
            d.error(pos, &path, format!("only the ecm_2rc model reads it; this battery is `{}`", b.model), Some("set `model: ecm_2rc`, or remove the table".into()));
            continue;
        }
        let ParamValue::Table(t) = value else {
            d.error(pos, &path, "expected a table, found a number", Some("a native pack takes its scalars as battery keys (r0_ohm, ocv_full_v, ...); here it takes tables".into()));
            continue;
        };
        let layout: Vec<(&str, &str)> = t.axes.iter().map(|a| (a.name.as_str(), a.unit.as_str())).collect();
        if !LAYOUTS.contains(&layout.as_slice()) {
            let found: Vec<String> = layout.iter().map(|(n, u)| format!("`{n}` [\"{u}\"]")).collect();
            d.error(pos, &path, format!("expected {LAYOUT_RULE}, found {}", found.join(" then ")), Some(LAYOUT_HINT.into()));
            continue;
        }
        let bad = t.values.iter().position(|&v| if positive { v <= 0.0 } else { v < 0.0 });
        if let Some(i) = bad {
            let rule = if positive { "> 0" } else { ">= 0" };
            d.error(pos, &path, format!("value {} is {}, expected a number {rule}", i + 1, compact(t.values[i])), None);
        }
    }
}

/// Reference temperature of a temperature-dependent OCV table when the
/// charge basis is derived from it, K (25 °C).
pub const OCV_REFERENCE_K: f64 = 298.15;

/// Mean of a native pack's `ocv_table_v` over SoC 0..1 at
/// [`OCV_REFERENCE_K`], V, if it has one: the exact integral of the
/// piecewise-linear, edge-held curve (its kinks are the SoC points).
pub fn mean_table_ocv_v(b: &Battery) -> Option<f64> {
    let t = ocv_table(b)?;
    let mut knots: Vec<f64> = t.axes.last().map_or(Vec::new(), |a| a.points.iter().copied().filter(|s| *s > 0.0 && *s < 1.0).collect());
    knots.insert(0, 0.0);
    knots.push(1.0);
    // Trapezoids between kinks integrate a piecewise-linear curve exactly.
    Some(knots.windows(2).map(|w| 0.5 * (table_ocv_at(t, w[0]) + table_ocv_at(t, w[1])) * (w[1] - w[0])).sum())
}

/// A native pack's `ocv_table_v` at `soc` and [`OCV_REFERENCE_K`], V, if it
/// has one (what the charger's CV default reads).
pub fn table_ocv_v(b: &Battery, soc: f64) -> Option<f64> {
    ocv_table(b).map(|t| table_ocv_at(t, soc))
}

fn ocv_table(b: &Battery) -> Option<&vehron_core::params::Table> {
    b.params.iter().find_map(|(n, v)| match v {
        ParamValue::Table(t) if n == "ocv_table_v" => Some(t),
        _ => None,
    })
}

fn table_ocv_at(t: &vehron_core::params::Table, soc: f64) -> f64 {
    match t.axes.as_slice() {
        [a] if a.name == "temperature" => t.at(&[OCV_REFERENCE_K]),
        [_] => t.at(&[soc]),
        _ => t.at(&[OCV_REFERENCE_K, soc]),
    }
}

/// The lumped pack's keys act only with `battery_model: lumped`, and its
/// heater must switch off below where its cooler switches on.
pub(crate) fn check_pack_thermal(th: &Thermal, d: &mut Diags, node: Option<&Node>) {
    let pos = |k| crate::key_pos(node, k);
    const LUMPED_ONLY: [&str; 7] =
        ["battery_coolant_ua_w_per_k", "battery_ambient_ua_w_per_k", "battery_heater_w", "battery_cooler_w", "battery_cooler_cop", "battery_heat_below_c", "battery_cool_above_c"];
    if th.battery_model != BatteryThermalKind::Lumped {
        for key in LUMPED_ONLY {
            if pos(key).is_some() {
                d.warn(pos(key), &format!("thermal.{key}"), "only affects thermal.battery_model: lumped; this pack follows the trend", Some("add `battery_model: lumped` to thermal:".into()));
            }
        }
        return;
    }
    if th.battery_heater_w > 0.0 && th.battery_cooler_w > 0.0 && th.battery_heat_below_c >= th.battery_cool_above_c {
        d.error(
            pos("battery_cool_above_c").or(pos("battery_heat_below_c")),
            "thermal.battery_cool_above_c",
            format!("must be above battery_heat_below_c ({} °C), found {} °C: the heater and the cooler would fight", compact(th.battery_heat_below_c), compact(th.battery_cool_above_c)),
            Some("the pack is conditioned toward the window battery_heat_below_c < T < battery_cool_above_c".into()),
        );
    }
}
