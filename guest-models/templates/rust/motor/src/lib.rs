//! `{{name}}`: a traction motor and its inverter for VEHRON's motor slot.
//!
//! - Envelope: the setup's peak torque up to the base speed, then its peak
//!   power (constant power); the same with the regen torque and power
//!   while generating. A request beyond the envelope is cut to it.
//! - Motor efficiency, analytical and clipped to [`min_efficiency`, 1]:
//!   η = peak_efficiency − part_load_penalty·(1 − |T|/T_peak)² − speed_penalty·ω/ω_max
//! - Inverter: the setup's efficiency η_inv. Motoring draws
//!   P_dc = T·ω / (η·η_inv); generating feeds back |T·ω|·η·η_inv.
//!
//! Signs: torque and DC power + motoring, − generating. Units: SI.
//! Edit `describe` for the parameters and channels, `init` and `step` for
//! the physics; `cargo test` runs the tests at the end of this file.

use vehron_guest::{ChannelSpec, ModelInfo, Motor, MotorInput, MotorOutput, MotorSetup, ParamSpec, Params, Provenance};

/// The rating and the efficiency parameters.
pub struct Drive {
    setup: MotorSetup,
    peak_efficiency: f64,
    part_load_penalty: f64,
    speed_penalty: f64,
    min_efficiency: f64,
}

impl Drive {
    /// The largest torque at speed `w` (rad/s), motoring or generating.
    pub fn torque_limit_nm(&self, w: f64, generating: bool) -> f64 {
        let s = &self.setup;
        let (torque_nm, power_w) = if generating { (s.max_regen_torque_nm, s.max_regen_power_w) } else { (s.peak_torque_nm, s.peak_power_w) };
        if w <= s.base_speed_rad_per_s { torque_nm } else { torque_nm.min(power_w / w) }
    }

    /// The motor's efficiency at `torque_nm` and `w`.
    pub fn efficiency(&self, torque_nm: f64, w: f64) -> f64 {
        let load = (torque_nm.abs() / self.setup.peak_torque_nm).min(1.0);
        let speed = (w / self.setup.max_speed_rad_per_s).min(1.0);
        let eta = self.peak_efficiency - self.part_load_penalty * (1.0 - load).powi(2) - self.speed_penalty * speed;
        eta.clamp(self.min_efficiency, 1.0)
    }
}

impl Motor for Drive {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "{{name}}".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Constant-torque / constant-power motor with an analytical efficiency and the setup's inverter.".into(),
            provenance: Provenance { author: "the {{name}} authors".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: vec![
                ParamSpec::scalar("peak_efficiency", "1", 0.95, "Motor efficiency at peak torque and standstill."),
                ParamSpec::scalar("part_load_penalty", "1", 0.08, "Efficiency lost at zero torque (quadratic in the torque deficit)."),
                ParamSpec::scalar("speed_penalty", "1", 0.03, "Efficiency lost at the maximum speed (linear in speed)."),
                ParamSpec::scalar("min_efficiency", "1", 0.60, "Lower clip of the motor efficiency."),
            ],
            channels: vec![ChannelSpec::new("shaft_power", "W")],
        }
    }

    fn init(setup: &MotorSetup, params: &Params) -> Result<Self, String> {
        let inv = setup.inverter_efficiency;
        if !(inv > 0.0 && inv <= 1.0 && setup.peak_torque_nm > 0.0 && setup.max_speed_rad_per_s > 0.0) {
            return Err("setup inverter-efficiency must be in (0, 1], peak-torque-nm and max-speed-rad-per-s > 0".into());
        }
        let drive = Drive {
            setup: *setup,
            peak_efficiency: params.scalar("peak_efficiency"),
            part_load_penalty: params.scalar("part_load_penalty"),
            speed_penalty: params.scalar("speed_penalty"),
            min_efficiency: params.scalar("min_efficiency"),
        };
        if !(drive.min_efficiency > 0.0 && drive.min_efficiency <= drive.peak_efficiency && drive.peak_efficiency <= 1.0) {
            return Err(format!("need 0 < min_efficiency <= peak_efficiency <= 1, got {} and {}", drive.min_efficiency, drive.peak_efficiency));
        }
        if drive.part_load_penalty < 0.0 || drive.speed_penalty < 0.0 {
            return Err("part_load_penalty and speed_penalty must be >= 0".into());
        }
        Ok(drive)
    }

    fn step(&mut self, input: &MotorInput) -> Result<MotorOutput, String> {
        if !(input.torque_request_nm.is_finite() && input.shaft_speed_rad_per_s.is_finite()) {
            return Err("torque-request-nm and shaft-speed-rad-per-s must be finite".into());
        }
        let w = input.shaft_speed_rad_per_s.clamp(0.0, self.setup.max_speed_rad_per_s);
        let generating = input.torque_request_nm < 0.0;
        let limit_nm = self.torque_limit_nm(w, generating);
        let torque_nm = input.torque_request_nm.clamp(-limit_nm, limit_nm);
        let eta = self.efficiency(torque_nm, w);
        let inv = self.setup.inverter_efficiency;
        let shaft_w = torque_nm * w;
        let (dc_power_w, motor_loss_power_w, inverter_loss_power_w) = if shaft_w >= 0.0 {
            let electrical_w = shaft_w / eta;
            (electrical_w / inv, electrical_w - shaft_w, electrical_w / inv - electrical_w)
        } else {
            let electrical_w = -shaft_w * eta;
            (-electrical_w * inv, -shaft_w - electrical_w, electrical_w * (1.0 - inv))
        };
        Ok(MotorOutput {
            torque_nm,
            efficiency: eta,
            dc_power_w,
            motor_loss_power_w,
            inverter_loss_power_w,
            max_motoring_torque_nm: self.torque_limit_nm(w, false),
            max_generating_torque_nm: self.torque_limit_nm(w, true),
            channels: vec![shaft_w],
        })
    }
}

