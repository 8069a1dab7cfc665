//! Closed-form checks of the 2-RC model, run on the host
//! (`cargo test -p rust-ecm-battery`).

use crate::model::{Ecm2Rc, StepInput};
use vehron_guest::current_for_power as solve_current;
use crate::params::{EcmParams, PackSetup, param_infos};

fn setup() -> PackSetup {
    PackSetup {
        capacity_ah: 200.0,
        nominal_voltage_v: 400.0,
        internal_resistance_ohm: 0.08,
        soc_init: 0.8,
        soc_min: 0.05,
        soc_max: 0.98,
        max_charge_current_a: 400.0,
        max_discharge_current_a: 800.0,
        ambient_temp_k: 298.15,
        dt_s: 0.5,
    }
}

fn new_pack(setup: PackSetup, given: &[(&str, f64)]) -> Ecm2Rc {
    let given: Vec<(String, f64)> = given.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Ecm2Rc::new(
        setup,
        EcmParams::resolve(&setup, &given).expect("valid params"),
    )
}

fn assert_rel(actual: f64, expected: f64, tol: f64, what: &str) {
    let err = (actual - expected).abs() / expected.abs().max(1e-300);
    assert!(
        err <= tol,
        "{what}: {actual} vs {expected} (relative error {err:e})"
    );
}

/// The power that makes the pack deliver exactly `current_a` this step.
fn power_for_current(pack: &Ecm2Rc, dt_s: f64, current_a: f64) -> f64 {
    let src = pack.source(dt_s);
    (src.e_eff_v - src.r_eff_ohm * current_a) * current_a
}

#[test]
fn rc_branches_follow_the_analytic_step_response() {
    // A capacity so large the SoC (and so the OCV) hardly moves.
    let setup = PackSetup {
        capacity_ah: 1.0e9,
        ..setup()
    };
    let (r1, c1, r2, c2) = (0.05, 8000.0, 0.07, 35000.0);
    let mut pack = new_pack(
        setup,
        &[("r1_ohm", r1), ("c1_f", c1), ("r2_ohm", r2), ("c2_f", c2)],
    );
    let (dt, current) = (0.5, 100.0);
    for k in 1..=4000 {
        let p = power_for_current(&pack, dt, current);
        let out = pack
            .step(&StepInput {
                dt_s: dt,
                power_demand_w: p,
            })
            .unwrap();
        assert_rel(out.current_a, current, 1e-12, "current");
        let t = f64::from(k) * dt;
        let (v1, v2) = pack.rc_voltages();
        assert_rel(
            v1,
            r1 * current * (1.0 - (-t / (r1 * c1)).exp()),
            1e-9,
            "v_rc1",
        );
        assert_rel(
            v2,
            r2 * current * (1.0 - (-t / (r2 * c2)).exp()),
            1e-9,
            "v_rc2",
        );
    }
}

#[test]
fn rc_branches_relax_exponentially_at_zero_current() {
    let setup = PackSetup {
        capacity_ah: 1.0e9,
        ..setup()
    };
    let mut pack = new_pack(setup, &[]);
    let dt = 1.0;
    for _ in 0..600 {
        let p = power_for_current(&pack, dt, 150.0);
        pack.step(&StepInput {
            dt_s: dt,
            power_demand_w: p,
        })
        .unwrap();
    }
    let (v1_0, v2_0) = pack.rc_voltages();
    let (tau1, tau2) = (0.6 * 0.08 * 8000.0, 0.9 * 0.08 * 35000.0);
    for k in 1..=900 {
        let out = pack
            .step(&StepInput {
                dt_s: dt,
                power_demand_w: 0.0,
            })
            .unwrap();
        assert_eq!(out.current_a, 0.0);
        let t = f64::from(k) * dt;
        let (v1, v2) = pack.rc_voltages();
        assert_rel(v1, v1_0 * (-t / tau1).exp(), 1e-9, "v_rc1 relaxation");
        assert_rel(v2, v2_0 * (-t / tau2).exp(), 1e-9, "v_rc2 relaxation");
    }
}

#[test]
fn one_long_step_equals_many_short_ones_at_constant_current() {
    // The exponential update is exact for a current held over the step.
    let setup = PackSetup {
        capacity_ah: 1.0e9,
        ..setup()
    };
    let mut fine = new_pack(setup, &[]);
    let mut coarse = new_pack(setup, &[]);
    for _ in 0..10 {
        let p = power_for_current(&fine, 1.0, 120.0);
        fine.step(&StepInput {
            dt_s: 1.0,
            power_demand_w: p,
        })
        .unwrap();
    }
    let p = power_for_current(&coarse, 10.0, 120.0);
    coarse
        .step(&StepInput {
            dt_s: 10.0,
            power_demand_w: p,
        })
        .unwrap();
    let (f1, f2) = fine.rc_voltages();
    let (c1, c2) = coarse.rc_voltages();
    assert_rel(f1, c1, 1e-12, "v_rc1");
    assert_rel(f2, c2, 1e-12, "v_rc2");
}

