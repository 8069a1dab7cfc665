// Native checks of model.c (run on this machine, no wasm): `make test`,
// or the cc line in README.md. They call the exports as the host would
// and check the physics: the power balance shaft + losses = DC, the
// torque envelope (constant torque, then constant power), the delivered
// torque on the request's side and no larger, and bad input refused.

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehron_sdk.h"

static int failures, checks;

#define CHECK(cond, ...)                                         \
    do {                                                         \
        checks++;                                                \
        if (!(cond)) {                                           \
            failures++;                                          \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                        \
            fputc('\n', stderr);                                 \
        }                                                        \
    } while (0)

static bool near(double a, double b, double rel) { return fabs(a - b) <= rel * (fabs(a) + fabs(b)) + 1e-9; }

// The host allocates the params list and its strings; init frees them.
static vehron_param_list_t params_of(const char *name, double value) {
    vehron_param_list_t l = {NULL, 0};
    if (!name) return l;
    l.ptr = calloc(1, sizeof *l.ptr);
    vehron_string_dup(&l.ptr[0].name, name);
    l.ptr[0].value.tag = VEHRON_MODELS_TYPES_PARAM_VALUE_SCALAR;
    l.ptr[0].value.val.scalar = value;
    l.len = 1;
    return l;
}

// 160 kW / 350 N*m, base 4366 rpm (457 rad/s), top 1676 rad/s.
static const vehron_motor_setup_t SETUP = {
    .peak_power_w = 160e3, .peak_torque_nm = 350.0, .max_speed_rad_per_s = 1676.0,
    .base_speed_rad_per_s = 457.0, .max_regen_power_w = 100e3, .max_regen_torque_nm = 250.0,
    .inverter_efficiency = 0.97, .ambient_temp_k = 298.15, .dt_s = 0.1};

static bool init(vehron_motor_setup_t s, vehron_param_list_t p, char *msg, size_t n) {
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_motor_init(&s, &p, &err);
    if (!ok) snprintf(msg, n, "%.*s", (int)err.len, (const char *)err.ptr);
    free(err.ptr);
    return ok;
}

static vehron_motor_output_t step(double w, double request_nm) {
    vehron_motor_input_t in = {.dt_s = 0.1, .shaft_speed_rad_per_s = w, .torque_request_nm = request_nm,
                               .dc_bus_voltage_v = 350.0, .motor_temp_k = 330.0,
                               .coolant_temp_k = 320.0, .ambient_temp_k = 298.15};
    vehron_motor_output_t o;
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_motor_step(&in, &o, &err);
    CHECK(ok, "step failed: %.*s", (int)err.len, (const char *)err.ptr);
    const double wc = w < SETUP.max_speed_rad_per_s ? w : SETUP.max_speed_rad_per_s; // the model holds the speed at its top
    CHECK(o.channels.len == 1 && near(o.channels.ptr[0], o.torque_nm * wc, 1e-12), "shaft_power channel");
    free(o.channels.ptr);
    // What the host checks, and the power balance.
    CHECK(o.efficiency > 0.0 && o.efficiency <= 1.0, "efficiency %g in (0, 1]", o.efficiency);
    CHECK(o.motor_loss_power_w >= 0.0 && o.inverter_loss_power_w >= 0.0, "losses >= 0 at %g rad/s, %g N*m", w, request_nm);
    CHECK(o.torque_nm == 0.0 || (o.torque_nm > 0.0) == (request_nm > 0.0), "torque on the request's side");
    CHECK(fabs(o.torque_nm) <= fabs(request_nm), "torque no larger than asked");
    CHECK(near(o.dc_power_w, o.torque_nm * wc + o.motor_loss_power_w + o.inverter_loss_power_w, 1e-12), "DC = shaft + losses");
    return o;
}

static void describes_itself(void) {
    vehron_model_info_t info;
    exports_vehron_models_motor_describe(&info);
    CHECK(info.params.len >= 1 && info.channels.len == 1, "describe lists params and a channel");
    for (size_t i = 0; i < info.params.len; i++)
        CHECK(info.params.ptr[i].unit.len > 0 && info.params.ptr[i].description.len > 0, "param %zu has unit and description", i);
}

static void envelope_and_balance(void) {
    char msg[256] = "";
    CHECK(init(SETUP, params_of(NULL, 0), msg, sizeof msg), "init: %s", msg);
    for (double w = 0.0; w <= 1700.0; w += 50.0)
        for (double t = -400.0; t <= 400.0; t += 25.0) step(w, t);
    // Below base speed: constant torque.
    vehron_motor_output_t o = step(300.0, 1000.0);
    CHECK(o.torque_nm == 350.0 && o.max_motoring_torque_nm == 350.0, "peak torque below base speed: %g", o.torque_nm);
    CHECK(o.dc_power_w > o.torque_nm * 300.0, "motoring draws more than the shaft gives");
    // Above: constant power.
    o = step(1000.0, 1000.0);
    CHECK(near(o.torque_nm * 1000.0, 160e3, 1e-12), "peak power above base speed: %g W", o.torque_nm * 1000.0);
    o = step(1000.0, -1000.0);
    CHECK(near(-o.torque_nm * 1000.0, 100e3, 1e-12) && near(o.max_generating_torque_nm, 100.0, 1e-12), "regen power limit");
    CHECK(o.dc_power_w < 0.0 && -o.dc_power_w < -o.torque_nm * 1000.0, "generating feeds back less than the shaft takes");
    // At standstill no power flows.
    o = step(0.0, 200.0);
    CHECK(o.dc_power_w == 0.0 && o.torque_nm == 200.0, "standstill torque without power");
}

static void refuses_bad_input(void) {
    char msg[256] = "";
    CHECK(!init(SETUP, params_of("eta_peak", 1.2), msg, sizeof msg) && strstr(msg, "eta_peak"), "eta_peak > 1 refused: %s", msg);
    CHECK(!init(SETUP, params_of("poles", 8.0), msg, sizeof msg) && strstr(msg, "unknown parameter 'poles'"), "unknown name refused: %s", msg);
    vehron_motor_setup_t s = SETUP;
    s.inverter_efficiency = 1.5;
    CHECK(!init(s, params_of(NULL, 0), msg, sizeof msg) && strstr(msg, "inverter_efficiency"), "bad setup refused: %s", msg);
    vehron_motor_input_t in = {.dt_s = 0.1, .shaft_speed_rad_per_s = 100.0, .torque_request_nm = 10.0};
    vehron_motor_output_t o;
    vehron_string_t err = {NULL, 0};
    CHECK(!exports_vehron_models_motor_step(&in, &o, &err), "step after a failed init refused");
    free(err.ptr);
}

int main(void) {
    describes_itself();
    envelope_and_balance();
    refuses_bad_input();
    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
