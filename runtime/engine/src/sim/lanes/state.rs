//! What four lock-step cases hold lane by lane: their constant
//! parameters and the per-step part of their bus and books. Everything
//! else (the slow modules' state, the battery's limits, the windows'
//! results) stays in each lane's own [`Simulation`], whose methods the
//! runner calls when a slow module acts.

use super::super::Simulation;
use crate::sim::modules::MotorSlot;
use vehron_core::lanes::{F64x4, M64x4, LANES};
use vehron_core::{Bus, EnergyLedger};
use vehron_models::dynamics::RoadLoadTerms;
use vehron_models::motor::MotorCore;
use vehron_models::reducer::Reducer;
use vehron_models::regen::RegenParams;

/// Lane `i`'s item of a group: lanes past the last case repeat it (they
/// are computed and thrown away).
pub(super) fn nth<S>(items: &[S], i: usize) -> &S {
    &items[i.min(items.len() - 1)]
}

/// `f` of each lane's item ([`nth`]) as lanes.
pub(super) fn lanes<S>(items: &[S], f: impl Fn(&S) -> f64) -> F64x4 {
    F64x4::from_fn(|i| f(nth(items, i)))
}

/// Declares a record of `F64x4` fields mirroring fields of `$target`,
/// with the lane loads and stores between the two.
macro_rules! lane_record {
    ($(#[$doc:meta])* $name:ident of $target:ty { $($f:ident),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Default)]
        pub(super) struct $name {
            $(pub $f: F64x4,)+
        }

        impl $name {
            pub fn load(src: impl Fn(usize) -> $target) -> Self {
                let mut r = Self::default();
                for i in 0..LANES {
                    let s = src(i);
                    $(r.$f.0[i] = s.$f;)+
                }
                r
            }

            /// Lane `i` into `dst`'s fields of the same names.
            pub fn store(&self, i: usize, dst: &mut $target) {
                $(dst.$f = self.$f.0[i];)+
            }

            /// Every field summed (for the finiteness check).
            #[allow(dead_code)] // not every record is checked this way
            #[inline(always)]
            pub fn sum(&self) -> F64x4 {
                F64x4::default() $(+ self.$f)+
            }
        }
    };
}

lane_record!(
    /// The bus channels a master step writes, or reads back from a slow
    /// module (`p_hvac_w`, `p_aux_w`, `soc`, the two temperatures).
    HotBus of Bus {
        throttle, brake, f_aero_n, f_roll_n, f_grade_n, f_inertia_n, wheel_torque_nm, wheel_power_w,
        motor_torque_nm, motor_speed_rads, motor_efficiency, motor_torque_limit_nm, motor_loss_w, traction_short_w,
        p_drive_w, p_regen_w, p_friction_brake_w, p_hvac_w, p_aux_w, soc, t_batt_k, t_motor_k,
    }
);

lane_record!(
    /// The accounts a master step adds to (the battery window's own live
    /// in each lane's ledger; `regen_j` is shared with it and synced
    /// around each battery step).
    HotBooks of EnergyLedger {
        aero_j, rolling_j, grade_j, inertia_j, inertia_accel_j, wheel_traction_j, transmission_loss_j, motor_loss_j, inverter_loss_j,
        wheel_braking_j, friction_brake_j, regen_path_loss_j, traction_short_j, traction_short_s, overspeed_short_j, overspeed_short_s,
        drive_j, regen_j, aux_j, hvac_j,
    }
);

lane_record!(
    /// The bus channels a native pack's window writes besides `soc` (which
    /// [`HotBus`] holds): lanes of the vectorised battery only.
    PackBus of Bus { i_batt_a, v_batt_v, v_ocv_v, p_batt_w, p_batt_loss_w }
);

lane_record!(
    /// The accounts a battery window books besides `regen_j` (which
    /// [`HotBooks`] holds): lanes of the vectorised battery only.
    PackBooks of EnergyLedger { battery_terminal_j, battery_loss_j, unserved_j, regen_refused_j, charge_j, charge_refused_j }
);

/// The battery window's sums, lane by lane, added in the order
/// [`vehron_core::Window::push`] adds them (its charge power is +0 on the
/// common path, and so is its sum).
#[derive(Clone, Copy, Default)]
pub(super) struct BatterySums {
    pub count: u32,
    pub demand_w: F64x4,
    pub regen_w: F64x4,
}

/// The thermal window's sums ([`crate::sim::battery::HeatSample`]).
#[derive(Clone, Copy, Default)]
pub(super) struct HeatSums {
    pub count: u32,
    pub abs_current_a: F64x4,
    pub model_heat_w: F64x4,
    pub pack_heat_w: F64x4,
    pub motor_loss_w: F64x4,
    pub t_batt_k: F64x4,
    pub t_motor_k: F64x4,
}

/// The coolant window's sums.
#[derive(Clone, Copy, Default)]
pub(super) struct CoolSums {
    pub count: u32,
    pub t_batt_k: F64x4,
    pub t_motor_k: F64x4,
}

/// The pack's heat terms of each lane's last battery output.
#[derive(Clone, Copy, Default)]
pub(super) struct PackHeatLanes {
    pub abs_current_a: F64x4,
    pub model_heat_w: F64x4,
    pub pack_heat_w: F64x4,
}

/// Each case's constant parameters, one lane per case.
pub(super) struct Params {
    pub road: RoadLoadTerms<F64x4>,
    pub headwind_ms: F64x4,
    pub rolling_speed_coeff_s_per_m: F64x4,
    pub reducer: Reducer<F64x4>,
    pub motor: MotorCore<F64x4>,
    pub max_speed_rads: F64x4,
    pub regen: RegenParams<F64x4>,
    pub soc_max: F64x4,
    pub soc_min: F64x4,
    pub aux_w: F64x4,
}

impl Params {
    pub fn of(sims: &[Simulation]) -> Self {
        let l = |f: fn(&Simulation) -> f64| lanes(sims, f);
        let cores: Vec<MotorCore> = sims
            .iter()
            .map(|s| match &s.motor {
                MotorSlot::Native(m) => m.params().core(),
                MotorSlot::Model(_) => unreachable!("lane runs take the native motor only"),
            })
            .collect();
        let m = |f: fn(&MotorCore) -> f64| lanes(&cores, f);
        Params {
            road: RoadLoadTerms {
                weight_n: l(|s| s.road_terms.weight_n),
                rolling_n: l(|s| s.road_terms.rolling_n),
                aero_n_per_ms2: l(|s| s.road_terms.aero_n_per_ms2),
                inertia_kg: l(|s| s.road_terms.inertia_kg),
                full_drive_n: l(|s| s.road_terms.full_drive_n),
                full_brake_n: l(|s| s.road_terms.full_brake_n),
            },
            headwind_ms: l(|s| s.plan.road.headwind_ms),
            rolling_speed_coeff_s_per_m: l(|s| s.plan.road.rolling_speed_coeff_s_per_m),
            reducer: Reducer { ratio: l(|s| s.plan.reducer.ratio), efficiency: l(|s| s.plan.reducer.efficiency), wheel_radius_m: l(|s| s.plan.reducer.wheel_radius_m) },
            motor: MotorCore {
                peak_power_w: m(|c| c.peak_power_w),
                peak_torque_nm: m(|c| c.peak_torque_nm),
                max_speed_rads: m(|c| c.max_speed_rads),
                base_speed_rads: m(|c| c.base_speed_rads),
                regen_power_w: m(|c| c.regen_power_w),
                regen_torque_nm: m(|c| c.regen_torque_nm),
                base_efficiency: m(|c| c.base_efficiency),
                min_efficiency: m(|c| c.min_efficiency),
                max_efficiency: m(|c| c.max_efficiency),
                regen_efficiency: m(|c| c.regen_efficiency),
                regen_efficiency_set: M64x4::of(|i| nth(&cores, i).regen_efficiency_set),
                inverter_efficiency: m(|c| c.inverter_efficiency),
            },
            max_speed_rads: l(|s| s.plan.motor_setup.max_speed_rads),
            regen: RegenParams {
                blend_factor: l(|s| s.plan.regen.blend_factor),
                efficiency: l(|s| s.plan.regen.efficiency),
                max_power_w: l(|s| s.plan.regen.max_power_w),
                min_speed_ms: l(|s| s.plan.regen.min_speed_ms),
                routing: sims[0].plan.regen.routing,
            },
            soc_max: l(|s| s.plan.soc_max),
            soc_min: l(|s| s.plan.soc_min),
            aux_w: l(|s| s.plan.aux_w),
        }
    }
}
