//! The battery window of four native untabled Rint packs at once: the
//! pack's step ([`RintCore::step`], the model's own code at `F64x4`) and
//! what `Simulation::battery_step` does around it — the output check, the
//! broken-promise check, the new limits, the window's books, the bus and
//! the pack's heat — each branch a select, in the scalar order. A lane
//! where the scalar step would fail is reported, to leave the lock-step.
//!
//! A group takes this path when every case's battery slot holds a native
//! [`Rint`] without tables ([`native_rint`]: a downcast of the very model
//! the scalar engine would step, so a factory's choice cannot be guessed
//! wrong); any other battery keeps the per-lane path through its slot.

use super::state::{lanes, nth, BatterySums, HotBooks, HotBus, PackBooks, PackBus, PackHeatLanes};
use crate::sim::battery::{promise_broken, PackHeat};
use crate::sim::stages::Limits;
use crate::sim::Simulation;
use vehron_core::lanes::{F64x4, M64x4, Real};
use vehron_core::slots::battery_output_passes;
use vehron_models::battery::{PackLimits, Rint, RintCore};

/// The constants of the case's battery when it is a native untabled Rint
/// whose bounds the lanes' clamps may take unchecked: current limits of
/// at least zero and an ordered SoC window (where they are not, the
/// scalar `f64::clamp` panics, so such a case stays on its own engine).
pub(super) fn native_rint(s: &Simulation) -> Option<RintCore> {
    let any: &dyn std::any::Any = &*s.battery;
    let core = any.downcast_ref::<Rint>()?.untabled_core()?;
    let l = &core.lim;
    (l.max_charge_current_a >= 0.0 && l.max_discharge_current_a >= 0.0 && l.soc_min <= l.soc_max).then_some(core)
}

/// Four packs' constants and what their windows write that the master
/// step does not hold in lanes; the SoC is [`HotBus::soc`].
pub(super) struct PackLanes {
    core: RintCore<F64x4>,
    bus: PackBus,
    books: PackBooks,
    /// The pack temperature of each lane's last window, K.
    pack_temp_k: F64x4,
    /// Windows stepped (the same for every lane).
    steps: u64,
}

impl PackLanes {
    /// `cores[i]` is [`native_rint`] of `sims[i]`.
    pub fn of(sims: &[Simulation], cores: &[RintCore]) -> Self {
        let c = |f: fn(&RintCore) -> f64| lanes(cores, f);
        let lim = PackLimits {
            capacity_as: c(|x| x.lim.capacity_as),
            soc_min: c(|x| x.lim.soc_min),
            soc_max: c(|x| x.lim.soc_max),
            max_charge_current_a: c(|x| x.lim.max_charge_current_a),
            max_discharge_current_a: c(|x| x.lim.max_discharge_current_a),
            window_s: c(|x| x.lim.window_s),
            max_voltage_v: c(|x| x.lim.max_voltage_v),
            min_voltage_v: c(|x| x.lim.min_voltage_v),
        };
        Self {
            core: RintCore { ocv_v: c(|x| x.ocv_v), r_ohm: c(|x| x.r_ohm), lim },
            bus: PackBus::load(|i| nth(sims, i).bus),
            books: PackBooks::load(|i| nth(sims, i).ledger),
            pack_temp_k: lanes(sims, |s| s.bus.t_batt_k),
            steps: 0,
        }
    }

