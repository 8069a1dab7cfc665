// vehron_sdk.c: the helper declared in vehron_sdk.h (ownership rules
// there). Every allocation that goes into a result is malloc'd, because
// the generated cabi_post_* functions free() it.
// SPDX-License-Identifier: Apache-2.0 OR MIT

#include "vehron_sdk.h"

#include <stdlib.h>
#include <string.h>

static void *alloc_or_trap(size_t n) {
    void *p = malloc(n ? n : 1);
    if (!p) abort(); // rule 4
    return p;
}

// ------------------------------------------------------------ strings

static void string_from(vehron_string_t *dst, const char *s, size_t n) {
    uint8_t *p = alloc_or_trap(n);
    if (n) memcpy(p, s, n);
    dst->ptr = p;
    dst->len = n;
}

void vehron_string_dup(vehron_string_t *dst, const char *s) { string_from(dst, s, strlen(s)); }

// A growing, NUL-terminated message buffer (malloc'd).
typedef struct {
    char *p;
    size_t len, cap;
} msg_t;

static void put_n(msg_t *m, const char *s, size_t n) {
    if (m->len + n + 1 > m->cap) {
        size_t cap = (m->len + n + 1) * 2;
        char *p = realloc(m->p, cap);
        if (!p) abort();
        m->p = p;
        m->cap = cap;
    }
    if (n) memcpy(m->p + m->len, s, n);
    m->len += n;
    m->p[m->len] = '\0';
}

static void put_c(msg_t *m, char c) { put_n(m, &c, 1); }

static void put_uint(msg_t *m, unsigned long long v) {
    char d[24];
    size_t n = 0;
    do d[n++] = (char)('0' + v % 10); while ((v /= 10) && n < sizeof d);
    while (n) put_c(m, d[--n]);
}

// Like printf's %g (6 significant digits, trailing zeros dropped), close
// enough for a message; printf itself would pull wasi-libc's stdio, and
// with it WASI imports, into the module.
static void put_g(msg_t *m, double x) {
    if (x != x) {
        put_n(m, "NaN", 3);
        return;
    }
    if (x < 0.0 || (x == 0.0 && 1.0 / x < 0.0)) {
        put_c(m, '-');
        x = -x;
    }
    if (x - x != 0.0) {
        put_n(m, "inf", 3);
        return;
    }
    if (x == 0.0) {
        put_c(m, '0');
        return;
    }
    // The decimal exponent, then the 6 digits from x over an exact power of
    // ten (one rounding), fixing the exponent when the first guess was off.
    int e10 = 0, shift = 0;
    if (x < 1e-290) x *= 1e300, shift = -300; // keep 10^k finite below
    for (double y = x; y >= 10.0; y /= 10.0) e10++;
    for (double y = x; y < 1.0; y *= 10.0) e10--;
    unsigned long long digits = 0;
    for (int tries = 0; tries < 3; tries++) {
        double scale = 1.0;
        for (int k = e10 - 5 < 0 ? 5 - e10 : e10 - 5; k > 0; k--) scale *= 10.0;
        digits = (unsigned long long)((e10 >= 5 ? x / scale : x * scale) + 0.5);
        if (digits >= 1000000ULL) e10++;
        else if (digits < 100000ULL) e10--;
        else break;
    }
    e10 += shift;
    char d[6];
    for (int k = 5; k >= 0; k--) d[k] = (char)('0' + digits % 10), digits /= 10;
    int last = 5;
    while (last > 0 && d[last] == '0') last--;
    if (e10 < -4 || e10 >= 6) {
        put_c(m, d[0]);
        if (last > 0) put_c(m, '.'), put_n(m, d + 1, (size_t)last);
        put_c(m, 'e');
        put_c(m, e10 < 0 ? '-' : '+');
        unsigned e = (unsigned)(e10 < 0 ? -e10 : e10);
        if (e < 10) put_c(m, '0');
        put_uint(m, e);
    } else if (e10 < 0) {
        put_n(m, "0.", 2);
        for (int k = -1; k > e10; k--) put_c(m, '0');
        put_n(m, d, (size_t)last + 1);
    } else {
        put_n(m, d, (size_t)e10 + 1);
        if (last > e10) put_c(m, '.'), put_n(m, d + e10 + 1, (size_t)(last - e10));
    }
}

