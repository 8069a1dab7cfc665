//! `{{name}}`: a one-node cabin with a thermostatic heater and cooler, for
//! VEHRON's HVAC slot.
//!
//! The cabin air and interior are one heat capacity C exchanging heat with
//! the ambient through UA, plus the occupants' sensible heat:
//!
//! ```text
//! Q_pass = UA·(T_amb − T_cab) + N·occupant_heat_w
//! T_cab' = T_cab + (Q_pass + Q_hvac)·dt / C
//! ```
//!
//! The thermostat heats at `heater_capacity_w` when the cabin falls below
//! `setpoint − deadband_k` and stops at the setpoint; it cools at
//! `cooler_capacity_w` above `setpoint + deadband_k`, likewise. The
//! electrical power is |Q_hvac| / COP (`heating_cop` or `cooling_cop`).
//!
//! Signs: thermal power + heating, − cooling. Units: SI.
//! Edit `describe` for the parameters and channels, `init` and `step` for
//! the physics; `cargo test` runs the tests at the end of this file.

use vehron_guest::{ChannelSpec, Hvac, HvacInput, HvacOutput, HvacSetup, ModelInfo, ParamSpec, Params, Provenance};

/// What the thermostat is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Off,
    Heating,
    Cooling,
}

/// The cabin and its thermostat between calls.
pub struct Cabin {
    heat_capacity_j_per_k: f64,
    ua_w_per_k: f64,
    occupant_heat_w: f64,
    heater_capacity_w: f64,
    cooler_capacity_w: f64,
    heating_cop: f64,
    cooling_cop: f64,
    deadband_k: f64,
    mode: Mode,
}

impl Cabin {
    /// The thermostat's next mode at cabin temperature `cabin_k`.
    fn next_mode(&self, cabin_k: f64, setpoint_k: f64) -> Mode {
        match self.mode {
            _ if cabin_k < setpoint_k - self.deadband_k => Mode::Heating,
            _ if cabin_k > setpoint_k + self.deadband_k => Mode::Cooling,
            Mode::Heating if cabin_k < setpoint_k => Mode::Heating,
            Mode::Cooling if cabin_k > setpoint_k => Mode::Cooling,
            _ => Mode::Off,
        }
    }
}

const PARAMS: [(&str, &str, f64, &str); 8] = [
    ("heat_capacity_j_per_k", "J/K", 80_000.0, "Heat capacity of the cabin air and interior."),
    ("ua_w_per_k", "W/K", 60.0, "Heat conductance from the cabin to the ambient."),
    ("occupant_heat_w", "W", 100.0, "Sensible heat of one occupant."),
    ("heater_capacity_w", "W", 5_000.0, "Heat delivered while heating."),
    ("cooler_capacity_w", "W", 4_000.0, "Heat removed while cooling."),
    ("heating_cop", "1", 2.0, "Heat delivered per unit of electrical power while heating."),
    ("cooling_cop", "1", 2.5, "Heat removed per unit of electrical power while cooling."),
    ("deadband_k", "K", 1.0, "Heating starts this far below the setpoint, cooling this far above."),
];

impl Hvac for Cabin {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "{{name}}".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "One-node cabin with a thermostatic heater and cooler of fixed capacity and COP.".into(),
            provenance: Provenance { author: "the {{name}} authors".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: PARAMS.iter().map(|(n, u, d, text)| ParamSpec::scalar(n, u, *d, text)).collect(),
            channels: vec![ChannelSpec::new("mode", "1")],
        }
    }

    fn init(setup: &HvacSetup, params: &Params) -> Result<Self, String> {
        if !(setup.dt_s > 0.0 && setup.cabin_temp_init_k > 0.0) {
            return Err("setup dt-s and cabin-temp-init-k must be > 0".into());
        }
        for (name, ..) in PARAMS {
            let v = params.scalar(name);
            let allowed_zero = name == "occupant_heat_w" || name == "deadband_k";
            if v < 0.0 || (v == 0.0 && !allowed_zero) {
                return Err(format!("parameter '{name}' must be > 0, got {v}"));
            }
        }
        Ok(Cabin {
            heat_capacity_j_per_k: params.scalar("heat_capacity_j_per_k"),
            ua_w_per_k: params.scalar("ua_w_per_k"),
            occupant_heat_w: params.scalar("occupant_heat_w"),
            heater_capacity_w: params.scalar("heater_capacity_w"),
            cooler_capacity_w: params.scalar("cooler_capacity_w"),
            heating_cop: params.scalar("heating_cop"),
            cooling_cop: params.scalar("cooling_cop"),
            deadband_k: params.scalar("deadband_k"),
            mode: Mode::Off,
        })
    }

    fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, String> {
        if !(input.dt_s > 0.0 && input.cabin_temp_k.is_finite() && input.ambient_temp_k.is_finite()) {
            return Err(format!("need dt-s > 0 and finite temperatures, got {} s", input.dt_s));
        }
        self.mode = self.next_mode(input.cabin_temp_k, input.setpoint_k);
        let (thermal_power_w, electrical_power_w, mode) = match self.mode {
            Mode::Off => (0.0, 0.0, 0.0),
            Mode::Heating => (self.heater_capacity_w, self.heater_capacity_w / self.heating_cop, 1.0),
            Mode::Cooling => (-self.cooler_capacity_w, self.cooler_capacity_w / self.cooling_cop, -1.0),
        };
        let passive_w = self.ua_w_per_k * (input.ambient_temp_k - input.cabin_temp_k) + f64::from(input.occupants) * self.occupant_heat_w;
        let cabin_temp_k = input.cabin_temp_k + (passive_w + thermal_power_w) * input.dt_s / self.heat_capacity_j_per_k;
        Ok(HvacOutput { electrical_power_w, thermal_power_w, cabin_temp_k, channels: vec![mode] })
    }
}

