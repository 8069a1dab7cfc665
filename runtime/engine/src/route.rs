//! The prescribed speed and grade at any master tick: a constant speed, or
//! a drive cycle interpolated linearly and repeated end to end.

use vehron_config::{DriveCycle, GradeProfile};

#[derive(Debug, Clone)]
pub enum Route {
    Constant { speed_ms: f64, grade_rad: f64 },
    Cycle(CycleRoute),
}

#[derive(Debug, Clone)]
pub struct CycleRoute {
    cycle: DriveCycle,
    base_grade_rad: f64,
    cursor: usize,
    /// One pass's duration, s (the cycle's last time, read once).
    duration_s: f64,
    /// The speed segment last interpolated on (see [`SpeedSegment`]).
    segment: SpeedSegment,
}

/// The speed segment starting at trace point `index`, with the values its
/// interpolation reads, taken from the trace by the same operations the
/// lookup does; a query inside it while the cursor still stands on it is
/// the lookup's own answer without re-reading the trace. Most steps fall
/// in the segment of the step before (a 1 s trace at dt 0.1 s: 9 in 10).
#[derive(Debug, Clone, Copy)]
struct SpeedSegment {
    index: usize,
    t0_s: f64,
    t1_s: f64,
    /// `t1_s − t0_s`, as the lookup subtracts it.
    span_s: f64,
    v0_ms: f64,
    /// `v1 − v0`, as the lookup subtracts it.
    dv_ms: f64,
}

impl SpeedSegment {
    /// An empty segment (`t0 > t1`): no query falls in it.
    const NONE: SpeedSegment = SpeedSegment { index: usize::MAX, t0_s: f64::INFINITY, t1_s: f64::NEG_INFINITY, span_s: 0.0, v0_ms: 0.0, dv_ms: 0.0 };
}

impl Route {
    pub fn cycle(cycle: DriveCycle, base_grade_rad: f64) -> Self {
        let duration_s = cycle.duration_s();
        Route::Cycle(CycleRoute { cycle, base_grade_rad, cursor: 0, duration_s, segment: SpeedSegment::NONE })
    }

    /// The grade, when it is the same at every time (a constant route, or
    /// a cycle without a grade column): what [`Route::grade_rad`] returns
    /// for any time, so the loop can skip the query.
    pub fn constant_grade_rad(&self) -> Option<f64> {
        match self {
            Route::Constant { grade_rad, .. } => Some(*grade_rad),
            Route::Cycle(c) if c.cycle.grade == GradeProfile::None => Some(c.base_grade_rad),
            Route::Cycle(_) => None,
        }
    }

    /// Speed at time `t_s`, m/s.
    #[inline(always)]
    pub fn speed_ms(&mut self, t_s: f64) -> f64 {
        match self {
            Route::Constant { speed_ms, .. } => *speed_ms,
            Route::Cycle(c) => c.speed(t_s),
        }
    }

    /// Grade over a step centred on `t_mid_s`, rad.
    #[inline]
    pub fn grade_rad(&mut self, t_mid_s: f64) -> f64 {
        match self {
            Route::Constant { grade_rad, .. } => *grade_rad,
            Route::Cycle(c) => c.grade(t_mid_s),
        }
    }

    /// Duration of one pass of a cycle.
    pub fn pass_s(&self) -> Option<f64> {
        match self {
            Route::Constant { .. } => None,
            Route::Cycle(c) => Some(c.cycle.duration_s()),
        }
    }
}

impl CycleRoute {
    /// Time within the current pass; the end of a pass maps to the pass's
    /// last point, not the next pass's first.
    #[inline]
    fn local(&self, t_s: f64) -> f64 {
        let d = self.duration_s;
        if t_s <= d {
            return t_s;
        }
        let r = t_s % d;
        if r == 0.0 {
            d
        } else {
            r
        }
    }

