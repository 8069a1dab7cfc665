//! Generates docs/validation.md:
//!
//!     cargo run --release -p vehron-engine --example validation_report > docs/validation.md
//!
//! For each reference case A–F: the uncalibrated (β = 1) energy budget,
//! the calibrated β and its budget, the published figure, the VEHRON
//! paper's result, and the paper's analytic road-load decomposition; for
//! the WLTP cases A–D also β and the gaps on the wall basis.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_core::{G_MS2, RHO_AIR_KGM3};
use vehron_engine::calibrate::{calibrate_with, patch_value, read_value, Basis, CalibrateError, Calibration, BETA_BOUNDS};
use vehron_engine::*;

struct Case {
    id: &'static str,
    file: &'static str,
    testcase: &'static str,
    target: f64,
    target_kind: &'static str,
    paper_kwh: f64,
    paper_beta: f64,
    /// Paper budget table (Wh): aero, roll, inertia, drive, regen, aux, hvac, net (WLTP cases only).
    paper_budget: Option<[f64; 8]>,
}

const CASES: &[Case] = &[
    Case {
        id: "A",
        file: "case_a_compact_fastback_84kwh",
        testcase: "wltc_class3b",
        target: 13.5,
        target_kind: "WLTP",
        paper_kwh: 13.21,
        paper_beta: 0.83,
        paper_budget: Some([933.0, 1010.0, 2037.0, 3964.0, 1045.0, 100.0, 53.0, 3073.0]),
    },
    Case {
        id: "B",
        file: "case_b_large_fastback_82kwh",
        testcase: "wltc_class3b",
        target: 14.3,
        target_kind: "WLTP",
        paper_kwh: 14.02,
        paper_beta: 0.61,
        paper_budget: Some([978.0, 983.0, 1842.0, 3779.0, 670.0, 100.0, 53.0, 3262.0]),
    },
    Case {
        id: "C",
        file: "case_c_compact_suv_65kwh_awd",
        testcase: "wltc_class3b",
        target: 18.0,
        target_kind: "WLTP",
        paper_kwh: 17.81,
        paper_beta: 0.72,
        paper_budget: Some([1343.0, 1322.0, 2167.0, 4847.0, 868.0, 110.0, 54.0, 4143.0]),
    },
    Case {
        id: "D",
        file: "case_d_city_hatchback_52kwh",
        testcase: "wltc_class3b",
        target: 13.9,
        target_kind: "WLTP",
        paper_kwh: 13.78,
        paper_beta: 0.72,
        paper_budget: Some([1211.0, 874.0, 1529.0, 3660.0, 598.0, 90.0, 53.0, 3205.0]),
    },
    Case {
        id: "E",
        file: "case_e_suv_coupe_59kwh",
        testcase: "midc",
        target: 59.0 / 535.0 * 100.0,
        target_kind: "ARAI-implied (59 kWh / 535 km)",
        paper_kwh: 12.05,
        paper_beta: 0.80,
        paper_budget: None,
    },
    Case {
        id: "F",
        file: "case_f_compact_suv_40kwh",
        testcase: "midc",
        target: 40.5 / 465.0 * 100.0,
        target_kind: "ARAI-implied (40.5 kWh / 465 km)",
        paper_kwh: 13.37,
        paper_beta: 0.72,
        paper_budget: None,
    },
];

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
}

/// One run's budget, Wh (and kWh/100 km).
#[derive(Clone, Copy, Default)]
struct Budget {
    aero: f64,
    roll: f64,
    /// Kinetic energy put in during accelerating steps: Σ max(½m(v₁² − v₀²), 0).
    inertia_pos: f64,
    traction: f64,
    braking: f64,
    drive: f64,
    regen: f64,
    friction: f64,
    aux: f64,
    hvac: f64,
    net: f64,
    km: f64,
    kwh100: f64,
    /// Energy at the wall per distance (`kwh_per_100km_wall`).
    wall_kwh100: f64,
    residual: f64,
    /// Paper's analytic decomposition: ∫½ρCdAv³dt, ∫m g Crr v dt.
    an_aero: f64,
    an_roll: f64,
}

