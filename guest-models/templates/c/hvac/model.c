// {{name}}: a cabin HVAC for VEHRON's hvac slot, written in C on the VEHRON
// C SDK (vendor/vehron/vehron_sdk.h), world vehron:models/hvac-model@0.2.0.
//
// The cabin is one thermal node of heat capacity C, exchanging heat with
// the ambient through a conductance UA and warmed by its occupants. A
// thermostat asks for the heat that brings the cabin to the set-point with
// time constant TAU_S, clipped to the heater's or the cooler's capacity
// and held off inside the dead band on the wrong side; the electrical
// power is that heat over the heating or cooling COP.
//
// Edit this file: describe() declares the parameters and channels,
// init() reads them, step() is the physics. `make test` runs the checks
// of tests/test_model.c on this machine; `vehron model build .` makes
// out/{{ident}}.wasm.

#include "vehron_sdk.h"

#define TAU_S 240.0       // thermostat time constant
#define OCCUPANT_W 75.0   // sensible heat of one occupant

enum { HEATER_W, COOLER_W, HEATING_COP, COOLING_COP, CABIN_C, CABIN_UA, DEADBAND, N_PARAMS };

static const struct {
    const char *name, *unit;
    double default_value;
    const char *description;
} SPECS[N_PARAMS] = {
    {"heater_capacity_w", "W", 4000.0, "Largest heat the heater gives the cabin (> 0)"},
    {"cooler_capacity_w", "W", 4000.0, "Largest heat the cooler takes from the cabin (> 0)"},
    {"heating_cop", "1", 2.0, "Heat into the cabin per electrical watt while heating (> 0)"},
    {"cooling_cop", "1", 2.5, "Heat out of the cabin per electrical watt while cooling (> 0)"},
    {"cabin_heat_capacity_j_per_k", "J/K", 80000.0, "Heat capacity of the cabin air and interior (> 0)"},
    {"cabin_ua_w_per_k", "W/K", 150.0, "Conductance from the cabin to the ambient (>= 0)"},
    {"deadband_k", "K", 0.25, "Heat only below set-point + band, cool only above set-point - band (>= 0)"},
};

// The model's state between calls; the cabin temperature itself comes in
// with every step (the host keeps it).
static struct {
    bool ready;
    double p[N_PARAMS];
    double passive_w; // heat into the cabin besides the HVAC, last step: the channel
} M;

void exports_vehron_models_hvac_describe(vehron_model_info_t *info) {
    vehron_info_init(info, "{{name}}", "0.1.0",
                     "One-node cabin with a thermostatic heater and cooler of fixed capacity and COP",
                     "the {{name}} authors", "LicenseRef-Proprietary", NULL);
    for (int k = 0; k < N_PARAMS; k++)
        vehron_info_add_scalar(info, SPECS[k].name, SPECS[k].unit, SPECS[k].default_value,
                               SPECS[k].description);
    vehron_info_add_channel(info, "passive_heat", "W");
}

bool exports_vehron_models_hvac_init(vehron_hvac_setup_t *setup, vehron_param_list_t *params,
                                     vehron_string_t *err) {
    M.ready = false;
    const char *names[N_PARAMS];
    for (int k = 0; k < N_PARAMS; k++) {
        names[k] = SPECS[k].name;
        M.p[k] = vehron_param_scalar(params, SPECS[k].name, SPECS[k].default_value);
    }
    bool known = vehron_params_only(params, names, N_PARAMS, err);
    vehron_params_free(params); // on every path
    if (!known) return false;
    for (int k = 0; k < N_PARAMS; k++) {
        const bool may_be_zero = k == CABIN_UA || k == DEADBAND;
        if (!vehron_is_finite(M.p[k]) || M.p[k] < 0.0 || (!may_be_zero && M.p[k] == 0.0))
            return vehron_fail(err, "%s is %g, expected %s", SPECS[k].name, M.p[k],
                               may_be_zero ? ">= 0" : "> 0");
    }
    if (!(setup->dt_s > 0.0)) return vehron_fail(err, "setup dt_s is %g, expected > 0", setup->dt_s);
    M.passive_w = 0.0;
    M.ready = true;
    return true;
}

bool exports_vehron_models_hvac_step(vehron_hvac_input_t *in, vehron_hvac_output_t *out,
                                     vehron_string_t *err) {
    if (!M.ready) return vehron_fail(err, "step called before a successful init");
    const double t_cab = in->cabin_temp_k, t_set = in->setpoint_k, dt_s = in->dt_s;
    if (!vehron_is_finite(dt_s) || !(dt_s > 0.0))
        return vehron_fail(err, "dt_s is %g, expected finite and > 0", dt_s);
    if (!vehron_is_finite(t_cab) || !vehron_is_finite(t_set) || !vehron_is_finite(in->ambient_temp_k))
        return vehron_fail(err, "cabin, set-point and ambient temperatures must be finite");

    const double c = M.p[CABIN_C];
    const double passive_w = M.p[CABIN_UA] * (in->ambient_temp_k - t_cab) + in->occupants * OCCUPANT_W;
    // The heat that would reach the set-point in TAU_S, net of the passive gains.
    double hvac_w = c * (t_set - t_cab) / TAU_S - passive_w;
    if (hvac_w > 0.0 && t_cab > t_set + M.p[DEADBAND]) hvac_w = 0.0; // warm enough: no heating
    if (hvac_w < 0.0 && t_cab < t_set - M.p[DEADBAND]) hvac_w = 0.0; // cool enough: no cooling
    if (hvac_w > M.p[HEATER_W]) hvac_w = M.p[HEATER_W];
    if (hvac_w < -M.p[COOLER_W]) hvac_w = -M.p[COOLER_W];

    M.passive_w = passive_w;
    out->thermal_power_w = hvac_w;
    out->electrical_power_w = hvac_w > 0.0 ? hvac_w / M.p[HEATING_COP] : -hvac_w / M.p[COOLING_COP];
    out->cabin_temp_k = t_cab + (passive_w + hvac_w) * dt_s / c;
    vehron_channels_set(&out->channels, &M.passive_w, 1);
    return true;
}
