//! DC fast-charging curve (`charging.dc_curve_file`): rows `soc,power_kw`,
//! the power the vehicle draws at its inlet by state of charge, as
//! published charging curves show it. SoC strictly increasing in 0..=1,
//! power in 0..=5000 kW (the `dc_power_limit_kw` ceiling); at least two
//! rows. The charger reads it linearly between rows, flat beyond the ends
//! (`vehron_models::charger::PowerCurve`).

use crate::diag::{excerpt, ConfigError, Diags};
use crate::files::{FileSource, InputFile};
use crate::schema::compact;
use crate::yaml::{Node, Pos};
use std::path::Path;

/// Highest inlet power of a curve row, kW (as `charging.dc_power_limit_kw`).
pub const MAX_POWER_KW: f64 = 5000.0;

#[derive(Debug, Clone, PartialEq)]
pub struct DcCurve {
    pub soc: Vec<f64>,
    pub power_kw: Vec<f64>,
}

const COLUMNS: &str = "soc,power_kw";

pub fn parse_dc_curve(text: &str, file: &str) -> Result<DcCurve, ConfigError> {
    crate::diag::refuse_binary(file, text, COLUMNS)?;
    let mut d = Diags::new(file);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut curve = DcCurve { soc: Vec::new(), power_kw: Vec::new() };
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim_end_matches('\r').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let pos = Some(Pos { line: i as u32 + 1, col: 1 });
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if !header_seen && curve.soc.is_empty() && cells.first().is_some_and(|c| c.parse::<f64>().is_err()) {
            header_seen = true;
            if cells.iter().map(|c| c.to_ascii_lowercase()).collect::<Vec<_>>() != ["soc", "power_kw"] {
                d.error(pos, "", format!("unexpected header `{}`", excerpt(line)), Some(format!("the columns are `{COLUMNS}`")));
                return Err(ConfigError { diagnostics: d.items });
            }
            continue;
        }
        row(&mut d, pos, &cells, &mut curve);
    }
    if curve.soc.len() < 2 && d.items.is_empty() {
        d.error(None, "", format!("needs at least 2 rows, found {}", curve.soc.len()), Some(format!("rows are `{COLUMNS}`, SoC increasing from 0 to 1")));
    }
    d.finish()?;
    Ok(curve)
}

/// Checks one data row and appends it.
fn row(d: &mut Diags, pos: Option<Pos>, cells: &[&str], curve: &mut DcCurve) {
    if cells.len() != 2 {
        d.error(pos, "", format!("expected 2 columns, found {}", cells.len()), Some(format!("rows are `{COLUMNS}`")));
        return;
    }
    let num = |c: &str| c.parse::<f64>().ok().filter(|x| x.is_finite());
    let (Some(soc), Some(p)) = (num(cells[0]), num(cells[1])) else {
        d.error(pos, "", format!("expected two finite numbers, found `{}`", excerpt(&cells.join(","))), Some(format!("rows are `{COLUMNS}`")));
        return;
    };
    if !(0.0..=1.0).contains(&soc) {
        d.error(pos, "", format!("SoC {} lies outside 0..=1", compact(soc)), Some("the first column is the state of charge as a fraction".into()));
    } else if curve.soc.last().is_some_and(|&last| soc <= last) {
        d.error(pos, "", format!("SoC {} does not increase (the row before has {})", compact(soc), compact(*curve.soc.last().unwrap())), Some("sort the rows by SoC, each SoC once".into()));
    }
    if !(0.0..=MAX_POWER_KW).contains(&p) {
        d.error(pos, "", format!("power {} kW lies outside 0..={MAX_POWER_KW}", compact(p)), Some("the second column is the inlet power in kW".into()));
    }
    curve.soc.push(soc);
    curve.power_kw.push(p);
}

/// Reads `charging.dc_curve_file` of a vehicle, if given, recording the
/// file among the inputs.
pub fn read_dc_curve(path: Option<&str>, d: &mut Diags, node: Option<&Node>, files: &dyn FileSource, base_dir: &Path, inputs: &mut Vec<InputFile>) -> Option<DcCurve> {
    let path = path?;
    let reference = crate::Reference {
        files,
        base_dir,
        kind: "param_table",
        role: "dc_curve".into(),
        pos: crate::key_pos(node, "dc_curve_file"),
        yaml_path: "charging.dc_curve_file",
        hint: "relative paths are resolved against the vehicle file's folder",
    };
    reference.read_parsed(path, d, inputs, parse_dc_curve)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_rows_and_skips_comments() {
        let c = parse_dc_curve("soc,power_kw\n0.1,150\n0.5,100\n# comment\n0.9,20\n", "c.csv").unwrap();
        assert_eq!((c.soc, c.power_kw), (vec![0.1, 0.5, 0.9], vec![150.0, 100.0, 20.0]));
    }

    #[test]
    fn bad_rows_are_located() {
        let e = parse_dc_curve("soc,power_kw\n0.5,100\n0.4,90\n1.2,-1\n0.9\n", "c.csv").unwrap_err().to_string();
        assert!(e.contains("c.csv:3:1: SoC 0.4 does not increase (the row before has 0.5)"), "{e}");
        assert!(e.contains("c.csv:4:1: SoC 1.2 lies outside 0..=1"), "{e}");
        assert!(e.contains("c.csv:4:1: power -1 kW lies outside 0..=5000"), "{e}");
        assert!(e.contains("c.csv:5:1: expected 2 columns, found 1"), "{e}");
        assert!(parse_dc_curve("soc,kw\n0,1\n", "c.csv").unwrap_err().to_string().contains("unexpected header `soc,kw`"));
        assert!(parse_dc_curve("soc,power_kw\n0,1\n", "c.csv").unwrap_err().to_string().contains("needs at least 2 rows, found 1"));
    }
}
