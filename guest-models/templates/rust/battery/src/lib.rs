//! `{{name}}`: a Rint battery pack for VEHRON's battery slot.
//!
//! The pack is an open-circuit voltage behind one resistance:
//!
//! - OCV linear in SoC, from `ocv_empty_ratio × V_nom` at SoC 0 to
//!   `ocv_full_ratio × V_nom` at SoC 1 (`V_nom`: the vehicle's nominal voltage);
//! - R = the vehicle's internal resistance + `contact_resistance_ohm`;
//! - the current for a terminal power P solves P = (OCV − R·I)·I
//!   (`vehron_guest::current_for_power`), then is clamped to the current
//!   limits and to what the SoC window leaves for this step;
//! - the limits for the next window come from the same circuit
//!   (`vehron_guest::power_limits`), so any demand within them is delivered.
//!
//! Signs: current and power + discharge, − charge. Units: SI.
//! Edit `describe` for the parameters and channels, `init` and `step` for
//! the physics; `cargo test` runs the tests at the end of this file.

use vehron_guest::{Battery, BatteryInput, BatteryLimits, BatterySetup, BatteryState, ChannelSpec, LimitWindow, ModelInfo, ParamSpec, Params, Provenance, current_for_power, power_limits};

/// The pack between calls.
pub struct RintPack {
    setup: BatterySetup,
    ocv_empty_v: f64,
    ocv_full_v: f64,
    r_ohm: f64,
    soc: f64,
}

impl RintPack {
    /// Open-circuit voltage at `soc` (clamped to [0, 1]).
    pub fn ocv_v(&self, soc: f64) -> f64 {
        self.ocv_empty_v + (self.ocv_full_v - self.ocv_empty_v) * soc.clamp(0.0, 1.0)
    }

    /// What the pack can give and take over the next window from its
    /// present SoC.
    fn limits(&self) -> BatteryLimits {
        let s = &self.setup;
        let window = LimitWindow {
            max_discharge_current_a: s.max_discharge_current_a,
            max_charge_current_a: s.max_charge_current_a,
            min_terminal_voltage_v: None,
            max_terminal_voltage_v: None,
            soc: self.soc,
            soc_min: s.soc_min,
            soc_max: s.soc_max,
            capacity_ah: s.capacity_ah,
            dt_s: s.dt_s,
        };
        let l = power_limits(self.ocv_v(self.soc), self.r_ohm, &window);
        BatteryLimits { max_discharge_power_w: l.max_discharge_power_w, max_charge_power_w: l.max_charge_power_w }
    }
}

impl Battery for RintPack {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "{{name}}".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Rint pack: OCV linear in SoC, one series resistance.".into(),
            provenance: Provenance { author: "the {{name}} authors".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: vec![
                ParamSpec::scalar("ocv_empty_ratio", "1", 0.90, "OCV at SoC 0 as a fraction of the nominal voltage."),
                ParamSpec::scalar("ocv_full_ratio", "1", 1.08, "OCV at SoC 1 as a fraction of the nominal voltage."),
                ParamSpec::scalar("contact_resistance_ohm", "ohm", 0.0, "Resistance added to the vehicle's internal resistance (busbars, contactors)."),
            ],
            channels: vec![ChannelSpec::new("ocv_drop_v", "V")],
        }
    }

    fn init(setup: &BatterySetup, params: &Params) -> Result<(Self, BatteryState), String> {
        if !(setup.capacity_ah > 0.0 && setup.nominal_voltage_v > 0.0 && setup.dt_s > 0.0) {
            return Err("setup capacity-ah, nominal-voltage-v and dt-s must be > 0".into());
        }
        let (empty, full) = (params.scalar("ocv_empty_ratio"), params.scalar("ocv_full_ratio"));
        if !(empty > 0.0 && full > empty) {
            return Err(format!("need 0 < ocv_empty_ratio < ocv_full_ratio, got {empty} and {full}"));
        }
        let r_ohm = setup.internal_resistance_ohm + params.scalar("contact_resistance_ohm");
        // NaN fails this test too.
        if r_ohm.is_nan() || r_ohm <= 0.0 {
            return Err(format!("the pack resistance must be > 0, got {r_ohm} ohm"));
        }
        let pack = RintPack { setup: *setup, ocv_empty_v: empty * setup.nominal_voltage_v, ocv_full_v: full * setup.nominal_voltage_v, r_ohm, soc: setup.soc_init };
        let ocv_v = pack.ocv_v(pack.soc);
        let rest = BatteryState { terminal_voltage_v: ocv_v, soc: pack.soc, ocv_v, limits: pack.limits(), heat_power_w: Some(0.0), channels: vec![0.0], ..BatteryState::default() };
        Ok((pack, rest))
    }

    fn step(&mut self, input: &BatteryInput) -> Result<BatteryState, String> {
        if !(input.dt_s > 0.0 && input.power_demand_w.is_finite()) {
            return Err(format!("need dt-s > 0 and a finite power demand, got {} s and {} W", input.dt_s, input.power_demand_w));
        }
        let s = self.setup;
        let q_as = s.capacity_ah * 3600.0;
        let ocv_v = self.ocv_v(self.soc);
        let current_a = current_for_power(ocv_v, self.r_ohm, input.power_demand_w)
            .clamp(-s.max_charge_current_a, s.max_discharge_current_a)
            .min(((self.soc - s.soc_min) * q_as / input.dt_s).max(0.0))
            .max(((self.soc - s.soc_max) * q_as / input.dt_s).min(0.0));
        let drop_v = self.r_ohm * current_a;
        let loss_power_w = drop_v * current_a;
        self.soc = (self.soc - current_a * input.dt_s / q_as).clamp(0.0, 1.0);
        Ok(BatteryState { current_a, terminal_voltage_v: ocv_v - drop_v, soc: self.soc, ocv_v, loss_power_w, limits: self.limits(), heat_power_w: Some(loss_power_w), channels: vec![drop_v] })
    }
}

