//! Calibration of one numeric vehicle parameter against a published
//! consumption figure (paper, "Calibration of regen_blend_factor"): patch
//! the value in the vehicle YAML text, reload, run, and solve
//! kWh/100 km = target with Brent's method on a sign-changing bracket.
//!
//! The patch is textual: the line `key: value` under the `section:`
//! block named by `yaml_path` (`section.key`) has its value replaced, so
//! comments and layout of the file survive in [`Calibration::patched_yaml`].
//!
//! The consumption is read on a [`Basis`]: at the battery terminals (DC,
//! the default) or at the wall, where published WLTP figures are measured.

use crate::plan::SlotFactory;
use crate::{NativeSlots, Simulation};
use std::path::Path;
use vehron_config::{parse_vehicle, FileSource, TestcaseConfig};
use vehron_core::slots::SlotLoadError;

/// Where the consumption that is matched to the target is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Basis {
    /// Net energy at the battery terminals per distance (`kwh_per_100km`).
    #[default]
    Dc,
    /// Energy at the wall per distance (`kwh_per_100km_wall`, see
    /// [`crate::plan::wall_energy_j`]).
    Wall,
}

impl Basis {
    /// The run's consumption on this basis, kWh/100 km (0 when the car did not move).
    pub fn kwh_per_100km(self, v: &vehron_config::VehicleConfig, r: &crate::RunResult) -> f64 {
        match self {
            Basis::Dc => r.kwh_per_100km(),
            Basis::Wall => {
                let km = r.distance_km();
                if km > 0.0 {
                    crate::plan::wall_energy_j(v, &r.ledger) / 3.6e6 / km * 100.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// Default search interval for `motor.regen_blend_factor` (β ∈ [0, 1]).
pub const BETA_BOUNDS: (f64, f64) = (0.0, 1.0);

#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Parameter value found.
    pub value: f64,
    pub achieved_kwh_per_100km: f64,
    /// achieved − target, kWh/100 km.
    pub residual: f64,
    /// Simulation runs made (including the two bracket ends).
    pub iterations: u32,
    /// The vehicle YAML with the value written in.
    pub patched_yaml: String,
}

#[derive(Debug, Clone, PartialEq)]
pub enum CalibrateError {
    /// `yaml_path` is not `section.key`, or the key is not in the file.
    PathNotFound(String),
    /// The key exists but its value is not a plain number.
    NotNumeric {
        path: String,
        found: String,
    },
    BadBounds(f64, f64),
    /// The target lies outside the consumption range spanned by the bounds.
    Unreachable {
        target: f64,
        lo: f64,
        hi: f64,
        kwh_at_lo: f64,
        kwh_at_hi: f64,
    },
    /// The patched file did not load.
    Config(String),
    /// A slot could not be filled (its kind decides the exit code).
    Setup(SlotLoadError),
    /// A model failed during a run.
    Run(String),
    NoConvergence {
        best_value: f64,
        best_kwh: f64,
        iterations: u32,
    },
}

impl std::fmt::Display for CalibrateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::PathNotFound(p) => write!(f, "`{p}` not found in the vehicle file (expected `section.key` with the key present)"),
            Self::NotNumeric { path, found } => write!(f, "`{path}` is `{found}`, not a number"),
            Self::BadBounds(a, b) => write!(f, "bounds [{a}, {b}] are not an interval"),
            Self::Unreachable { target, lo, hi, kwh_at_lo, kwh_at_hi } => {
                write!(f, "target {target:.3} kWh/100 km is unreachable: {kwh_at_lo:.3} kWh/100 km at {lo} and {kwh_at_hi:.3} kWh/100 km at {hi}")
            }
            Self::Config(e) => write!(f, "patched vehicle file does not load: {e}"),
            Self::Setup(e) => write!(f, "run could not start: {e}"),
            Self::Run(e) => write!(f, "run failed: {e}"),
            Self::NoConvergence { best_value, best_kwh, iterations } => {
                write!(f, "no convergence after {iterations} runs (best {best_value} → {best_kwh:.4} kWh/100 km)")
            }
        }
    }
}

impl std::error::Error for CalibrateError {}

/// Byte range of the value of `section.key` in `yaml` (the value only,
/// without a trailing comment).
fn locate(yaml: &str, yaml_path: &str) -> Result<(usize, usize), CalibrateError> {
    let not_found = || CalibrateError::PathNotFound(yaml_path.to_string());
    let (section, key) = yaml_path.split_once('.').ok_or_else(not_found)?;
    if section.is_empty() || key.is_empty() || key.contains('.') {
        return Err(not_found());
    }
    let mut offset = 0usize;
    let mut in_section = false;
    for line in yaml.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let body = line.trim_end_matches(['\n', '\r']);
        let trimmed = body.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let indent = body.len() - trimmed.len();
        if indent == 0 {
            in_section = trimmed.split_once(':').is_some_and(|(k, rest)| k.trim() == section && strip_comment(rest).trim().is_empty());
            continue;
        }
        if !in_section {
            continue;
        }
        let Some((k, rest)) = trimmed.split_once(':') else { continue };
        if k.trim() != key {
            continue;
        }
        let value = strip_comment(rest);
        let lead = value.len() - value.trim_start().len();
        let v = value.trim();
        let vstart = start + indent + k.len() + 1 + lead;
        if v.parse::<f64>().map_or(true, |x| !x.is_finite()) {
            return Err(CalibrateError::NotNumeric { path: yaml_path.to_string(), found: v.to_string() });
        }
        return Ok((vstart, vstart + v.len()));
    }
    Err(not_found())
}

