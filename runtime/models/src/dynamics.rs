//! Prescribed-speed longitudinal dynamics. The trace gives the speed at
//! the start and end of a step; the model derives acceleration and the
//! wheel force that motion needs:
//! `F = k_rot m a + ½ ρ Cd A v_rel|v_rel| + m g Crr cosθ (1 + k v) + m g sinθ`,
//! all evaluated at the step's mean speed, so wheel work per step is
//! exactly `F · v̄ · dt` and the road-load terms sum to it. A coastdown
//! road load replaces the aero and rolling terms by `f2 v_rel|v_rel|` and
//! `f0 + f1 v` (the books keep that split: the speed-squared term is the
//! air's, the rest the tyres' and bearings').
//!
//! The defaults (ρ = 1.225, k = 0.01 s/m, k_rot = 1, steady state) are
//! VEHRON's; each factor multiplies in the same order as before, so a
//! file that leaves them out gets the same bits.

use vehron_core::lanes::Real;
use vehron_core::G_MS2;

/// A target road-load curve `F = f0 + f1 v + f2 v²` in SI (v in m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coastdown {
    pub f0_n: f64,
    pub f1_n_per_ms: f64,
    pub f2_n_per_ms2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoadParams {
    /// Vehicle plus payload, kg.
    pub mass_kg: f64,
    /// Cd × A, m².
    pub cd_a_m2: f64,
    pub crr: f64,
    /// Wind component against the direction of travel (+ headwind), m/s.
    pub headwind_ms: f64,
    /// Largest traction and braking forces, for the logged pedal values.
    pub f_drive_max_n: f64,
    pub f_brake_max_n: f64,
    /// Only scales the logged throttle (as in VEHRON).
    pub drivetrain_efficiency: f64,
    pub air_density_kg_m3: f64,
    /// k of the rolling speed factor (1 + k v), s/m.
    pub rolling_speed_coeff_s_per_m: f64,
    /// Equivalent-mass factor of the inertia force (rotating parts).
    pub rotating_mass_factor: f64,
    /// When set, replaces the aero (Cd A, ρ) and rolling (Crr) terms.
    pub coastdown: Option<Coastdown>,
}

/// Forces and pedal values of one step (of one case, or lanes of cases).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadLoad<T = f64> {
    pub a_ms2: T,
    pub v_avg_ms: T,
    pub f_aero_n: T,
    pub f_roll_n: T,
    pub f_grade_n: T,
    pub f_inertia_n: T,
    /// Sum of the four: the force the wheels must transmit.
    pub f_wheel_n: T,
    pub throttle: T,
    pub brake: T,
}

impl RoadLoadParams {
    pub fn step(&self, v_prev_ms: f64, v_next_ms: f64, grade_rad: f64, dt_s: f64) -> RoadLoad {
        let (sin, cos) = grade_rad.sin_cos();
        self.step_trig(v_prev_ms, v_next_ms, cos, sin, dt_s)
    }

    /// As [`Self::step`] with the grade's cosine and sine given, so a run
    /// on a constant grade does not recompute them every step.
    #[inline]
    pub fn step_trig(&self, v_prev_ms: f64, v_next_ms: f64, cos_grade: f64, sin_grade: f64, dt_s: f64) -> RoadLoad {
        self.step_with(&self.terms(), v_prev_ms, v_next_ms, cos_grade, sin_grade, dt_s)
    }

    /// The products every step multiplies by, for [`Self::step_with`].
    pub fn terms(&self) -> RoadLoadTerms {
        // Each formed as the step's own expression forms it, left to
        // right (`m * g * crr * cos` is `((m * g) * crr) * cos`).
        RoadLoadTerms {
            weight_n: self.mass_kg * G_MS2,
            rolling_n: self.mass_kg * G_MS2 * self.crr,
            aero_n_per_ms2: 0.5 * self.air_density_kg_m3 * self.cd_a_m2,
            inertia_kg: self.rotating_mass_factor * self.mass_kg,
            full_drive_n: (self.f_drive_max_n * self.drivetrain_efficiency).max(1e-9),
            full_brake_n: self.f_brake_max_n.max(1e-9),
        }
    }

