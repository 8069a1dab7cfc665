// The Rint step as statements, included inside the `step` export of each
// glue file (rint.c, rint_v0_2.c) after its input checks, with `dt` and `p`
// (finite, dt > 0) and `out` (the version's output record) in scope.
// Textual inclusion rather than a function: the 0.1.0 build then compiles
// to exactly the bytes it had when these lines were inline in rint.c (an
// inlined function is scheduled differently by clang).
    const setup_t *s = &S.setup;
    const double e = s->nominal_voltage_v;
    const double r = s->internal_resistance_ohm;
    const double q_as = S.q_as;
    double soc = S.soc;

    // Current from the power demand: P = (E - R*I)*I, stable root.
    double i;
    const double disc = e * e - 4.0 * r * p;
    if (disc < 0.0) {
        i = e / (2.0 * r); // beyond max power: deliver the peak
    } else {
        i = 2.0 * p / (e + __builtin_sqrt(disc));
    }

    // 1. current limits
    if (i > s->max_discharge_current_a) i = s->max_discharge_current_a;
    if (i < -s->max_charge_current_a) i = -s->max_charge_current_a;
    // 2. SoC gating
    if (soc <= s->soc_min && i > 0.0) i = 0.0;
    if (soc >= s->soc_max && i < 0.0) i = 0.0;
    // 3. SoC headroom within the step
    if (i > 0.0) {
        const double lim = (soc - s->soc_min) * q_as / dt;
        if (i > lim) i = lim;
    } else if (i < 0.0) {
        const double lim = (soc - s->soc_max) * q_as / dt;
        if (i < lim) i = lim;
    }

    // SoC update, clamp only removes rounding.
    soc = soc - i * dt / q_as;
    if (soc < s->soc_min) soc = s->soc_min;
    if (soc > s->soc_max) soc = s->soc_max;
    S.soc = soc;

    const double v = e - r * i;
    const double loss = r * i * i;
    S.loss_w = loss;

    // Limits at the SoC after this step (what the pack can do from now on).
#include "rint_limits.inc"

    out->current_a = i;
    out->terminal_voltage_v = v;
    out->soc = soc;
    out->ocv_v = e;
    out->loss_power_w = loss;
    out->RINT_MAX_DISCHARGE = max_dis;
    out->RINT_MAX_CHARGE = max_chg;
