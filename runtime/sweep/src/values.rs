//! The values one parameter takes: a list as written, or a range.
//!
//! Ranges are never enumerated up front (a sweep is counted before it is
//! built), and value `k` is computed from `k`, never by adding `step`
//! again and again, so case 9 999 has the same value on every machine and
//! no rounding builds up along the range.

use crate::SweptValue;
use vehron_config::yaml::{Node, Pos, Value};

/// Most decimals a range bound may have to be stepped exactly in decimal.
const MAX_DECIMALS: i32 = 12;
/// Integers below this are exact in an `f64`.
const EXACT_INT: i128 = 1 << 53;

#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers, texts or booleans as the sweep file lists them (each node
    /// keeps its line, so an error names the list item).
    List(Vec<Node>),
    /// `{from, to, step}`: from, from + step, ... up to `to` inclusive.
    Stepped(Stepped),
    /// `{from, to, n}`: `n` evenly spaced values, both ends included.
    Spaced { from: f64, to: f64, n: u64 },
    /// `{from, to}` under `combine: sample`: the sampler places values.
    Interval { from: f64, to: f64 },
}

/// A stepped range. When its bounds and step are short decimals (at most
/// [`MAX_DECIMALS`] places) it is stepped in integers of that decimal
/// place, so `{from: 0, to: 1, step: 0.1}` gives 0.3, not
/// 0.30000000000000004, and ends exactly at 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Stepped {
    pub from: f64,
    pub to: f64,
    pub step: f64,
    /// `(from, step, 10^decimals)` as integers, when exact.
    decimal: Option<(i128, i128, i128)>,
    count: u64,
}