#[test]
fn terminal_power_meets_the_demand_and_voltages_are_consistent() {
    let mut pack = new_pack(setup(), &[]);
    for (k, demand) in [40_000.0, -25_000.0, 0.0, 80_000.0, -60_000.0]
        .iter()
        .cycle()
        .take(50)
        .enumerate()
    {
        let src = pack.source(0.5);
        let soc_before = pack.soc();
        let out = pack
            .step(&StepInput {
                dt_s: 0.5,
                power_demand_w: *demand,
            })
            .unwrap();
        assert_rel(
            out.terminal_voltage_v * out.current_a + 1e-300,
            demand + 1e-300,
            1e-9,
            "power",
        );
        assert_rel(
            out.terminal_voltage_v,
            src.e_eff_v - src.r_eff_ohm * out.current_a,
            1e-12,
            "V",
        );
        assert_eq!(
            out.ocv_v, src.ocv_v,
            "step {k}: OCV is taken at the start of the step"
        );
        assert_rel(
            out.soc,
            soc_before - out.current_a * 0.5 / (200.0 * 3600.0),
            1e-15,
            "soc",
        );
        assert_rel(
            out.loss_power_w + 1e-300,
            (out.ocv_v - out.terminal_voltage_v) * out.current_a + 1e-300,
            1e-12,
            "loss",
        );
    }
}

#[test]
fn ocv_curve_matches_its_closed_form() {
    let pack = new_pack(setup(), &[]);
    let (e, f, k) = (360.0, 432.0, 0.08);
    assert_rel(pack.ocv(0.5), (e + f) / 2.0, 1e-15, "ocv(0.5)");
    assert_rel(
        pack.ocv(0.0),
        e - k * (f - e) * 2f64.tanh(),
        1e-15,
        "ocv(0)",
    );
    assert_rel(
        pack.ocv(1.0),
        f + k * (f - e) * 2f64.tanh(),
        1e-15,
        "ocv(1)",
    );
    assert_eq!(pack.ocv(1.3), pack.ocv(1.0), "soc is clamped to [0, 1]");
}

#[test]
fn demand_beyond_peak_power_delivers_the_peak_current() {
    let (e, r) = (400.0, 0.1);
    let peak = e * e / (4.0 * r);
    assert_eq!(solve_current(e, r, 2.0 * peak), e / (2.0 * r));
    assert_rel(
        solve_current(e, r, peak),
        e / (2.0 * r),
        1e-12,
        "at the peak",
    );
    assert_eq!(solve_current(e, r, 0.0), 0.0);
    assert!(solve_current(e, r, -50_000.0) < 0.0);
}

#[test]
fn current_is_clamped_to_the_c_rate_limits() {
    let mut pack = new_pack(setup(), &[]);
    let out = pack
        .step(&StepInput {
            dt_s: 0.5,
            power_demand_w: 1.0e6,
        })
        .unwrap();
    assert_eq!(out.current_a, 800.0);
    let out = pack
        .step(&StepInput {
            dt_s: 0.5,
            power_demand_w: -1.0e6,
        })
        .unwrap();
    assert_eq!(out.current_a, -400.0);
}

#[test]
fn soc_gating_and_headroom_keep_the_window() {
    // Nearly empty: the headroom rule caps the current so soc lands on soc_min.
    let low = PackSetup {
        capacity_ah: 1.0,
        soc_init: 0.0501,
        ..setup()
    };
    let mut pack = new_pack(low, &[]);
    let out = pack
        .step(&StepInput {
            dt_s: 1.0,
            power_demand_w: 100_000.0,
        })
        .unwrap();
    assert_rel(out.current_a, 0.0001 * 3600.0, 1e-9, "headroom current");
    assert_eq!(out.soc, 0.05);
    assert_eq!(out.max_discharge_power_w, 0.0);
    assert!(out.max_charge_power_w > 0.0);
    let out = pack
        .step(&StepInput {
            dt_s: 1.0,
            power_demand_w: 100_000.0,
        })
        .unwrap();
    assert_eq!(out.current_a, 0.0, "gated at soc_min");

    let high = PackSetup {
        capacity_ah: 1.0,
        soc_init: 0.9799,
        ..setup()
    };
    let mut pack = new_pack(high, &[]);
    let out = pack
        .step(&StepInput {
            dt_s: 1.0,
            power_demand_w: -100_000.0,
        })
        .unwrap();
    assert_rel(out.current_a, -0.0001 * 3600.0, 1e-9, "headroom current");
    assert_eq!(out.soc, 0.98);
    assert_eq!(out.max_charge_power_w, 0.0);
    let out = pack
        .step(&StepInput {
            dt_s: 1.0,
            power_demand_w: -100_000.0,
        })
        .unwrap();
    assert_eq!(out.current_a, 0.0, "gated at soc_max");
}

