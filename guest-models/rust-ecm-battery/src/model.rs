//! The 2-RC equivalent-circuit pack of SPEC.md ("ECM, two RC branches"),
//! with the clamps shared by both reference batteries (the current solver is
//! the SDK's `vehron_guest::current_for_power`).
//!
//! `Ecm2Rc` owns the state (SoC and the two polarisation voltages);
//! `Ecm2Rc::step` turns a power demand into a `StepOutput`.

use crate::params::{EcmParams, PackSetup};
use crate::tables::EcmTables;

/// What the host asks of the pack over one step (the fields of the WIT
/// `battery-input` the physics needs; the others are only checked).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput {
    pub dt_s: f64,
    /// + discharges, - charges.
    pub power_demand_w: f64,
}

/// The result of one step (mirror of the WIT `battery-output` record).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    pub current_a: f64,
    pub terminal_voltage_v: f64,
    pub soc: f64,
    pub ocv_v: f64,
    pub loss_power_w: f64,
    pub max_discharge_power_w: f64,
    pub max_charge_power_w: f64,
}

/// The pack seen from its terminals over one step: an EMF behind a
/// resistance, plus the quantities the RC update needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    pub ocv_v: f64,
    pub e_eff_v: f64,
    pub r_eff_ohm: f64,
    /// `exp(-dt/(R1*C1))` and `exp(-dt/(R2*C2))`.
    pub a1: f64,
    pub a2: f64,
}

/// The model state and its fixed data.
#[derive(Debug, Clone, PartialEq)]
pub struct Ecm2Rc {
    params: EcmParams,
    setup: PackSetup,
    /// Capacity in ampere-seconds.
    q_as: f64,
    soc: f64,
    v_rc1_v: f64,
    v_rc2_v: f64,
    /// `(dt, a1, a2)` of the last step: the step length is constant in a
    /// run, so the two `exp` are computed once (they cost more than the
    /// rest of the step in wasm).
    alphas: std::cell::Cell<(f64, f64, f64)>,
    tables: EcmTables,
}

impl Ecm2Rc {
    /// A pack at `setup.soc_init` with both RC branches relaxed.
    pub fn new(setup: PackSetup, params: EcmParams) -> Self {
        Self {
            params,
            setup,
            q_as: setup.capacity_ah * 3600.0,
            soc: setup.soc_init,
            v_rc1_v: 0.0,
            v_rc2_v: 0.0,
            alphas: std::cell::Cell::new((f64::NAN, 0.0, 0.0)),
                    tables: EcmTables::default(),
        }
    }

    pub fn soc(&self) -> f64 {
        self.soc
    }

    /// Polarisation voltages of the fast and slow branch (the channels).
    pub fn rc_voltages(&self) -> (f64, f64) {
        (self.v_rc1_v, self.v_rc2_v)
    }

    /// Open-circuit voltage at `soc` (clamped to [0, 1] first).
    pub fn ocv(&self, soc: f64) -> f64 {
        let p = &self.params;
        let s = soc.clamp(0.0, 1.0);
            if let Some(table) = &self.tables.ocv_v {
            return table.at(s);
        }
        let span = p.ocv_full_v - p.ocv_empty_v;
        p.ocv_empty_v + span * s + p.ocv_shape_gain * span * (4.0 * (s - 0.5)).tanh()
    }

    /// The Thevenin source of the pack for a step of `dt_s` from the
    /// present state.
    pub fn source(&self, dt_s: f64) -> Source {
        let p = &self.params;
        let ocv_v = self.ocv(self.soc);
        let (dt_cached, mut a1, mut a2) = self.alphas.get();
        if dt_cached != dt_s {
            a1 = (-dt_s / (p.r1_ohm * p.c1_f)).exp();
            a2 = (-dt_s / (p.r2_ohm * p.c2_f)).exp();
            self.alphas.set((dt_s, a1, a2));
        }
        Source {
            ocv_v,
            e_eff_v: ocv_v - a1 * self.v_rc1_v - a2 * self.v_rc2_v,
            r_eff_ohm: p.r0_ohm + (1.0 - a1) * p.r1_ohm + (1.0 - a2) * p.r2_ohm,
            a1,
            a2,
        }
    }

