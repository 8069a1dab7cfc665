// Rint traction battery as a WebAssembly component guest, world
// vehron:models/battery-model@0.2.0: the 0.2.0 glue, written against the C
// bindings that wit-bindgen-c 0.60 generates into gen/v0_2/. The physics is
// rint_model.h and rint_step.inc, shared with the 0.1.0 glue rint.c; what
// 0.2.0 adds is here: provenance, the rest state with its limits from
// `init`, and the `loss` channel inside every state.
//
// Memory ownership as in rint.c: arguments are ours to free; returned
// strings and lists are heap-allocated and freed by the generated
// cabi_post_* functions after the host has copied them.

#include <stdlib.h>
#include <string.h>

#include "battery_model.h"

typedef exports_vehron_models_battery_battery_setup_t setup_t;
typedef exports_vehron_models_battery_battery_input_t input_t;
typedef exports_vehron_models_battery_battery_state_t state_t;

static struct {
    bool initialized;
    setup_t setup;
    double q_as;   // capacity in A*s
    double soc;
    double loss_w; // loss of the last step, for the "loss" channel
} S;

// NaN and +-inf fail (x - x) == 0.
static bool is_finite(double x) { return (x - x) == 0.0; }

static void set_error(battery_model_string_t *err, const char *msg) {
    battery_model_string_dup(err, msg);
}

#define RINT_MAX_DISCHARGE limits.max_discharge_power_w
#define RINT_MAX_CHARGE limits.max_charge_power_w
#include "rint_model.h"

// The state's channel list: the loss of the last step.
static void set_channels(state_t *out) {
    double *v = malloc(sizeof *v);
    if (!v) abort();
    v[0] = S.loss_w;
    out->channels.ptr = v;
    out->channels.len = 1;
    out->heat_power_w.is_some = false; // the host keeps its own estimate
    out->heat_power_w.val = 0.0;
}

// ---------------------------------------------------------------- describe

void exports_vehron_models_battery_describe(exports_vehron_models_battery_model_info_t *ret) {
    battery_model_string_dup(&ret->name, "rint-c");
    battery_model_string_dup(&ret->version, "0.2.0");
    battery_model_string_dup(&ret->description,
        "Rint battery (constant OCV = nominal voltage behind the internal "
        "resistance), written in C; equations of guest-models/SPEC.md");
    battery_model_string_dup(&ret->provenance.author, "VEHRON-rs example models");
    battery_model_string_dup(&ret->provenance.license, "Apache-2.0 OR MIT");
    ret->provenance.url.is_some = false;
    ret->params.ptr = NULL;
    ret->params.len = 0;
    vehron_models_types_channel_spec_t *ch = malloc(sizeof *ch);
    if (!ch) abort();
    battery_model_string_dup(&ch->name, "loss");
    battery_model_string_dup(&ch->unit, "W");
    ret->channels.ptr = ch;
    ret->channels.len = 1;
}

// -------------------------------------------------------------------- init

static bool unknown_param(const battery_model_string_t *name, battery_model_string_t *err) {
    static const char pre[] = "unknown parameter '";
    static const char post[] = "'; this model takes none";
    size_t n = (sizeof pre - 1) + name->len + (sizeof post - 1);
    char *buf = malloc(n);
    if (!buf) abort();
    memcpy(buf, pre, sizeof pre - 1);
    if (name->len) memcpy(buf + sizeof pre - 1, name->ptr, name->len);
    memcpy(buf + sizeof pre - 1 + name->len, post, sizeof post - 1);
    err->ptr = (uint8_t *)buf;
    err->len = n;
    return false;
}

bool exports_vehron_models_battery_init(setup_t *setup,
                                        exports_vehron_models_battery_list_param_t *params,
                                        state_t *ret, battery_model_string_t *err) {
    S.initialized = false;
    bool ok = true;
    if (params->len > 0) {
        // This model takes no parameters beyond the setup.
        ok = unknown_param(&params->ptr[0].name, err);
    } else {
        const char *msg = check_setup(setup);
        if (msg) {
            set_error(err, msg);
            ok = false;
        }
    }
    exports_vehron_models_battery_list_param_free(params);
    if (!ok) return false;

    S.setup = *setup;
    S.q_as = setup->capacity_ah * 3600.0;
    S.soc = setup->soc_init;
    S.loss_w = 0.0;
    S.initialized = true;

    // At rest: no current, the terminals at the OCV, the limits at soc-init.
    ret->current_a = 0.0;
    ret->terminal_voltage_v = setup->nominal_voltage_v;
    ret->soc = S.soc;
    ret->ocv_v = setup->nominal_voltage_v;
    ret->loss_power_w = 0.0;
    rint_limits(&S.setup, S.soc, &ret->limits.max_discharge_power_w,
                &ret->limits.max_charge_power_w);
    set_channels(ret);
    return true;
}

// -------------------------------------------------------------------- step

bool exports_vehron_models_battery_step(input_t *in, state_t *out, battery_model_string_t *err) {
    if (!S.initialized) {
        set_error(err, "step called before a successful init");
        return false;
    }
    const double dt = in->dt_s;
    const double p = in->power_demand_w;
    if (!is_finite(dt) || !(dt > 0.0)) {
        set_error(err, "dt_s must be finite and > 0");
        return false;
    }
    if (!is_finite(p)) {
        set_error(err, "power_demand_w must be finite");
        return false;
    }
#include "rint_step.inc"
    set_channels(out);
    return true;
}