vehron_guest::export_motor!(Drive);

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> MotorSetup {
        MotorSetup {
            peak_power_w: 150e3,
            peak_torque_nm: 300.0,
            max_speed_rad_per_s: 1500.0,
            base_speed_rad_per_s: 500.0,
            max_regen_power_w: 100e3,
            max_regen_torque_nm: 250.0,
            inverter_efficiency: 0.97,
            ambient_temp_k: 298.15,
            dt_s: 0.1,
        }
    }

    fn drive() -> Drive {
        Drive::init(&setup(), &Params::scalars(&Drive::describe().params, &[]).unwrap()).unwrap()
    }

    fn ask(d: &mut Drive, torque_nm: f64, w: f64) -> MotorOutput {
        let input = MotorInput { dt_s: 0.1, shaft_speed_rad_per_s: w, torque_request_nm: torque_nm, dc_bus_voltage_v: 400.0, motor_temp_k: 330.0, coolant_temp_k: 320.0, ambient_temp_k: 298.15 };
        d.step(&input).unwrap()
    }

    #[test]
    fn the_envelope_is_constant_torque_then_constant_power() {
        let d = drive();
        assert_eq!(d.torque_limit_nm(100.0, false), 300.0);
        assert_eq!(d.torque_limit_nm(1000.0, false), 150.0);
        assert_eq!(d.torque_limit_nm(1000.0, true), 100.0);
        let o = ask(&mut drive(), 400.0, 1000.0);
        assert_eq!((o.torque_nm, o.max_motoring_torque_nm), (150.0, 150.0));
    }

    #[test]
    fn power_balances_in_both_quadrants() {
        let mut d = drive();
        for (t, w) in [(120.0, 300.0), (-80.0, 600.0), (0.0, 200.0)] {
            let o = ask(&mut d, t, w);
            let shaft_w = o.torque_nm * w;
            assert!((o.dc_power_w - shaft_w - o.motor_loss_power_w - o.inverter_loss_power_w).abs() < 1e-6, "{t} at {w}");
            assert!(o.motor_loss_power_w >= 0.0 && o.inverter_loss_power_w >= 0.0);
            assert_eq!(o.channels, vec![shaft_w]);
        }
    }

    #[test]
    fn the_efficiency_matches_its_closed_form() {
        let o = ask(&mut drive(), 150.0, 600.0);
        // 0.95 - 0.08 (1 - 0.5)² - 0.03 × 0.4 = 0.918
        assert!((o.efficiency - 0.918).abs() < 1e-12);
        assert!((o.dc_power_w - 150.0 * 600.0 / (0.918 * 0.97)).abs() < 1e-6);
        let o = ask(&mut drive(), -150.0, 600.0);
        assert!((o.dc_power_w + 150.0 * 600.0 * 0.918 * 0.97).abs() < 1e-6);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let specs = Drive::describe().params;
        assert!(Params::scalars(&specs, &[("eta", 0.9)]).unwrap_err().contains("unknown parameter 'eta'"));
        let p = Params::scalars(&specs, &[("min_efficiency", 0.99)]).unwrap();
        assert!(Drive::init(&setup(), &p).is_err());
    }
}
