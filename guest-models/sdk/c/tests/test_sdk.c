// Native checks of vehron_sdk.c against the battery world's header (the
// helper is the same for every world): message formatting, model-info
// lists, parameters, tables, freeing, and the battery solvers. Run by
// vehron-author's tests (cargo test -p vehron-author), or by hand:
//   cd guest-models/sdk/c && cc -std=c11 -Wall -Wextra -I. -Igen/battery_model
//      vehron_sdk.c tests/test_sdk.c -lm -o /tmp/test_sdk && /tmp/test_sdk
// SPDX-License-Identifier: Apache-2.0 OR MIT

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

static bool str_is(const vehron_string_t *s, const char *c) { return vehron_string_eq(s, c); }

static void formats_like_printf(void) {
    const double xs[] = {0.0, 1.0, -2.5, 0.1, 123456.0, 1234567.0, 1e-5, 0.00012345, 3.14159265,
                         -1e300, 5e-324, 999999.5, 0.0001, 350.0, 60.0, 1e6};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        char want[64];
        snprintf(want, sizeof want, "x=%g;", xs[i]);
        vehron_string_t s;
        CHECK(!vehron_fail(&s, "x=%g;", xs[i]), "vehron_fail returns false");
        CHECK(str_is(&s, want), "%%g of %.17g: got '%.*s', printf says '%s'", xs[i], (int)s.len, (const char *)s.ptr, want);
        free(s.ptr);
    }
    vehron_string_t s;
    vehron_fail(&s, "%s|%.*s|%d|%u|%zu|%%", "a", 2, "bcd", -42, 7u, (size_t)12345);
    CHECK(str_is(&s, "a|bc|-42|7|12345|%"), "directives: '%.*s'", (int)s.len, (const char *)s.ptr);
    CHECK(s.ptr[s.len] == '\0', "NUL-terminated inside the allocation");
    free(s.ptr);
    double inf = HUGE_VAL;
    vehron_fail(&s, "%g %g", -inf, inf - inf);
    CHECK(str_is(&s, "-inf NaN"), "non-finite: '%.*s'", (int)s.len, (const char *)s.ptr);
    free(s.ptr);
}

// What cabi_post_describe does: free() every string and list pointer. A
// pointer that is not a malloc'd block would crash here (or under ASan).
static void post_return_free(vehron_model_info_t *m) {
    free(m->name.ptr), free(m->version.ptr), free(m->description.ptr);
    free(m->provenance.author.ptr), free(m->provenance.license.ptr);
    if (m->provenance.url.is_some) free(m->provenance.url.val.ptr);
    for (size_t i = 0; i < m->params.len; i++) {
        vehron_param_spec_t *p = &m->params.ptr[i];
        free(p->name.ptr), free(p->unit.ptr), free(p->description.ptr);
        if (p->kind.tag == VEHRON_MODELS_TYPES_PARAM_KIND_TABLE) {
            for (size_t a = 0; a < p->kind.val.table.axes.len; a++)
                free(p->kind.val.table.axes.ptr[a].name.ptr), free(p->kind.val.table.axes.ptr[a].unit.ptr);
            free(p->kind.val.table.axes.ptr);
        }
    }
    free(m->params.ptr);
    for (size_t i = 0; i < m->channels.len; i++) free(m->channels.ptr[i].name.ptr), free(m->channels.ptr[i].unit.ptr);
    free(m->channels.ptr);
}