    /// Index i with time[i] <= t < time[i+1], moving the cursor from where
    /// it was (queries move by less than a step, so this is O(1)).
    #[inline]
    fn seek(&mut self, t: f64) -> usize {
        let ts = &self.cycle.time_s;
        let last = ts.len() - 2;
        self.cursor = self.cursor.min(last);
        // Speed (step end) and grade (step middle) queries interleave, so
        // walk back as well as forward instead of restarting from 0.
        while self.cursor > 0 && ts[self.cursor] > t {
            self.cursor -= 1;
        }
        while self.cursor < last && ts[self.cursor + 1] <= t {
            self.cursor += 1;
        }
        self.cursor
    }

    #[inline(always)]
    fn speed(&mut self, t_s: f64) -> f64 {
        let t = self.local(t_s);
        let g = &self.segment;
        // Inside the segment the cursor stands on, [`CycleRoute::seek`]
        // would move nowhere (ts[i] <= t < ts[i + 1]) and return i.
        if !(g.index == self.cursor && t >= g.t0_s && t < g.t1_s) {
            let i = self.seek(t);
            let (ts, vs) = (&self.cycle.time_s, &self.cycle.speed_ms);
            self.segment = SpeedSegment { index: i, t0_s: ts[i], t1_s: ts[i + 1], span_s: ts[i + 1] - ts[i], v0_ms: vs[i], dv_ms: vs[i + 1] - vs[i] };
        }
        let g = &self.segment;
        let f = ((t - g.t0_s) / g.span_s).clamp(0.0, 1.0);
        g.v0_ms + g.dv_ms * f
    }

    #[inline]
    fn grade(&mut self, t_mid_s: f64) -> f64 {
        if self.cycle.grade == GradeProfile::None {
            return self.base_grade_rad;
        }
        let t = self.local(t_mid_s);
        let i = self.seek(t);
        match &self.cycle.grade {
            GradeProfile::None => self.base_grade_rad,
            GradeProfile::Segments(g) => g[i],
            GradeProfile::Points(g) => {
                let ts = &self.cycle.time_s;
                let f = ((t - ts[i]) / (ts[i + 1] - ts[i])).clamp(0.0, 1.0);
                g[i] + (g[i + 1] - g[i]) * f
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Route {
        let c = DriveCycle { name: "t".into(), time_s: vec![0.0, 10.0, 20.0], speed_ms: vec![0.0, 10.0, 0.0], grade: GradeProfile::None };
        Route::cycle(c, 0.0)
    }

    #[test]
    fn interpolates_and_repeats() {
        let mut r = tri();
        assert_eq!(r.speed_ms(5.0), 5.0);
        assert_eq!(r.speed_ms(10.0), 10.0);
        assert_eq!(r.speed_ms(20.0), 0.0);
        assert_eq!(r.speed_ms(25.0), 5.0);
        assert_eq!(r.speed_ms(3.0), 3.0); // backwards query resets the cursor
        assert_eq!(r.speed_ms(40.0), 0.0);
    }

    #[test]
    fn interleaved_speed_and_grade_queries_agree_with_fresh_lookups() {
        let c = DriveCycle { name: "g".into(), time_s: vec![0.0, 1.0, 2.0, 3.0], speed_ms: vec![0.0, 1.0, 2.0, 3.0], grade: GradeProfile::Points(vec![0.0, 0.1, 0.2, 0.3]) };
        let mut r = Route::cycle(c.clone(), 0.0);
        for k in 0..60 {
            let (t1, mid) = ((k + 1) as f64 * 0.1, (k as f64 + 0.5) * 0.1);
            let (v, g) = (r.speed_ms(t1), r.grade_rad(mid));
            let mut fresh = Route::cycle(c.clone(), 0.0);
            assert!((v - fresh.speed_ms(t1)).abs() < 1e-12);
            let mut fresh = Route::cycle(c.clone(), 0.0);
            assert!((g - fresh.grade_rad(mid)).abs() < 1e-12, "{k}");
        }
    }
}
