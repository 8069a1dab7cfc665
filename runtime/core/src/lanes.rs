//! Numbers a model step can be written over once and run on one case
//! (`f64`) or on four cases in lock-step ([`F64x4`]), each lane holding
//! one case's value.
//!
//! Every lane operation is the `f64` operation on that lane, written as a
//! loop over the four lanes: its result is the scalar result by
//! construction (Rust never fuses a multiply and an add, and the min/max
//! are `f64::min`/`f64::max` themselves). Inside a function compiled with
//! `#[target_feature(enable = "avx2")]` the loops vectorise to one ymm
//! instruction each (plus the NaN fix-ups of min/max that the scalar form
//! has too). A branch becomes a comparison returning a mask and a
//! [`Real::select`]; both sides are computed, which is harmless for pure
//! arithmetic (a division by zero or a NaN in the lane not taken is
//! thrown away).

use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, MulAssign, Neg, Not, Sub, SubAssign};

/// A lane mask: one truth value per lane.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// True in some lane.
    fn any(self) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
}

/// A number of one or more lanes with `f64` semantics in each.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> + AddAssign + SubAssign + MulAssign {
    type Mask: Mask;
    fn splat(x: f64) -> Self;
    /// The same truth in every lane.
    fn splat_mask(b: bool) -> Self::Mask;
    /// `f64::max` per lane (NaN loses; the sign of an equal zero is the
    /// scalar form's, whatever the compiler makes of it).
    fn max(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    /// `f64::clamp` per lane. The lanes form skips the panic check of
    /// `lo <= hi` (neither NaN): bounds are the run's parameters, and a
    /// lane runner checks them once before it starts.
    fn clamp(self, lo: Self, hi: Self) -> Self;
    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    /// Per lane: `a` where `m` holds, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// [`Real::select`] of two computations: one case branches and
    /// computes only the side it takes (as scalar code written with `if`
    /// does), lanes compute both and select.
    #[inline(always)]
    fn pick(m: Self::Mask, a: impl FnOnce() -> Self, b: impl FnOnce() -> Self) -> Self {
        Self::select(m, a(), b())
    }
    /// Per lane: finite (no NaN, no infinity).
    fn is_finite(self) -> Self::Mask;
    /// The truth of a one-lane mask, for code that branches where it runs
    /// one case (`None` for lanes).
    #[inline(always)]
    fn one_truth(_m: Self::Mask) -> Option<bool> {
        None
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn splat_mask(b: bool) -> bool {
        b
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f64::min(self, o)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn pick(m: bool, a: impl FnOnce() -> Self, b: impl FnOnce() -> Self) -> Self {
        if m {
            a()
        } else {
            b()
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn one_truth(m: bool) -> Option<bool> {
        Some(m)
    }
}

/// Lanes of a lock-step run.
pub const LANES: usize = 4;

/// Four `f64` lanes, aligned for one ymm load.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; LANES]);

/// Four lane truths as all-ones or all-zero words, the form a vector
/// comparison produces and a blend reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M64x4(pub [u64; LANES]);

impl M64x4 {
    /// Lane `i` holds `f(i)`.
    #[inline(always)]
    pub fn of(f: impl Fn(usize) -> bool) -> Self {
        let mut m = [0u64; LANES];
        for (i, w) in m.iter_mut().enumerate() {
            *w = if f(i) { u64::MAX } else { 0 };
        }
        M64x4(m)
    }

    /// The truth in lane `i`.
    #[inline(always)]
    pub fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

impl Mask for M64x4 {
    #[inline(always)]
    fn any(self) -> bool {
        (self.0[0] | self.0[1] | self.0[2] | self.0[3]) != 0
    }
}

macro_rules! mask_op {
    ($tr:ident, $f:ident, $op:tt) => {
        #[allow(clippy::assign_op_pattern)] // one macro for both operators
        impl $tr for M64x4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for (x, y) in r.iter_mut().zip(o.0) {
                    *x = *x $op y;
                }
                M64x4(r)
            }
        }
    };
}
mask_op!(BitAnd, bitand, &);
mask_op!(BitOr, bitor, |);

impl Not for M64x4 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        M64x4(self.0.map(|x| !x))
    }
}

impl F64x4 {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = self.0;
        for x in &mut r {
            *x = f(*x);
        }
        F64x4(r)
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = self.0;
        for (x, y) in r.iter_mut().zip(o.0) {
            *x = f(*x, y);
        }
        F64x4(r)
    }

    /// Lane `i`'s value from each of `cases`.
    #[inline]
    pub fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        F64x4(std::array::from_fn(f))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl $tr for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
        impl $tra for F64x4 {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
lane_op!(Add, add, AddAssign, add_assign, +);
lane_op!(Sub, sub, SubAssign, sub_assign, -);
lane_op!(Mul, mul, MulAssign, mul_assign, *);

impl Div for F64x4 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self.zip(o, |a, b| a / b)
    }
}

