// Rint physics of guest-models/SPEC.md ("Current from a power demand",
// "Rint"), shared by the glue of each WIT version: rint.c
// (vehron:models@0.1.0) and rint_v0_2.c (@0.2.0); the step itself is in
// rint_step.inc. Include it after the generated battery_model.h of either
// version and a `setup_t` typedef of its battery-setup record (the fields
// are the same in both). The glue defines RINT_MAX_DISCHARGE and
// RINT_MAX_CHARGE: where its step record keeps the two limits (0.1.0: flat
// in battery-output; 0.2.0: in battery-state's `limits`).
//
// Every floating-point expression is written in the same order as the Rust
// reference so that, with -ffp-contract=off and no -ffast-math, the results
// are bit-for-bit those of Rust's f64.

#ifndef RINT_MODEL_H
#define RINT_MODEL_H

#if !defined(RINT_MAX_DISCHARGE) || !defined(RINT_MAX_CHARGE)
#error "define RINT_MAX_DISCHARGE and RINT_MAX_CHARGE before including rint_model.h"
#endif

static const char *check_setup(const setup_t *s) {
    const double v[] = {s->capacity_ah, s->nominal_voltage_v, s->internal_resistance_ohm,
                        s->soc_init, s->soc_min, s->soc_max, s->max_charge_current_a,
                        s->max_discharge_current_a, s->ambient_temp_k, s->dt_s};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!is_finite(v[i])) return "battery setup contains a non-finite value";
    if (!(s->capacity_ah > 0.0)) return "capacity_ah must be > 0";
    if (!(s->nominal_voltage_v > 0.0)) return "nominal_voltage_v must be > 0";
    if (!(s->internal_resistance_ohm >= 0.0)) return "internal_resistance_ohm must be >= 0";
    if (!(s->soc_min >= 0.0 && s->soc_min <= s->soc_max && s->soc_max <= 1.0))
        return "need 0 <= soc_min <= soc_max <= 1";
    if (!(s->soc_init >= 0.0 && s->soc_init <= 1.0)) return "soc_init must be in [0, 1]";
    if (!(s->max_charge_current_a >= 0.0)) return "max_charge_current_a must be >= 0";
    if (!(s->max_discharge_current_a >= 0.0)) return "max_discharge_current_a must be >= 0";
    if (!(s->dt_s > 0.0)) return "dt_s must be > 0";
    return NULL;
}

// The limits at `soc`: what the pack can give and take from there on.
static inline void rint_limits(const setup_t *s, double soc, double *max_dis_w, double *max_chg_w) {
    const double e = s->nominal_voltage_v;
    const double r = s->internal_resistance_ohm;
#include "rint_limits.inc"
    *max_dis_w = max_dis;
    *max_chg_w = max_chg;
}

#endif