bool vehron_fail(vehron_string_t *err, const char *fmt, ...) {
    msg_t m = {NULL, 0, 0};
    put_n(&m, "", 0);
    va_list ap;
    va_start(ap, fmt);
    for (const char *f = fmt; *f; f++) {
        if (*f != '%') {
            put_c(&m, *f);
            continue;
        }
        f++;
        if (*f == 's') {
            const char *s = va_arg(ap, const char *);
            put_n(&m, s ? s : "(null)", strlen(s ? s : "(null)"));
        } else if (f[0] == '.' && f[1] == '*' && f[2] == 's') {
            int n = va_arg(ap, int);
            const char *s = va_arg(ap, const char *);
            put_n(&m, s, n > 0 ? (size_t)n : 0);
            f += 2;
        } else if (*f == 'g') {
            put_g(&m, va_arg(ap, double));
        } else if (*f == 'd') {
            int v = va_arg(ap, int);
            if (v < 0) put_c(&m, '-');
            put_uint(&m, v < 0 ? 0ULL - (unsigned long long)v : (unsigned long long)v);
        } else if (*f == 'u') {
            put_uint(&m, va_arg(ap, unsigned));
        } else if (f[0] == 'z' && f[1] == 'u') {
            put_uint(&m, va_arg(ap, size_t));
            f++;
        } else if (*f == '%') {
            put_c(&m, '%');
        } else {
            // Not in the subset: show the directive as written.
            put_c(&m, '%');
            if (!*f) break;
            put_c(&m, *f);
        }
    }
    va_end(ap);
    // The host reads `len` bytes; the NUL stays in the allocation and goes
    // with it to free().
    err->ptr = (uint8_t *)m.p;
    err->len = m.len;
    return false;
}

bool vehron_string_eq(const vehron_string_t *s, const char *c) {
    size_t n = strlen(c);
    return s->len == n && (n == 0 || memcmp(s->ptr, c, n) == 0);
}

// ------------------------------------------------------- model-info

void vehron_info_init(vehron_model_info_t *info, const char *name, const char *version,
                      const char *description, const char *author, const char *license,
                      const char *url) {
    vehron_string_dup(&info->name, name);
    vehron_string_dup(&info->version, version);
    vehron_string_dup(&info->description, description);
    vehron_string_dup(&info->provenance.author, author);
    vehron_string_dup(&info->provenance.license, license);
    info->provenance.url.is_some = url != NULL;
    if (url) vehron_string_dup(&info->provenance.url.val, url);
    info->params.ptr = NULL;
    info->params.len = 0;
    info->channels.ptr = NULL;
    info->channels.len = 0;
}

// Grows a result list by one element; realloc keeps it a single malloc'd
// block, which is what post-return frees.
static void *grow(void *ptr, size_t *len, size_t elem) {
    void *p = realloc(ptr, (*len + 1) * elem);
    if (!p) abort();
    *len += 1;
    return p;
}

static vehron_param_spec_t *add_param(vehron_model_info_t *info, const char *name,
                                      const char *unit, const char *description) {
    info->params.ptr = grow(info->params.ptr, &info->params.len, sizeof *info->params.ptr);
    vehron_param_spec_t *p = &info->params.ptr[info->params.len - 1];
    memset(p, 0, sizeof *p);
    vehron_string_dup(&p->name, name);
    vehron_string_dup(&p->unit, unit);
    vehron_string_dup(&p->description, description);
    return p;
}

void vehron_info_add_scalar(vehron_model_info_t *info, const char *name, const char *unit,
                            double default_value, const char *description) {
    vehron_param_spec_t *p = add_param(info, name, unit, description);
    p->kind.tag = VEHRON_MODELS_TYPES_PARAM_KIND_SCALAR;
    p->kind.val.scalar = default_value;
}

void vehron_info_add_table(vehron_model_info_t *info, const char *name, const char *unit,
                           bool required, const char *description, const char *axis1_name,
                           const char *axis1_unit, const char *axis2_name,
                           const char *axis2_unit) {
    vehron_param_spec_t *p = add_param(info, name, unit, description);
    p->kind.tag = VEHRON_MODELS_TYPES_PARAM_KIND_TABLE;
    vehron_models_types_table_spec_t *t = &p->kind.val.table;
    size_t n = axis2_name ? 2 : 1;
    t->required = required;
    t->axes.ptr = alloc_or_trap(n * sizeof *t->axes.ptr);
    t->axes.len = n;
    vehron_string_dup(&t->axes.ptr[0].name, axis1_name);
    vehron_string_dup(&t->axes.ptr[0].unit, axis1_unit);
    if (axis2_name) {
        vehron_string_dup(&t->axes.ptr[1].name, axis2_name);
        vehron_string_dup(&t->axes.ptr[1].unit, axis2_unit ? axis2_unit : "1");
    }
}

