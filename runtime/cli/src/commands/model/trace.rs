//! The input trace of `vehron model test`: a CSV file with a header row
//! naming, per column, one field of the slot's WIT input record (`-` as
//! `_`, units in the names), then one row per step. Blank lines and lines
//! starting with `#` are skipped. A column left out takes its fallback
//! (see [`Fallback`]); an unknown or repeated column, a missing required
//! one, a ragged row, or a cell that is not what its column holds is an
//! error at its line and column. Read bounded, like a drive cycle.

use crate::error::CliError;
use std::path::Path;
use vehron_config::yaml::Pos;
use vehron_config::ConfigError;

/// What one column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Cell {
    /// Any finite number.
    Number,
    /// A finite number > 0 (a time step).
    Positive,
    /// A finite number >= 0 (a speed, an irradiance).
    NonNegative,
    /// A temperature in kelvin, > 0.
    Kelvin,
    /// `0`/`1` or `true`/`false`.
    Flag,
    /// A whole number 0..=1000 (occupants).
    Count,
}

/// What a left-out column becomes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Fallback {
    /// The column must be there.
    Required,
    /// The setup's field of the same meaning (`dt_s`, a temperature).
    Setup,
    /// This value.
    Value(f64),
    /// The model's own previous output (the HVAC cabin temperature): a
    /// closed loop, as in a vehicle run.
    FedBack,
}

/// One column a slot's trace may have.
#[derive(Debug, Clone, Copy)]
pub(super) struct InputCol {
    pub name: &'static str,
    pub cell: Cell,
    pub fallback: Fallback,
}

/// A trace read against a slot's columns: per row its line in the file
/// and, per column of the slot (in the slot's order), the value or
/// `None` when the file leaves the column out.
pub(super) struct Trace {
    pub display: String,
    pub rows: Vec<(u32, Vec<Option<f64>>)>,
}

pub(super) fn read(path: &Path, slot: &str, cols: &[InputCol]) -> Result<Trace, CliError> {
    let display = path.display().to_string();
    let bytes = vehron_config::read_bounded(path, vehron_config::InputKind::DriveCycle).map_err(|e| CliError::input(format!("{display}: {}", e.message), e.hint))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| at(&display, None, "", format!("is not UTF-8 text (invalid byte at offset {})", e.valid_up_to()), None))?;
    parse(text.strip_prefix('\u{feff}').unwrap_or(text), &display, slot, cols)
}

fn at(file: &str, pos: Option<Pos>, column: &str, message: String, hint: Option<String>) -> CliError {
    ConfigError::single(file, pos, column, message, hint).into()
}

fn parse(text: &str, display: &str, slot: &str, cols: &[InputCol]) -> Result<Trace, CliError> {
    let names = || cols.iter().map(|c| c.name).collect::<Vec<_>>().join(", ");
    let mut lines = text.lines().enumerate().map(|(i, l)| (i as u32 + 1, l.strip_suffix('\r').unwrap_or(l))).filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(at(display, None, "", "has no header row".into(), Some(format!("the first row names the columns; a {slot} trace has {}", names()))));
    };
    // Which slot column each file column fills.
    let mut filled: Vec<usize> = Vec::new();
    for (name, col) in cells(header) {
        let pos = Some(Pos { line: header_line, col });
        let Some(i) = cols.iter().position(|c| c.name == name) else {
            let hint = match vehron_config::diag::did_you_mean(name, cols.iter().map(|c| c.name)) {
                Some(close) => format!("did you mean `{close}`? a {slot} trace has the columns {}", names()),
                None => format!("a {slot} trace has the columns {} (the WIT input record's fields, `-` as `_`)", names()),
            };
            return Err(at(display, pos, name, format!("unknown column `{}`", vehron_config::diag::excerpt(name)), Some(hint)));
        };
        if filled.contains(&i) {
            return Err(at(display, pos, name, format!("column `{name}` appears twice"), None));
        }
        filled.push(i);
    }
    if let Some(missing) = cols.iter().enumerate().find(|(i, c)| c.fallback == Fallback::Required && !filled.contains(i)).map(|(_, c)| c) {
        return Err(at(
            display,
            Some(Pos { line: header_line, col: 1 }),
            "",
            format!("the {slot} trace needs a `{}` column", missing.name),
            Some(format!("a {slot} trace has the columns {}", names())),
        ));
    }
    let mut rows = Vec::new();
    for (line, text) in lines {
        let got = cells(text);
        if got.len() != filled.len() {
            return Err(at(display, Some(Pos { line, col: 1 }), "", format!("this row has {} cells; the header has {} columns", got.len(), filled.len()), None));
        }
        let mut values = vec![None; cols.len()];
        for ((cell, col), &i) in got.into_iter().zip(&filled) {
            let v = value(cell, cols[i].cell)
                .map_err(|expected| at(display, Some(Pos { line, col }), cols[i].name, format!("expected {expected}, found `{}`", vehron_config::diag::excerpt(cell)), None))?;
            values[i] = Some(v);
        }
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(at(display, None, "", "has a header but no rows".into(), Some("one row per step".into())));
    }
    Ok(Trace { display: display.to_string(), rows })
}