impl Stepped {
    /// The range, or `None` when it has more than `limit` values.
    /// `from <= to` and `step > 0` are checked by the caller.
    pub fn new(from: f64, to: f64, step: f64, limit: u64) -> Option<Stepped> {
        let decimal = decimal_scale(&[from, to, step]);
        let last: i128 = match decimal {
            Some((_, [f, t, s])) => (t - f) / s,
            None => {
                let q = (to - from) / step;
                if q.is_nan() || q >= limit as f64 {
                    return None;
                }
                // A bound meant to be hit (0..1 by 0.1) may fall a hair short.
                (q + 1e-9).floor() as i128
            }
        };
        let count = u64::try_from(last).ok()?.checked_add(1)?;
        if count > limit {
            return None;
        }
        let decimal = decimal.map(|(scale, [f, _, s])| (f, s, scale));
        Some(Stepped { from, to, step, decimal, count })
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    pub fn value(&self, k: u64) -> f64 {
        match self.decimal {
            // Every value lies between two integers below 2^53: exact, and
            // one correctly rounded division gives the decimal's f64.
            Some((f, s, scale)) => (f + i128::from(k) * s) as f64 / scale as f64,
            None => self.from + k as f64 * self.step,
        }
    }
}

/// The power of ten that makes every value an integer below 2^53, with
/// those integers, if there is one of at most [`MAX_DECIMALS`] places.
fn decimal_scale<const N: usize>(xs: &[f64; N]) -> Option<(i128, [i128; N])> {
    let places = xs.iter().map(|&x| decimals(x)).try_fold(0, |a, d| d.map(|d| a.max(d)))?;
    if places > MAX_DECIMALS {
        return None;
    }
    let scale = 10f64.powi(places);
    let mut ints = [0i128; N];
    for (i, &x) in xs.iter().enumerate() {
        let scaled = (x * scale).round();
        if scaled.abs() >= EXACT_INT as f64 || scaled / scale != x {
            return None;
        }
        ints[i] = scaled as i128;
    }
    Some((10i128.pow(places as u32), ints))
}

/// Decimal places of the shortest text that reads back as `x`.
fn decimals(x: f64) -> Option<i32> {
    if !x.is_finite() {
        return None;
    }
    let text = format!("{x:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let digits = mantissa.split_once('.').map_or(0, |(_, frac)| frac.len() as i32);
    Some((digits - exp.parse::<i32>().ok()?).max(0))
}

impl Values {
    pub fn count(&self) -> u64 {
        match self {
            Values::List(items) => items.len() as u64,
            Values::Stepped(s) => s.count(),
            Values::Spaced { n, .. } => *n,
            // A sampled parameter takes as many values as there are samples.
            Values::Interval { .. } => 0,
        }
    }

    /// Value `k` (< `len()`) as the tables show it and as the override
    /// node set into the base file's tree (at `pos`).
    pub fn value(&self, k: u64, pos: Pos) -> (SweptValue, Node) {
        match self {
            Values::List(items) => {
                let item = &items[k as usize];
                let shown = match &item.value {
                    Value::Number(x) => SweptValue::Number(*x),
                    Value::Bool(b) => SweptValue::Bool(*b),
                    Value::Str { text, .. } => SweptValue::Text(text.clone()),
                    // Refused when the sweep file is read.
                    _ => SweptValue::Text(String::new()),
                };
                (shown, Node { value: item.value.clone(), pos })
            }
            Values::Stepped(s) => number(s.value(k), pos),
            Values::Spaced { from, to, n } => number(spaced(*from, *to, *n, k), pos),
            Values::Interval { .. } => unreachable!("sampled values come from the sampler"),
        }
    }

    /// Where value `k` is written in the sweep file: its list item, or the
    /// range (`range_pos`).
    pub fn pos_of(&self, k: u64, range_pos: Pos) -> Pos {
        match self {
            Values::List(items) => items[k as usize].pos,
            _ => range_pos,
        }
    }
}

pub(crate) fn number(x: f64, pos: Pos) -> (SweptValue, Node) {
    (SweptValue::Number(x), Node { value: Value::Number(x), pos })
}

/// `k`-th of `n` evenly spaced values; the last is `to` itself.
fn spaced(from: f64, to: f64, n: u64, k: u64) -> f64 {
    if k + 1 == n && n > 1 {
        to
    } else if n <= 1 {
        from
    } else {
        from + (to - from) * (k as f64 / (n - 1) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(s: &Stepped) -> Vec<f64> {
        (0..s.count()).map(|k| s.value(k)).collect()
    }

    #[test]
    fn decimal_steps_give_the_decimals_a_person_would_type() {
        let s = Stepped::new(0.0, 1.0, 0.1, 100).unwrap();
        assert_eq!(all(&s), vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]);
        let s = Stepped::new(-10.0, 35.0, 5.0, 100).unwrap();
        assert_eq!(all(&s), vec![-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0]);
        // `to` off the grid: the last value is the last step below it.
        assert_eq!(all(&Stepped::new(1.5, 2.0, 0.2, 100).unwrap()), vec![1.5, 1.7, 1.9]);
        assert_eq!(all(&Stepped::new(3.0, 3.0, 1.0, 100).unwrap()), vec![3.0]);
    }

    #[test]
    fn bounds_without_a_short_decimal_form_step_in_floats_from_k() {
        let third = 1.0 / 3.0;
        let s = Stepped::new(0.0, 1.0, third, 100).unwrap();
        assert_eq!(all(&s), vec![0.0, third, 2.0 * third, 3.0 * third]);
    }

    #[test]
    fn huge_ranges_are_refused_without_being_listed() {
        assert!(Stepped::new(0.0, 1e300, 1.0, 1_000_000).is_none());
        assert!(Stepped::new(0.0, 1e6, 1.0, 1_000_000).is_none());
        assert_eq!(Stepped::new(0.0, 999_999.0, 1.0, 1_000_000).unwrap().count(), 1_000_000);
    }

    #[test]
    fn spaced_values_end_on_both_bounds() {
        let v = Values::Spaced { from: 0.0, to: 1.0, n: 4 };
        let got: Vec<SweptValue> = (0..4).map(|k| v.value(k, Pos::default()).0).collect();
        assert_eq!(got, [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(SweptValue::Number));
        assert_eq!(spaced(2.0, 9.0, 1, 0), 2.0);
    }

    #[test]
    fn decimals_count_places_of_the_shortest_form() {
        assert_eq!(decimals(0.15), Some(2));
        assert_eq!(decimals(35.0), Some(0));
        assert_eq!(decimals(1e3), Some(0));
        assert_eq!(decimals(1.25e-7), Some(9));
        assert_eq!(decimals(f64::NAN), None);
    }
}