vehron_guest::export_battery!(RintPack);

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> BatterySetup {
        BatterySetup {
            capacity_ah: 200.0,
            nominal_voltage_v: 400.0,
            internal_resistance_ohm: 0.08,
            soc_init: 0.5,
            soc_min: 0.05,
            soc_max: 0.95,
            max_charge_current_a: 250.0,
            max_discharge_current_a: 500.0,
            ambient_temp_k: 298.15,
            dt_s: 1.0,
        }
    }

    fn pack() -> (RintPack, BatteryState) {
        RintPack::init(&setup(), &Params::scalars(&RintPack::describe().params, &[]).unwrap()).unwrap()
    }

    fn ask(pack: &mut RintPack, power_w: f64) -> BatteryState {
        let input = BatteryInput { dt_s: 1.0, power_demand_w: power_w, ambient_temp_k: 298.15, pack_temp_k: 298.15, plugged_in: false };
        pack.step(&input).unwrap()
    }

    #[test]
    fn the_current_solves_the_quadratic_in_closed_form() {
        let (mut p, rest) = pack();
        // OCV at SoC 0.5: 400 × (0.90 + 0.18 × 0.5) = 396 V.
        assert!((rest.ocv_v - 396.0).abs() < 1e-9);
        let s = ask(&mut p, 30e3);
        let expected_a = (396.0 - (396.0f64 * 396.0 - 4.0 * 0.08 * 30e3).sqrt()) / (2.0 * 0.08);
        assert!((s.current_a - expected_a).abs() < 1e-9, "{} vs {expected_a}", s.current_a);
        assert!((s.channels[0] - 0.08 * expected_a).abs() < 1e-9);
    }

    #[test]
    fn energy_balances_both_ways() {
        let (mut p, _) = pack();
        for demand_w in [40e3, -25e3, 0.0] {
            let s = ask(&mut p, demand_w);
            let terminal_w = s.terminal_voltage_v * s.current_a;
            assert!((terminal_w - demand_w).abs() < 1e-6, "{terminal_w} vs {demand_w}");
            assert!((s.ocv_v * s.current_a - terminal_w - s.loss_power_w).abs() < 1e-6);
            assert!(s.loss_power_w >= 0.0);
        }
    }

    #[test]
    fn the_stated_limits_are_delivered_and_bound_the_current() {
        let (mut p, rest) = pack();
        let s = ask(&mut p, rest.limits.max_discharge_power_w);
        assert!((s.current_a - 500.0).abs() < 1e-6, "at the limit the current is the 500 A limit: {}", s.current_a);
        let s = ask(&mut p, 10.0 * s.limits.max_discharge_power_w);
        assert!(s.current_a <= 500.0 + 1e-9);
        let s = ask(&mut p, -s.limits.max_charge_power_w);
        assert!((s.current_a + 250.0).abs() < 1e-6, "{}", s.current_a);
    }

    #[test]
    fn the_soc_window_is_never_crossed() {
        let (mut p, _) = pack();
        p.soc = 0.0501;
        let s = ask(&mut p, 100e3);
        assert!((s.soc - 0.05).abs() < 1e-12, "{}", s.soc);
        assert_eq!(s.limits.max_discharge_power_w, 0.0);
        assert_eq!(ask(&mut p, 100e3).current_a, 0.0);
    }

    #[test]
    fn unknown_and_inconsistent_parameters_are_refused() {
        let specs = RintPack::describe().params;
        let e = Params::scalars(&specs, &[("r_ohm", 0.1)]).unwrap_err();
        assert!(e.contains("unknown parameter 'r_ohm'"), "{e}");
        let params = Params::scalars(&specs, &[("ocv_full_ratio", 0.5)]).unwrap();
        assert!(RintPack::init(&setup(), &params).is_err());
    }
}
