// Rint traction battery as a WebAssembly component guest of the world
// vehron:models/battery-model@0.2.0, written on the C SDK
// (guest-models/sdk/c: vehron_sdk.h over the generated battery_model.h).
// The equations are SPEC.md's "Rint"; the current solver, the clamp and
// the limits are the SDK's, which keep the native model's floating-point
// order, so the results match runtime/models' Rint to the bit.
//
// Ownership: vehron_sdk.h's rules; in short, `params` is freed here, and
// every string and list returned is malloc'd by the SDK and freed by the
// generated cabi_post_* functions after the host has copied it.
// SPDX-License-Identifier: Apache-2.0 OR MIT

#include "vehron_sdk.h"

static struct {
    bool initialized;
    vehron_battery_setup_t setup;
    double soc;
    double loss_w; // loss of the last step, for the "loss" channel
} S;

// The state's extras: the loss channel, and no heat (the host keeps its
// own estimate).
static void finish_state(vehron_battery_state_t *out) {
    vehron_channels_set(&out->channels, &S.loss_w, 1);
    out->heat_power_w.is_some = false;
    out->heat_power_w.val = 0.0;
}

void exports_vehron_models_battery_describe(vehron_model_info_t *ret) {
    vehron_info_init(ret, "rint-c", "0.2.0",
                     "Rint battery (constant OCV = nominal voltage behind the internal "
                     "resistance), written in C; equations of guest-models/SPEC.md",
                     "VEHRON-rs example models", "Apache-2.0 OR MIT", NULL);
    vehron_info_add_channel(ret, "loss", "W");
}

bool exports_vehron_models_battery_init(vehron_battery_setup_t *setup, vehron_param_list_t *params,
                                        vehron_battery_state_t *ret, vehron_string_t *err) {
    S.initialized = false;
    // This model takes no parameters beyond the setup.
    bool ok = vehron_params_only(params, NULL, 0, err);
    vehron_params_free(params);
    if (!ok) return false;
    const char *msg = vehron_battery_check_setup(setup);
    if (msg) return vehron_fail(err, "%s", msg);

    S.setup = *setup;
    S.soc = setup->soc_init;
    S.loss_w = 0.0;
    S.initialized = true;

    // At rest: no current, the terminals at the OCV, the limits at soc-init.
    const double e = setup->nominal_voltage_v;
    ret->current_a = 0.0;
    ret->terminal_voltage_v = e;
    ret->soc = S.soc;
    ret->ocv_v = e;
    ret->loss_power_w = 0.0;
    ret->limits = vehron_battery_limits(&S.setup, e, setup->internal_resistance_ohm, S.soc);
    finish_state(ret);
    return true;
}

bool exports_vehron_models_battery_step(vehron_battery_input_t *in, vehron_battery_state_t *out,
                                        vehron_string_t *err) {
    if (!S.initialized) return vehron_fail(err, "step called before a successful init");
    const double dt = in->dt_s;
    const double p = in->power_demand_w;
    if (!vehron_is_finite(dt) || !(dt > 0.0)) return vehron_fail(err, "dt_s must be finite and > 0");
    if (!vehron_is_finite(p)) return vehron_fail(err, "power_demand_w must be finite");

    const vehron_battery_setup_t *s = &S.setup;
    const double e = s->nominal_voltage_v;
    const double r = s->internal_resistance_ohm;
    const double q_as = s->capacity_ah * 3600.0;

    double i = vehron_current_for_power(e, r, p);
    i = vehron_battery_clamp_current(s, i, S.soc, dt);

    // SoC update; the clamp only removes rounding.
    double soc = S.soc - i * dt / q_as;
    if (soc < s->soc_min) soc = s->soc_min;
    if (soc > s->soc_max) soc = s->soc_max;
    S.soc = soc;
    S.loss_w = r * i * i;

    out->current_a = i;
    out->terminal_voltage_v = e - r * i;
    out->soc = soc;
    out->ocv_v = e;
    out->loss_power_w = S.loss_w;
    // The limits at the SoC after this step (what the pack can do next).
    out->limits = vehron_battery_limits(s, e, r, soc);
    finish_state(out);
    return true;
}
