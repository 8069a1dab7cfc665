//! How a run names its models (in errors and in the summary's module
//! list) and the warnings it ends with.

use crate::plan::Plan;
use crate::record::{Cumulative, ModuleRecord};
use vehron_core::*;
use vehron_models::motor_slot::NativeMotor;
use vehron_models::regen::Routing;

/// The motor slot, which steps every master step: the native twin held by
/// value, so its call inlines into the loop, or any other model through
/// its trait object. Both answer exactly as the model itself does.
// One per run, and the native twin is held inline on purpose: boxing it
// again would put the pointer chase back into every step.
#[allow(clippy::large_enum_variant)]
pub(crate) enum MotorSlot {
    Native(NativeMotor),
    Model(Box<dyn MotorModel>),
}

impl MotorSlot {
    pub fn new(model: Box<dyn MotorModel>) -> Self {
        let any: &dyn std::any::Any = &*model;
        if !any.is::<NativeMotor>() {
            return MotorSlot::Model(model);
        }
        let any: Box<dyn std::any::Any> = model;
        MotorSlot::Native(*any.downcast::<NativeMotor>().expect("checked to be the native motor just above"))
    }
}

impl MotorModel for MotorSlot {
    fn info(&self) -> &ModelInfo {
        match self {
            MotorSlot::Native(m) => m.info(),
            MotorSlot::Model(m) => m.info(),
        }
    }

    #[inline]
    fn step(&mut self, input: &MotorInput, channels: &mut [f64]) -> Result<MotorOutput, SlotError> {
        match self {
            MotorSlot::Native(m) => m.step(input, channels),
            MotorSlot::Model(m) => m.step(input, channels),
        }
    }

    fn captured_output(&self) -> Option<String> {
        match self {
            MotorSlot::Native(m) => m.captured_output(),
            MotorSlot::Model(m) => m.captured_output(),
        }
    }
}

pub(crate) fn cumulative(l: &EnergyLedger) -> Cumulative {
    Cumulative { drive_wh: l.drive_j / J_PER_WH, regen_wh: l.regen_j / J_PER_WH, hvac_wh: l.hvac_j / J_PER_WH, aux_wh: l.aux_j / J_PER_WH, net_wh: l.net_j() / J_PER_WH }
}

/// How a run error names a model: a component by its file too, so the
/// message says which input failed.
pub(crate) fn model_label(info: &ModelInfo) -> String {
    match &info.source {
        Some(src) => format!("`{}` {} ({})", info.name, info.version, src.path),
        None => format!("`{}` {}", info.name, info.version),
    }
}

/// A model built into this program.
pub(crate) fn native_info(name: &str) -> ModelInfo {
    ModelInfo { name: name.into(), version: env!("CARGO_PKG_VERSION").into(), kind: "native".into(), ..ModelInfo::default() }
}

/// The modules after the battery and HVAC slots, in the summary's order;
/// the motor slot's record comes from its model, like theirs.
pub(crate) fn builtin_modules(p: &Plan, motor: &ModelInfo, motor_output: Option<String>) -> Vec<ModuleRecord> {
    let record = |slot, info, rate_divisor| ModuleRecord { slot, info, rate_divisor, output: None };
    let mut v = vec![
        record("dynamics", native_info("longitudinal"), 1),
        record("reducer", native_info("fixed_ratio"), 1),
        ModuleRecord { slot: "motor", info: motor.clone(), rate_divisor: p.rates.motor.get(), output: motor_output },
        record("inverter", native_info("fixed_efficiency"), 1),
        record("regen", native_info(regen_model_name(p.regen.routing)), 1),
        record("aux_loads", native_info("dc_loads"), p.rates.aux.get()),
    ];
    if let Some(c) = &p.charger {
        let name = if c.params.supply.is_dc() { "dc_basic" } else { "ac_basic" };
        v.push(record("charger", native_info(name), 1));
    }
    v.push(record("battery_thermal", native_info("first_order"), p.rates.thermal.get()));
    v.push(record("motor_thermal", native_info("first_order"), p.rates.thermal.get()));
    v.push(record("coolant_loop", native_info("first_order"), p.rates.coolant.get()));
    v
}

/// The regen module's name in the summary: VEHRON's blend, or the blend
/// routed through the components (`motor.regen_path`).
fn regen_model_name(routing: Routing) -> &'static str {
    match routing {
        Routing::SingleFactor => "blended",
        Routing::Components => "blended_components",
    }
}

/// Simulated time for a message: at least one decimal, no float noise
/// (`49.0`, `1.4`, `0.05`).
pub(crate) fn seconds(t_s: f64) -> String {
    let s = format!("{t_s:.6}");
    let s = s.trim_end_matches('0');
    if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_string()
    }
}

/// Watt-hours for a warning: one decimal, in exponent form past 1e6 Wh
/// so a runaway figure cannot print as hundreds of digits.
fn wh(j: f64) -> String {
    let x = j / J_PER_WH;
    if x.abs() < 1e6 {
        format!("{x:.1}")
    } else {
        vehron_config::schema::compact(x)
    }
}

pub(crate) fn run_warnings(l: &EnergyLedger) -> Vec<String> {
    let mut w = Vec::new();
    if l.traction_short_s > 0.0 {
        w.push(format!(
            "the motor envelope could not follow the trace for {:.1} s: {} Wh of wheel traction were not delivered (the prescribed speed was kept)",
            l.traction_short_s,
            wh(l.traction_short_j)
        ));
    }
    if l.traction_limited_s > 0.0 {
        w.push(format!(
            "the battery's discharge limit cut traction for {:.1} s: {} Wh of wheel traction were not delivered (the prescribed speed was kept)",
            l.traction_limited_s,
            wh(l.traction_limited_j)
        ));
    }
    if l.overspeed_short_s > 0.0 {
        w.push(format!(
            "the trace ran the motor above its top speed (motor.max_speed_rpm) for {:.1} s, where its controller cuts torque: {} Wh of wheel traction were not delivered and any braking there went to the friction brakes (the prescribed speed was kept)",
            l.overspeed_short_s,
            wh(l.overspeed_short_j)
        ));
    }
    if l.regen_limited_j > 0.0 {
        w.push(format!("the battery's charge limit cut {} Wh of regen; that braking went to the friction brakes", wh(l.regen_limited_j)));
    }
    if l.charge_limited_j > 0.0 {
        w.push(format!("the battery's charge limit cut {} Wh of charger power", wh(l.charge_limited_j)));
    }
    if l.regen_refused_j > 0.0 {
        w.push(format!("the battery refused {} Wh of regen (full pack or charge-current limit); it is not booked as recovered", wh(l.regen_refused_j)));
    }
    if l.unserved_j > 0.0 {
        w.push(format!("the battery could not serve {} Wh of demand (empty pack or discharge limit)", wh(l.unserved_j)));
    }
    w
}

#[cfg(test)]
mod tests {
    #[test]
    fn seconds_read_plainly() {
        assert_eq!(super::seconds(49.0), "49.0");
        assert_eq!(super::seconds(14.0 * 0.1), "1.4");
        assert_eq!(super::seconds(0.05), "0.05");
    }
}