    /// As [`Self::step_trig`] with [`Self::terms`] formed once for the
    /// run: the same operations on the same values, so the same bits.
    /// The Crr road load is [`road_load`] (generic, so a lane runner
    /// shares it); a coastdown curve replaces its aero and rolling terms.
    /// Always inlined, so the engine's AVX2 loop compiles it too.
    #[inline(always)]
    pub fn step_with(&self, k: &RoadLoadTerms, v_prev_ms: f64, v_next_ms: f64, cos_grade: f64, sin_grade: f64, dt_s: f64) -> RoadLoad {
        let Some(c) = self.coastdown else {
            return road_load(k, self.headwind_ms, self.rolling_speed_coeff_s_per_m, v_prev_ms, v_next_ms, cos_grade, sin_grade, dt_s);
        };
        let a = (v_next_ms - v_prev_ms) / dt_s;
        let v = 0.5 * (v_prev_ms + v_next_ms);
        // The curve was measured on the flat, so f0 is not scaled by the
        // grade's cosine; wind changes the airspeed of f2 only. A
        // coastdown curve's f0 + f1 v describes a rolling vehicle: none at rest.
        let v_rel = v + self.headwind_ms;
        let f_aero = c.f2_n_per_ms2 * v_rel * v_rel.abs();
        let f_roll = if v > 0.0 { c.f0_n + c.f1_n_per_ms * v } else { 0.0 };
        finish(k, a, v, f_aero, f_roll, sin_grade)
    }
}

/// The Crr road load of one step, for one case (`f64`) or lanes of cases:
/// the step's acceleration and mean speed `v`, aero on the airspeed
/// `v + headwind`, and rolling `m g Crr cosθ (1 + k v)` — none at rest (a
/// tyre at rest has no rolling loss; VEHRON charges it at standstill).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn road_load<T: Real>(k: &RoadLoadTerms<T>, headwind_ms: T, rolling_speed_coeff_s_per_m: T, v_prev_ms: T, v_next_ms: T, cos_grade: T, sin_grade: T, dt_s: T) -> RoadLoad<T> {
    let a = (v_next_ms - v_prev_ms) / dt_s;
    let v = T::splat(0.5) * (v_prev_ms + v_next_ms);
    let v_rel = v + headwind_ms;
    let f_aero = k.aero_n_per_ms2 * v_rel * v_rel.abs();
    let zero = T::splat(0.0);
    let f_roll = T::pick(v.gt(zero), || k.rolling_n * cos_grade * (T::splat(1.0) + rolling_speed_coeff_s_per_m * v), || zero);
    finish(k, a, v, f_aero, f_roll, sin_grade)
}

/// Grade and inertia forces, their sum and the pedals.
#[inline(always)]
fn finish<T: Real>(k: &RoadLoadTerms<T>, a: T, v: T, f_aero: T, f_roll: T, sin_grade: T) -> RoadLoad<T> {
    let f_grade = k.weight_n * sin_grade;
    let f_inertia = k.inertia_kg * a;
    let f = f_inertia + f_aero + f_roll + f_grade;
    let zero = T::splat(0.0);
    let throttle = pedal(f.max(zero), k.full_drive_n);
    let brake = pedal((-f).max(zero), k.full_brake_n);
    RoadLoad { a_ms2: a, v_avg_ms: v, f_aero_n: f_aero, f_roll_n: f_roll, f_grade_n: f_grade, f_inertia_n: f_inertia, f_wheel_n: f, throttle, brake }
}

/// The constant products of a [`RoadLoadParams`] ([`RoadLoadParams::terms`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoadTerms<T = f64> {
    /// m·g, N.
    pub weight_n: T,
    /// m·g·Crr, N.
    pub rolling_n: T,
    /// ½·ρ·CdA, N/(m/s)².
    pub aero_n_per_ms2: T,
    /// Equivalent mass of the inertia force, kg.
    pub inertia_kg: T,
    /// Full-pedal forces, N (> 0).
    pub full_drive_n: T,
    pub full_brake_n: T,
}