void vehron_info_add_channel(vehron_model_info_t *info, const char *name, const char *unit) {
    info->channels.ptr = grow(info->channels.ptr, &info->channels.len, sizeof *info->channels.ptr);
    vehron_channel_spec_t *c = &info->channels.ptr[info->channels.len - 1];
    vehron_string_dup(&c->name, name);
    vehron_string_dup(&c->unit, unit);
}

// ------------------------------------------------------- parameters

const vehron_param_t *vehron_param_find(const vehron_param_list_t *params, const char *name) {
    for (size_t i = 0; i < params->len; i++)
        if (vehron_string_eq(&params->ptr[i].name, name)) return &params->ptr[i];
    return NULL;
}

double vehron_param_scalar(const vehron_param_list_t *params, const char *name,
                           double default_value) {
    const vehron_param_t *p = vehron_param_find(params, name);
    if (!p || p->value.tag != VEHRON_MODELS_TYPES_PARAM_VALUE_SCALAR) return default_value;
    return p->value.val.scalar;
}

static double *copy_f64(const double *src, size_t n) {
    double *d = alloc_or_trap(n * sizeof *d);
    if (n) memcpy(d, src, n * sizeof *d);
    return d;
}

bool vehron_param_table(const vehron_param_list_t *params, const char *name, vehron_lut_t *out) {
    memset(out, 0, sizeof *out);
    const vehron_param_t *p = vehron_param_find(params, name);
    if (!p || p->value.tag != VEHRON_MODELS_TYPES_PARAM_VALUE_TABLE) return false;
    const vehron_table_t *t = &p->value.val.table;
    if (t->axes.len < 1 || t->axes.len > 2) return false;
    out->n_axes = t->axes.len;
    out->len[1] = 1;
    for (size_t a = 0; a < t->axes.len; a++) {
        out->len[a] = t->axes.ptr[a].points.len;
        out->points[a] = copy_f64(t->axes.ptr[a].points.ptr, out->len[a]);
    }
    out->values = copy_f64(t->values.ptr, t->values.len);
    return true;
}

void vehron_lut_free(vehron_lut_t *t) {
    free(t->points[0]);
    free(t->points[1]);
    free(t->values);
    memset(t, 0, sizeof *t);
}

// The segment [i, i+1] holding x and the fraction along it, with x held
// inside [points[0], points[n-1]].
static void bracket(const double *pts, size_t n, double x, size_t *i, double *f) {
    if (n < 2 || !(x > pts[0])) {
        *i = 0;
        *f = 0.0;
        return;
    }
    if (x >= pts[n - 1]) {
        *i = n - 2;
        *f = 1.0;
        return;
    }
    size_t k = 0;
    while (x > pts[k + 1]) k++;
    *i = k;
    *f = (x - pts[k]) / (pts[k + 1] - pts[k]);
}

double vehron_lut_1d(const vehron_lut_t *t, double x) {
    if (t->len[0] == 1) return t->values[0];
    size_t i;
    double f;
    bracket(t->points[0], t->len[0], x, &i, &f);
    return t->values[i] + (t->values[i + 1] - t->values[i]) * f;
}

double vehron_lut_2d(const vehron_lut_t *t, double x, double y) {
    size_t i, j;
    double fx, fy;
    const size_t m = t->len[1];
    bracket(t->points[0], t->len[0], x, &i, &fx);
    bracket(t->points[1], m, y, &j, &fy);
    const size_t i1 = t->len[0] > 1 ? i + 1 : i, j1 = m > 1 ? j + 1 : j;
    const double *v = t->values;
    const double lo = v[i * m + j] + (v[i * m + j1] - v[i * m + j]) * fy;
    const double hi = v[i1 * m + j] + (v[i1 * m + j1] - v[i1 * m + j]) * fy;
    return lo + (hi - lo) * fx;
}

bool vehron_params_only(const vehron_param_list_t *params, const char *const *known, size_t n,
                        vehron_string_t *err) {
    for (size_t i = 0; i < params->len; i++) {
        const vehron_string_t *name = &params->ptr[i].name;
        bool ok = false;
        for (size_t k = 0; k < n && !ok; k++) ok = vehron_string_eq(name, known[k]);
        if (ok) continue;
        // The accepted names, comma separated, for the message.
        size_t cap = 1;
        for (size_t k = 0; k < n; k++) cap += strlen(known[k]) + 2;
        char *list = alloc_or_trap(cap);
        list[0] = '\0';
        for (size_t k = 0; k < n; k++) {
            if (k) strcat(list, ", ");
            strcat(list, known[k]);
        }
        if (n)
            vehron_fail(err, "unknown parameter '%.*s'; accepted: %s", (int)name->len,
                        (const char *)name->ptr, list);
        else
            vehron_fail(err, "unknown parameter '%.*s'; this model takes none", (int)name->len,
                        (const char *)name->ptr);
        free(list);
        return false;
    }
    return true;
}

