//! The native motors behind the motor slot: [`MotorParams`] (analytical
//! or efficiency map, plus the inverter) wrapped as a [`MotorModel`], so
//! the engine calls the native twin exactly as it would a component.
//!
//! The twin reports what [`MotorParams::step`] computes, field for field,
//! so a run through the slot is bit-identical to the direct call. While
//! generating it also states the DC power fed back (`mech · η · η_inv`,
//! negative) and the inverter's share of the loss; the engine records
//! them, but braking energy still flows through the regen blend.

use crate::motor::MotorParams;
use vehron_core::{ModelInfo, MotorInput, MotorModel, MotorOutput, SlotError};

/// A native motor and inverter in the motor slot.
#[derive(Debug, Clone)]
pub struct NativeMotor {
    info: ModelInfo,
    params: MotorParams,
}

impl NativeMotor {
    /// `analytical` or `efficiency_map`, after the parameters' map.
    pub fn new(params: MotorParams) -> Self {
        let name = if params.map.is_some() { "efficiency_map" } else { "analytical" };
        // No description: the summary records this motor as it did before
        // the slot existed, byte for byte.
        let info = ModelInfo { name: name.into(), version: env!("CARGO_PKG_VERSION").into(), kind: "native".into(), ..ModelInfo::default() };
        Self { info, params }
    }

    pub fn params(&self) -> &MotorParams {
        &self.params
    }
}

impl MotorModel for NativeMotor {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    #[inline]
    fn step(&mut self, input: &MotorInput, _channels: &mut [f64]) -> Result<MotorOutput, SlotError> {
        let p = &self.params;
        let m = p.step(input.torque_request_nm, input.speed_rads);
        let (dc_power_w, inverter_loss_w) = if m.mech_power_w > 0.0 {
            (m.dc_power_w, m.inverter_loss_w)
        } else {
            let fed_back_w = -m.mech_power_w * m.efficiency * p.inverter_efficiency;
            (-fed_back_w, fed_back_w * (1.0 - p.inverter_efficiency) / p.inverter_efficiency)
        };
        Ok(MotorOutput {
            torque_nm: m.torque_nm,
            efficiency: m.efficiency,
            dc_power_w,
            motor_loss_w: m.motor_loss_w,
            inverter_loss_w,
            max_motoring_torque_nm: p.torque_limit_nm(m.speed_rads, false),
            max_generating_torque_nm: p.torque_limit_nm(m.speed_rads, true),
        })
    }
}
