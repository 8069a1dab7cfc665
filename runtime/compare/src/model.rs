//! The comparison as data: sections of rows, one value per package.
//! Every output (terminal, Markdown, JSON, HTML) renders this one
//! structure, so they cannot disagree.

/// One value of one package. Numbers stay numbers (deltas, JSON); the
/// rest is compared and shown as text.
#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    Num(f64),
    Text(String),
}

impl Val {
    /// The value as a person reads it (numbers shortened; see [`fmt_num`]).
    pub fn shown(&self) -> String {
        match self {
            Val::Num(x) => fmt_num(*x),
            Val::Text(t) => t.clone(),
        }
    }
}

/// How a section's rows are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Every row shown; numbers get deltas against the baseline.
    Figures,
    /// Only the rows that differ are shown; the rest are counted.
    Differences,
}

/// A row: a key and one value per package (`None`: the package lacks it).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub key: String,
    pub values: Vec<Option<Val>>,
}

impl Row {
    /// True when every package has the key with the same value.
    pub fn all_same(&self) -> bool {
        self.values.windows(2).all(|w| w[0] == w[1])
    }

    /// The delta of package `i` against the baseline (package 0), when
    /// both are numbers.
    pub fn delta(&self, i: usize) -> Option<Delta> {
        match (self.values.first()?, self.values.get(i)?) {
            (Some(Val::Num(base)), Some(Val::Num(v))) => Some(Delta::new(*base, *v)),
            _ => None,
        }
    }

    /// True when at least one value is a number (a row that gets deltas).
    pub fn numeric(&self) -> bool {
        self.values.iter().any(|v| matches!(v, Some(Val::Num(_))))
    }
}

/// A package's value against the baseline's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delta {
    /// value − baseline, in the row's unit.
    pub abs: f64,
    /// `abs` relative to |baseline|, in percent; `None` when the baseline
    /// is 0 or rounding noise (below [`NOISE_FLOOR`]).
    pub rel_pct: Option<f64>,
}

/// Magnitudes below this are what summing floats leaves of a zero (an
/// inertia term of a cycle that ends where it started is ±1e-12 Wh): a
/// percentage of them means nothing. No summary figure is meaningful at
/// a nano-unit in its own unit.
pub const NOISE_FLOOR: f64 = 1e-9;

impl Delta {
    pub fn new(base: f64, value: f64) -> Self {
        let abs = value - base;
        let rel_pct = if base.abs() < NOISE_FLOOR { None } else { Some(abs / base.abs() * 100.0) };
        Delta { abs, rel_pct }
    }

    /// `+12.35` (four significant digits, the sign always shown; 0 without one).
    pub fn abs_shown(&self) -> String {
        signed(self.abs, fmt_sig(self.abs, 4))
    }

    /// `+1.23%`, or `—` when the baseline is 0.
    pub fn rel_shown(&self) -> String {
        match self.rel_pct {
            None => "—".into(),
            Some(r) => signed(r, format!("{}%", trim_zeros(format!("{r:.2}")))),
        }
    }
}

