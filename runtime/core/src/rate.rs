//! Multi-rate execution. A module with divisor `d` steps every `d` master
//! steps with `dt_eff = d·dt`; in between, its outputs are held on the bus.
//! So that a slow module is not fed one instantaneous sample, the engine
//! pushes its inputs into a [`Window`] every master step and the module
//! receives the window mean when it steps.

use std::num::NonZeroU32;

/// How many master steps pass between two steps of a module.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RateDivisor(NonZeroU32);

impl RateDivisor {
    pub const ONE: RateDivisor = RateDivisor(NonZeroU32::MIN);

    pub fn new(d: u32) -> Option<Self> {
        NonZeroU32::new(d).map(Self)
    }

    #[inline]
    pub fn get(self) -> u32 {
        self.0.get()
    }

    /// True on the ticks where a window that started at tick 0 closes:
    /// ticks d-1, 2d-1, ...
    #[inline]
    pub fn closes_at(self, tick: u64) -> bool {
        (tick + 1).is_multiple_of(u64::from(self.get()))
    }

    /// True on the ticks where a new window opens: 0, d, 2d, ...
    #[inline]
    pub fn opens_at(self, tick: u64) -> bool {
        tick.is_multiple_of(u64::from(self.get()))
    }
}

/// Where the master loop stands in a module's windows, kept step by step
/// so the loop needs no integer division per step: at tick `k` (counted
/// from 0, one [`Phase::advance`] per tick) [`Phase::opens`] and
/// [`Phase::closes`] say what [`RateDivisor::opens_at`] and
/// [`RateDivisor::closes_at`] say of `k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Phase {
    /// Master steps since the current window opened, `0..divisor`.
    at: u32,
    divisor: u32,
}

impl Phase {
    /// At tick 0, where the first window opens.
    pub fn new(d: RateDivisor) -> Self {
        Self { at: 0, divisor: d.get() }
    }

    #[inline]
    pub fn opens(self) -> bool {
        self.at == 0
    }

    #[inline]
    pub fn closes(self) -> bool {
        self.at + 1 == self.divisor
    }

    /// On to the next tick.
    #[inline]
    pub fn advance(&mut self) {
        self.at += 1;
        if self.at == self.divisor {
            self.at = 0;
        }
    }
}

/// A record whose fields can be summed and scaled, so a window of them
/// can be averaged.
pub trait Mean: Copy + Default {
    fn add(&mut self, other: &Self);
    fn scale(&mut self, k: f64);
}

/// Implements [`Mean`] field by field for a record of `f64`s:
/// `impl_mean!(Sample { a, b });`.
#[macro_export]
macro_rules! impl_mean {
    ($t:ty { $($f:ident),+ $(,)? }) => {
        impl $crate::rate::Mean for $t {
            fn add(&mut self, o: &Self) {
                $(self.$f += o.$f;)+
            }
            fn scale(&mut self, k: f64) {
                $(self.$f *= k;)+
            }
        }
    };
}

/// Running sum of the samples since the window was last taken.
#[derive(Debug, Clone, Copy, Default)]
pub struct Window<T: Mean> {
    sum: T,
    count: u32,
}

impl<T: Mean> Window<T> {
    #[inline]
    pub fn push(&mut self, sample: &T) {
        self.sum.add(sample);
        self.count += 1;
    }

    pub fn count(&self) -> u32 {
        self.count
    }

    /// A window whose samples summed to `sum` (added in push order from
    /// `T::default()`, as [`Window::push`] adds them) over `count` pushes:
    /// for a runner that sums several windows side by side.
    pub fn from_sum(sum: T, count: u32) -> Self {
        Self { sum, count }
    }

    /// The mean of the samples and their number, emptying the window;
    /// `None` when no sample arrived since the last take.
    #[inline]
    pub fn take(&mut self) -> Option<(T, u32)> {
        if self.count == 0 {
            return None;
        }
        let mut mean = self.sum;
        mean.scale(1.0 / f64::from(self.count));
        let n = self.count;
        *self = Self::default();
        Some((mean, n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, Default, PartialEq)]
    struct S {
        x: f64,
    }
    impl_mean!(S { x });

    #[test]
    fn divisor_twenty_sees_the_mean_of_a_ramp() {
        let d = RateDivisor::new(20).unwrap();
        let mut w = Window::<S>::default();
        let mut means = Vec::new();
        for tick in 0..60u64 {
            w.push(&S { x: tick as f64 });
            if d.closes_at(tick) {
                means.push(w.take().unwrap());
            }
        }
        // ramp 0..19 has mean 9.5, then 29.5, then 49.5
        assert_eq!(means, vec![(S { x: 9.5 }, 20), (S { x: 29.5 }, 20), (S { x: 49.5 }, 20)]);
        assert!(w.take().is_none());
    }

    #[test]
    fn a_phase_says_what_the_divisor_says_of_every_tick() {
        for d in [1, 2, 3, 5, 7, 20, 100] {
            let rate = RateDivisor::new(d).unwrap();
            let mut phase = Phase::new(rate);
            for tick in 0..1000u64 {
                assert_eq!((phase.opens(), phase.closes()), (rate.opens_at(tick), rate.closes_at(tick)), "divisor {d}, tick {tick}");
                phase.advance();
            }
        }
    }

    #[test]
    fn opens_and_closes() {
        let d = RateDivisor::new(5).unwrap();
        assert!(d.opens_at(0) && d.opens_at(5) && !d.opens_at(4));
        assert!(d.closes_at(4) && d.closes_at(9) && !d.closes_at(5));
        assert!(RateDivisor::new(0).is_none());
    }
}