    /// Advances the pack by one step. Errors only on inputs that are not
    /// finite or a step that is not > 0.
    pub fn step(&mut self, input: &StepInput) -> Result<StepOutput, String> {
        let dt = input.dt_s;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!("input dt-s must be finite and > 0, got {dt}"));
        }
        if !input.power_demand_w.is_finite() {
            return Err(format!(
                "input power-demand-w must be finite, got {}",
                input.power_demand_w
            ));
        }
        let src = self.source(dt);
        let p = self.params;
        let raw = vehron_guest::current_for_power(src.e_eff_v, src.r_eff_ohm, input.power_demand_w);
        let current_a = self.limit_current(raw, dt);

        self.v_rc1_v = src.a1 * self.v_rc1_v + (1.0 - src.a1) * p.r1_ohm * current_a;
        self.v_rc2_v = src.a2 * self.v_rc2_v + (1.0 - src.a2) * p.r2_ohm * current_a;
        let terminal_voltage_v = src.ocv_v - p.r0_ohm * current_a - self.v_rc1_v - self.v_rc2_v;
        // SPEC.md's loss: chemical minus terminal power. It includes the
        // energy moving into or out of the RC capacitors, so right after a
        // current reversal (regen following a discharge) it is negative,
        // although the WIT comment says `>= 0`. Kept as specified so the
        // guest agrees with its native twin.
        let loss_power_w = (src.ocv_v - terminal_voltage_v) * current_a;
        self.soc =
            (self.soc - current_a * dt / self.q_as).clamp(self.setup.soc_min, self.setup.soc_max);

        let (max_discharge_power_w, max_charge_power_w) = self.power_limits(&src);
        Ok(StepOutput {
            current_a,
            terminal_voltage_v,
            soc: self.soc,
            ocv_v: src.ocv_v,
            loss_power_w,
            max_discharge_power_w,
            max_charge_power_w,
        })
    }

    /// Clamps a solved current: C-rate limits, then SoC gating, then the
    /// SoC headroom within the step (SPEC.md, in that order).
    fn limit_current(&self, current_a: f64, dt_s: f64) -> f64 {
        let s = &self.setup;
        let mut i = current_a.clamp(-s.max_charge_current_a, s.max_discharge_current_a);
        if (self.soc <= s.soc_min && i > 0.0) || (self.soc >= s.soc_max && i < 0.0) {
            i = 0.0;
        }
        if i > 0.0 {
            i = i.min((self.soc - s.soc_min) * self.q_as / dt_s);
        } else if i < 0.0 {
            i = i.max((self.soc - s.soc_max) * self.q_as / dt_s);
        }
        i
    }

    /// Powers the pack can deliver and accept, with the step's
    /// `E_eff`/`R_eff` and the SoC after the step (0 at the window edges).
    fn power_limits(&self, src: &Source) -> (f64, f64) {
        let s = &self.setup;
        let (e, r) = (src.e_eff_v, src.r_eff_ohm);
        let discharge = if self.soc <= s.soc_min {
            0.0
        } else {
            let i_d = s.max_discharge_current_a.min(e / (2.0 * r));
            (e - r * i_d) * i_d
        };
        let charge = if self.soc >= s.soc_max {
            0.0
        } else {
            let i_c = s.max_charge_current_a;
            (e + r * i_c) * i_c
        };
        (discharge, charge)
    }
}

impl Ecm2Rc {
    /// The pack with its OCV and/or R0 given as tables.
    pub fn with_tables(mut self, tables: EcmTables) -> Self {
        self.tables = tables;
        self
    }

    /// Sets R0 for the next step from the R0 table at the pack temperature
    /// and the present SoC; without a table R0 stays the scalar one. The RC
    /// branches keep the resistances resolved at `init`.
    pub fn update_r0(&mut self, pack_temp_k: f64) {
        if let Some(table) = &self.tables.r0_ohm {
            self.params.r0_ohm = table.at(pack_temp_k, self.soc);
        }
    }

    /// The pack at rest before the first step: no current, the terminals at
    /// the OCV, and the limits of a first step of `setup.dt_s`.
    pub fn rest(&self) -> StepOutput {
        let src = self.source(self.setup.dt_s);
        let (max_discharge_power_w, max_charge_power_w) = self.power_limits(&src);
        StepOutput {
            current_a: 0.0,
            terminal_voltage_v: src.ocv_v,
            soc: self.soc,
            ocv_v: src.ocv_v,
            loss_power_w: 0.0,
            max_discharge_power_w,
            max_charge_power_w,
        }
    }

    pub fn setup(&self) -> &PackSetup {
        &self.setup
    }
}
