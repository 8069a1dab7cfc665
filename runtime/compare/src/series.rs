//! The plotted columns of a package's `timeseries.csv`, reduced while
//! reading to a per-pixel min/max envelope, so a run of any length costs
//! the same memory and draws as readably as a short one.
//!
//! The file is read by vehron's own writer's rules: plain CSV, the header
//! on the first line, one row per line, no quoting (no column we read is
//! text). Only the columns in [`PLOTTED`] are parsed.

use crate::CompareError;
use std::io::{BufRead, BufReader};
use std::path::Path;
use vehron_case::envelope::{Envelope, Sample};

/// The columns the overlay plots draw, in this order, and how each is
/// scaled to its axis (W → kW, SoC → %).
pub const PLOTTED: [(&str, f64); 6] = [("v_kmh", 1.0), ("soc", 100.0), ("p_batt_w", 1e-3), ("t_batt_c", 1.0), ("t_motor_c", 1.0), ("t_cabin_c", 1.0)];

/// The time column.
const TIME: &str = "t";

/// The envelope of every plotted column of one package: the case
/// writer's own, so a comparison draws a run exactly as its package does.
pub struct Series {
    envelope: Envelope<{ PLOTTED.len() }>,
}

impl std::fmt::Debug for Series {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Series").field("rows", &self.rows()).field("t_end_s", &self.t_end_s()).finish_non_exhaustive()
    }
}

impl Series {
    fn new() -> Self {
        Series { envelope: Envelope::new() }
    }

    /// Adds one row: its time and the value of each plotted column.
    pub fn push(&mut self, t: f64, values: &[f64; PLOTTED.len()]) {
        self.envelope.push(t, values);
    }

    /// Time of the last row, s.
    pub fn t_end_s(&self) -> f64 {
        self.envelope.t_end_s()
    }

    pub fn rows(&self) -> u64 {
        self.envelope.rows()
    }

    /// The buckets of column `column` (a name in [`PLOTTED`]) in time order.
    pub fn samples(&self, column: &str) -> Vec<Sample> {
        PLOTTED.iter().position(|(n, _)| *n == column).map_or_else(Vec::new, |c| self.envelope.samples(c))
    }
}

/// Reads the plotted columns of `path`. A missing column, a ragged row or
/// a cell that is not a number is an error naming the file, line and column.
pub fn read(path: &Path) -> Result<Series, CompareError> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| CompareError::input(format!("cannot read {shown}: {}", vehron_config::io_reason(&e)), None))?;
    let mut lines = BufReader::new(file).lines();
    let header = match lines.next() {
        Some(Ok(h)) => h,
        Some(Err(e)) => return Err(CompareError::input(format!("cannot read {shown}: {e}"), None)),
        None => return Err(CompareError::input(format!("{shown}: the file is empty; expected a header line"), None)),
    };
    let names: Vec<&str> = header.trim_end_matches('\r').split(',').collect();
    let find = |col: &str| {
        names.iter().position(|n| *n == col).ok_or_else(|| {
            CompareError::input(
                format!("{shown}:1: the time series has no column `{col}` (needed for the overlay plots)"),
                Some("timeseries.csv as vehron writes it has `t`, `v_kmh`, `soc`, `p_batt_w` and the temperatures".into()),
            )
        })
    };
    let time = find(TIME)?;
    let wanted: Vec<usize> = PLOTTED.iter().map(|(n, _)| find(n)).collect::<Result<_, _>>()?;
    let mut series = Series::new();
    let mut values = [0.0; PLOTTED.len()];
    for (i, line) in lines.enumerate() {
        let line_no = i + 2;
        let line = line.map_err(|e| CompareError::input(format!("{shown}:{line_no}: cannot read: {e}"), None))?;
        if line.is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.trim_end_matches('\r').split(',').collect();
        if cells.len() != names.len() {
            return Err(CompareError::input(format!("{shown}:{line_no}: {} cells, the header has {}", cells.len(), names.len()), None));
        }
        let number = |col: usize| {
            cells[col].parse::<f64>().map_err(|_| CompareError::input(format!("{shown}:{line_no}: column `{}` holds `{}`, not a number", names[col], vehron_core::text::excerpt(cells[col], 40)), None))
        };
        let t = number(time)?;
        for (k, &col) in wanted.iter().enumerate() {
            values[k] = number(col)? * PLOTTED[k].1;
        }
        series.push(t, &values);
    }
    Ok(series)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_case::envelope::BUCKETS;

    #[test]
    fn a_long_run_stays_within_the_buckets_and_keeps_its_peaks() {
        let mut s = Series::new();
        for i in 1..=200_000u32 {
            let t = f64::from(i) * 0.1;
            let v = if i == 123_457 { 500.0 } else { (t / 50.0).sin() };
            s.push(t, &[v; PLOTTED.len()]);
        }
        let samples = s.samples("v_kmh");
        assert!(samples.len() <= BUCKETS && samples.len() > BUCKETS / 2, "{} buckets", samples.len());
        assert!(samples.iter().any(|b| b.max == 500.0), "the one-row peak survives");
        assert!(samples.windows(2).all(|w| w[0].t1_s < w[1].t0_s), "buckets in time order");
        assert_eq!((s.t_end_s(), s.rows()), (20_000.0, 200_000));
        assert!(s.samples("no_such_column").is_empty());
    }

    #[test]
    fn a_missing_column_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("timeseries.csv");
        std::fs::write(&p, "t,v_kmh,soc,p_batt_w,t_batt_c,t_motor_c\n0.1,1,1,1,1,1\n").unwrap();
        let e = read(&p).unwrap_err();
        assert!(e.message.contains("no column `t_cabin_c`"), "{}", e.message);
    }

    #[test]
    fn a_bad_cell_is_located() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("timeseries.csv");
        std::fs::write(&p, "t,v_kmh,soc,p_batt_w,t_batt_c,t_motor_c,t_cabin_c,x\n0.1,1,1,1,1,1,1,False\n0.2,1,x,1,1,1,1,True\n").unwrap();
        let e = read(&p).unwrap_err();
        assert!(e.message.contains(":3: column `soc` holds `x`"), "{}", e.message);
    }
}