    /// One battery window of every lane over the window's `sums` of
    /// master steps of `dt_s`; returns the lanes whose scalar step would
    /// have failed (their other results are then meaningless).
    #[inline(always)]
    pub fn step(&mut self, sums: &BatterySums, dt_s: f64, hot: &mut HotBus, books: &mut HotBooks, lim: &mut Limits<F64x4>, heat: &mut PackHeatLanes) -> M64x4 {
        let zero = F64x4::splat(0.0);
        // `Window::take`'s mean and the window's length.
        let k = F64x4::splat(1.0 / f64::from(sums.count));
        let (demand_w, regen_w) = (sums.demand_w * k, sums.regen_w * k);
        let dtw = F64x4::splat(dt_s * f64::from(sums.count));
        self.pack_temp_k = hot.t_batt_k;
        self.steps += 1;
        let o = self.core.step(hot.soc, demand_w, dtw);
        // `check_battery_output`'s test (an Rint states no heat).
        let ok = battery_output_passes(o.current_a, o.terminal_voltage_v, o.soc, o.ocv_v, o.loss_power_w, o.max_discharge_power_w, o.max_charge_power_w, zero);
        let delivered_w = o.terminal_voltage_v * o.current_a;
        let stated = Limits { discharge_w: o.max_discharge_power_w, charge_w: o.max_charge_power_w };
        let broken = promise_broken(demand_w, delivered_w, *lim, stated);
        *lim = stated;
        book_window(&mut self.books, &mut books.regen_j, demand_w, regen_w, delivered_w, o.loss_power_w, dtw);
        hot.soc = o.soc;
        (self.bus.i_batt_a, self.bus.v_batt_v, self.bus.v_ocv_v) = (o.current_a, o.terminal_voltage_v, o.ocv_v);
        (self.bus.p_batt_w, self.bus.p_batt_loss_w) = (delivered_w, o.loss_power_w);
        // `PackHeat::of` without a stated heat.
        (heat.abs_current_a, heat.model_heat_w, heat.pack_heat_w) = (o.current_a.abs(), zero, o.loss_power_w);
        // What the scalar step's finiteness check reads that the step
        // wrote and no other check covers (as `battery_finite`).
        let finite = (self.bus.p_batt_w + self.books.unserved_j + self.books.charge_j).is_finite();
        !ok | broken | !finite
    }

    /// Lane `i`'s pack state into its simulation (after the master
    /// step's lanes are stored there), so its flush and result continue
    /// as if its own pack had stepped every window.
    pub fn store(&self, i: usize, lim: &Limits<F64x4>, s: &mut Simulation) {
        self.bus.store(i, &mut s.bus);
        self.books.store(i, &mut s.ledger);
        s.limits = Limits { discharge_w: lim.discharge_w.0[i], charge_w: lim.charge_w.0[i] };
        s.pack_heat = PackHeat::of(&s.bus, None);
        s.calls.battery += self.steps;
        if self.steps > 0 {
            let any: &mut dyn std::any::Any = &mut *s.battery;
            let rint = any.downcast_mut::<Rint>().expect("a lane of the vectorised battery holds a native Rint");
            rint.resume_at(s.bus.soc, self.pack_temp_k.0[i]);
        }
    }
}

