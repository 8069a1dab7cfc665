// {{name}}: a traction motor and inverter for VEHRON's motor slot, written
// in C on the VEHRON C SDK (vendor/vehron/vehron_sdk.h), world
// vehron:models/motor-model@0.2.0.
//
// The torque envelope is constant torque up to the base speed and constant
// power above it (the setup's peak values while motoring, its regen values
// while generating). The motor's efficiency is analytical: eta_peak, less
// a drop at part load and one at high speed. The inverter's efficiency is
// the setup's. Power flows shaft -> motor -> inverter -> DC bus while
// generating and the other way while motoring, losing on each step.
//
// Edit this file: describe() declares the parameters and channels,
// init() reads them, step() is the physics. `make test` runs the checks
// of tests/test_model.c on this machine; `vehron model build .` makes
// out/{{ident}}.wasm.

#include "vehron_sdk.h"

#define ETA_MIN 0.5 // the efficiency never drops below this

enum { ETA_PEAK, LOW_LOAD_DROP, HIGH_SPEED_DROP, N_PARAMS };

static const struct {
    const char *name, *unit;
    double default_value;
    const char *description;
} SPECS[N_PARAMS] = {
    {"eta_peak", "1", 0.95, "Motor efficiency at full torque and standstill, in (0.5, 1]"},
    {"low_load_drop", "1", 0.08, "Efficiency lost towards zero torque: eta -= drop*(1 - T/T_peak)^2 (>= 0)"},
    {"high_speed_drop", "1", 0.03, "Efficiency lost towards top speed: eta -= drop*(w/w_max)^2 (>= 0)"},
};

static struct {
    bool ready;
    vehron_motor_setup_t setup;
    double p[N_PARAMS];
    double shaft_power_w; // of the last step: the channel
} M;

// The largest torque at shaft speed w (rad/s), motoring or generating.
static double envelope_nm(double w, bool generating) {
    const double t = generating ? M.setup.max_regen_torque_nm : M.setup.peak_torque_nm;
    const double p = generating ? M.setup.max_regen_power_w : M.setup.peak_power_w;
    if (w <= M.setup.base_speed_rad_per_s) return t;
    return p / w < t ? p / w : t;
}

static double efficiency(double torque_nm, double w) {
    double load = (torque_nm < 0.0 ? -torque_nm : torque_nm) / M.setup.peak_torque_nm;
    double speed = w / M.setup.max_speed_rad_per_s;
    if (load > 1.0) load = 1.0;
    if (speed > 1.0) speed = 1.0;
    const double eta = M.p[ETA_PEAK] - M.p[LOW_LOAD_DROP] * (1.0 - load) * (1.0 - load) -
                       M.p[HIGH_SPEED_DROP] * speed * speed;
    return eta < ETA_MIN ? ETA_MIN : eta;
}

void exports_vehron_models_motor_describe(vehron_model_info_t *info) {
    vehron_info_init(info, "{{name}}", "0.1.0",
                     "Constant-torque/constant-power motor with an analytical efficiency, "
                     "and the setup's inverter efficiency",
                     "the {{name}} authors", "LicenseRef-Proprietary", NULL);
    for (int k = 0; k < N_PARAMS; k++)
        vehron_info_add_scalar(info, SPECS[k].name, SPECS[k].unit, SPECS[k].default_value,
                               SPECS[k].description);
    vehron_info_add_channel(info, "shaft_power", "W");
}

bool exports_vehron_models_motor_init(vehron_motor_setup_t *setup, vehron_param_list_t *params,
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

    const vehron_motor_setup_t *s = setup;
    const double positive[] = {s->peak_power_w, s->peak_torque_nm, s->max_speed_rad_per_s,
                               s->base_speed_rad_per_s, s->max_regen_power_w,
                               s->max_regen_torque_nm};
    for (size_t k = 0; k < sizeof positive / sizeof positive[0]; k++)
        if (!vehron_is_finite(positive[k]) || !(positive[k] > 0.0))
            return vehron_fail(err, "motor setup: power, torque and speed ratings must be finite and > 0");
    if (!(s->inverter_efficiency > 0.0 && s->inverter_efficiency <= 1.0))
        return vehron_fail(err, "motor setup: inverter_efficiency is %g, expected in (0, 1]",
                           s->inverter_efficiency);
    if (!(M.p[ETA_PEAK] > ETA_MIN && M.p[ETA_PEAK] <= 1.0))
        return vehron_fail(err, "eta_peak is %g, expected in (0.5, 1]", M.p[ETA_PEAK]);
    for (int k = LOW_LOAD_DROP; k < N_PARAMS; k++)
        if (!vehron_is_finite(M.p[k]) || M.p[k] < 0.0)
            return vehron_fail(err, "%s is %g, expected >= 0", SPECS[k].name, M.p[k]);

    M.setup = *setup;
    M.shaft_power_w = 0.0;
    M.ready = true;
    return true;
}

bool exports_vehron_models_motor_step(vehron_motor_input_t *in, vehron_motor_output_t *out,
                                      vehron_string_t *err) {
    if (!M.ready) return vehron_fail(err, "step called before a successful init");
    if (!vehron_is_finite(in->shaft_speed_rad_per_s) || !vehron_is_finite(in->torque_request_nm))
        return vehron_fail(err, "shaft speed and torque request must be finite");

    double w = in->shaft_speed_rad_per_s;
    if (w < 0.0) w = 0.0;
    if (w > M.setup.max_speed_rad_per_s) w = M.setup.max_speed_rad_per_s;
    const double motoring_max = envelope_nm(w, false), generating_max = envelope_nm(w, true);

    const double request = in->torque_request_nm;
    double torque = request;
    if (torque > motoring_max) torque = motoring_max;
    if (torque < -generating_max) torque = -generating_max;

    const double eta = efficiency(torque, w), eta_inv = M.setup.inverter_efficiency;
    const double shaft_w = torque * w;
    // Motoring: the motor and the inverter each need more than they give;
    // generating: each gives less than it gets.
    const double terminal_w = shaft_w > 0.0 ? shaft_w / eta : shaft_w * eta;
    const double dc_w = terminal_w > 0.0 ? terminal_w / eta_inv : terminal_w * eta_inv;
    M.shaft_power_w = shaft_w;

    out->torque_nm = torque;
    out->efficiency = eta;
    out->dc_power_w = dc_w;
    out->motor_loss_power_w = terminal_w - shaft_w;
    out->inverter_loss_power_w = dc_w - terminal_w;
    out->max_motoring_torque_nm = motoring_max;
    out->max_generating_torque_nm = generating_max;
    vehron_channels_set(&out->channels, &M.shaft_power_w, 1);
    return true;
}
