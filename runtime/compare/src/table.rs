//! A section as a grid of strings (header + rows), shared by the
//! terminal and Markdown outputs, and the terminal's column alignment.

use crate::model::{Kind, Row, Section};

/// Shown for a value a package lacks.
pub const ABSENT: &str = "—";

/// A grid: the first column is the key (left-aligned), the others values.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

fn value(row: &Row, i: usize) -> String {
    row.values.get(i).cloned().flatten().map_or_else(|| ABSENT.to_string(), |v| v.shown())
}

/// The Δ cell of package `i` for a row without numbers: blank when the
/// same as the baseline, `differs` otherwise.
fn text_delta(row: &Row, i: usize) -> String {
    if row.values.first() == row.values.get(i) {
        String::new()
    } else {
        "differs".into()
    }
}

/// The grid of `section` for `labels` (one per package). Figures get,
/// for two packages, separate Δ and Δ% columns; for more, one Δ column
/// per package after its value (`+1.2 (+3%)`), so five stay readable.
pub fn grid(section: &Section, labels: &[String]) -> Grid {
    let n = labels.len();
    let mut header = vec!["key".to_string()];
    match section.kind {
        Kind::Differences => header.extend(labels.iter().cloned()),
        Kind::Figures if n == 2 => header.extend([labels[0].clone(), labels[1].clone(), format!("Δ {}−{}", labels[1], labels[0]), "Δ%".into()]),
        Kind::Figures => {
            header.push(labels[0].clone());
            for l in &labels[1..] {
                header.push(l.clone());
                header.push(format!("Δ{l}"));
            }
        }
    }
    let rows = section
        .rows
        .iter()
        .map(|row| {
            let mut cells = vec![row.key.clone()];
            match section.kind {
                Kind::Differences => cells.extend((0..n).map(|i| value(row, i))),
                Kind::Figures if n == 2 => {
                    cells.push(value(row, 0));
                    cells.push(value(row, 1));
                    match row.delta(1) {
                        Some(d) => cells.extend([d.abs_shown(), d.rel_shown()]),
                        None if row.numeric() => cells.extend([ABSENT.into(), ABSENT.into()]),
                        None => cells.extend([text_delta(row, 1), String::new()]),
                    }
                }
                Kind::Figures => {
                    cells.push(value(row, 0));
                    for i in 1..n {
                        cells.push(value(row, i));
                        cells.push(match row.delta(i) {
                            Some(d) => format!("{} ({})", d.abs_shown(), d.rel_shown()),
                            None if row.numeric() => ABSENT.into(),
                            None => text_delta(row, i),
                        });
                    }
                }
            }
            cells
        })
        .collect();
    Grid { header, rows }
}

/// Cuts `text` to `max` characters, the last one an ellipsis.
pub fn shorten(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        text.chars().take(max.saturating_sub(1)).collect::<String>() + "…"
    }
}

/// The grid as aligned terminal lines, indented by two spaces: the key
/// column left-aligned, values right-aligned, two spaces between columns.
/// Cells are cut to `max_key` (the key) and `max_cell` characters.
pub fn aligned(grid: &Grid, max_key: usize, max_cell: usize) -> Vec<String> {
    let clip = |i: usize, s: &str| shorten(&vehron_core::text::terminal(s), if i == 0 { max_key } else { max_cell });
    let all: Vec<Vec<String>> = std::iter::once(&grid.header).chain(&grid.rows).map(|r| r.iter().enumerate().map(|(i, c)| clip(i, c)).collect()).collect();
    let cols = grid.header.len();
    let widths: Vec<usize> = (0..cols).map(|c| all.iter().filter_map(|r| r.get(c)).map(|s| s.chars().count()).max().unwrap_or(0)).collect();
    all.iter()
        .map(|r| {
            let mut line = String::from(" ");
            for (c, cell) in r.iter().enumerate() {
                let pad = widths[c] - cell.chars().count();
                line.push(' ');
                if c == 0 {
                    line.push_str(cell);
                    line.push_str(&" ".repeat(pad));
                } else {
                    line.push(' ');
                    line.push_str(&" ".repeat(pad));
                    line.push_str(cell);
                }
            }
            line.trim_end().to_string()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Val;

    fn figures(values: Vec<Vec<Option<Val>>>) -> Section {
        let rows = values.into_iter().enumerate().map(|(i, values)| Row { key: format!("key_{i}"), values }).collect();
        Section::new("s", "S", Kind::Figures, rows)
    }

    fn labels(n: usize) -> Vec<String> {
        (0..n).map(crate::build::label).collect()
    }

    #[test]
    fn two_packages_get_delta_and_percent_columns() {
        let s = figures(vec![vec![Some(Val::Num(80.0)), Some(Val::Num(70.0))], vec![Some(Val::Num(0.0)), Some(Val::Num(1.0))], vec![Some(Val::Num(1.0)), None]]);
        let g = grid(&s, &labels(2));
        assert_eq!(g.header, ["key", "A", "B", "Δ B−A", "Δ%"]);
        assert_eq!(g.rows[0], ["key_0", "80", "70", "-10", "-12.5%"]);
        assert_eq!(g.rows[1], ["key_1", "0", "1", "+1", "—"], "zero baseline: no percentage");
        assert_eq!(g.rows[2], ["key_2", "1", "—", "—", "—"], "a value one package lacks");
    }

    #[test]
    fn five_packages_put_each_delta_after_its_value() {
        let s = figures(vec![(0..5).map(|i| Some(Val::Num(10.0 + f64::from(i)))).collect()]);
        let g = grid(&s, &labels(5));
        assert_eq!(g.header, ["key", "A", "B", "ΔB", "C", "ΔC", "D", "ΔD", "E", "ΔE"]);
        assert_eq!(g.rows[0][3], "+1 (+10%)");
        assert_eq!(g.rows[0][9], "+4 (+40%)");
    }

    #[test]
    fn columns_align_and_long_cells_are_cut() {
        let g = Grid { header: vec!["key".into(), "A".into()], rows: vec![vec!["short".into(), "1".into()], vec!["a_much_longer_key".into(), "123456".into()], vec!["k".into(), "x".repeat(50)]] };
        let lines = aligned(&g, 12, 10);
        // key column 12 wide (the cut key), values 10 (the cut cell), two spaces apart
        assert_eq!(lines[0], format!("  {:<12}  {:>10}", "key", "A"));
        assert_eq!(lines[1], format!("  {:<12}  {:>10}", "short", "1"));
        assert_eq!(lines[2], format!("  {:<12}  {:>10}", "a_much_long…", "123456"));
        assert_eq!(lines[3], format!("  {:<12}  {:>10}", "k", "xxxxxxxxx…"));
        let widths: Vec<usize> = lines.iter().map(|l| l.chars().count()).collect();
        assert!(widths.iter().all(|w| *w == widths[0]), "{widths:?}");
    }
}
