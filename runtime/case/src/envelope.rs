//! The plots' view of a time series of any length, in bounded memory.
//!
//! Rows are folded into at most [`BUCKETS`] time buckets per channel —
//! about one per pixel of a plot's width — each keeping the minimum and
//! maximum with their times, so peaks survive. When the buckets are full,
//! neighbours merge pairwise and each bucket covers twice as many rows.
//! Non-finite values are counted, never kept; finite values beyond
//! [`CLAMP_ABS`] are clamped and counted, so the plotting library always
//! gets finite data with a finite axis span.

use crate::columns::{self, Value, COLUMNS};
use vehron_engine::Row;

/// Upper bound of buckets per channel (a plot is 1100 px wide).
pub const BUCKETS: usize = 1024;

/// Largest magnitude drawn; beyond it values are clamped and the plot
/// says so (the span of ±1e300 would overflow the axis arithmetic).
pub const CLAMP_ABS: f64 = 1e12;

/// A plotted channel: a declared column of `timeseries.csv`
/// ([`crate::columns::COLUMNS`]) in its plot's axis unit.
#[derive(Clone, Copy)]
pub struct Channel {
    /// The column's name; plots pick their series by it.
    pub column: &'static str,
    value: fn(&Row, f64) -> f64,
    to_axis: fn(f64) -> f64,
}

/// The channel of numeric column `column`; naming a column that is not
/// declared, or not a number, fails the build.
const fn plotted(column: &'static str, to_axis: fn(f64) -> f64) -> Channel {
    match COLUMNS[columns::index_of(column)].value {
        Value::Number(value) => Channel { column, value, to_axis },
        _ => panic!("a plotted column holds numbers"),
    }
}

/// The plotted channels, in [`channels`]' order.
pub const CHANNELS: [Channel; 14] = [
    plotted("v_kmh", |v| v),
    plotted("a_ms2", |a| a),
    plotted("distance_km", |d| d),
    plotted("soc", |soc| soc * 100.0),    // %
    plotted("p_drive_w", |w| w / 1000.0), // kW
    plotted("p_regen_w", |w| w / 1000.0),
    plotted("p_hvac_w", |w| w / 1000.0),
    plotted("p_aux_w", |w| w / 1000.0),
    plotted("p_batt_w", |w| w / 1000.0),
    plotted("t_ambient_c", |c| c),
    plotted("t_batt_c", |c| c),
    plotted("t_motor_c", |c| c),
    plotted("t_coolant_c", |c| c),
    plotted("t_cabin_c", |c| c),
];

/// The plotted values of one row at master step `dt_s`, in [`CHANNELS`]'
/// order.
pub fn channels(row: &Row, dt_s: f64) -> [f64; 14] {
    CHANNELS.map(|c| (c.to_axis)((c.value)(row, dt_s)))
}

/// Extremes of one channel within one bucket: (time, value) pairs, and
/// the sum and count of its values for the bucket's mean.
#[derive(Clone, Copy, Debug)]
struct Extremes {
    min: (f64, f64),
    max: (f64, f64),
    /// Times of the first and last value folded in.
    span_s: (f64, f64),
    sum: f64,
    count: u64,
}

const EMPTY: Extremes = Extremes { min: (0.0, f64::INFINITY), max: (0.0, f64::NEG_INFINITY), span_s: (f64::INFINITY, f64::NEG_INFINITY), sum: 0.0, count: 0 };

impl Extremes {
    fn add(&mut self, t: f64, y: f64) {
        if y < self.min.1 {
            self.min = (t, y);
        }
        if y > self.max.1 {
            self.max = (t, y);
        }
        self.span_s = (self.span_s.0.min(t), self.span_s.1.max(t));
        self.sum += y;
        self.count += 1;
    }

    fn seen(&self) -> bool {
        self.count > 0
    }

    fn merge(a: Extremes, b: Extremes) -> Extremes {
        if !b.seen() {
            return a;
        }
        if !a.seen() {
            return b;
        }
        let pick = |x: (f64, f64), y: (f64, f64), first: bool| if first { x } else { y };
        Extremes {
            min: pick(a.min, b.min, a.min.1 <= b.min.1),
            max: pick(a.max, b.max, a.max.1 >= b.max.1),
            span_s: (a.span_s.0.min(b.span_s.0), a.span_s.1.max(b.span_s.1)),
            sum: a.sum + b.sum,
            count: a.count + b.count,
        }
    }
}

