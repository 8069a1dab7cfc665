//! The native motors behind the motor slot: [`MotorParams`] (analytical
//! or efficiency map, plus the inverter) wrapped as a [`MotorModel`], so
//! the engine calls the native twin exactly as it would a component.
//!
//! The twin reports what [`MotorParams::step`] computes, field for field,
//! so a run through the slot is bit-identical to the direct call. While
//! generating it also states the DC power fed back (`mech · η · η_inv`,
//! negative) and the inverter's share of the loss; the engine records
//! them, but braking energy still flows through the regen blend.
//!
//! With a [`MotorDerate`] the motoring envelope falls with the winding
//! temperature the engine passes in (`motor_temp_k`): the request is
//! clamped to the derated limit before the motor sees it, so the torque
//! withheld shows up in the engine's traction-shortfall books, and the
//! stated motoring limit is the derated one. The twin then also reports
//! two channels, the derate fraction and the derated limit.

use crate::motor::{MotorCore, MotorOut, MotorParams};
use crate::motor_derate::MotorDerate;
use vehron_core::lanes::Real;
use vehron_core::{ChannelSpec, ModelInfo, MotorInput, MotorModel, MotorOutput, SlotError};

/// A native motor and inverter in the motor slot.
#[derive(Debug, Clone)]
pub struct NativeMotor {
    info: ModelInfo,
    params: MotorParams,
    derate: Option<MotorDerate>,
}

impl NativeMotor {
    /// `analytical` or `efficiency_map`, after the parameters' map.
    pub fn new(params: MotorParams) -> Self {
        let name = if params.map.is_some() { "efficiency_map" } else { "analytical" };
        // No description: the summary records this motor as it did before
        // the slot existed, byte for byte.
        let info = ModelInfo { name: name.into(), version: env!("CARGO_PKG_VERSION").into(), kind: "native".into(), ..ModelInfo::default() };
        Self { info, params, derate: None }
    }

    /// The same motor with its motoring envelope derated as the winding
    /// warms; declares the `derate` and `derated_torque_limit_nm` channels.
    pub fn with_derate(mut self, derate: MotorDerate) -> Self {
        self.info.channels = vec![ChannelSpec::new("derate", "1"), ChannelSpec::new("derated_torque_limit", "nm")];
        self.derate = Some(derate);
        self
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
    fn step(&mut self, input: &MotorInput, channels: &mut [f64]) -> Result<MotorOutput, SlotError> {
        Ok(self.output(input, channels))
    }
}

impl NativeMotor {
    /// What [`MotorModel::step`] returns; a native motor never fails, so
    /// the engine can take the output without a `Result` around it.
    #[inline(always)]
    pub fn output(&self, input: &MotorInput, channels: &mut [f64]) -> MotorOutput {
        let p = &self.params;
        let mut request_nm = input.torque_request_nm;
        let mut motoring_limit_nm = None;
        if let Some(d) = &self.derate {
            let w = input.speed_rads.clamp(0.0, p.max_speed_rads);
            let limit_nm = d.limit_nm(p.torque_limit_nm(w, false), w, input.motor_temp_k);
            if let [fraction, limit] = channels {
                (*fraction, *limit) = (d.fraction(input.motor_temp_k), limit_nm);
            }
            request_nm = request_nm.min(limit_nm);
            motoring_limit_nm = Some(limit_nm);
        }
        let m = p.step(request_nm, input.speed_rads);
        let o = twin_output(&p.core(), &m, motoring_limit_nm);
        MotorOutput {
            torque_nm: o.torque_nm,
            efficiency: o.efficiency,
            dc_power_w: o.dc_power_w,
            motor_loss_w: o.motor_loss_w,
            inverter_loss_w: o.inverter_loss_w,
            max_motoring_torque_nm: o.max_motoring_torque_nm,
            max_generating_torque_nm: o.max_generating_torque_nm,
        }
    }

