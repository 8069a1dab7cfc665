//! The battery solvers every pack model needs: the current that delivers a
//! terminal power from an EMF behind a resistance, and the power limits at
//! the terminals. Signs: current and power + discharge, - charge.

/// The current at the maximum-power point of an EMF `emf_v` behind
/// `r_ohm`: `emf / (2 r)`, where `(emf - r i) i` peaks.
pub fn max_power_current_a(emf_v: f64, r_ohm: f64) -> f64 {
    emf_v / (2.0 * r_ohm)
}

/// The current drawing `power_w` at the terminals of an EMF `emf_v` behind
/// `r_ohm`: the physical (smaller-magnitude) root of
/// `P = (emf - r i) i`, written as `2P / (emf + sqrt(emf² - 4 r P))` so it
/// stays exact for small `r`. Beyond the maximum power `emf² / (4 r)` there
/// is no root: the current is clamped at the maximum-power point.
pub fn current_for_power(emf_v: f64, r_ohm: f64, power_w: f64) -> f64 {
    let disc = emf_v * emf_v - 4.0 * r_ohm * power_w;
    if disc < 0.0 { max_power_current_a(emf_v, r_ohm) } else { 2.0 * power_w / (emf_v + disc.sqrt()) }
}

/// What bounds the pack's current over the next window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitWindow {
    /// Discharge current limit, A (a magnitude).
    pub max_discharge_current_a: f64,
    /// Charge current limit, A (a magnitude).
    pub max_charge_current_a: f64,
    /// Lowest terminal voltage while discharging, if the pack has one.
    pub min_terminal_voltage_v: Option<f64>,
    /// Highest terminal voltage while charging, if the pack has one.
    pub max_terminal_voltage_v: Option<f64>,
    /// SoC now and its window: the current over `dt_s` may not carry the
    /// SoC past `soc_min` or `soc_max`.
    pub soc: f64,
    /// Lower end of the SoC window.
    pub soc_min: f64,
    /// Upper end of the SoC window.
    pub soc_max: f64,
    /// Pack capacity, Ah.
    pub capacity_ah: f64,
    /// Length of the next window, s.
    pub dt_s: f64,
}

/// The largest powers the pack can give and take at its terminals over
/// the next window, both >= 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLimits {
    /// Largest power the pack can give, W.
    pub max_discharge_power_w: f64,
    /// Largest power the pack can take, W.
    pub max_charge_power_w: f64,
}

/// The power limits of an EMF `emf_v` behind `r_ohm` within `w`.
///
/// Discharge: the current is the least of the current limit, the
/// maximum-power current, the SoC headroom `(soc - soc_min) Q / dt` and,
/// with a minimum voltage, `(emf - v_min) / r`; the power is
/// `(emf - r i) i`. Charge likewise with `(soc_max - soc) Q / dt`,
/// `(v_max - emf) / r` and `(emf + r i) i`.
pub fn power_limits(emf_v: f64, r_ohm: f64, w: &LimitWindow) -> PowerLimits {
    let q_as = w.capacity_ah * 3600.0;
    let mut i_d = w.max_discharge_current_a.min(max_power_current_a(emf_v, r_ohm));
    i_d = i_d.min((w.soc - w.soc_min) * q_as / w.dt_s);
    if let Some(v_min) = w.min_terminal_voltage_v {
        i_d = i_d.min((emf_v - v_min) / r_ohm);
    }
    let mut i_c = w.max_charge_current_a.min((w.soc_max - w.soc) * q_as / w.dt_s);
    if let Some(v_max) = w.max_terminal_voltage_v {
        i_c = i_c.min((v_max - emf_v) / r_ohm);
    }
    let (i_d, i_c) = (i_d.max(0.0), i_c.max(0.0));
    PowerLimits { max_discharge_power_w: (emf_v - r_ohm * i_d) * i_d, max_charge_power_w: (emf_v + r_ohm * i_c) * i_c }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * b.abs().max(1.0)
    }

    #[test]
    fn current_delivers_the_power_asked() {
        let (e, r) = (400.0, 0.1);
        for p in [-80e3, -1.0, 0.0, 1.0, 50e3, 399e3] {
            let i = current_for_power(e, r, p);
            assert!(close((e - r * i) * i, p), "P = {p}: got {}", (e - r * i) * i);
            // The physical root is the smaller one: the terminals stay above emf/2.
            assert!(e - r * i >= e / 2.0 - 1e-9, "P = {p}");
        }
        assert_eq!(current_for_power(e, 0.0, 8e3), 20.0);
    }

    #[test]
    fn current_is_clamped_at_the_maximum_power_point() {
        let (e, r) = (400.0, 0.1);
        let p_max = e * e / (4.0 * r);
        assert!(close(current_for_power(e, r, p_max), 2000.0));
        assert_eq!(current_for_power(e, r, 2.0 * p_max), 2000.0);
    }

    fn window() -> LimitWindow {
        LimitWindow {
            max_discharge_current_a: 300.0,
            max_charge_current_a: 150.0,
            min_terminal_voltage_v: None,
            max_terminal_voltage_v: None,
            soc: 0.5,
            soc_min: 0.1,
            soc_max: 0.9,
            capacity_ah: 100.0,
            dt_s: 1.0,
        }
    }

    #[test]
    fn current_limits_bound_the_powers() {
        let l = power_limits(400.0, 0.1, &window());
        assert!(close(l.max_discharge_power_w, (400.0 - 30.0) * 300.0));
        assert!(close(l.max_charge_power_w, (400.0 + 15.0) * 150.0));
    }

    #[test]
    fn voltage_window_bounds_the_current() {
        let w = LimitWindow { min_terminal_voltage_v: Some(390.0), max_terminal_voltage_v: Some(405.0), ..window() };
        let l = power_limits(400.0, 0.1, &w);
        // i_d = (400 - 390) / 0.1 = 100 A at 390 V; i_c = (405 - 400) / 0.1 = 50 A at 405 V.
        assert!(close(l.max_discharge_power_w, 390.0 * 100.0));
        assert!(close(l.max_charge_power_w, 405.0 * 50.0));
        let w = LimitWindow { min_terminal_voltage_v: Some(410.0), ..window() };
        assert_eq!(power_limits(400.0, 0.1, &w).max_discharge_power_w, 0.0);
    }

    #[test]
    fn soc_headroom_bounds_the_current() {
        // 0.001 of 100 Ah over 10 s: 36 A either way.
        let w = LimitWindow { soc: 0.101, dt_s: 10.0, ..window() };
        assert!(close(power_limits(400.0, 0.1, &w).max_discharge_power_w, (400.0 - 3.6) * 36.0));
        let w = LimitWindow { soc: 0.899, dt_s: 10.0, ..window() };
        assert!(close(power_limits(400.0, 0.1, &w).max_charge_power_w, (400.0 + 3.6) * 36.0));
        let w = LimitWindow { soc: 0.1, ..window() };
        assert_eq!(power_limits(400.0, 0.1, &w).max_discharge_power_w, 0.0);
    }

    #[test]
    fn maximum_power_point_bounds_the_discharge() {
        let w = LimitWindow { max_discharge_current_a: 1e6, ..window() };
        // e / 2r = 2000 A is below the SoC headroom (144 000 A over 1 s): P = e² / 4r.
        assert!(close(power_limits(400.0, 0.1, &w).max_discharge_power_w, 400.0 * 400.0 / 0.4));
    }
}