/// One bucket of one channel as the plots draw it: the time span its
/// values cover and their minimum, maximum and mean (all finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t0_s: f64,
    pub t1_s: f64,
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

/// Per-channel counts of values not drawn as they were.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dropped {
    pub non_finite: u64,
    pub clamped: u64,
}

/// Min/max envelope of `N` channels (a case's 14 plotted channels by
/// default; a comparison reads fewer).
pub struct Envelope<const N: usize = 14> {
    /// `buckets[b][c]`: bucket `b`, channel `c`.
    buckets: Vec<[Extremes; N]>,
    /// Rows per bucket (a power of two).
    width: u64,
    /// Rows in the last, open bucket.
    open_rows: u64,
    dropped: [Dropped; N],
    /// First and last row (time, values): always drawn, whatever the extremes.
    first: Option<(f64, [f64; N])>,
    last: Option<(f64, [f64; N])>,
    rows: u64,
}

impl<const N: usize> Default for Envelope<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Envelope<N> {
    pub fn new() -> Self {
        Self { buckets: Vec::with_capacity(BUCKETS), width: 1, open_rows: 0, dropped: [Dropped::default(); N], first: None, last: None, rows: 0 }
    }

    /// Rows folded in so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Folds in one row at time `t_s`.
    pub fn push(&mut self, t_s: f64, values: &[f64; N]) {
        if self.open_rows == 0 || self.open_rows >= self.width {
            if self.buckets.len() == BUCKETS {
                self.halve();
            }
            if self.buckets.is_empty() || self.open_rows >= self.width {
                self.buckets.push([EMPTY; N]);
                self.open_rows = 0;
            }
        }
        let clean = self.clean(values);
        let bucket = self.buckets.last_mut().expect("a bucket is open");
        for (c, y) in clean.iter().enumerate() {
            if let Some(y) = y {
                bucket[c].add(t_s, *y);
            }
        }
        self.open_rows += 1;
        self.rows += 1;
        let kept = clean.map(|y| y.unwrap_or(f64::NAN));
        if self.first.is_none() {
            self.first = Some((t_s, kept));
        }
        self.last = Some((t_s, kept));
    }

    /// Values to draw: `None` for a non-finite one, clamped when huge.
    fn clean(&mut self, values: &[f64; N]) -> [Option<f64>; N] {
        let mut out = [None; N];
        for (c, &y) in values.iter().enumerate() {
            if !y.is_finite() {
                self.dropped[c].non_finite += 1;
            } else if y.abs() > CLAMP_ABS {
                self.dropped[c].clamped += 1;
                out[c] = Some(y.clamp(-CLAMP_ABS, CLAMP_ABS));
            } else {
                out[c] = Some(y);
            }
        }
        out
    }

    /// Merges neighbouring buckets pairwise; each now covers twice the rows.
    fn halve(&mut self) {
        let merged: Vec<[Extremes; N]> = self
            .buckets
            .chunks(2)
            .map(|pair| {
                let mut m = pair[0];
                if let Some(b) = pair.get(1) {
                    for c in 0..N {
                        m[c] = Extremes::merge(m[c], b[c]);
                    }
                }
                m
            })
            .collect();
        self.buckets = merged;
        self.width *= 2;
        // The last merged bucket is full (BUCKETS is even): open a new one.
        self.open_rows = self.width;
    }

    /// Counts of values not drawn as they were, for channel `c`.
    pub fn dropped(&self, c: usize) -> Dropped {
        self.dropped[c]
    }

