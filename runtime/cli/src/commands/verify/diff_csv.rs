//! timeseries.csv of a package against its rerun, streamed line by line
//! (a range test has millions of rows): equal lines are skipped without
//! parsing; a differing line is compared cell by cell, by column name,
//! so a rerun by another version with columns added still lines up.

use std::io::BufRead;

/// What differs between two time series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CsvDiff {
    /// Data rows of the package and of the rerun.
    pub rows: (u64, u64),
    /// The first differing cell of a shared column.
    pub first: Option<CellDiff>,
    /// Rows (among those both have) with at least one differing cell.
    pub differing_rows: u64,
    /// Per column of the package, in its order: the column's comparison.
    pub columns: Vec<ColumnDiff>,
    /// Columns only the rerun has.
    pub only_rerun: Vec<String>,
    /// The header lines differ (names or order).
    pub header_differs: bool,
}

impl CsvDiff {
    pub fn identical(&self) -> bool {
        self.rows.0 == self.rows.1 && self.differing_rows == 0 && !self.header_differs && self.only_rerun.is_empty()
    }
}

/// One differing cell: data row (1-based), the row's time (s), both values.
#[derive(Debug, Clone, PartialEq)]
pub struct CellDiff {
    pub row: u64,
    pub time_s: String,
    pub column: String,
    pub old: String,
    pub new: String,
}

impl CellDiff {
    pub fn describe(&self) -> String {
        format!("row {} (t = {} s), column {}: {} in the package, {} rerun", self.row, self.time_s, self.column, self.old, self.new)
    }
}

/// How one column of the package compares.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnDiff {
    pub name: String,
    /// The rerun has this column.
    pub in_rerun: bool,
    /// Rows whose cells differ.
    pub differing: u64,
    /// Largest |new − old| of numeric cells, with its row and time_s.
    pub max_abs: Option<(f64, u64, String)>,
}

impl ColumnDiff {
    pub fn describe(&self) -> String {
        if !self.in_rerun {
            return format!("{}: absent from the rerun", self.name);
        }
        match (&self.max_abs, self.differing) {
            (_, 0) => format!("{}: matches", self.name),
            (Some((d, row, t)), n) => format!("{}: {n} rows differ, largest |difference| {d:.6e} at row {row} (t = {t} s)", self.name),
            (None, n) => format!("{}: {n} rows differ (not numbers)", self.name),
        }
    }
}

fn cells(line: &str) -> Vec<&str> {
    line.trim_end_matches(['\r', '\n']).split(',').collect()
}

/// Compares two CSV streams whose first line is the header.
pub fn compare_csv(package: impl BufRead, rerun: impl BufRead) -> std::io::Result<CsvDiff> {
    let mut a_lines = package.lines();
    let mut b_lines = rerun.lines();
    let a_head = a_lines.next().transpose()?.unwrap_or_default();
    let b_head = b_lines.next().transpose()?.unwrap_or_default();
    let (a_cols, b_cols): (Vec<String>, Vec<String>) = (cells(&a_head).iter().map(|s| s.to_string()).collect(), cells(&b_head).iter().map(|s| s.to_string()).collect());
    // For each package column, its index in the rerun.
    let map: Vec<Option<usize>> = a_cols.iter().map(|c| b_cols.iter().position(|d| d == c)).collect();
    // The time column: `t` in our series, `time_s` in a plain one.
    let time_at = a_cols.iter().position(|c| c == "t").or_else(|| a_cols.iter().position(|c| c == "time_s"));
    let mut diff = CsvDiff {
        header_differs: a_head != b_head,
        columns: a_cols.iter().zip(&map).map(|(name, m)| ColumnDiff { name: name.clone(), in_rerun: m.is_some(), differing: 0, max_abs: None }).collect(),
        only_rerun: b_cols.iter().filter(|c| !a_cols.contains(c)).cloned().collect(),
        ..Default::default()
    };
    let mut row = 0u64;
    loop {
        let (a, b) = (a_lines.next().transpose()?, b_lines.next().transpose()?);
        match (&a, &b) {
            (None, None) => break,
            (Some(_), None) => diff.rows.0 += 1,
            (None, Some(_)) => diff.rows.1 += 1,
            (Some(a), Some(b)) => {
                row += 1;
                diff.rows.0 += 1;
                diff.rows.1 += 1;
                if a != b || diff.header_differs {
                    compare_row(&mut diff, row, &cells(a), &cells(b), &map, time_at);
                }
            }
        }
    }
    Ok(diff)
}