static void builds_model_info(void) {
    vehron_model_info_t info;
    vehron_info_init(&info, "m", "1.2.3", "d", "me", "MIT", "https://example.org");
    vehron_info_add_scalar(&info, "a_w", "W", 5.0, "first");
    vehron_info_add_table(&info, "t", "V", true, "two axes", "temperature", "K", "soc", "1");
    vehron_info_add_table(&info, "u", "1", false, "one axis", "soc", "1", NULL, NULL);
    vehron_info_add_channel(&info, "c1", "W");
    vehron_info_add_channel(&info, "c2", "1");
    CHECK(str_is(&info.name, "m") && str_is(&info.version, "1.2.3") && str_is(&info.provenance.license, "MIT"), "strings");
    CHECK(info.provenance.url.is_some && str_is(&info.provenance.url.val, "https://example.org"), "url");
    CHECK(info.params.len == 3 && info.channels.len == 2, "lists grow: %zu params, %zu channels", info.params.len, info.channels.len);
    const vehron_param_spec_t *p = info.params.ptr;
    CHECK(p[0].kind.tag == VEHRON_MODELS_TYPES_PARAM_KIND_SCALAR && p[0].kind.val.scalar == 5.0 && str_is(&p[0].unit, "W"), "scalar spec");
    CHECK(p[1].kind.tag == VEHRON_MODELS_TYPES_PARAM_KIND_TABLE && p[1].kind.val.table.axes.len == 2 && p[1].kind.val.table.required, "2-axis table spec");
    CHECK(str_is(&p[1].kind.val.table.axes.ptr[1].name, "soc") && str_is(&p[1].kind.val.table.axes.ptr[0].unit, "K"), "axis names and units");
    CHECK(p[2].kind.val.table.axes.len == 1 && !p[2].kind.val.table.required, "1-axis optional table spec");
    CHECK(str_is(&info.channels.ptr[1].name, "c2"), "channel order");
    // What cabi_post_describe would do: every pointer is a malloc'd block.
    post_return_free(&info);
    vehron_model_info_t none;
    vehron_info_init(&none, "n", "0", "", "a", "MIT", NULL);
    CHECK(!none.provenance.url.is_some && none.params.ptr == NULL && none.channels.len == 0, "empty lists are {NULL, 0}");
    CHECK(none.description.ptr != NULL && none.description.len == 0, "an empty string is still a malloc'd block");
    post_return_free(&none);
}

// A params list as the host lowers it: every block malloc'd.
static vehron_param_list_t host_params(void) {
    vehron_param_list_t l = {calloc(2, sizeof(vehron_param_t)), 2};
    vehron_string_dup(&l.ptr[0].name, "k");
    l.ptr[0].value.tag = VEHRON_MODELS_TYPES_PARAM_VALUE_SCALAR;
    l.ptr[0].value.val.scalar = 2.5;
    vehron_string_dup(&l.ptr[1].name, "r_table");
    l.ptr[1].value.tag = VEHRON_MODELS_TYPES_PARAM_VALUE_TABLE;
    vehron_table_t *t = &l.ptr[1].value.val.table;
    t->axes.ptr = calloc(2, sizeof *t->axes.ptr);
    t->axes.len = 2;
    const double x[] = {0.0, 10.0, 20.0}, y[] = {0.0, 1.0};
    const double v[] = {1.0, 2.0, 3.0, 5.0, 4.0, 4.0}; // rows over x, columns over y
    for (int a = 0; a < 2; a++) {
        vehron_string_dup(&t->axes.ptr[a].name, a ? "soc" : "temperature");
        vehron_string_dup(&t->axes.ptr[a].unit, a ? "1" : "K");
        size_t n = a ? 2 : 3;
        t->axes.ptr[a].points.ptr = malloc(n * sizeof(double));
        memcpy(t->axes.ptr[a].points.ptr, a ? y : x, n * sizeof(double));
        t->axes.ptr[a].points.len = n;
    }
    t->values.ptr = malloc(sizeof v);
    memcpy(t->values.ptr, v, sizeof v);
    t->values.len = 6;
    return l;
}