    /// Points to draw for channel `c`, in time order: the first row, each
    /// bucket's minimum and maximum, the last row. Runs of non-finite
    /// values leave the bucket out (a straight line bridges the gap).
    pub fn points(&self, c: usize) -> Vec<(f64, f64)> {
        let mut pts = Vec::with_capacity(2 * self.buckets.len() + 2);
        let mut push = |p: (f64, f64)| {
            if p.1.is_finite() && pts.last().is_none_or(|q: &(f64, f64)| q.0 < p.0 || (q.0 == p.0 && q.1 != p.1)) {
                pts.push(p);
            }
        };
        if let Some((t, v)) = self.first {
            push((t, v[c]));
        }
        for b in &self.buckets {
            let e = b[c];
            if !e.seen() {
                continue;
            }
            let (a, z) = if e.min.0 <= e.max.0 { (e.min, e.max) } else { (e.max, e.min) };
            push(a);
            push(z);
        }
        if let Some((t, v)) = self.last {
            push((t, v[c]));
        }
        pts
    }

    /// The buckets of channel `c` in time order, those that saw no finite
    /// value left out. Their number never exceeds [`BUCKETS`].
    pub fn samples(&self, c: usize) -> Vec<Sample> {
        let finite_mean = |e: &Extremes| {
            let mean = e.sum / e.count as f64;
            // The sum of clamped values can overflow; the midpoint cannot.
            if mean.is_finite() {
                mean.clamp(e.min.1, e.max.1)
            } else {
                e.min.1 / 2.0 + e.max.1 / 2.0
            }
        };
        self.buckets.iter().map(|b| b[c]).filter(Extremes::seen).map(|e| Sample { t0_s: e.span_s.0, t1_s: e.span_s.1, min: e.min.1, max: e.max.1, mean: finite_mean(&e) }).collect()
    }

    /// Time of the last row, s (0 before any row).
    pub fn t_end_s(&self) -> f64 {
        self.last.map_or(0.0, |(t, _)| t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(y: f64) -> [f64; 14] {
        [y; 14]
    }

    #[test]
    fn short_series_are_kept_exactly() {
        let mut e = Envelope::new();
        for i in 0..100 {
            e.push(i as f64, &values((i * i) as f64));
        }
        let p = e.points(0);
        assert_eq!(p.len(), 100);
        assert_eq!(p[7], (7.0, 49.0));
    }

    #[test]
    fn long_series_stay_bounded_and_keep_their_peaks() {
        let mut e = Envelope::new();
        let n = 300_000u64;
        for i in 0..n {
            let y = if i == 123_457 {
                500.0
            } else if i == 200_001 {
                -7.0
            } else {
                (i % 10) as f64
            };
            e.push(i as f64 * 0.1, &values(y));
        }
        assert!(e.buckets.len() <= BUCKETS && e.buckets.len() > BUCKETS / 2 - 1);
        let p = e.points(3);
        assert!(p.len() <= 2 * BUCKETS + 2);
        assert!(p.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
        assert!(p.iter().any(|q| q.1 == 500.0) && p.iter().any(|q| q.1 == -7.0), "peaks survive");
        assert_eq!(p.last().unwrap().0, (n - 1) as f64 * 0.1);
    }

    #[test]
    fn samples_keep_each_buckets_span_extremes_and_mean() {
        let mut e = Envelope::new();
        let n = 10 * BUCKETS as u64;
        for i in 0..n {
            e.push(i as f64, &values(if i % 2 == 0 { 1.0 } else { 3.0 }));
        }
        let s = e.samples(0);
        assert!(s.len() <= BUCKETS && s.len() >= BUCKETS / 2, "{}", s.len());
        assert!(s.iter().all(|b| b.min == 1.0 && b.max == 3.0 && b.mean == 2.0), "{:?}", &s[..2]);
        assert_eq!((s[0].t0_s, s.last().unwrap().t1_s), (0.0, (n - 1) as f64));
        assert!(s.windows(2).all(|w| w[0].t1_s < w[1].t0_s), "buckets do not overlap");
    }

    #[test]
    fn non_finite_values_are_counted_not_kept() {
        let mut e = Envelope::new();
        for (i, y) in [1.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 2.0].into_iter().enumerate() {
            e.push(i as f64, &values(y));
        }
        assert_eq!(e.dropped(0), Dropped { non_finite: 3, clamped: 2 });
        let p = e.points(0);
        assert!(p.iter().all(|q| q.0.is_finite() && q.1.is_finite() && q.1.abs() <= CLAMP_ABS), "{p:?}");
    }
}