fn run(yaml: &str, display: &str, base: &Path, t: &TestcaseConfig) -> Budget {
    let fs = Filesystem { packaged: None };
    let v = parse_vehicle(yaml.as_bytes(), display, base, &fs).expect("vehicle loads");
    let r = Simulation::new(&v, t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap();
    let m = v.body.mass_kg + v.body.payload_kg + t.payload_kg();
    let cda = v.body.drag_coefficient * v.body.frontal_area_m2;
    let crr = v.tyre.rolling_resistance_coeff;
    let dt = r.dt_s * r.record_stride as f64;
    let (mut inertia, mut an_aero, mut an_roll) = (0.0, 0.0, 0.0);
    let mut v0 = r.initial.v_ms;
    for row in &r.rows {
        let v1 = row.bus.v_ms;
        inertia += (0.5 * m * (v1 * v1 - v0 * v0)).max(0.0);
        let vm3 = (v0.powi(3) + v1.powi(3)) / 2.0;
        an_aero += 0.5 * RHO_AIR_KGM3 * cda * vm3 * dt;
        an_roll += m * G_MS2 * crr * (v0 + v1) / 2.0 * dt;
        v0 = v1;
    }
    let l = &r.ledger;
    let wh = |j: f64| j / 3600.0;
    let [a, b] = l.balance_residuals();
    Budget {
        aero: wh(l.aero_j),
        roll: wh(l.rolling_j),
        inertia_pos: wh(inertia),
        traction: wh(l.wheel_traction_j),
        braking: wh(l.wheel_braking_j),
        drive: wh(l.drive_j),
        regen: wh(l.regen_j),
        friction: wh(l.friction_brake_j),
        aux: wh(l.aux_j),
        hvac: wh(l.hvac_j),
        net: wh(l.net_j()),
        km: r.distance_km(),
        kwh100: r.kwh_per_100km(),
        wall_kwh100: Basis::Wall.kwh_per_100km(&v, &r),
        residual: a.max(b),
        an_aero: wh(an_aero),
        an_roll: wh(an_roll),
    }
}

fn row(out: &mut String, label: &str, b: &Budget, beta: f64) {
    writeln!(
        out,
        "| {label} | {beta:.4} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | **{:.2}** |",
        b.aero, b.roll, b.inertia_pos, b.traction, b.braking, b.drive, b.regen, b.aux, b.hvac, b.net, b.kwh100
    )
    .unwrap();
}

/// One row of the DC-vs-wall table: the gaps at β = 1 and the calibrated
/// β on both bases.
fn basis_row(out: &mut String, c: &Case, b1: &Budget, dc: &Result<Calibration, CalibrateError>, wall: &Result<Calibration, CalibrateError>) {
    let gap = |k: f64| (k - c.target) / c.target * 100.0;
    let beta = |r: &Result<Calibration, CalibrateError>| match r {
        Ok(k) => format!("{:.4}", k.value),
        Err(CalibrateError::Unreachable { .. }) => "unreachable (> 1)".into(),
        Err(e) => format!("— ({e})"),
    };
    writeln!(out, "| {} | {:.2} | {:.2} | {:+.1} % | {} | {:.2} | {:+.1} % | {} |", c.id, c.target, b1.kwh100, gap(b1.kwh100), beta(dc), b1.wall_kwh100, gap(b1.wall_kwh100), beta(wall)).unwrap();
}

fn main() {
    let fs = Filesystem { packaged: None };
    let mut out = String::new();
    let mut summary = String::new();
    let mut detail = String::new();
    let mut bases = String::new();
    writeln!(bases, "| case | target kWh/100 km | DC β = 1 | gap DC | β DC | wall β = 1 | gap wall | β wall |").unwrap();
    writeln!(bases, "|---|---|---|---|---|---|---|---|").unwrap();
    writeln!(summary, "| case | cycle | target kWh/100 km | β = 1 | gap β = 1 | β in file | file kWh/100 km | gap | calibrated β | calibrated kWh/100 km | runs | paper kWh/100 km (β) |").unwrap();
    writeln!(summary, "|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
    for c in CASES {
        let vpath = resources().join("vehicles").join(format!("{}.yaml", c.file));
        let tpath = resources().join("testcases").join(format!("{}.yaml", c.testcase));
        let yaml = std::fs::read_to_string(&vpath).unwrap();
        let base = vpath.parent().unwrap();
        let display = format!("resources/vehicles/{}.yaml", c.file);
        let t = load_testcase(&tpath, &fs).unwrap();
        let beta_file = read_value(&yaml, "motor.regen_blend_factor").unwrap();
        let b1 = run(&patch_value(&yaml, "motor.regen_blend_factor", 1.0).unwrap(), &display, base, &t);
        let bf = run(&yaml, &display, base, &t);
        let calibrate = |basis| calibrate_with(&yaml, &display, base, &t, &fs, "motor.regen_blend_factor", c.target, BETA_BOUNDS, 1e-4, basis, &NativeSlots);
        let cal = calibrate(Basis::Dc);
        if c.target_kind == "WLTP" {
            basis_row(&mut bases, c, &b1, &cal, &calibrate(Basis::Wall));
        }
        let gap = |k: f64| (k - c.target) / c.target * 100.0;
        let (cal_beta, cal_kwh, runs, bc) = match &cal {
            Ok(k) => (format!("{:.4}", k.value), format!("{:.3}", k.achieved_kwh_per_100km), k.iterations.to_string(), Some((k.value, run(&k.patched_yaml, &display, base, &t)))),
            Err(e) => (format!("— ({e})"), "—".into(), "—".into(), None),
        };
        writeln!(
            summary,
            "| {} | {} | {:.2} ({}) | {:.2} | {:+.1} % | {:.4} | {:.2} | {:+.1} % | {} | {} | {} | {:.2} ({:.2}) |",
            c.id,
            c.testcase,
            c.target,
            c.target_kind,
            b1.kwh100,
            gap(b1.kwh100),
            beta_file,
            bf.kwh100,
            gap(bf.kwh100),
            cal_beta,
            cal_kwh,
            runs,
            c.paper_kwh,
            c.paper_beta
        )
        .unwrap();

        writeln!(detail, "### Case {} — `{}.yaml` on `{}.yaml` ({:.3} km)\n", c.id, c.file, c.testcase, b1.km).unwrap();
        writeln!(detail, "| run | β | E_aero | E_roll | E_inertia+ | W_traction | W_braking | E_drive | E_regen | E_aux | E_hvac | E_net | kWh/100 km |").unwrap();
        writeln!(detail, "|---|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
        row(&mut detail, "uncalibrated", &b1, 1.0);
        row(&mut detail, "file β", &bf, beta_file);
        if let Some((beta, b)) = &bc {
            row(&mut detail, "calibrated", b, *beta);
        }
        if let Some(p) = c.paper_budget {
            writeln!(
                detail,
                "| paper (VEHRON 0.2.2) | {:.2} | {:.0} | {:.0} | {:.0} | — | — | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.2} |",
                c.paper_beta, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], c.paper_kwh
            )
            .unwrap();
        } else {
            writeln!(detail, "| paper (VEHRON 0.2.2) | {:.2} | — | — | — | — | — | — | — | — | — | — | {:.2} |", c.paper_beta, c.paper_kwh).unwrap();
        }
        writeln!(
            detail,
            "\nAnalytic (paper §Analytical Energy Budget, no (1 + 0.01 v) factor): ∫½ρC_dA v³ dt = {:.0} Wh (simulated aero {:.0} Wh, {:+.1} %), ∫m g C_rr v dt = {:.0} Wh (simulated rolling {:.0} Wh, {:+.1} % — the engine's (1 + 0.01 v) correction). Friction braking at β = 1: {:.0} Wh (regen ceiling and the 0.5 m/s cut-off). Largest books residual over the runs: {:.1e}. Physics floor (lossless drivetrain, every joule of kinetic energy recovered, same aux and HVAC): (E_aero + E_roll + E_aux + E_hvac) / distance = {:.2} kWh/100 km vs target {:.2}.\n",
            b1.an_aero, b1.aero, (b1.aero / b1.an_aero - 1.0) * 100.0, b1.an_roll, b1.roll, (b1.roll / b1.an_roll - 1.0) * 100.0, b1.friction,
            b1.residual.max(bf.residual).max(bc.as_ref().map_or(0.0, |x| x.1.residual)),
            (b1.aero + b1.roll + b1.aux + b1.hvac) / 10.0 / b1.km,
            c.target
        )
        .unwrap();
        eprintln!("case {} done: β=1 {:.3}, file {:.3}, cal {}", c.id, b1.kwh100, bf.kwh100, cal_beta);
    }
    out.push_str(HEAD);
    out.push_str("\n## Summary\n\n");
    out.push_str(&summary);
    out.push_str(DEFS);
    out.push_str(BASES_HEAD);
    out.push_str(&bases);
    out.push_str(BASES_TAIL);
    out.push_str("\n## Energy budgets (Wh)\n\n");
    out.push_str(&detail);
    out.push_str(TAIL);
    out.push_str(FASTSIM_LINK);
    print!("{out}");
}

/// The FASTSim 3.1 cross-check is generated by its own script (it needs FASTSim).
const FASTSIM_LINK: &str = "\nA cross-check of battery-terminal consumption against FASTSim 3.1 on WLTC 3b, UDDS and HWFET is in [validation-fastsim.md](validation-fastsim.md) (generated by `scripts/fastsim_crosscheck.py`).\n";

const HEAD: &str = "<!-- Generated by `cargo run --release -p vehron-engine --example validation_report > docs/validation.md`; do not edit by hand. -->
# Validation: reference cases A–F

Six reference vehicles (`resources/vehicles/case_*.yaml`) built from public
specification data with the VEHRON paper's estimation method (frontal area
from width × height × body factor, C_rr by tyre class, efficiency classes
for reducer, motor and inverter). Each header lists every value's source
and every estimate's reason. Cases A–D run one pass of WLTC class 3b
(`resources/testcases/wltc_class3b.yaml`, 23 °C, driver + 90 kg test-mass
allowance); E–F one pass of MIDC (`resources/testcases/midc.yaml`, 25 °C,
driver + 75 kg). The only calibrated parameter is the regen blend factor β
(`motor.regen_blend_factor`), solved by `vehron_engine::calibrate::calibrate`
(Brent's method on β ∈ [0, 1], tolerance 0.01 % of the target).
";

const DEFS: &str = "
Gaps are (simulated − target) / target. \"β in file\" is the value written in
the vehicle YAML (the calibrated value rounded to 4 decimals, or, where the
target is out of reach, the bound nearest the target, β = 1).

### Definitions

* **E_aero, E_roll** — the engine's wheel-side work of the aerodynamic and
  rolling forces (ledger `aero_j`, `rolling_j`); rolling includes the
  engine's (1 + 0.01 v) speed correction.
* **E_inertia+** — kinetic energy put into the vehicle during accelerating
  steps, Σ max(½ m (v_{k+1}² − v_k²), 0) over the recorded steps. The
  ledger's `inertia_j` is the *net* inertial work (≈ 0 over a cycle that
  starts and ends at rest), so it is not shown; E_inertia+ is the quantity
  the paper's budget tables call E_inertia (its upper bound on what regen
  could recover).