fn signed(x: f64, text: String) -> String {
    if x > 0.0 {
        format!("+{text}")
    } else if x == 0.0 {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// A titled group of rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Stable identifier (the JSON key): `headline`, `energy_breakdown_wh`, ...
    pub id: String,
    pub title: String,
    pub kind: Kind,
    /// For [`Kind::Differences`]: only the differing rows are kept here.
    pub rows: Vec<Row>,
    /// For [`Kind::Differences`]: how many keys were the same everywhere.
    pub same: usize,
    /// Said under the table (a missing file, ...).
    pub notes: Vec<String>,
}

impl Section {
    /// A section of `kind` from all its rows; a differences section keeps
    /// only the rows that differ and counts the rest.
    pub fn new(id: &str, title: &str, kind: Kind, rows: Vec<Row>) -> Self {
        let (rows, same) = match kind {
            Kind::Figures => (rows, 0),
            Kind::Differences => {
                let total = rows.len();
                let differ: Vec<Row> = rows.into_iter().filter(|r| !r.all_same()).collect();
                let same = total - differ.len();
                (differ, same)
            }
        };
        Section { id: id.into(), title: title.into(), kind, rows, same, notes: Vec::new() }
    }
}

/// Numbers for people: up to six significant digits, no float noise
/// (`0.30000000000000004` → `0.3`), scientific for the very small or
/// large; whole numbers as integers.
pub fn fmt_num(x: f64) -> String {
    fmt_sig(x, 6)
}

/// [`fmt_num`] with `digits` significant digits (at least 1).
pub fn fmt_sig(x: f64, digits: i32) -> String {
    let a = x.abs();
    if !x.is_finite() {
        return x.to_string();
    }
    if a == 0.0 {
        return "0".into();
    }
    if x.fract() == 0.0 && a < 1e15 {
        return format!("{x:.0}");
    }
    if !(1e-3..1e9).contains(&a) {
        let mantissa = (digits - 1).max(0) as usize;
        let s = format!("{x:.mantissa$e}");
        // 1.2000e-13 → 1.2e-13
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m.to_string())),
            None => s,
        };
    }
    let decimals = (digits - 1 - a.log10().floor() as i32).clamp(0, 8) as usize;
    trim_zeros(format!("{x:.decimals$}"))
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deltas_are_value_minus_baseline() {
        let d = Delta::new(80.0, 70.0);
        assert_eq!(d.abs, -10.0);
        assert_eq!(d.rel_pct, Some(-12.5));
        assert_eq!(d.abs_shown(), "-10");
        assert_eq!(d.rel_shown(), "-12.5%");
        let up = Delta::new(-4.0, -2.0);
        assert_eq!(up.rel_pct, Some(50.0), "relative to |baseline|");
        assert_eq!(up.abs_shown(), "+2");
    }

    #[test]
    fn a_zero_baseline_has_no_relative_delta() {
        let d = Delta::new(0.0, 5.0);
        assert_eq!(d.abs, 5.0);
        assert_eq!(d.rel_pct, None);
        assert_eq!(d.rel_shown(), "—");
        assert_eq!(Delta::new(0.0, 0.0).abs_shown(), "0");
        assert_eq!(Delta::new(3.0, 3.0).rel_shown(), "0%");
        assert_eq!(Delta::new(-9.1e-13, 5.5e-13).rel_shown(), "—", "noise around zero");
    }

    #[test]
    fn rows_give_deltas_only_between_numbers() {
        let row = Row { key: "k".into(), values: vec![Some(Val::Num(2.0)), Some(Val::Num(3.0)), None, Some(Val::Text("x".into()))] };
        assert_eq!(row.delta(1), Some(Delta { abs: 1.0, rel_pct: Some(50.0) }));
        assert_eq!(row.delta(2), None);
        assert_eq!(row.delta(3), None);
        assert!(!row.all_same());
    }

    #[test]
    fn a_differences_section_counts_what_is_the_same() {
        let same = Row { key: "a".into(), values: vec![Some(Val::Num(1.0)), Some(Val::Num(1.0))] };
        let differ = Row { key: "b".into(), values: vec![Some(Val::Num(1.0)), None] };
        let s = Section::new("x", "X", Kind::Differences, vec![same, differ.clone()]);
        assert_eq!(s.rows, vec![differ]);
        assert_eq!(s.same, 1);
    }

    #[test]
    fn numbers_read_without_noise() {
        assert_eq!(fmt_num(0.30000000000000004), "0.3");
        assert_eq!(fmt_num(3322.122237871642), "3322.12");
        assert_eq!(fmt_num(13.287012616752955), "13.287");
        assert_eq!(fmt_num(0.9103421615979083), "0.910342");
        assert_eq!(fmt_num(9001.0), "9001");
        assert_eq!(fmt_num(1.1889028718909434e-13), "1.1889e-13");
        assert_eq!(fmt_num(-0.5), "-0.5");
        assert_eq!(fmt_sig(-12.59614, 4), "-12.6");
        assert_eq!(fmt_sig(-0.400074, 4), "-0.4001");
        assert_eq!(fmt_sig(8.0072e-16, 4), "8.007e-16");
    }
}
