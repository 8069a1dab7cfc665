// Native checks of model.c (run on this machine, no wasm): `make test`,
// or the cc line in README.md. They call the exports as the host would
// and check the physics: the demand is delivered, charge and energy
// balance, the current limits and the SoC window hold, the limits are
// honest, and bad parameters are refused.

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehron_sdk.h"

static int failures, checks;

#define CHECK(cond, ...)                                    \
    do {                                                    \
        checks++;                                           \
        if (!(cond)) {                                      \
            failures++;                                     \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                   \
            fputc('\n', stderr);                            \
        }                                                   \
    } while (0)

static bool near(double a, double b, double rel) { return fabs(a - b) <= rel * (fabs(a) + fabs(b)) + 1e-12; }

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

// A Case A-like pack: 60 Ah, 350 V, 0.1 ohm.
static vehron_battery_setup_t setup(void) {
    return (vehron_battery_setup_t){.capacity_ah = 60.0, .nominal_voltage_v = 350.0,
                                    .internal_resistance_ohm = 0.1, .soc_init = 0.8,
                                    .soc_min = 0.1, .soc_max = 0.95, .max_charge_current_a = 150.0,
                                    .max_discharge_current_a = 400.0, .ambient_temp_k = 298.15,
                                    .dt_s = 1.0};
}

static bool init(vehron_battery_setup_t s, vehron_param_list_t p, vehron_battery_state_t *st,
                 char *msg, size_t n) {
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_battery_init(&s, &p, st, &err);
    if (!ok) snprintf(msg, n, "%.*s", (int)err.len, (const char *)err.ptr);
    free(err.ptr);
    if (ok) free(st->channels.ptr);
    return ok;
}

static vehron_battery_state_t step(double power_w, double dt_s) {
    vehron_battery_input_t in = {.dt_s = dt_s, .power_demand_w = power_w, .ambient_temp_k = 298.15,
                                 .pack_temp_k = 298.15, .plugged_in = false};
    vehron_battery_state_t st;
    vehron_string_t err = {NULL, 0};
    bool ok = exports_vehron_models_battery_step(&in, &st, &err);
    CHECK(ok, "step(%g W) failed: %.*s", power_w, (int)err.len, (const char *)err.ptr);
    CHECK(st.channels.len == 1, "one channel value, got %zu", st.channels.len);
    CHECK(fabs(st.channels.ptr[0] - (st.ocv_v - st.terminal_voltage_v)) < 1e-9, "ir_drop = OCV - V");
    free(st.channels.ptr);
    return st;
}

static void describes_itself(void) {
    vehron_model_info_t info;
    exports_vehron_models_battery_describe(&info);
    CHECK(info.name.len > 0 && info.params.len >= 1 && info.channels.len == 1, "describe lists params and a channel");
    for (size_t i = 0; i < info.params.len; i++)
        CHECK(info.params.ptr[i].unit.len > 0 && info.params.ptr[i].description.len > 0, "param %zu has unit and description", i);
}

static void delivers_and_balances(void) {
    char msg[256] = "";
    vehron_battery_state_t st;
    CHECK(init(setup(), params_of(NULL, 0), &st, msg, sizeof msg), "init: %s", msg);
    CHECK(st.current_a == 0.0 && st.terminal_voltage_v == st.ocv_v, "at rest after init");
    CHECK(st.limits.max_discharge_power_w > 0.0 && st.limits.max_charge_power_w > 0.0, "limits at rest");
    const double q_as = 60.0 * 3600.0;
    double soc0 = st.soc, charge_as = 0.0, chemical_j = 0.0, terminal_j = 0.0, loss_j = 0.0;
    for (int k = 0; k < 600; k++) {
        const double p = (k % 3 == 2) ? -20e3 : 30e3; // drive and regenerate
        vehron_battery_state_t s = step(p, 1.0);
        CHECK(near(s.terminal_voltage_v * s.current_a, p, 1e-9), "step %d delivers %g W, got %g", k, p, s.terminal_voltage_v * s.current_a);
        charge_as += s.current_a * 1.0;
        chemical_j += s.ocv_v * s.current_a * 1.0;
        terminal_j += s.terminal_voltage_v * s.current_a * 1.0;
        loss_j += s.loss_power_w * 1.0;
        CHECK(s.loss_power_w >= 0.0 && s.heat_power_w.is_some, "loss >= 0 and reported as heat");
        st = s;
    }
    CHECK(near(charge_as, (soc0 - st.soc) * q_as, 1e-9), "charge balance: %g A*s vs %g", charge_as, (soc0 - st.soc) * q_as);
    CHECK(near(chemical_j, terminal_j + loss_j, 1e-9), "energy balance: OCV*I = V*I + R*I^2");
}

static void holds_its_limits(void) {
    char msg[256] = "";
    vehron_battery_setup_t s = setup();
    vehron_battery_state_t st;
    CHECK(init(s, params_of(NULL, 0), &st, msg, sizeof msg), "init: %s", msg);
    // Far beyond what the pack can give: the current limit holds.
    st = step(1e6, 1.0);
    CHECK(st.current_a <= s.max_discharge_current_a + 1e-9, "discharge current limit, got %g A", st.current_a);
    st = step(-1e6, 1.0);
    CHECK(st.current_a >= -s.max_charge_current_a - 1e-9, "charge current limit, got %g A", st.current_a);
    // Drain it: the SoC stops at soc_min and the discharge limit goes to 0.
    for (int k = 0; k < 20000 && st.soc > s.soc_min; k++) st = step(100e3, 10.0);
    CHECK(st.soc == s.soc_min, "drained to soc_min, got %g", st.soc);
    CHECK(st.limits.max_discharge_power_w == 0.0, "no discharge at soc_min");
    CHECK(step(50e3, 1.0).current_a == 0.0, "no current out of an empty pack");
    // Fill it: stops at soc_max, the charge limit goes to 0.
    for (int k = 0; k < 20000 && st.soc < s.soc_max; k++) st = step(-100e3, 10.0);
    CHECK(st.soc == s.soc_max, "filled to soc_max, got %g", st.soc);
    CHECK(st.limits.max_charge_power_w == 0.0, "no charge at soc_max");
    // A demand within the stated limit is delivered in full.
    st = step(0.0, 1.0);
    const double lim = st.limits.max_discharge_power_w;
    vehron_battery_state_t d = step(lim, 1.0);
    CHECK(near(d.terminal_voltage_v * d.current_a, lim, 1e-9), "the stated limit %g W is deliverable", lim);
}

static void refuses_bad_input(void) {
    char msg[256] = "";
    vehron_battery_state_t st;
    CHECK(!init(setup(), params_of("ocv_full_fraction", 0.5), &st, msg, sizeof msg) && strstr(msg, "ocv_full_fraction"), "full <= empty refused: %s", msg);
    CHECK(!init(setup(), params_of("r0", 0.1), &st, msg, sizeof msg) && strstr(msg, "unknown parameter 'r0'"), "unknown name refused: %s", msg);
    vehron_battery_setup_t s = setup();
    s.capacity_ah = -1.0;
    CHECK(!init(s, params_of(NULL, 0), &st, msg, sizeof msg) && strstr(msg, "capacity_ah"), "bad setup refused: %s", msg);
    vehron_string_t err = {NULL, 0};
    vehron_battery_input_t in = {.dt_s = 1.0, .power_demand_w = 1.0};
    CHECK(!exports_vehron_models_battery_step(&in, &st, &err), "step after a failed init refused");
    free(err.ptr);
}

int main(void) {
    describes_itself();
    delivers_and_balances();
    holds_its_limits();
    refuses_bad_input();
    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