* **W_traction / W_braking** — positive and negative wheel work asked by the
  trace (`wheel_traction_j`, `wheel_braking_j`). W_braking is the braking
  opportunity β scales.
* **E_drive** — DC energy into the traction inverter; **E_regen** — DC
  energy the battery took back; **E_aux**, **E_hvac** — DC loads;
  **E_net** = E_drive − E_regen + E_aux + E_hvac (`net_j`), and kWh/100 km =
  E_net / distance (`RunResult::kwh_per_100km`).
";

const BASES_HEAD: &str = "
## DC and wall basis (WLTP cases A–D)

A published WLTP figure is energy at the wall: the AC recharge energy after
the test divided by its distance. The table above compares it with our net
energy at the battery terminals (`kwh_per_100km`, `vehron calibrate --basis
dc`, the default and what the vehicle files were calibrated on). The wall
basis (`kwh_per_100km_wall`, `--basis wall`) puts the run's energy back
through the vehicle's AC charger (`charging.charge_efficiency_ac`) and the
pack's charging loss at that power, after the pack's own discharge losses:
wall = (terminal energy + battery internal losses) / (η_charger × η_battery
charge). The gaps are at β = 1; β is the calibrated blend factor on each
basis (\"unreachable\" where even β = 1 stays above the target). The files
keep their DC-basis β.

";

const BASES_TAIL: &str = "
**What β absorbs.** β is the one fitted parameter, so it soaks up every
difference between this model and the test. On the DC basis that includes
the recharge losses a published figure carries and terminal energy does
not: the AC charger (η = 0.95 by default; no case file sets it), the pack's
charging loss and its discharge loss during the drive (together the wall
figure lies 6–9 % above the DC one for A–D). DC β is pushed down to waste
braking energy in their place. On the wall basis those are modelled and β
is left with the rest: drivetrain spin losses (bearings, gear churning, an
inverter idling at zero torque), brake drag, tyre losses beyond the class
C_rr, HVAC and 12 V loads other than our constants, the test-mass and
coast-down conventions, the SoC window and temperature of the test charge,
and the regen strategy itself. For A, C and D the wall figure at β = 1 is
already above the target: with all the braking energy the regen path can
take, the model still draws more at the wall than the published figure, so
no β in [0, 1] fits, and the surplus lies in the estimated efficiencies
(motor and inverter classes, the 0.84–0.85 regen path, the regen ceiling
and cut-off speed), the default charger efficiency, or a published figure
that belongs to the most efficient trim. Only B keeps a wall β. The vehicle
files keep their DC-basis β, so packaged results do not move; compare with
published figures on the wall basis, and read neither β as a measured
regen share.
";

const TAIL: &str = "
## Reading the gaps

* **Uncalibrated (β = 1) runs sit below the targets for A–D** by the share of
  braking energy a real car leaves to friction brakes or never sees as
  regen, plus everything this model does not carry (wheel bearings and
  brake drag, tyre losses beyond the class C_rr, the charger-to-battery and
  battery losses that a wall-to-wheel WLTP figure includes, thermal
  management). β absorbs all of that, so a calibrated β is a *fit*
  parameter for this model and cycle, not a measured regen share; it should
  not be compared across models, and a β near or outside [0, 1] means the
  physical parameters, not the regen strategy, are off.
* **Published WLTP figures are AC (wall) energy** per distance after the
  full test procedure; our E_net is battery-terminal energy, so on the DC
  basis the charger and battery recharge losses are inside β (see \"DC and
  wall basis\" above for the wall-basis fit).
* **E and F (MIDC)**: ARAI publishes only a certified range; \"implied
  consumption\" is usable battery energy / range, which assumes the full
  nameplate capacity was used and ignores the test's charging losses. For
  **F** (40.5 kWh / 465 km = 8.71 kWh/100 km) the target sits below the
  physics floor printed under its table: the aero and rolling work of a
  ~1.6 t crossover with C_d A ≈ 0.86 m² over the 10.67 km MIDC, plus modest
  aux and HVAC, already exceeds 8.71 kWh/100 km before any motor, inverter,
  reducer or regen-path loss and with all kinetic energy recovered. No β in
  [0, 1] (nor any physically meaningful parameter set near the public data)
  reaches it; the calibration reports the target unreachable and the file
  keeps the bound nearest the target, β = 1. The paper reaches the same
  conclusion (+53.5 % gap). Likely causes are on the certification side:
  ARAI ranges are measured to the vehicle's own cut-off with gross rather
  than usable capacity in the ratio, at low speed where aero matters
  little, with test-mass and coast-down conventions we do not reproduce.
  The ARAI figure should not be used as a calibration target for this
  class of model.
* **E**: the BE 6 target (11.03) is above its physics floor, so it is not
  ruled out by road load alone, but with this drivetrain and regen path it
  needs more than β = 1 (+17.8 % at β = 1). Its kerb mass (1950 kg) and C_d
  (0.27) are unverified estimates (see the file header); a lighter or
  slipperier real car, a 25 °C HVAC trim the test does not include, and the
  same ARAI conventions as for F can each account for part of the gap. The
  file keeps β = 1. The paper's result is +9.2 %.
* **MIDC HVAC**: the MIDC testcase runs at 25 °C against a 22 °C set-point,
  so the cabin model cools ~3 K (≈ 85 Wh over 1180 s); this alone is
  ≈ 0.8 kWh/100 km of the E and F gaps.
* **Differences from the paper's budget table**: the paper's runs used
  VEHRON 0.2.2 (regen requested in proportion to brake force and capped by
  0.45 × P_peak, inverter fixed at 0.97), our engine uses the blended model
  of the paper's equations (β × kinetic power, capped by the configured
  ceiling) and the configured inverter efficiency; our files set the regen
  path efficiency from the reducer × motor × inverter chain (0.84–0.85)
  instead of VEHRON's fixed 0.70 (with 0.70, A and D cannot reach their
  targets for any β ≤ 1); and our masses, C_rr and test-mass allowance differ. Calibrated β values therefore differ from
  the paper's even where the consumption matches.
";