fn strip_comment(s: &str) -> &str {
    // A `#` starts a comment when preceded by whitespace (plain scalars only).
    let b = s.as_bytes();
    for i in 0..b.len() {
        if b[i] == b'#' && (i == 0 || b[i - 1].is_ascii_whitespace()) {
            return &s[..i];
        }
    }
    s
}

/// Returns `yaml` with the numeric value at `yaml_path` replaced by `value`.
pub fn patch_value(yaml: &str, yaml_path: &str, value: f64) -> Result<String, CalibrateError> {
    let (a, b) = locate(yaml, yaml_path)?;
    let mut out = String::with_capacity(yaml.len() + 16);
    out.push_str(&yaml[..a]);
    out.push_str(&format_value(value));
    out.push_str(&yaml[b..]);
    Ok(out)
}

/// Reads the numeric value at `yaml_path`.
pub fn read_value(yaml: &str, yaml_path: &str) -> Result<f64, CalibrateError> {
    let (a, b) = locate(yaml, yaml_path)?;
    Ok(yaml[a..b].parse().expect("checked by locate"))
}

fn format_value(v: f64) -> String {
    // Shortest round-trip form, always with a decimal point so YAML reads a float.
    let s = format!("{v:?}");
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// One run of the vehicle text against the testcase: kWh/100 km (native
/// models only; see [`consumption_with`]).
pub fn consumption(vehicle_yaml: &str, vehicle_display: &str, base_dir: &Path, testcase: &TestcaseConfig, files: &dyn FileSource) -> Result<f64, CalibrateError> {
    consumption_with(vehicle_yaml, vehicle_display, base_dir, testcase, files, Basis::Dc, &NativeSlots)
}

/// One run on `basis` with the slots built by `slots` (the binary passes
/// its own factory, so WebAssembly models calibrate like they run).
pub fn consumption_with(
    vehicle_yaml: &str,
    vehicle_display: &str,
    base_dir: &Path,
    testcase: &TestcaseConfig,
    files: &dyn FileSource,
    basis: Basis,
    slots: &dyn SlotFactory,
) -> Result<f64, CalibrateError> {
    let v = parse_vehicle(vehicle_yaml.as_bytes(), vehicle_display, base_dir, files).map_err(|e| CalibrateError::Config(e.to_string()))?;
    let sim = Simulation::new(&v, testcase, slots).map_err(CalibrateError::Setup)?;
    let r = sim.run(crate::Recorder::none(), &mut |_, _| {}).map_err(|e| CalibrateError::Run(e.to_string()))?;
    Ok(basis.kwh_per_100km(&v, &r))
}

/// Solves kWh/100 km(value at `yaml_path`) = `target_kwh_per_100km` within
/// `bounds`, to `|achieved − target| ≤ tol_rel · target`, on the DC basis
/// with native models only (see [`calibrate_with`]).
#[allow(clippy::too_many_arguments)]
pub fn calibrate(
    vehicle_yaml: &str,
    vehicle_display: &str,
    base_dir: &Path,
    testcase: &TestcaseConfig,
    files: &dyn FileSource,
    yaml_path: &str,
    target_kwh_per_100km: f64,
    bounds: (f64, f64),
    tol_rel: f64,
) -> Result<Calibration, CalibrateError> {
    calibrate_with(vehicle_yaml, vehicle_display, base_dir, testcase, files, yaml_path, target_kwh_per_100km, bounds, tol_rel, Basis::Dc, &NativeSlots)
}

/// [`calibrate`] on `basis`, with every run's slots built by `slots`.
#[allow(clippy::too_many_arguments)]
pub fn calibrate_with(
    vehicle_yaml: &str,
    vehicle_display: &str,
    base_dir: &Path,
    testcase: &TestcaseConfig,
    files: &dyn FileSource,
    yaml_path: &str,
    target_kwh_per_100km: f64,
    bounds: (f64, f64),
    tol_rel: f64,
    basis: Basis,
    slots: &dyn SlotFactory,
) -> Result<Calibration, CalibrateError> {
    let (lo, hi) = bounds;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(CalibrateError::BadBounds(lo, hi));
    }
    locate(vehicle_yaml, yaml_path)?;
    let tol = tol_rel.abs().max(1e-12) * target_kwh_per_100km.abs().max(1e-9);
    let mut runs = 0u32;
    let mut eval = |x: f64| -> Result<f64, CalibrateError> {
        runs += 1;
        let text = patch_value(vehicle_yaml, yaml_path, x)?;
        consumption_with(&text, vehicle_display, base_dir, testcase, files, basis, slots)
    };
    let k_lo = eval(lo)?;
    let k_hi = eval(hi)?;
    let (mut a, mut fa) = (lo, k_lo - target_kwh_per_100km);
    let (mut b, mut fb) = (hi, k_hi - target_kwh_per_100km);
    let done = |x: f64, k: f64, runs: u32| -> Result<Calibration, CalibrateError> {
        Ok(Calibration { value: x, achieved_kwh_per_100km: k, residual: k - target_kwh_per_100km, iterations: runs, patched_yaml: patch_value(vehicle_yaml, yaml_path, x)? })
    };
    if fa.abs() <= tol {
        return done(a, k_lo, 2);
    }
    if fb.abs() <= tol {
        return done(b, k_hi, 2);
    }
    if fa.signum() == fb.signum() {
        return Err(CalibrateError::Unreachable { target: target_kwh_per_100km, lo, hi, kwh_at_lo: k_lo, kwh_at_hi: k_hi });
    }
    // Brent's method (inverse quadratic interpolation / secant, with bisection fallback).
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut bisected = true;
    let x_tol = 1e-9 * (hi - lo);
    for _ in 0..60 {
        let s_interp =
            if fa != fc && fb != fc { a * fb * fc / ((fa - fb) * (fa - fc)) + b * fa * fc / ((fb - fa) * (fb - fc)) + c * fa * fb / ((fc - fa) * (fc - fb)) } else { b - fb * (b - a) / (fb - fa) };
        let q = (3.0 * a + b) / 4.0;
        let between = (s_interp > q.min(b) && s_interp < q.max(b)) || (s_interp > b.min(q) && s_interp < b.max(q));
        let use_bisect = !between
            || (bisected && (s_interp - b).abs() >= (b - c).abs() / 2.0)
            || (!bisected && (s_interp - b).abs() >= (c - d).abs() / 2.0)
            || (bisected && (b - c).abs() < x_tol)
            || (!bisected && (c - d).abs() < x_tol);
        let s = if use_bisect { (a + b) / 2.0 } else { s_interp };
        bisected = use_bisect;
        let ks = eval(s)?;
        let fs = ks - target_kwh_per_100km;
        if fs.abs() <= tol || (b - a).abs() < x_tol {
            return done(s, ks, runs);
        }
        d = c;
        c = b;
        fc = fb;
        if fa.signum() != fs.signum() {
            b = s;
            fb = fs;
        } else {
            a = s;
            fa = fs;
        }
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
    }
    Err(CalibrateError::NoConvergence { best_value: b, best_kwh: fb + target_kwh_per_100km, iterations: runs })
}

