//! Motor efficiency map reader: rows `speed_rpm,torque_nm,efficiency`
//! covering a full rectangular grid (every speed with every torque,
//! once). A ragged or incomplete grid is an error, not a silent fallback.

use crate::diag::{excerpt, ConfigError, Diags};
use crate::schema::compact;
use crate::yaml::Pos;

/// Axis ceilings, the same as the motor section's.
pub const MAX_SPEED_RPM: f64 = 100_000.0;
pub const MAX_TORQUE_NM: f64 = 100_000.0;

/// A rectangular grid, row-major: `eff[i_speed * torques.len() + i_torque]`.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorMap {
    pub speeds_rads: Vec<f64>,
    pub torques_nm: Vec<f64>,
    pub efficiency: Vec<f64>,
}

pub fn parse_motor_map(text: &str, file: &str) -> Result<MotorMap, ConfigError> {
    crate::diag::refuse_binary(file, text, "speed_rpm,torque_nm,efficiency")?;
    let mut d = Diags::new(file);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows: Vec<(f64, f64, f64, u32)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i as u32 + 1;
        let line = raw.trim_end_matches('\r').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let pos = Some(Pos { line: line_no, col: 1 });
        if rows.is_empty() && cells.first().is_some_and(|c| c.parse::<f64>().is_err()) {
            let header: Vec<String> = cells.iter().map(|c| c.to_ascii_lowercase()).collect();
            if header != ["speed_rpm", "torque_nm", "efficiency"] {
                d.error(pos, "", format!("unexpected header `{}`", excerpt(line)), Some("the columns are `speed_rpm,torque_nm,efficiency`".into()));
                return Err(ConfigError { diagnostics: d.items });
            }
            continue;
        }
        if cells.len() != 3 {
            d.error(pos, "", format!("expected 3 columns, found {}", cells.len()), Some("rows are `speed_rpm,torque_nm,efficiency`".into()));
            continue;
        }
        let nums: Vec<Option<f64>> = cells.iter().map(|c| c.parse::<f64>().ok().filter(|x| x.is_finite())).collect();
        match (nums[0], nums[1], nums[2]) {
            (Some(s), Some(t), Some(e)) => {
                if s < 0.0 {
                    d.error(pos, "", format!("speed {} rpm is negative", compact(s)), None);
                } else if s > MAX_SPEED_RPM {
                    d.error(
                        pos,
                        "",
                        format!("speed {} rpm is above {MAX_SPEED_RPM} rpm", compact(s)),
                        Some("the first column is the motor speed in rpm (motor.max_speed_rpm has the same ceiling)".into()),
                    );
                }
                if t.abs() > MAX_TORQUE_NM {
                    d.error(
                        pos,
                        "",
                        format!("torque {} N*m is outside -{MAX_TORQUE_NM}..={MAX_TORQUE_NM}", compact(t)),
                        Some("the second column is the motor torque in N*m (motor.peak_torque_nm has the same ceiling)".into()),
                    );
                }
                if !(e > 0.0 && e <= 1.0) {
                    d.error(pos, "", format!("efficiency {} is outside (0, 1]", compact(e)), Some("efficiencies are fractions, e.g. 0.93, not percent".into()));
                }
                // `-0` and `0` are one grid line (adding 0.0 turns -0.0 into 0.0);
                // the axes below are deduplicated and searched by total order.
                rows.push((s + 0.0, t + 0.0, e, line_no));
            }
            _ => d.error(pos, "", format!("`{}` has a cell that is not a finite number", excerpt(line)), None),
        }
    }
    if d.has_errors() {
        return Err(ConfigError { diagnostics: d.items });
    }
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let mut torques: Vec<f64> = rows.iter().map(|r| r.1).collect();
    for axis in [&mut speeds, &mut torques] {
        axis.sort_by(f64::total_cmp);
        axis.dedup();
    }
    if speeds.len() < 2 || torques.len() < 2 {
        d.error(
            None,
            "",
            format!("the map has {} speed(s) and {} torque(s); at least 2 of each are needed", speeds.len(), torques.len()),
            Some("give a grid of rows covering every speed with every torque".into()),
        );
        return Err(ConfigError { diagnostics: d.items });
    }
    let nt = torques.len();
    let mut eff = vec![f64::NAN; speeds.len() * nt];
    for &(s, t, e, line) in &rows {
        let i = speeds.binary_search_by(|x| x.total_cmp(&s)).unwrap();
        let j = torques.binary_search_by(|x| x.total_cmp(&t)).unwrap();
        if !eff[i * nt + j].is_nan() {
            d.error(Some(Pos { line, col: 1 }), "", format!("point ({} rpm, {} N*m) is given twice", compact(s), compact(t)), None);
        }
        eff[i * nt + j] = e;
    }
    if let Some(k) = eff.iter().position(|e| e.is_nan()) {
        let missing = eff.iter().filter(|e| e.is_nan()).count();
        d.error(
            None,
            "",
            format!("the grid is not rectangular: {missing} point(s) missing, first at ({} rpm, {} N*m)", speeds[k / nt], torques[k % nt]),
            Some(format!("{} speeds × {} torques need {} rows", speeds.len(), nt, speeds.len() * nt)),
        );
    }
    if d.has_errors() {
        return Err(ConfigError { diagnostics: d.items });
    }
    Ok(MotorMap { speeds_rads: speeds.iter().map(|s| s * std::f64::consts::PI / 30.0).collect(), torques_nm: torques, efficiency: eff })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_grid_loads_in_order() {
        let m = parse_motor_map("speed_rpm,torque_nm,efficiency\n1000,0,0.8\n0,0,0.7\n0,100,0.75\n1000,100,0.9\n", "m.csv").unwrap();
        assert_eq!(m.torques_nm, vec![0.0, 100.0]);
        assert_eq!(m.efficiency, vec![0.7, 0.75, 0.8, 0.9]);
    }

    #[test]
    fn ragged_and_missing_points_are_errors() {
        let e = parse_motor_map("0,0,0.7\n0,100,0.75\n1000,0,0.8\n", "m.csv").unwrap_err();
        assert!(e.to_string().contains("not rectangular: 1 point(s) missing, first at (1000 rpm, 100 N*m)"), "{e}");
        let e = parse_motor_map("0,0,0.7,1\n", "m.csv").unwrap_err();
        assert!(e.to_string().contains("m.csv:1:1: expected 3 columns, found 4"), "{e}");
        let e = parse_motor_map("0,0,93\n", "m.csv").unwrap_err();
        assert!(e.to_string().contains("outside (0, 1]"));
    }

    #[test]
    fn negative_zero_is_the_same_grid_line_as_zero() {
        let m = parse_motor_map("-0,0,0.7\n0,100,0.75\n1000,-0,0.8\n1000,100,0.9\n", "m.csv").unwrap();
        assert_eq!(m.efficiency, vec![0.7, 0.75, 0.8, 0.9]);
    }
}
