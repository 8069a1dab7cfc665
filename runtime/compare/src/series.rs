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

/// Buckets per series: about one per pixel of a plot's width.
pub const BUCKETS: usize = 1024;

/// The columns the overlay plots draw, in this order, and how each is
/// scaled to its axis (W → kW, SoC → %).
pub const PLOTTED: [(&str, f64); 6] = [("v_kmh", 1.0), ("soc", 100.0), ("p_batt_w", 1e-3), ("t_batt_c", 1.0), ("t_motor_c", 1.0), ("t_cabin_c", 1.0)];

/// The time column.
const TIME: &str = "t";

/// Smallest and largest value of one series in one time bucket, each
/// with its time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extremes {
    min: (f64, f64),
    max: (f64, f64),
}

impl Extremes {
    fn merge(a: Option<Extremes>, b: Option<Extremes>) -> Option<Extremes> {
        match (a, b) {
            (Some(a), Some(b)) => Some(Extremes { min: if b.min.1 < a.min.1 { b.min } else { a.min }, max: if b.max.1 > a.max.1 { b.max } else { a.max } }),
            (a, None) => a,
            (None, b) => b,
        }
    }
}

/// The envelope of every plotted column of one package.
#[derive(Debug, Clone)]
pub struct Series {
    /// Time of the last row, s.
    pub t_end_s: f64,
    pub rows: u64,
    /// Width of one bucket, s (doubles as the run outgrows [`BUCKETS`]).
    width_s: f64,
    /// Per column of [`PLOTTED`], per bucket.
    buckets: Vec<Vec<Option<Extremes>>>,
}

impl Series {
    fn new() -> Self {
        Series { t_end_s: 0.0, rows: 0, width_s: 0.0, buckets: vec![Vec::new(); PLOTTED.len()] }
    }

    /// Adds one row: its time and the value of each plotted column.
    /// Non-finite values are left out (there is nothing to draw).
    pub fn push(&mut self, t: f64, values: &[f64; PLOTTED.len()]) {
        self.rows += 1;
        self.t_end_s = self.t_end_s.max(t);
        if self.width_s <= 0.0 {
            // The first row's time is one recorded step: a fine start.
            self.width_s = if t > 0.0 { t } else { 1.0 };
        }
        let mut index = (t.max(0.0) / self.width_s) as usize;
        while index >= BUCKETS {
            for col in &mut self.buckets {
                let merged: Vec<Option<Extremes>> = col.chunks(2).map(|p| Extremes::merge(p[0], p.get(1).copied().flatten())).collect();
                *col = merged;
            }
            self.width_s *= 2.0;
            index = (t.max(0.0) / self.width_s) as usize;
        }
        for (col, &v) in self.buckets.iter_mut().zip(values) {
            if col.len() <= index {
                col.resize(index + 1, None);
            }
            if v.is_finite() {
                col[index] = Extremes::merge(col[index], Some(Extremes { min: (t, v), max: (t, v) }));
            }
        }
    }

    /// The points to draw of column `column` (a name in [`PLOTTED`]):
    /// each bucket's minimum and maximum, in time order.
    pub fn points(&self, column: &str) -> Vec<(f64, f64)> {
        let Some(c) = PLOTTED.iter().position(|(n, _)| *n == column) else { return Vec::new() };
        let mut out = Vec::with_capacity(2 * BUCKETS);
        for e in self.buckets[c].iter().flatten() {
            let (first, second) = if e.max.0 < e.min.0 { (e.max, e.min) } else { (e.min, e.max) };
            out.push(first);
            if second != first {
                out.push(second);
            }
        }
        out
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

    #[test]
    fn a_long_run_stays_within_the_buckets_and_keeps_its_peaks() {
        let mut s = Series::new();
        for i in 1..=200_000u32 {
            let t = f64::from(i) * 0.1;
            let v = if i == 123_457 { 500.0 } else { (t / 50.0).sin() };
            s.push(t, &[v; PLOTTED.len()]);
        }
        let pts = s.points("v_kmh");
        assert!(pts.len() <= 2 * BUCKETS, "{} points", pts.len());
        assert!(pts.len() > BUCKETS, "about two per bucket: {}", pts.len());
        assert!(pts.iter().any(|p| p.1 == 500.0), "the one-row peak survives");
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0), "points in time order");
        assert_eq!(s.t_end_s, 20_000.0);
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
