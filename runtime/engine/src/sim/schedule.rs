//! Which slow modules act on a master step, without stepping five window
//! counters every step. A leading module acts where its window opens, a
//! trailing one where its window closes ([`vehron_core::rate::Phase`]);
//! on most steps none acts (with the default divisors, 14 in 20), so the
//! schedule counts down the quiet steps to the next step where one does
//! and moves the counters on only there, by the steps skipped.

use crate::plan::Rates;

/// The slow modules that act on one step.
#[derive(Clone, Copy, Default, Debug, PartialEq, Eq)]
pub(super) struct Acts {
    pub hvac_opens: bool,
    pub aux_opens: bool,
    pub battery_closes: bool,
    pub thermal_closes: bool,
    pub coolant_closes: bool,
}

/// Counts master steps from 0; [`Schedule::next`] is called once per step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Schedule {
    /// Per module (hvac, aux, battery, thermal, coolant): steps from the
    /// step last looked at to the module's next act. A module acts every
    /// `divisor` steps: leading ones from step 0 (where a window opens),
    /// trailing ones from step `divisor − 1` (where the first closes).
    left: [u32; 5],
    divisor: [u32; 5],
    /// Steps left before the next step where a module acts.
    quiet: u32,
    /// Steps from the step last looked at to that step.
    gap: u32,
}

impl Schedule {
    pub fn new(r: &Rates) -> Self {
        let divisor = [r.hvac.get(), r.aux.get(), r.battery.get(), r.thermal.get(), r.coolant.get()];
        let left = [0, 0, divisor[2] - 1, divisor[3] - 1, divisor[4] - 1];
        // Step 0 is looked at: nothing is skipped to reach it.
        Self { left, divisor, quiet: 0, gap: 0 }
    }

    /// The modules that act on this step; then on to the next.
    #[inline]
    pub fn next(&mut self) -> Acts {
        if self.quiet > 0 {
            self.quiet -= 1;
            return Acts::default();
        }
        self.act()
    }

    #[inline]
    fn act(&mut self) -> Acts {
        let mut acts = [false; 5];
        let (skipped, mut gap) = (self.gap, u32::MAX);
        for ((act, left), divisor) in acts.iter_mut().zip(&mut self.left).zip(self.divisor) {
            // No module's act lies inside the gap, so `left` >= `skipped`.
            let to_act = *left - skipped;
            *act = to_act == 0;
            *left = if to_act == 0 { divisor } else { to_act };
            gap = gap.min(*left);
        }
        (self.gap, self.quiet) = (gap, gap - 1);
        let [hvac_opens, aux_opens, battery_closes, thermal_closes, coolant_closes] = acts;
        Acts { hvac_opens, aux_opens, battery_closes, thermal_closes, coolant_closes }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_core::rate::{Phase, RateDivisor};

    fn rates(d: [u32; 5]) -> Rates {
        let r = |x| RateDivisor::new(x).unwrap();
        Rates { hvac: r(d[0]), aux: r(d[1]), battery: r(d[2]), thermal: r(d[3]), coolant: r(d[4]), motor: r(1) }
    }

    /// The schedule says, step by step, what five window phases say.
    #[test]
    fn acts_where_the_phases_open_and_close() {
        for d in [[20, 10, 5, 20, 100], [1, 1, 1, 1, 1], [3, 7, 2, 5, 11], [1, 4, 6, 1, 9], [1_000_000, 2, 999_999, 3, 1]] {
            let r = rates(d);
            let mut s = Schedule::new(&r);
            let mut p = [r.hvac, r.aux, r.battery, r.thermal, r.coolant].map(Phase::new);
            for tick in 0..5000u64 {
                let want = Acts { hvac_opens: p[0].opens(), aux_opens: p[1].opens(), battery_closes: p[2].closes(), thermal_closes: p[3].closes(), coolant_closes: p[4].closes() };
                assert_eq!(s.next(), want, "divisors {d:?}, tick {tick}");
                p.iter_mut().for_each(Phase::advance);
            }
        }
    }
}
