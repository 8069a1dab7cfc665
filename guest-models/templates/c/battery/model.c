// {{name}}: a Rint traction battery for VEHRON's battery slot, written in C
// on the VEHRON C SDK (vendor/vehron/vehron_sdk.h), world
// vehron:models/battery-model@0.2.0.
//
// The pack is an open-circuit voltage behind the setup's internal
// resistance R. The OCV is linear in the state of charge, between
// ocv_empty_fraction and ocv_full_fraction of the setup's nominal voltage.
// Each step takes the current I that delivers the demand P at the
// terminals, P = (OCV - R*I)*I, bounds it by the current limits and the
// SoC window, and counts the charge.
//
// Edit this file: describe() declares the parameters and channels,
// init() reads them, step() is the physics. `make test` runs the checks
// of tests/test_model.c on this machine; `vehron model build .` makes
// out/{{ident}}.wasm.

#include "vehron_sdk.h"

// The model's state between calls (the host never touches it).
static struct {
    bool ready;
    vehron_battery_setup_t setup;
    double ocv_empty_v, ocv_full_v; // OCV at SoC 0 and 1
    double soc;
    double ir_drop_v; // R*I of the last step: the channel
} M;

static const char *const PARAMS[] = {"ocv_empty_fraction", "ocv_full_fraction"};

static double ocv_at(double soc) { return M.ocv_empty_v + (M.ocv_full_v - M.ocv_empty_v) * soc; }

// What every state carries besides the electrical values.
static void finish_state(vehron_battery_state_t *st) {
    st->limits = vehron_battery_limits(&M.setup, ocv_at(st->soc), M.setup.internal_resistance_ohm,
                                       st->soc);
    st->heat_power_w.is_some = true; // all of the loss heats the pack
    st->heat_power_w.val = st->loss_power_w;
    vehron_channels_set(&st->channels, &M.ir_drop_v, 1);
}

void exports_vehron_models_battery_describe(vehron_model_info_t *info) {
    vehron_info_init(info, "{{name}}", "0.1.0",
                     "Rint pack: OCV linear in SoC behind the setup's internal resistance",
                     "the {{name}} authors", "LicenseRef-Proprietary", NULL);
    vehron_info_add_scalar(info, PARAMS[0], "1", 0.90,
                           "OCV at SoC 0 as a fraction of the setup's nominal voltage (> 0)");
    vehron_info_add_scalar(info, PARAMS[1], "1", 1.05,
                           "OCV at SoC 1 as a fraction of the setup's nominal voltage "
                           "(> ocv_empty_fraction)");
    vehron_info_add_channel(info, "ir_drop", "V");
}

bool exports_vehron_models_battery_init(vehron_battery_setup_t *setup, vehron_param_list_t *params,
                                        vehron_battery_state_t *st, vehron_string_t *err) {
    M.ready = false;
    // Copy out what we keep, then free the list on every path.
    bool known = vehron_params_only(params, PARAMS, 2, err);
    double empty = vehron_param_scalar(params, PARAMS[0], 0.90);
    double full = vehron_param_scalar(params, PARAMS[1], 1.05);
    vehron_params_free(params);
    if (!known) return false;

    const char *bad = vehron_battery_check_setup(setup);
    if (bad) return vehron_fail(err, "battery setup: %s", bad);
    if (!(empty > 0.0)) return vehron_fail(err, "ocv_empty_fraction is %g, expected > 0", empty);
    if (!(full > empty))
        return vehron_fail(err, "ocv_full_fraction is %g, expected > ocv_empty_fraction (%g)", full,
                           empty);

    M.setup = *setup;
    M.ocv_empty_v = empty * setup->nominal_voltage_v;
    M.ocv_full_v = full * setup->nominal_voltage_v;
    M.soc = setup->soc_init;
    M.ir_drop_v = 0.0;
    M.ready = true;

    // At rest: no current, the terminals at the OCV.
    st->current_a = 0.0;
    st->soc = M.soc;
    st->ocv_v = ocv_at(M.soc);
    st->terminal_voltage_v = st->ocv_v;
    st->loss_power_w = 0.0;
    finish_state(st);
    return true;
}

bool exports_vehron_models_battery_step(vehron_battery_input_t *in, vehron_battery_state_t *st,
                                        vehron_string_t *err) {
    if (!M.ready) return vehron_fail(err, "step called before a successful init");
    const double dt_s = in->dt_s, power_w = in->power_demand_w;
    if (!vehron_is_finite(dt_s) || !(dt_s > 0.0))
        return vehron_fail(err, "dt_s is %g, expected finite and > 0", dt_s);
    if (!vehron_is_finite(power_w))
        return vehron_fail(err, "power_demand_w is %g, expected finite", power_w);

    const double r_ohm = M.setup.internal_resistance_ohm;
    const double ocv_v = ocv_at(M.soc); // at the start of the step
    double current_a = vehron_current_for_power(ocv_v, r_ohm, power_w);
    current_a = vehron_battery_clamp_current(&M.setup, current_a, M.soc, dt_s);

    // Coulomb counting; the clamp only removes rounding at the window edges.
    double soc = M.soc - current_a * dt_s / (M.setup.capacity_ah * 3600.0);
    if (soc < M.setup.soc_min) soc = M.setup.soc_min;
    if (soc > M.setup.soc_max) soc = M.setup.soc_max;
    M.soc = soc;
    M.ir_drop_v = r_ohm * current_a;

    st->current_a = current_a;
    st->ocv_v = ocv_v;
    st->terminal_voltage_v = ocv_v - M.ir_drop_v;
    st->soc = soc;
    st->loss_power_w = r_ohm * current_a * current_a;
    finish_state(st); // limits at the SoC after the step: what the pack can do next
    return true;
}