// A list or string the host passed: it allocated only when len > 0 (an
// empty one may carry a dangling, aligned pointer), as the generated
// *_free functions assume too.
static void free_host(void *ptr, size_t len) {
    if (len > 0) free(ptr);
}

// Written out rather than calling the generated list_param_free, so that
// the SDK links without the generated .c (the native tests do that).
void vehron_params_free(vehron_param_list_t *params) {
    for (size_t i = 0; i < params->len; i++) {
        vehron_param_t *p = &params->ptr[i];
        free_host(p->name.ptr, p->name.len);
        if (p->value.tag != VEHRON_MODELS_TYPES_PARAM_VALUE_TABLE) continue;
        vehron_table_t *t = &p->value.val.table;
        for (size_t a = 0; a < t->axes.len; a++) {
            vehron_models_types_table_axis_t *ax = &t->axes.ptr[a];
            free_host(ax->name.ptr, ax->name.len);
            free_host(ax->unit.ptr, ax->unit.len);
            free_host(ax->points.ptr, ax->points.len);
        }
        free_host(t->axes.ptr, t->axes.len);
        free_host(t->values.ptr, t->values.len);
    }
    free_host(params->ptr, params->len);
    params->ptr = NULL;
    params->len = 0;
}

// --------------------------------------------------------- channels

void vehron_channels_set(vehron_list_f64_t *list, const double *values, size_t n) {
    list->ptr = n ? copy_f64(values, n) : NULL;
    list->len = n;
}

// ---------------------------------------------------------- physics
// Every expression keeps the order of the native Rust models, so that
// with -ffp-contract=off the results are theirs to the bit.

double vehron_current_for_power(double ocv_v, double r_ohm, double power_w) {
    const double disc = ocv_v * ocv_v - 4.0 * r_ohm * power_w;
    if (disc < 0.0) return ocv_v / (2.0 * r_ohm); // beyond peak power: deliver the peak
    return 2.0 * power_w / (ocv_v + __builtin_sqrt(disc));
}

#ifdef VEHRON_WORLD_BATTERY
const char *vehron_battery_check_setup(const vehron_battery_setup_t *s) {
    const double v[] = {s->capacity_ah,   s->nominal_voltage_v,    s->internal_resistance_ohm,
                        s->soc_init,      s->soc_min,              s->soc_max,
                        s->max_charge_current_a, s->max_discharge_current_a, s->ambient_temp_k,
                        s->dt_s};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!vehron_is_finite(v[i])) return "battery setup contains a non-finite value";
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

double vehron_battery_clamp_current(const vehron_battery_setup_t *s, double i, double soc,
                                    double dt_s) {
    const double q_as = s->capacity_ah * 3600.0;
    // 1. current limits
    if (i > s->max_discharge_current_a) i = s->max_discharge_current_a;
    if (i < -s->max_charge_current_a) i = -s->max_charge_current_a;
    // 2. SoC gating
    if (soc <= s->soc_min && i > 0.0) i = 0.0;
    if (soc >= s->soc_max && i < 0.0) i = 0.0;
    // 3. SoC headroom within the step
    if (i > 0.0) {
        const double lim = (soc - s->soc_min) * q_as / dt_s;
        if (i > lim) i = lim;
    } else if (i < 0.0) {
        const double lim = (soc - s->soc_max) * q_as / dt_s;
        if (i < lim) i = lim;
    }
    return i;
}

vehron_battery_limits_t vehron_battery_limits(const vehron_battery_setup_t *s, double ocv_v,
                                              double r_ohm, double soc) {
    vehron_battery_limits_t out = {0.0, 0.0};
    if (soc > s->soc_min) {
        double id = s->max_discharge_current_a;
        const double peak = ocv_v / (2.0 * r_ohm);
        if (peak < id) id = peak;
        out.max_discharge_power_w = (ocv_v - r_ohm * id) * id;
    }
    if (soc < s->soc_max) {
        const double ic = s->max_charge_current_a;
        out.max_charge_power_w = (ocv_v + r_ohm * ic) * ic;
    }
    return out;
}
#endif