/// The cells of a row, trimmed, with the 1-based column each starts at.
fn cells(line: &str) -> Vec<(&str, u32)> {
    let mut out = Vec::new();
    let mut start = 0;
    for piece in line.split(',') {
        let lead = piece.len() - piece.trim_start().len();
        out.push((piece.trim(), (line[..start + lead].chars().count() + 1) as u32));
        start += piece.len() + 1;
    }
    out
}

/// The cell's value, or what the column expected.
fn value(text: &str, cell: Cell) -> Result<f64, &'static str> {
    if cell == Cell::Flag {
        return match text {
            "0" | "false" => Ok(0.0),
            "1" | "true" => Ok(1.0),
            _ => Err("0, 1, true or false"),
        };
    }
    let x: f64 = text.parse().ok().filter(|x: &f64| x.is_finite()).ok_or(match cell {
        Cell::Count => "a whole number 0..=1000",
        Cell::Kelvin => "a finite temperature in kelvin (> 0; 25 °C is 298.15)",
        _ => "a finite number",
    })?;
    match cell {
        Cell::Positive if x <= 0.0 => Err("a number > 0"),
        Cell::NonNegative if x < 0.0 => Err("a number >= 0"),
        Cell::Kelvin if x <= 0.0 => Err("a finite temperature in kelvin (> 0; 25 °C is 298.15)"),
        Cell::Count if !(x.fract() == 0.0 && (0.0..=1000.0).contains(&x)) => Err("a whole number 0..=1000"),
        _ => Ok(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const COLS: &[InputCol] = &[
        InputCol { name: "dt_s", cell: Cell::Positive, fallback: Fallback::Setup },
        InputCol { name: "power_demand_w", cell: Cell::Number, fallback: Fallback::Required },
        InputCol { name: "plugged_in", cell: Cell::Flag, fallback: Fallback::Value(0.0) },
    ];

    fn err(text: &str) -> String {
        parse(text, "t.csv", "battery", COLS).err().expect("refused").to_string()
    }

    #[test]
    fn columns_in_any_order_and_left_out() {
        let t = parse("# a comment\npower_demand_w, plugged_in\n\n1e3,true\r\n-5,0\n", "t.csv", "battery", COLS).unwrap();
        assert_eq!(t.rows, vec![(4, vec![None, Some(1e3), Some(1.0)]), (5, vec![None, Some(-5.0), Some(0.0)])]);
    }

    #[test]
    fn each_fault_is_located() {
        assert!(err("power_demand_w,pluged_in\n1,0\n").contains("t.csv:1:16: pluged_in: unknown column `pluged_in`"), "{}", err("power_demand_w,pluged_in\n1,0\n"));
        assert!(err("power_demand_w,pluged_in\n1,0\n").contains("did you mean `plugged_in`?"));
        assert!(err("power_demand_w,power_demand_w\n1,1\n").contains("t.csv:1:16: power_demand_w: column `power_demand_w` appears twice"));
        assert!(err("dt_s\n1\n").contains("needs a `power_demand_w` column"));
        assert!(err("power_demand_w,dt_s\n1,0.5\n2\n").contains("t.csv:3:1: this row has 1 cells; the header has 2 columns"));
        assert!(err("power_demand_w,dt_s\n1,0.5\nNaN,0.5\n").contains("t.csv:3:1: power_demand_w: expected a finite number, found `NaN`"));
        assert!(err("power_demand_w,dt_s\n1,0\n").contains("t.csv:2:3: dt_s: expected a number > 0, found `0`"));
        assert!(err("power_demand_w,plugged_in\n1,yes\n").contains("expected 0, 1, true or false"));
        assert!(err("power_demand_w\n").contains("has a header but no rows"));
        assert!(err("").contains("has no header row"));
    }
}