#[test]
fn power_limits_follow_the_rint_formulas_with_the_effective_source() {
    let mut pack = new_pack(setup(), &[]);
    let src = pack.source(0.5);
    let out = pack
        .step(&StepInput {
            dt_s: 0.5,
            power_demand_w: 10_000.0,
        })
        .unwrap();
    let (e, r) = (src.e_eff_v, src.r_eff_ohm);
    let i_d = 800f64.min(e / (2.0 * r));
    assert_rel(
        out.max_discharge_power_w,
        (e - r * i_d) * i_d,
        1e-15,
        "discharge limit",
    );
    assert_rel(
        out.max_charge_power_w,
        (e + r * 400.0) * 400.0,
        1e-15,
        "charge limit",
    );
}

#[test]
fn defaults_come_from_the_setup() {
    let s = setup();
    let p = EcmParams::resolve(&s, &[]).unwrap();
    assert_eq!(p.r0_ohm, 0.08);
    assert_rel(p.r1_ohm, 0.048, 1e-15, "r1");
    assert_rel(p.r2_ohm, 0.072, 1e-15, "r2");
    assert_eq!((p.c1_f, p.c2_f, p.ocv_shape_gain), (8000.0, 35000.0, 0.08));
    assert_rel(p.ocv_empty_v, 360.0, 1e-15, "E");
    assert_rel(p.ocv_full_v, 432.0, 1e-15, "F");
    // r1 and r2 follow a given r0.
    let p = EcmParams::resolve(&s, &[("r0_ohm".into(), 0.1)]).unwrap();
    assert_rel(p.r1_ohm, 0.06, 1e-15, "r1 from r0");
    assert_rel(p.r2_ohm, 0.09, 1e-15, "r2 from r0");
}

#[test]
fn bad_parameters_are_refused_with_a_clear_message() {
    let s = setup();
    let err = EcmParams::resolve(&s, &[("r3_ohm".into(), 1.0)]).unwrap_err();
    assert_eq!(
        err,
        "unknown parameter 'r3_ohm'; accepted: r0_ohm, r1_ohm, c1_f, r2_ohm, c2_f, \
         ocv_empty_v, ocv_full_v, ocv_shape_gain"
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = EcmParams::resolve(&s, &[("c1_f".into(), bad)]).unwrap_err();
        assert!(
            err.starts_with("parameter 'c1_f' must be finite and > 0"),
            "{err}"
        );
    }
    let err = EcmParams::resolve(&s, &[("c1_f".into(), 1.0), ("c1_f".into(), 2.0)]).unwrap_err();
    assert_eq!(err, "parameter 'c1_f' is given more than once");
    let err = EcmParams::resolve(&s, &[("ocv_full_v".into(), 300.0)]).unwrap_err();
    assert!(err.contains("must be above 'ocv_empty_v'"), "{err}");
}

#[test]
fn bad_setup_and_inputs_are_refused() {
    let err = PackSetup {
        soc_min: 0.9,
        soc_max: 0.5,
        ..setup()
    }
    .validate()
    .unwrap_err();
    assert!(err.contains("soc-min"), "{err}");
    let err = PackSetup {
        dt_s: f64::NAN,
        ..setup()
    }
    .validate()
    .unwrap_err();
    assert!(err.contains("dt-s"), "{err}");
    let mut pack = new_pack(setup(), &[]);
    assert!(
        pack.step(&StepInput {
            dt_s: 0.5,
            power_demand_w: f64::NAN
        })
        .is_err()
    );
    assert!(
        pack.step(&StepInput {
            dt_s: f64::INFINITY,
            power_demand_w: 1.0
        })
        .is_err()
    );
    assert!(
        pack.step(&StepInput {
            dt_s: 0.0,
            power_demand_w: 1.0
        })
        .is_err()
    );
}

#[test]
fn describe_lists_every_parameter_with_units() {
    let infos = param_infos();
    assert_eq!(infos.len(), 8);
    for p in &infos {
        assert!(!p.unit.is_empty() && !p.description.is_empty(), "{p:?}");
        // A reported 0.0 marks a setup-derived default, and the text says so.
        assert_eq!(
            p.default_value == 0.0,
            p.description.contains("reported as 0"),
            "{p:?}"
        );
    }
}

#[test]
fn loss_as_specified_goes_negative_right_after_a_current_reversal() {
    // SPEC.md's loss is (OCV - V)*I: regen right after a long discharge
    // meets still-charged RC branches, so OCV - V > 0 while I < 0. The WIT
    // comment says loss >= 0; this pins the specified behaviour.
    let mut pack = new_pack(setup(), &[]);
    for _ in 0..2000 {
        pack.step(&StepInput {
            dt_s: 0.5,
            power_demand_w: 40_000.0,
        })
        .unwrap();
    }
    let out = pack
        .step(&StepInput {
            dt_s: 0.5,
            power_demand_w: -20_000.0,
        })
        .unwrap();
    assert!(out.current_a < 0.0);
    assert!(out.loss_power_w < 0.0, "loss {}", out.loss_power_w);
}