#[cfg(test)]
mod tests {
    use super::*;

    const Y: &str = "vehicle:\n  name: x # motor: here\nmotor:\n  peak_power_kw: 100   # kW\n  regen_blend_factor: 0.5  # beta\n  model: analytical\ntyre:\n  regen_blend_factor: 9\n";

    #[test]
    fn patch_keeps_comments_and_section() {
        let p = patch_value(Y, "motor.regen_blend_factor", 0.75).unwrap();
        assert!(p.contains("  regen_blend_factor: 0.75  # beta\n"));
        assert!(p.contains("tyre:\n  regen_blend_factor: 9\n"));
        assert_eq!(read_value(&p, "motor.regen_blend_factor").unwrap(), 0.75);
        assert_eq!(patch_value(Y, "motor.peak_power_kw", 1.0).unwrap().lines().nth(3), Some("  peak_power_kw: 1.0   # kW"));
    }

    #[test]
    fn path_errors() {
        assert!(matches!(patch_value(Y, "motor.base_efficiency", 1.0), Err(CalibrateError::PathNotFound(_))));
        assert!(matches!(patch_value(Y, "regen_blend_factor", 1.0), Err(CalibrateError::PathNotFound(_))));
        assert!(matches!(patch_value(Y, "battery.capacity_kwh", 1.0), Err(CalibrateError::PathNotFound(_))));
        assert!(matches!(patch_value(Y, "motor.model", 1.0), Err(CalibrateError::NotNumeric { .. })));
    }
}