vehron_guest::export_hvac!(Cabin);

#[cfg(test)]
mod tests {
    use super::*;

    const C0: f64 = 273.15;

    fn cabin() -> Cabin {
        let setup = HvacSetup { cabin_temp_init_k: 20.0 + C0, setpoint_k: 22.0 + C0, ambient_temp_k: C0, dt_s: 2.0 };
        Cabin::init(&setup, &Params::scalars(&Cabin::describe().params, &[]).unwrap()).unwrap()
    }

    fn input(ambient_c: f64, cabin_c: f64, occupants: u32) -> HvacInput {
        HvacInput { dt_s: 2.0, ambient_temp_k: ambient_c + C0, cabin_temp_k: cabin_c + C0, vehicle_speed_m_per_s: 10.0, solar_irradiance_w_per_m2: 0.0, occupants, setpoint_k: 22.0 + C0 }
    }

    #[test]
    fn the_cabin_energy_balances() {
        let mut c = cabin();
        for (ambient, cabin, n) in [(-10.0, 15.0, 1), (35.0, 30.0, 3), (22.0, 22.0, 0)] {
            let i = input(ambient, cabin, n);
            let o = c.step(&i).unwrap();
            let passive_w = 60.0 * (ambient - cabin) + f64::from(n) * 100.0;
            let stored_j = 80_000.0 * (o.cabin_temp_k - i.cabin_temp_k);
            assert!((stored_j - (passive_w + o.thermal_power_w) * 2.0).abs() < 1e-6, "{ambient} {cabin}");
        }
    }

    #[test]
    fn cold_cabin_heats_at_capacity_with_its_cop() {
        let o = cabin().step(&input(-10.0, 15.0, 1)).unwrap();
        assert_eq!((o.thermal_power_w, o.electrical_power_w, o.channels[0]), (5_000.0, 2_500.0, 1.0));
        let o = cabin().step(&input(35.0, 30.0, 1)).unwrap();
        assert_eq!((o.thermal_power_w, o.electrical_power_w, o.channels[0]), (-4_000.0, 1_600.0, -1.0));
    }

    #[test]
    fn the_thermostat_holds_its_mode_inside_the_deadband() {
        let mut c = cabin();
        assert_eq!(c.step(&input(0.0, 20.0, 1)).unwrap().channels[0], 1.0);
        // 21.5 °C is inside the band: still heating until the setpoint.
        assert_eq!(c.step(&input(0.0, 21.5, 1)).unwrap().channels[0], 1.0);
        assert_eq!(c.step(&input(0.0, 22.0, 1)).unwrap().channels[0], 0.0);
        // From off, 21.5 °C does not start the heater.
        assert_eq!(c.step(&input(0.0, 21.5, 1)).unwrap().channels[0], 0.0);
    }

    #[test]
    fn a_cabin_left_alone_relaxes_towards_the_ambient_in_closed_form() {
        let mut c = cabin();
        // Inside the band with nobody aboard: only conduction, dT = UA (Ta - T) dt / C.
        let o = c.step(&input(21.0, 22.5, 0)).unwrap();
        assert!((o.cabin_temp_k - (22.5 + C0 + 60.0 * (21.0 - 22.5) * 2.0 / 80_000.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let specs = Cabin::describe().params;
        assert!(Params::scalars(&specs, &[("cop", 3.0)]).unwrap_err().contains("unknown parameter 'cop'"));
        let setup = HvacSetup { cabin_temp_init_k: 293.0, setpoint_k: 295.0, ambient_temp_k: 273.0, dt_s: 2.0 };
        let p = Params::scalars(&specs, &[("heating_cop", 0.0)]).unwrap();
        assert!(Cabin::init(&setup, &p).err().unwrap().contains("heating_cop"));
    }
}