    /// The thermal derating of the motoring envelope, if any.
    pub fn derate(&self) -> Option<&MotorDerate> {
        self.derate.as_ref()
    }
}

/// What the twin states for a motor step: [`MotorOutput`]'s fields, for
/// one case (`f64`) or lanes of cases.
#[derive(Clone, Copy)]
pub struct TwinOutput<T> {
    pub torque_nm: T,
    pub efficiency: T,
    pub dc_power_w: T,
    pub motor_loss_w: T,
    pub inverter_loss_w: T,
    pub max_motoring_torque_nm: T,
    pub max_generating_torque_nm: T,
}

/// The twin's output for the motor step `m` of `core`: while generating
/// the DC power fed back (`mech · η · η_inv`, negative) and the
/// inverter's share of the loss; the stated motoring limit is
/// `motoring_limit_nm` where derated, else the envelope's.
#[inline(always)]
pub fn twin_output<T: Real>(core: &MotorCore<T>, m: &MotorOut<T>, motoring_limit_nm: Option<T>) -> TwinOutput<T> {
    let inv = core.inverter_efficiency;
    let fed_back_w = -m.mech_power_w * m.efficiency * inv;
    let motoring = m.mech_power_w.gt(T::splat(0.0));
    TwinOutput {
        torque_nm: m.torque_nm,
        efficiency: m.efficiency,
        dc_power_w: T::select(motoring, m.dc_power_w, -fed_back_w),
        motor_loss_w: m.motor_loss_w,
        inverter_loss_w: T::select(motoring, m.inverter_loss_w, fed_back_w * (T::splat(1.0) - inv) / inv),
        max_motoring_torque_nm: motoring_limit_nm.unwrap_or_else(|| core.torque_limit_nm(m.speed_rads, T::splat_mask(false))),
        max_generating_torque_nm: core.torque_limit_nm(m.speed_rads, T::splat_mask(true)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::EfficiencyMap;
    use vehron_core::RPM_TO_RADS;

    fn params(map: bool) -> MotorParams {
        let max = 14_000.0 * RPM_TO_RADS;
        let map = map.then(|| {
            let (speeds, torques) = (vec![0.0, 400.0, max], vec![0.0, 150.0, 320.0]);
            let efficiency = speeds.iter().flat_map(|s| torques.iter().map(move |t| 0.8 + 1e-4 * s + 1e-4 * t)).collect();
            EfficiencyMap { speeds_rads: speeds, torques_nm: torques, efficiency }
        });
        MotorParams { regen_power_w: 72e3, regen_torque_nm: 250.0, map, ..crate::motor::test_motor() }
    }

    #[test]
    fn the_twin_reports_what_the_direct_call_computes_to_the_bit() {
        for map in [false, true] {
            let p = params(map);
            let mut twin = NativeMotor::new(p.clone());
            for i in 0..=60 {
                let w = p.max_speed_rads * f64::from(i) / 60.0;
                for j in -40..=40 {
                    let req = 12.0 * f64::from(j);
                    let direct = p.step(req, w);
                    let input = MotorInput { speed_rads: w, torque_request_nm: req, ..MotorInput::default() };
                    let o = twin.step(&input, &mut []).unwrap();
                    vehron_core::slots::check_motor_output(&o, req).unwrap();
                    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
                    assert!(same(o.torque_nm, direct.torque_nm) && same(o.efficiency, direct.efficiency) && same(o.motor_loss_w, direct.motor_loss_w), "{w} {req}");
                    let limit = if req < 0.0 { o.max_generating_torque_nm } else { o.max_motoring_torque_nm };
                    assert!(same(limit, direct.torque_limit_nm), "{w} {req}");
                    if direct.mech_power_w > 0.0 {
                        assert!(same(o.dc_power_w, direct.dc_power_w) && same(o.inverter_loss_w, direct.inverter_loss_w), "{w} {req}");
                    } else {
                        // Generating: the DC power fed back, and losses that close.
                        assert!(o.dc_power_w <= 0.0);
                        let mech_w = direct.mech_power_w;
                        assert!((-mech_w - o.motor_loss_w - o.inverter_loss_w + o.dc_power_w).abs() <= 1e-9 * mech_w.abs().max(1.0), "{w} {req}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_derated_twin_is_the_plain_one_while_cool_and_clamps_to_the_derated_limit_hot() {
        use crate::motor_derate::MotorDerate;
        use vehron_core::ZERO_C_K;
        let p = params(false);
        let d = MotorDerate { continuous_power_w: 80e3, continuous_torque_nm: 160.0, start_k: 100.0 + ZERO_C_K, end_k: 140.0 + ZERO_C_K };
        let (mut plain, mut derated) = (NativeMotor::new(p.clone()), NativeMotor::new(p.clone()).with_derate(d));
        assert_eq!(derated.info().channels.iter().map(|c| c.column("motor")).collect::<Vec<_>>(), ["motor.derate", "motor.derated_torque_limit_nm"]);
        for (w, req) in [(100.0, 300.0), (800.0, 180.0), (800.0, -200.0), (1200.0, 50.0)] {
            let cool = MotorInput { speed_rads: w, torque_request_nm: req, motor_temp_k: 60.0 + ZERO_C_K, ..MotorInput::default() };
            let mut ch = [f64::NAN; 2];
            assert_eq!(derated.step(&cool, &mut ch).unwrap(), plain.step(&cool, &mut []).unwrap(), "{w} {req}");
            assert_eq!(ch, [0.0, p.torque_limit_nm(w, false)]);
            // Hot: the continuous envelope, min(160, 80e3 / w).
            let hot = MotorInput { motor_temp_k: 150.0 + ZERO_C_K, ..cool };
            let o = derated.step(&hot, &mut ch).unwrap();
            let cont = (160.0_f64).min(80e3 / w);
            assert_eq!(ch, [1.0, cont]);
            assert_eq!(o.max_motoring_torque_nm, cont);
            if req > 0.0 {
                assert_eq!(o.torque_nm, req.min(cont), "{w} {req}");
            } else {
                // Generating is not derated; only the stated motoring limit is.
                let base = plain.step(&hot, &mut []).unwrap();
                assert_eq!(o, MotorOutput { max_motoring_torque_nm: cont, ..base });
            }
        }
    }
}