/// `(force / full).clamp(0, 1)` for a force >= 0 (or a signed zero) and
/// a full-pedal force > 0. One of the two pedals is at zero every step,
/// and zero over a positive number is that zero, sign and all, so its
/// division is skipped: same bits, one division fewer per step.
#[inline(always)]
fn pedal<T: Real>(force_n: T, full_n: T) -> T {
    T::pick(force_n.eq(T::splat(0.0)), || force_n, || (force_n / full_n).clamp(T::splat(0.0), T::splat(1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    use vehron_core::RHO_AIR_KGM3;

    fn car() -> RoadLoadParams {
        RoadLoadParams {
            mass_kg: 1500.0,
            cd_a_m2: 0.6,
            crr: 0.01,
            headwind_ms: 0.0,
            f_drive_max_n: 5000.0,
            f_brake_max_n: 9000.0,
            drivetrain_efficiency: 1.0,
            air_density_kg_m3: RHO_AIR_KGM3,
            rolling_speed_coeff_s_per_m: 0.01,
            rotating_mass_factor: 1.0,
            coastdown: None,
        }
    }

    /// Work of the wheel force over `n` steps at constant speed `v`.
    fn cruise_work_j(p: &RoadLoadParams, v: f64, dt: f64, n: usize) -> f64 {
        (0..n).map(|_| p.step(v, v, 0.0, dt).f_wheel_n * v * dt).sum()
    }

    #[test]
    fn a_pedal_at_zero_is_the_division_it_skips_to_the_bit() {
        for force in [0.0f64, -0.0, 1e-300, 5.0, 4999.0, 5000.0, 7000.0] {
            let full = 5000.0f64;
            let divided: f64 = (force / full).clamp(0.0, 1.0);
            assert_eq!(pedal(force, full).to_bits(), divided.to_bits(), "{force}");
        }
    }

    #[test]
    fn coastdown_at_constant_speed_is_f_times_d() {
        let (f0, f1, f2) = (120.0, 0.8, 0.03); // N, N/(km/h), N/(km/h)²
        let v_kmh = 90.0;
        let v = v_kmh / 3.6;
        let p = RoadLoadParams { coastdown: Some(Coastdown { f0_n: f0, f1_n_per_ms: f1 * 3.6, f2_n_per_ms2: f2 * 3.6 * 3.6 }), ..car() };
        let (dt, n) = (0.1, 36_000);
        let d = v * dt * n as f64;
        let exact = (f0 + f1 * v_kmh + f2 * v_kmh * v_kmh) * d;
        let work = cruise_work_j(&p, v, dt, n);
        assert!((work - exact).abs() / exact < 1e-12, "{work} vs {exact}");
        let r = p.step(v, v, 0.0, dt);
        assert!((r.f_aero_n - f2 * v_kmh * v_kmh).abs() < 1e-9, "f2 v² is booked as aero");
        assert!((r.f_roll_n - (f0 + f1 * v_kmh)).abs() < 1e-9, "f0 + f1 v is booked as rolling");
        assert_eq!(p.step(0.0, 0.0, 0.0, dt).f_wheel_n, 0.0, "no force at rest");
    }

    #[test]
    fn coastdown_wind_acts_on_the_f2_term_only() {
        let c = Coastdown { f0_n: 100.0, f1_n_per_ms: 2.0, f2_n_per_ms2: 0.4 };
        let p = RoadLoadParams { coastdown: Some(c), headwind_ms: 5.0, ..car() };
        let r = p.step(20.0, 20.0, 0.0, 0.1);
        assert!((r.f_aero_n - 0.4 * 625.0).abs() < 1e-9);
        assert!((r.f_roll_n - 140.0).abs() < 1e-9);
    }

    #[test]
    fn rolling_speed_coefficient_zero_makes_rolling_constant() {
        let p = RoadLoadParams { rolling_speed_coeff_s_per_m: 0.0, cd_a_m2: 0.0, ..car() };
        let (v, dt, n) = (30.0, 0.5, 2000);
        let exact = 1500.0 * G_MS2 * 0.01 * v * dt * n as f64;
        let work = cruise_work_j(&p, v, dt, n);
        assert!((work - exact).abs() / exact < 1e-12, "{work} vs {exact}");
    }

    #[test]
    fn air_density_scales_aero_work() {
        let p = RoadLoadParams { air_density_kg_m3: 1.2922, crr: 0.0, ..car() };
        let (v, dt, n) = (25.0, 0.1, 1000);
        let exact = 0.5 * 1.2922 * 0.6 * v * v * v * dt * n as f64;
        let work = cruise_work_j(&p, v, dt, n);
        assert!((work - exact).abs() / exact < 1e-12, "{work} vs {exact}");
    }

    #[test]
    fn rotating_mass_factor_scales_inertia_only() {
        let p = RoadLoadParams { rotating_mass_factor: 1.05, ..car() };
        let r = p.step(10.0, 12.0, 0.05f64.atan(), 1.0);
        assert!((r.f_inertia_n - 1.05 * 1500.0 * 2.0).abs() < 1e-9);
        // ½ k m v² up to 20 m/s at constant acceleration, rolling and grade on m
        let trace: Vec<f64> = (0..=100).map(|k| 0.2 * k as f64).collect();
        let up: f64 = trace.windows(2).map(|s| p.step(s[0], s[1], 0.0, 0.1).f_inertia_n * 0.5 * (s[0] + s[1]) * 0.1).sum();
        assert!((up - 0.5 * 1.05 * 1500.0 * 400.0).abs() < 1e-6, "{up}");
        let base = car().step(10.0, 12.0, 0.05f64.atan(), 1.0);
        assert_eq!((r.f_roll_n, r.f_grade_n), (base.f_roll_n, base.f_grade_n));
    }

    #[test]
    fn constant_speed_aero_work_is_closed_form() {
        let p = car();
        let (v, dt, n) = (25.0, 0.1, 10_000);
        let work: f64 = (0..n).map(|_| p.step(v, v, 0.0, dt).f_aero_n * v * dt).sum();
        let exact = 0.5 * RHO_AIR_KGM3 * 0.6 * v * v * v * (n as f64 * dt);
        assert!((work - exact).abs() / exact < 1e-12, "{work} vs {exact}");
    }

    #[test]
    fn headwind_adds_and_tailwind_can_push() {
        let mut p = car();
        p.headwind_ms = 5.0;
        let head = p.step(20.0, 20.0, 0.0, 0.1).f_aero_n;
        assert!((head - 0.5 * RHO_AIR_KGM3 * 0.6 * 625.0).abs() < 1e-9);
        p.headwind_ms = -30.0;
        assert!(p.step(20.0, 20.0, 0.0, 0.1).f_aero_n < 0.0);
    }

    #[test]
    fn rolling_factor_grade_and_inertia() {
        let p = car();
        let r = p.step(10.0, 12.0, 0.05f64.atan(), 1.0);
        assert_eq!(r.a_ms2, 2.0);
        assert_eq!(r.f_inertia_n, 3000.0);
        let cos = 0.05f64.atan().cos();
        assert!((r.f_roll_n - 1500.0 * G_MS2 * 0.01 * cos * 1.11).abs() < 1e-9);
        assert!((r.f_grade_n - 1500.0 * G_MS2 * 0.05f64.atan().sin()).abs() < 1e-9);
        assert_eq!(p.step(0.0, 0.0, 0.0, 0.1).f_wheel_n, 0.0);
    }

    #[test]
    fn inertia_work_over_a_stop_start_is_zero() {
        let p = car();
        let trace: Vec<f64> = (0..=200).map(|k| if k <= 100 { 0.2 * k as f64 } else { 0.2 * (200 - k) as f64 }).collect();
        let w: f64 = trace
            .windows(2)
            .map(|s| {
                let r = p.step(s[0], s[1], 0.0, 0.1);
                r.f_inertia_n * r.v_avg_ms * 0.1
            })
            .sum();
        assert!(w.abs() < 1e-9, "{w}");
        // and half of it is ½ m v² on the way up
        let up: f64 = trace[..=100].windows(2).map(|s| p.step(s[0], s[1], 0.0, 0.1).f_inertia_n * 0.5 * (s[0] + s[1]) * 0.1).sum();
        assert!((up - 0.5 * 1500.0 * 20.0 * 20.0).abs() < 1e-6, "{up}");
    }
}