static void reads_parameters_and_tables(void) {
    vehron_param_list_t l = host_params();
    CHECK(vehron_param_scalar(&l, "k", 1.0) == 2.5 && vehron_param_scalar(&l, "absent", 7.0) == 7.0, "scalar with default");
    CHECK(vehron_param_scalar(&l, "r_table", 7.0) == 7.0, "a table is not a scalar");
    CHECK(vehron_param_find(&l, "r_tabl") == NULL && vehron_param_find(&l, "r_table") != NULL, "exact names");
    vehron_lut_t t, none;
    CHECK(vehron_param_table(&l, "r_table", &t) && t.n_axes == 2 && t.len[0] == 3 && t.len[1] == 2, "table copied");
    CHECK(!vehron_param_table(&l, "k", &none) && none.values == NULL, "a scalar is not a table");
    const char *known[] = {"k", "r_table"};
    vehron_string_t err = {NULL, 0};
    CHECK(vehron_params_only(&l, known, 2, &err), "all known");
    CHECK(!vehron_params_only(&l, known, 1, &err) && str_is(&err, "unknown parameter 'r_table'; accepted: k"), "unknown: '%.*s'", (int)err.len, (const char *)err.ptr);
    free(err.ptr);
    CHECK(!vehron_params_only(&l, NULL, 0, &err) && str_is(&err, "unknown parameter 'k'; this model takes none"), "none: '%.*s'", (int)err.len, (const char *)err.ptr);
    free(err.ptr);
    vehron_params_free(&l);
    CHECK(l.ptr == NULL && l.len == 0, "freed list emptied");
    // The copy outlives the host's list. Bilinear, held at the edges.
    CHECK(vehron_lut_2d(&t, 0.0, 0.0) == 1.0 && vehron_lut_2d(&t, 20.0, 1.0) == 4.0, "corners");
    CHECK(fabs(vehron_lut_2d(&t, 5.0, 0.5) - 2.75) < 1e-12, "bilinear inside: %g", vehron_lut_2d(&t, 5.0, 0.5));
    CHECK(vehron_lut_2d(&t, -100.0, 2.0) == 2.0 && vehron_lut_2d(&t, 99.0, -1.0) == 4.0, "held outside");
    vehron_lut_t one = {1, {3, 1}, {(double[]){0.0, 0.5, 1.0}, NULL}, (double[]){300.0, 350.0, 400.0}};
    CHECK(vehron_lut_1d(&one, 0.25) == 325.0 && vehron_lut_1d(&one, -1.0) == 300.0 && vehron_lut_1d(&one, 2.0) == 400.0, "linear, held");
    vehron_lut_free(&t);
    CHECK(t.values == NULL, "lut freed");
    vehron_list_f64_t ch;
    vehron_channels_set(&ch, (double[]){1.0, 2.0}, 2);
    CHECK(ch.len == 2 && ch.ptr[1] == 2.0, "channels copied");
    free(ch.ptr);
    vehron_channels_set(&ch, NULL, 0);
    CHECK(ch.ptr == NULL && ch.len == 0, "no channels");
}

static void solves_the_battery(void) {
    // P = (E - R I) I holds at the root; beyond peak power, the peak current.
    const double e = 350.0, r = 0.1;
    for (double p = -200e3; p <= 300e3; p += 12345.0) {
        double i = vehron_current_for_power(e, r, p);
        if (p <= e * e / (4 * r)) CHECK(fabs((e - r * i) * i - p) < 1e-6 * (1 + fabs(p)), "root at %g W", p);
        else CHECK(i == e / (2 * r), "peak current beyond %g W", p);
    }
    CHECK(vehron_current_for_power(e, 0.0, 35e3) == 100.0, "R = 0: P/E");
    vehron_battery_setup_t s = {.capacity_ah = 1.0, .nominal_voltage_v = e, .internal_resistance_ohm = r,
                                .soc_init = 0.5, .soc_min = 0.1, .soc_max = 0.9,
                                .max_charge_current_a = 50.0, .max_discharge_current_a = 100.0,
                                .ambient_temp_k = 298.0, .dt_s = 1.0};
    CHECK(vehron_battery_check_setup(&s) == NULL, "a good setup");
    CHECK(vehron_battery_clamp_current(&s, 500.0, 0.5, 1.0) == 100.0 && vehron_battery_clamp_current(&s, -500.0, 0.5, 1.0) == -50.0, "current limits");
    CHECK(vehron_battery_clamp_current(&s, 10.0, 0.1, 1.0) == 0.0 && vehron_battery_clamp_current(&s, -10.0, 0.9, 1.0) == 0.0, "SoC gating");
    CHECK(fabs(vehron_battery_clamp_current(&s, 100.0, 0.1 + 1e-3, 1.0) - 3.6) < 1e-9, "SoC headroom");
    vehron_battery_limits_t lim = vehron_battery_limits(&s, e, r, 0.5);
    CHECK(lim.max_discharge_power_w == (e - r * 100.0) * 100.0 && lim.max_charge_power_w == (e + r * 50.0) * 50.0, "limits");
    lim = vehron_battery_limits(&s, e, r, 0.1);
    CHECK(lim.max_discharge_power_w == 0.0 && lim.max_charge_power_w > 0.0, "empty: no discharge");
    s.soc_min = 0.95;
    CHECK(vehron_battery_check_setup(&s) != NULL && strstr(vehron_battery_check_setup(&s), "soc_min"), "bad window named");
}

int main(void) {
    formats_like_printf();
    builds_model_info();
    reads_parameters_and_tables();
    solves_the_battery();
    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