/// `battery::book_window`, each branch a select: an account gains +0
/// (or loses +0) where its branch is not taken, which leaves it as it
/// was (`x − 0` is `x`; the accounts added to start at +0 and only
/// ever gain values >= 0 or +0, so they never hold −0).
#[inline(always)]
fn book_window(l: &mut PackBooks, regen_j: &mut F64x4, demand_w: F64x4, regen_w: F64x4, delivered_w: F64x4, loss_w: F64x4, dtw: F64x4) {
    let zero = F64x4::splat(0.0);
    l.battery_terminal_j += delivered_w * dtw;
    l.battery_loss_j += loss_w * dtw;
    let gap_j = (demand_w - delivered_w) * dtw;
    let gap_j = F64x4::select(gap_j.abs().le(F64x4::splat(1e-9) * (demand_w.abs() * dtw)), zero, gap_j);
    let (short, refused) = (gap_j.gt(zero), gap_j.lt(zero));
    l.unserved_j += F64x4::select(short, gap_j, zero);
    let refused_j = -gap_j;
    let from_regen_j = refused_j.min(regen_w * dtw);
    let rest_j = F64x4::select(refused, refused_j - from_regen_j, zero);
    let from_regen_j = F64x4::select(refused, from_regen_j, zero);
    *regen_j -= from_regen_j;
    l.regen_refused_j += from_regen_j;
    l.charge_j -= rest_j;
    l.charge_refused_j += rest_j;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::battery::{self, BatterySample};
    use vehron_core::lanes::LANES;
    use vehron_core::{BatteryOutput, EnergyLedger};

    /// Demand, delivered and regen (W) and the window (s): served, off by
    /// rounding, unserved, refused within the regen and beyond it, idle.
    const WINDOWS: [(f64, f64, f64, f64); 8] = [
        (20e3, 20e3, 0.0, 0.5),
        (20e3, 20e3 * (1.0 - 1e-12), 0.0, 0.5),
        (20e3, 15e3, 0.0, 0.5),
        (-10e3, -4e3, 8e3, 0.5),
        (-10e3, -4e3, 2e3, 0.3),
        (0.0, 0.0, 0.0, 0.5),
        (-5e3, -5e3, 5e3, 0.2),
        (1e3, 0.0, 0.0, 0.2),
    ];

    #[test]
    fn lane_books_are_the_scalar_books() {
        let start = EnergyLedger { regen_j: 4e5, charge_j: 1e4, ..EnergyLedger::default() };
        let mut scalar = [start; LANES];
        let mut books = PackBooks::load(|_| start);
        let mut regen_j = F64x4::splat(start.regen_j);
        for round in 0..3 {
            let w = |i: usize| WINDOWS[(i + LANES * round + round) % WINDOWS.len()];
            let l = |f: fn((f64, f64, f64, f64)) -> f64| F64x4::from_fn(|i| f(w(i)));
            let (delivered_w, loss_w) = (l(|w| w.1), l(|w| 1e-3 * w.1 * w.1));
            book_window(&mut books, &mut regen_j, l(|w| w.0), l(|w| w.2), delivered_w, loss_w, l(|w| w.3));
            for (i, ledger) in scalar.iter_mut().enumerate() {
                let (demand_w, delivered_w, regen_w, dtw) = w(i);
                // A 1 V terminal, so its power is the delivered power exactly.
                let out = BatteryOutput { current_a: delivered_w, terminal_voltage_v: 1.0, loss_power_w: loss_w.0[i], ..BatteryOutput::default() };
                battery::book_window(ledger, &BatterySample { demand_w, regen_w, charge_w: 0.0 }, &out, dtw);
            }
        }
        for (i, ledger) in scalar.iter().enumerate() {
            let mut lane = start;
            books.store(i, &mut lane);
            lane.regen_j = regen_j.0[i];
            assert_eq!(format!("{lane:?}"), format!("{ledger:?}"), "lane {i}");
        }
    }

    #[test]
    fn lane_promise_is_the_scalar_promise() {
        let limits = [(50e3, 30e3), (5e3, 30e3), (0.0, 0.0), (50e3, 3e3)];
        let delivered = [9_950.0, 5e3, -4e3, 20e3, f64::NAN, 491.0, -10e3, 10e3];
        for demand_w in [10e3, -10e3, 500.0, 60e3, 0.0, -5e3] {
            for bound in limits {
                for stated in limits {
                    for d in delivered.chunks(LANES) {
                        let lanes_of = |(dis, chg): (f64, f64)| Limits { discharge_w: F64x4::splat(dis), charge_w: F64x4::splat(chg) };
                        let m = promise_broken(F64x4::splat(demand_w), F64x4::from_fn(|i| d[i]), lanes_of(bound), lanes_of(stated));
                        for (i, &delivered_w) in d.iter().enumerate() {
                            let limits_of = |(discharge_w, charge_w): (f64, f64)| Limits { discharge_w, charge_w };
                            let scalar = battery::broken_promise(demand_w, delivered_w, limits_of(bound), limits_of(stated)).is_some();
                            assert_eq!(m.lane(i), scalar, "{demand_w} {delivered_w} {bound:?} {stated:?}");
                        }
                    }
                }
            }
        }
    }
}
