//! The project's `vehicle.yaml`: the packaged Case A vehicle with one slot
//! switched to the project's component, as a small textual edit so the
//! rest of the file (and its units and comments) stays exactly Case A's.

use crate::error::AuthorError;
use crate::project::Slot;

/// Keys of a slot's section that only the native model reads; with
/// `model: wasm` the component's own parameters replace them, so they are
/// dropped rather than left to look as if they did something.
fn native_only_keys(slot: Slot) -> &'static [&'static str] {
    match slot {
        Slot::Battery => &[],
        Slot::Hvac => &["rated_power_kw", "cop_cooling", "cop_heating"],
        Slot::Motor => &["base_efficiency", "min_efficiency", "max_efficiency"],
    }
}

/// Case A (`case_a`, the packaged YAML) with `slot` served by
/// `out/<ident>.wasm`, relative to the vehicle file.
pub fn vehicle_yaml(case_a: &str, name: &str, slot: Slot, ident: &str) -> Result<String, AuthorError> {
    let broken = |what: &str| AuthorError::new(format!("the packaged Case A vehicle has no {what}; cannot write vehicle.yaml"));
    let lines: Vec<&str> = case_a.lines().collect();
    // The header comment is Case A's sources and estimates; ours replaces it.
    let body_start = lines.iter().position(|l| !(l.starts_with('#') || l.trim().is_empty())).ok_or_else(|| broken("body"))?;
    let body = &lines[body_start..];
    let section = slot.name();
    let (start, end) = section_range(body, section).ok_or_else(|| broken(&format!("`{section}:` section")))?;
    let (vstart, vend) = section_range(body, "vehicle").ok_or_else(|| broken("`vehicle:` section"))?;

    let mut out = header(name, slot, ident);
    let mut replaced_model = false;
    let mut renamed = false;
    for (i, line) in body.iter().enumerate() {
        let key = line.trim_start().split(':').next().unwrap_or("");
        let indented = line.starts_with(' ');
        if (start..end).contains(&i) && indented && key == "model" {
            out.push_str(&format!("  model: wasm\n  wasm_file: out/{ident}.wasm   # written by `vehron model build`\n"));
            out.push_str(&format!("  # params: {{ name: value }}   # the model's parameters: `vehron model inspect out/{ident}.wasm`\n"));
            replaced_model = true;
            continue;
        }
        if (start..end).contains(&i) && indented && native_only_keys(slot).contains(&key) {
            continue;
        }
        if (vstart..vend).contains(&i) && indented && key == "name" && !renamed {
            out.push_str(&format!("  name: \"Case A (compact fastback, 84 kWh) with the {name} {section} model\"\n"));
            renamed = true;
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    if !replaced_model {
        return Err(broken(&format!("`model:` key in `{section}:`")));
    }
    if !renamed {
        return Err(broken("`name:` key in `vehicle:`"));
    }
    Ok(out)
}

/// Lines `[start, end)` of the top-level section `name:` (its header line
/// and the indented or comment lines under it).
fn section_range(lines: &[&str], name: &str) -> Option<(usize, usize)> {
    let head = format!("{name}:");
    let start = lines.iter().position(|l| l.trim_end() == head)?;
    let len = lines[start + 1..].iter().position(|l| !(l.starts_with(' ') || l.starts_with('#') || l.trim().is_empty()));
    Some((start, len.map_or(lines.len(), |n| start + 1 + n)))
}

fn header(name: &str, slot: Slot, ident: &str) -> String {
    let s = slot.name();
    format!(
        "# The vehicle of model project {name} (written by `vehron model new`).\n\
         #\n\
         # It is VEHRON's packaged Case A vehicle, case_a_compact_fastback_84kwh\n\
         # (`vehron list-examples`; its own header gives every source and\n\
         # estimate), with the {s} slot served by this project's component\n\
         # out/{ident}.wasm. Build the component, then run the vehicle from the\n\
         # folder holding the project (or from inside it, as `vehicle.yaml`) on a\n\
         # testcase file or a packaged testcase (`vehron list-examples`):\n\
         #\n\
         #     vehron model build {name}\n\
         #     vehron run {name}/vehicle.yaml wltc_class3b\n\
         \n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE_A: &str = "# Case A\n# sources\n\nvehicle:\n  name: \"Compact\"\n  mass_kg: 1925.0\n\nbattery:\n  model: rint\n  capacity_kwh: 84.0\n\nmotor:\n  model: analytical   # the native one\n  peak_power_kw: 168.0\n  base_efficiency: 0.93\n  min_efficiency: 0.70\n  max_efficiency: 0.98\n  inverter_efficiency: 0.985\n\nhvac:\n  model: cabin_load\n  rated_power_kw: 5.0\n  cop_cooling: 2.5\n  cop_heating: 2.0\n  cabin_setpoint_c: 22.0\n\naux_loads:\n  adas_w: 60.0\n";

    #[test]
    fn only_the_chosen_slot_changes() {
        let y = vehicle_yaml(CASE_A, "my-battery", Slot::Battery, "my_battery").unwrap();
        assert!(y.contains("battery:\n  model: wasm\n  wasm_file: out/my_battery.wasm"), "{y}");
        assert!(y.contains("  model: analytical   # the native one\n"), "the motor stays native: {y}");
        assert!(y.contains("  model: cabin_load\n  rated_power_kw: 5.0\n"), "{y}");
        assert!(y.contains("  capacity_kwh: 84.0\n") && y.contains("aux_loads:\n  adas_w: 60.0\n"), "{y}");
        assert!(!y.contains("# sources"), "Case A's header is replaced: {y}");
        assert!(y.contains("vehron run my-battery/vehicle.yaml wltc_class3b"), "{y}");
        assert!(y.contains("name: \"Case A (compact fastback, 84 kWh) with the my-battery battery model\""), "{y}");
        assert_eq!(y.matches("model: wasm").count(), 1);
    }

    #[test]
    fn native_only_keys_of_the_slot_go() {
        let y = vehicle_yaml(CASE_A, "m", Slot::Motor, "m").unwrap();
        assert!(y.contains("motor:\n  model: wasm\n  wasm_file: out/m.wasm"), "{y}");
        assert!(!y.contains("base_efficiency") && !y.contains("min_efficiency") && !y.contains("max_efficiency"), "{y}");
        assert!(y.contains("  peak_power_kw: 168.0\n") && y.contains("  inverter_efficiency: 0.985\n"), "{y}");
        let y = vehicle_yaml(CASE_A, "h", Slot::Hvac, "h").unwrap();
        assert!(y.contains("hvac:\n  model: wasm\n  wasm_file: out/h.wasm"), "{y}");
        assert!(!y.contains("rated_power_kw") && !y.contains("cop_heating"), "{y}");
        assert!(y.contains("  cabin_setpoint_c: 22.0\n"), "the set-point goes to the component's setup: {y}");
    }

    #[test]
    fn a_case_a_without_the_section_is_an_error_not_a_silent_copy() {
        let e = vehicle_yaml("vehicle:\n  name: x\n", "m", Slot::Motor, "m").unwrap_err();
        assert!(e.message.contains("`motor:` section"), "{e}");
        let e = vehicle_yaml("vehicle:\n  name: x\nmotor:\n  peak_power_kw: 1\n", "m", Slot::Motor, "m").unwrap_err();
        assert!(e.message.contains("`model:` key"), "{e}");
    }
}
