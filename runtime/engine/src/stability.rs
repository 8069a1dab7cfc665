//! Refuses a vehicle × testcase pair whose explicit updates would blow up
//! at the testcase's windows, before anything runs. The slow trends step
//! once per window `w = dt_s × rate divisor`; a relaxation with time
//! constant τ over that window multiplies its error by `1 − w/τ`, which
//! overshoots for `w > τ` and diverges for `w ≥ 2τ` (coolant_tau_s 4 s
//! over 10 s gave −7e17 °C). So every τ must be strictly above its window.
//! The limits themselves live with the models ([`ThermalParams::unstable_taus`],
//! [`CabinParams::passive_tau_s`]); this file words the refusal. The ECM
//! battery's RC branches use exact exponentials and are stable at any
//! window, so they need no limit.

use crate::plan::{cabin_params, Plan};
use vehron_config::schema::compact;
use vehron_config::{HvacChoice, PairCheck, TestcaseConfig, VehicleConfig};
use vehron_models::hvac::CabinParams;

/// One slow module's update window.
struct Window<'a> {
    /// `simulation.rate_divisors.<key>`.
    key: &'a str,
    divisor: u32,
    dt_s: f64,
}

impl Window<'_> {
    fn s(&self) -> f64 {
        self.dt_s * f64::from(self.divisor)
    }

    /// "every 100 × 0.1 s = 10 s"
    fn every(&self) -> String {
        format!("every {} × {} s = {} s", self.divisor, compact(self.dt_s), secs(self.s()))
    }

    /// Hint: the largest divisor whose window stays below `tau_s`.
    fn hint(&self, raise: &str, tau_s: f64, testcase: &str) -> String {
        let fits = (1..self.divisor).rev().find(|d| self.dt_s * f64::from(*d) < tau_s);
        let lower = match fits {
            Some(d) => format!("or lower simulation.rate_divisors.{} in {testcase} from {} to {d} or less", self.key, self.divisor),
            None => format!("or lower simulation.dt_s in {testcase}: even a divisor of 1 gives a {} s window", compact(self.dt_s)),
        };
        format!("raise {raise}, {lower}")
    }
}

/// Seconds, rounded to 9 significant digits so 100 × 0.1 shows as 10.
fn secs(x: f64) -> String {
    significant(x, 9)
}

fn significant(x: f64, digits: usize) -> String {
    compact(format!("{x:.*e}", digits - 1).parse().unwrap_or(x))
}

/// Every time constant of `v` that is not above its window under `t`.
pub fn check_windows(v: &VehicleConfig, t: &TestcaseConfig, plan: &Plan) -> Result<(), String> {
    let testcase = t.inputs.iter().find(|f| f.role == "testcase").map_or("the testcase", |f| f.display.as_str());
    let dt_s = plan.dt_s;
    let thermal = Window { key: "thermal", divisor: t.rates.thermal, dt_s };
    let coolant = Window { key: "coolant", divisor: t.rates.coolant, dt_s };
    let mut check = PairCheck::new(v);
    for short in plan.thermal.unstable_taus(thermal.s(), coolant.s()) {
        let (w, what) = if short.key == "coolant_tau_s" { (&coolant, "coolant") } else { (&thermal, if short.key == "battery_tau_s" { "battery" } else { "motor" }) };
        check.error(
            "thermal",
            short.key,
            format!(
                "must be > {} s, found {} s: the {what} temperature steps explicitly {}, and a time constant at or below its window makes it overshoot and diverge",
                secs(w.s()),
                compact(short.tau_s),
                w.every()
            ),
            Some(w.hint(&format!("thermal.{} above {} s", short.key, secs(w.s())), short.tau_s, testcase)),
        );
    }
    if matches!(v.hvac_choice, HvacChoice::CabinLoad | HvacChoice::HeatPump) {
        let top_speed_ms = t.cycle.as_ref().map_or(t.route.target_speed_kmh / 3.6, |c| c.max_speed_ms());
        check_cabin(&mut check, &cabin_params(v), &Window { key: "hvac", divisor: t.rates.hvac, dt_s }, top_speed_ms, testcase);
    }
    check.finish().map_err(|e| e.to_string())
}

/// The cabin update is explicit too: under control it relaxes with the
/// control time constant, switched off or saturated with its own.
fn check_cabin(check: &mut PairCheck<'_>, cabin: &CabinParams, w: &Window<'_>, top_speed_ms: f64, testcase: &str) {
    let control_tau_s = cabin.effective_control_tau_s();
    if control_tau_s <= w.s() {
        check.error(
            "hvac",
            "control_tau_s",
            format!(
                "must be > {} s, found {} s: the cabin temperature steps explicitly {}, and a control time constant at or below that window overshoots and diverges",
                secs(w.s()),
                compact(control_tau_s),
                w.every()
            ),
            Some(w.hint(&format!("hvac.control_tau_s above {} s", secs(w.s())), control_tau_s, testcase)),
        );
    }
    let passive_tau_s = cabin.passive_tau_s(top_speed_ms);
    if passive_tau_s <= w.s() {
        check.error(
            "hvac",
            "interior_thermal_mass_kjk",
            format!(
                "leaves the cabin a time constant of {} s (heat capacity {} J/K over the envelope and ventilation conductance at {} km/h), which must be > {} s: the cabin temperature steps explicitly {} and would overshoot and diverge whenever heating or cooling is off or at its limit",
                significant(passive_tau_s, 3),
                significant(cabin.heat_capacity_jk(), 3),
                significant(top_speed_ms * 3.6, 4),
                secs(w.s()),
                w.every()
            ),
            Some(w.hint("hvac.interior_thermal_mass_kjk or cabin_volume_m3, lower body_ua_wk, speed_ua_per_ms_wk or fresh_air_ach", passive_tau_s, testcase)),
        );
    }
}