impl Neg for F64x4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl Real for F64x4 {
    type Mask = M64x4;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x4([x; LANES])
    }
    #[inline(always)]
    fn splat_mask(b: bool) -> M64x4 {
        M64x4::of(|_| b)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, f64::min)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        // `f64::clamp`'s body after its assert (`if x < lo { x = lo }`,
        // then `if x > hi { x = hi }`) as two compare-and-blends, so it
        // vectorises: a NaN fails both tests and stays, as there.
        let x = Self::select(self.lt(lo), lo, self);
        Self::select(x.gt(hi), hi, x)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M64x4 {
        M64x4::of(|i| self.0[i] < o.0[i])
    }
    #[inline(always)]
    fn le(self, o: Self) -> M64x4 {
        M64x4::of(|i| self.0[i] <= o.0[i])
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M64x4 {
        M64x4::of(|i| self.0[i] > o.0[i])
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M64x4 {
        M64x4::of(|i| self.0[i] >= o.0[i])
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M64x4 {
        M64x4::of(|i| self.0[i] == o.0[i])
    }
    #[inline(always)]
    fn select(m: M64x4, a: Self, b: Self) -> Self {
        // Bitwise, so it is a blend (no lane's value is examined).
        let mut r = [0.0; LANES];
        for (i, x) in r.iter_mut().enumerate() {
            *x = f64::from_bits((a.0[i].to_bits() & m.0[i]) | (b.0[i].to_bits() & !m.0[i]));
        }
        F64x4(r)
    }
    #[inline(always)]
    fn is_finite(self) -> M64x4 {
        M64x4::of(|i| self.0[i].is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ODD: [f64; 8] = [0.0, -0.0, 1.5, -2.25, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-310];

    /// An operation's name, its lanes result and its scalar form.
    type Case = (&'static str, F64x4, fn(f64, f64) -> f64);

    fn lanes_of(a: f64, b: f64, c: f64, d: f64) -> F64x4 {
        F64x4([a, b, c, d])
    }

    /// Each lane of every operation is the scalar operation's bits.
    #[test]
    fn every_lane_is_the_scalar_result() {
        let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
        for &a in &ODD {
            for &b in &ODD {
                let (x, y) = (lanes_of(a, b, -a, a * 0.5), lanes_of(b, a, b, -b));
                let ops: [Case; 7] = [
                    ("add", x + y, |a, b| a + b),
                    ("sub", x - y, |a, b| a - b),
                    ("mul", x * y, |a, b| a * b),
                    ("div", x / y, |a, b| a / b),
                    ("max", Real::max(x, y), f64::max),
                    ("min", Real::min(x, y), f64::min),
                    ("select", F64x4::select(x.lt(y), x, y), |a, b| if a < b { a } else { b }),
                ];
                for (name, r, f) in ops {
                    for i in 0..LANES {
                        assert!(same(r.0[i], f(x.0[i], y.0[i])), "{name} lane {i}: {a} {b}");
                    }
                }
                let c = Real::clamp(x, F64x4::splat(-1.0), F64x4::splat(1.0));
                for i in 0..LANES {
                    assert!(same(c.0[i], x.0[i].clamp(-1.0, 1.0)), "clamp {a}");
                    assert_eq!(x.ge(y).lane(i), x.0[i] >= y.0[i]);
                    assert_eq!(x.is_finite().lane(i), x.0[i].is_finite());
                }
            }
        }
    }
}
