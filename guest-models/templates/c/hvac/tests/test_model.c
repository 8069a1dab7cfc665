// Native checks of model.c (run on this machine, no wasm): `make test`,
// or the cc line in README.md. They call the exports as the host would
// and check the physics: the cabin's energy balance, the COPs, the
// capacities, that the thermostat reaches the set-point from cold and
// from hot, and that bad parameters are refused.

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

static bool near(double a, double b, double tol) { return fabs(a - b) <= tol; }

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

static bool init(vehron_param_list_t p, char *msg, size_t n) {
    vehron_hvac_setup_t s = {.cabin_temp_init_k = 268.15, .setpoint_k = 294.15, .ambient_temp_k = 268.15, .dt_s = 2.0};
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_hvac_init(&s, &p, &err);
    if (!ok) snprintf(msg, n, "%.*s", (int)err.len, (const char *)err.ptr);
    free(err.ptr);
    return ok;
}

static vehron_hvac_output_t step(double cabin_k, double ambient_k, double dt_s) {
    vehron_hvac_input_t in = {.dt_s = dt_s, .ambient_temp_k = ambient_k, .cabin_temp_k = cabin_k,
                              .vehicle_speed_m_per_s = 10.0, .solar_irradiance_w_per_m2 = 0.0,
                              .occupants = 1, .setpoint_k = 294.15};
    vehron_hvac_output_t o;
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_hvac_step(&in, &o, &err);
    CHECK(ok, "step failed: %.*s", (int)err.len, (const char *)err.ptr);
    CHECK(o.channels.len == 1, "one channel value, got %zu", o.channels.len);
    // Energy balance of the cabin node (default C = 80 kJ/K).
    const double passive = o.channels.ptr[0];
    CHECK(near(80000.0 * (o.cabin_temp_k - cabin_k), (passive + o.thermal_power_w) * dt_s, 1e-6), "cabin energy balance");
    // The electrical side: heat over the COP, never negative, within capacity.
    CHECK(o.electrical_power_w >= 0.0, "electrical power >= 0");
    if (o.thermal_power_w > 0.0) CHECK(near(o.electrical_power_w * 2.0, o.thermal_power_w, 1e-9), "heating COP");
    if (o.thermal_power_w < 0.0) CHECK(near(o.electrical_power_w * 2.5, -o.thermal_power_w, 1e-9), "cooling COP");
    CHECK(fabs(o.thermal_power_w) <= 4000.0, "within capacity: %g W", o.thermal_power_w);
    free(o.channels.ptr);
    return o;
}

static void describes_itself(void) {
    vehron_model_info_t info;
    exports_vehron_models_hvac_describe(&info);
    CHECK(info.params.len >= 1 && info.channels.len == 1, "describe lists params and a channel");
    for (size_t i = 0; i < info.params.len; i++)
        CHECK(info.params.ptr[i].unit.len > 0 && info.params.ptr[i].description.len > 0, "param %zu has unit and description", i);
}

static void reaches_the_setpoint(double start_k, double ambient_k) {
    char msg[256] = "";
    CHECK(init(params_of(NULL, 0), msg, sizeof msg), "init: %s", msg);
    double t = start_k;
    vehron_hvac_output_t o = step(t, ambient_k, 2.0);
    CHECK(start_k < 294.15 ? o.thermal_power_w == 4000.0 : o.thermal_power_w == -4000.0, "full power far from the set-point, got %g W", o.thermal_power_w);
    for (int k = 0; k < 1800; k++) t = step(t, ambient_k, 2.0).cabin_temp_k; // one hour
    CHECK(fabs(t - 294.15) < 0.5, "at the set-point after an hour from %g K in %g K: %g K", start_k, ambient_k, t);
}

static void refuses_bad_input(void) {
    char msg[256] = "";
    CHECK(!init(params_of("heating_cop", 0.0), msg, sizeof msg) && strstr(msg, "heating_cop"), "zero COP refused: %s", msg);
    CHECK(!init(params_of("fan_w", 1.0), msg, sizeof msg) && strstr(msg, "unknown parameter 'fan_w'"), "unknown name refused: %s", msg);
    vehron_hvac_input_t in = {.dt_s = 1.0, .cabin_temp_k = 290.0, .setpoint_k = 294.0, .ambient_temp_k = 280.0};
    vehron_hvac_output_t o;
    vehron_string_t err = {NULL, 0};
    CHECK(!exports_vehron_models_hvac_step(&in, &o, &err), "step after a failed init refused");
    free(err.ptr);
}

int main(void) {
    describes_itself();
    reaches_the_setpoint(263.15, 273.15); // winter: heat
    reaches_the_setpoint(313.15, 308.15); // summer: cool
    refuses_bad_input();
    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