fn compare_row(diff: &mut CsvDiff, row: u64, a: &[&str], b: &[&str], map: &[Option<usize>], time_at: Option<usize>) {
    let time = time_at.and_then(|i| a.get(i)).unwrap_or(&"?").to_string();
    let mut any = false;
    for (i, col) in diff.columns.iter_mut().enumerate() {
        let Some(j) = map[i] else { continue };
        let (x, y) = (a.get(i).copied().unwrap_or(""), b.get(j).copied().unwrap_or(""));
        if x == y {
            continue;
        }
        any = true;
        col.differing += 1;
        if let (Ok(p), Ok(q)) = (x.parse::<f64>(), y.parse::<f64>()) {
            let d = (q - p).abs();
            if col.max_abs.as_ref().is_none_or(|(m, _, _)| d > *m || (m.is_nan() && !d.is_nan())) {
                col.max_abs = Some((d, row, time.clone()));
            }
        }
        if diff.first.is_none() {
            diff.first = Some(CellDiff { row, time_s: time.clone(), column: col.name.clone(), old: x.to_string(), new: y.to_string() });
        }
    }
    diff.differing_rows += u64::from(any);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmp(a: &str, b: &str) -> CsvDiff {
        compare_csv(a.as_bytes(), b.as_bytes()).unwrap()
    }

    #[test]
    fn equal_series_are_identical() {
        let s = "time_s,speed_kmh\n0,0\n1,1.5\n";
        let d = cmp(s, s);
        assert!(d.identical(), "{d:?}");
        assert_eq!(d.rows, (2, 2));
    }

    #[test]
    fn the_first_differing_cell_names_row_time_and_column_and_rows_are_counted() {
        let d = cmp("time_s,speed_kmh,soc\n0,0,0.9\n1,1.5,0.8\n2,2,0.7\n", "time_s,speed_kmh,soc\n0,0,0.9\n1,1.5,0.81\n2,2.5,0.72\n");
        assert!(!d.identical());
        assert_eq!(d.first.as_ref().unwrap().describe(), "row 2 (t = 1 s), column soc: 0.8 in the package, 0.81 rerun");
        assert_eq!(d.differing_rows, 2);
        assert_eq!(d.columns[0].describe(), "time_s: matches");
        assert_eq!(d.columns[1].describe(), "speed_kmh: 1 rows differ, largest |difference| 5.000000e-1 at row 3 (t = 2 s)");
        let (m, row, _) = d.columns[2].max_abs.clone().unwrap();
        assert!((m - 0.02).abs() < 1e-12 && row == 3, "{m} {row}");
    }

    #[test]
    fn columns_line_up_by_name_and_extra_rows_or_columns_are_seen() {
        let d = cmp("time_s,a\n0,1\n1,2\n", "time_s,b,a\n0,9,1\n1,9,2\n2,9,3\n");
        assert!(d.header_differs && !d.identical());
        assert_eq!(d.differing_rows, 0, "column a agrees where both have rows");
        assert_eq!(d.only_rerun, ["b"]);
        assert_eq!(d.rows, (2, 3));
        let d = cmp("time_s,a\n0,1\n", "time_s\n0\n");
        assert_eq!(d.columns[1].describe(), "a: absent from the rerun");
    }
}
