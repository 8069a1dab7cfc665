// vehron_sdk.h: a small C helper over the generated bindings of
// vehron:models@0.2.0 (gen/<world>/<world>.h, wit-bindgen-c 0.60.0).
// SPDX-License-Identifier: Apache-2.0 OR MIT
//
// Which world: the one whose generated header is on the include path
// (battery_model.h, hvac_model.h or motor_model.h; a project vendors only
// its own world's folder). The header then defines VEHRON_WORLD_BATTERY,
// VEHRON_WORLD_HVAC or VEHRON_WORLD_MOTOR and the short type names below.
//
// ===================================================================
// Ownership rules (the canonical ABI, as wit-bindgen-c implements it)
// ===================================================================
//
// 1. Arguments belong to the model. Whatever the host passes to an export
//    (the `params` list of `init` with its names, tables and strings) is
//    allocated in the model's memory by the host through `cabi_realloc`
//    (which is `realloc`) before the call, and nothing frees it afterwards.
//    The model must free it exactly once: call vehron_params_free(params)
//    in `init`, on every path (success and error), after copying out what
//    it keeps. Keep no pointer into it (vehron_param_table copies a table).
//    Records passed by value (setup, input) hold no pointers: nothing to
//    free.
//
// 2. Results are handed over to the host. Every string and list inside
//    what an export returns (model-info's strings and lists, an error
//    string, a state's or output's `channels`) must be allocated with
//    malloc: after the host has copied the result out, the generated
//    `cabi_post_<export>` function calls free() on each of those
//    pointers. So:
//      - never return a string literal or a static buffer (use
//        vehron_string_dup, vehron_fail, never <world>_string_set);
//      - never return the same allocation twice, nor keep and reuse it
//        after returning it (it is freed behind your back);
//      - an empty list is {NULL, 0} (free(NULL) does nothing).
//    Every helper here that fills a result field allocates with malloc
//    and hands the allocation over with the result.
//
// 3. On `false` (an error), only `err` is read and later freed; whatever
//    the model wrote into the ok-record is ignored and NOT freed: fill the
//    ok-record's lists (channels) only on the success path, or free them
//    yourself before failing.
//
// 4. Out of memory: the helpers abort(), which traps the instance; the
//    host reports the trap and stops the run (there is no way to return
//    an error from describe, and a model that cannot allocate a few bytes
//    has exhausted its memory cap anyway).
//
// The model's own state (static variables) lives between calls; the host
// never frees it.

#ifndef VEHRON_SDK_H
#define VEHRON_SDK_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#if __has_include("battery_model.h")
#include "battery_model.h"
#define VEHRON_WORLD_BATTERY 1
#define VEHRON_WORLD_NAME "battery-model"
typedef battery_model_string_t vehron_string_t;
typedef battery_model_list_f64_t vehron_list_f64_t;
typedef exports_vehron_models_battery_list_param_t vehron_param_list_t;
typedef exports_vehron_models_battery_battery_setup_t vehron_battery_setup_t;
typedef exports_vehron_models_battery_battery_input_t vehron_battery_input_t;
typedef exports_vehron_models_battery_battery_state_t vehron_battery_state_t;
typedef exports_vehron_models_battery_battery_limits_t vehron_battery_limits_t;
#elif __has_include("hvac_model.h")
#include "hvac_model.h"
#define VEHRON_WORLD_HVAC 1
#define VEHRON_WORLD_NAME "hvac-model"
typedef hvac_model_string_t vehron_string_t;
typedef hvac_model_list_f64_t vehron_list_f64_t;
typedef exports_vehron_models_hvac_list_param_t vehron_param_list_t;
typedef exports_vehron_models_hvac_hvac_setup_t vehron_hvac_setup_t;
typedef exports_vehron_models_hvac_hvac_input_t vehron_hvac_input_t;
typedef exports_vehron_models_hvac_hvac_output_t vehron_hvac_output_t;
#elif __has_include("motor_model.h")
#include "motor_model.h"
#define VEHRON_WORLD_MOTOR 1
#define VEHRON_WORLD_NAME "motor-model"
typedef motor_model_string_t vehron_string_t;
typedef motor_model_list_f64_t vehron_list_f64_t;
typedef exports_vehron_models_motor_list_param_t vehron_param_list_t;
typedef exports_vehron_models_motor_motor_setup_t vehron_motor_setup_t;
typedef exports_vehron_models_motor_motor_input_t vehron_motor_input_t;
typedef exports_vehron_models_motor_motor_output_t vehron_motor_output_t;
#else
#error "no generated world header on the include path: add -I vendor/vehron/gen/<world> (battery_model, hvac_model or motor_model)"
#endif

// The shared records of vehron:models/types, the same in every world.
typedef vehron_models_types_model_info_t vehron_model_info_t;
typedef vehron_models_types_param_spec_t vehron_param_spec_t;
typedef vehron_models_types_channel_spec_t vehron_channel_spec_t;
typedef vehron_models_types_param_t vehron_param_t;
typedef vehron_models_types_table_t vehron_table_t;

// ------------------------------------------------------------ strings

// dst = a malloc'd copy of the NUL-terminated `s` (rule 2).
void vehron_string_dup(vehron_string_t *dst, const char *s);

// Formats an error message into a malloc'd `err` and returns false, so an
// export can `return vehron_fail(err, "soc_min is %g, expected >= 0", x);`.
// The directives are a printf subset: %s %.*s %d %u %zu %g %% (%g with 6
// significant digits). It is not printf because wasi-libc's printf would
// bring stdio, and with it WASI imports, into the component.
bool vehron_fail(vehron_string_t *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

// True when the generated string `s` equals the NUL-terminated `c`.
bool vehron_string_eq(const vehron_string_t *s, const char *c);

// ------------------------------------------------------- model-info

// Fills name, version and description, and the provenance (author, an
// SPDX licence expression, and a URL or NULL for none); the parameter
// and channel lists start empty. Call first in `describe`.
void vehron_info_init(vehron_model_info_t *info, const char *name, const char *version,
                      const char *description, const char *author, const char *license,
                      const char *url);

// Appends a scalar parameter (unit "1" for dimensionless).
void vehron_info_add_scalar(vehron_model_info_t *info, const char *name, const char *unit,
                            double default_value, const char *description);

// Appends a table parameter over one axis (axis2_name NULL) or two
// (row-major: axis 1 varies slowest). `required` false: the vehicle YAML
// may leave it out, and the description should say what the model uses
// then.
void vehron_info_add_table(vehron_model_info_t *info, const char *name, const char *unit,
                           bool required, const char *description, const char *axis1_name,
                           const char *axis1_unit, const char *axis2_name,
                           const char *axis2_unit);

// Appends a channel; its values go, in declaration order, into every
// state's or output's `channels` (vehron_channels_set).
void vehron_info_add_channel(vehron_model_info_t *info, const char *name, const char *unit);

// ------------------------------------------------------- parameters
// The host has already checked every given parameter against the
// declared specs (known name, kind, axes, units, finite values, increasing
// axes); an optional parameter the YAML leaves out is not in the list.

// The parameter called `name`, or NULL when it was not given.
const vehron_param_t *vehron_param_find(const vehron_param_list_t *params, const char *name);

// The scalar `name`, or `default_value` when it was not given.
double vehron_param_scalar(const vehron_param_list_t *params, const char *name,
                           double default_value);

// A table the model keeps after `init` (its own malloc'd copy).
typedef struct vehron_lut {
    size_t n_axes;     // 1 or 2
    size_t len[2];     // points per axis
    double *points[2]; // strictly increasing
    double *values;    // row-major, len[0] * len[1] (len[1] = 1 for one axis)
} vehron_lut_t;

// Copies the table `name` into `out` and returns true; false (and `out`
// zeroed) when it was not given or is not a table.
bool vehron_param_table(const vehron_param_list_t *params, const char *name, vehron_lut_t *out);

// Frees a table filled by vehron_param_table (safe on a zeroed one).
void vehron_lut_free(vehron_lut_t *t);

// Linear interpolation over a 1-axis table, held at the end values
// outside the points.
double vehron_lut_1d(const vehron_lut_t *t, double x);

// Bilinear interpolation over a 2-axis table at (x on axis 1, y on axis
// 2), held at the grid's edges.
double vehron_lut_2d(const vehron_lut_t *t, double x, double y);

// Refuses a parameter that is not one of `known` (n names): returns false
// with "unknown parameter 'x'; accepted: a, b" (or "; this model takes
// none") in `err`. The host refuses undeclared names already; this guards
// a model whose declarations and code disagree.
bool vehron_params_only(const vehron_param_list_t *params, const char *const *known, size_t n,
                        vehron_string_t *err);

// Frees the list `init` received (rule 1); call it once, on every path.
void vehron_params_free(vehron_param_list_t *params);

// --------------------------------------------------------- channels

// list = a malloc'd copy of values[0..n) (rule 2); {NULL, 0} for n = 0.
void vehron_channels_set(vehron_list_f64_t *list, const double *values, size_t n);

// ---------------------------------------------------------- physics

// True for a finite number (NaN and +-inf are not).
static inline bool vehron_is_finite(double x) { return (x - x) == 0.0; }

// The current (A, + discharge) that delivers `power_w` (+ discharge) at
// the terminals of a source `ocv_v` behind `r_ohm`: the stable root of
// P = (OCV - R*I)*I. Beyond the peak power OCV^2/(4R) it returns the
// peak-power current OCV/(2R). r_ohm = 0 gives P/OCV.
double vehron_current_for_power(double ocv_v, double r_ohm, double power_w);

#ifdef VEHRON_WORLD_BATTERY
// NULL when the setup is usable, else a message naming the field (finite
// values, capacity and voltage > 0, resistance and current limits >= 0,
// 0 <= soc_min <= soc_max <= 1, soc_init in [0, 1], dt_s > 0).
const char *vehron_battery_check_setup(const vehron_battery_setup_t *s);

// The current within the pack's bounds for one step of dt_s from `soc`:
// the current limits, no discharge at soc <= soc_min and no charge at
// soc >= soc_max, and the SoC headroom so that the step cannot cross the
// window (capacity from s->capacity_ah).
double vehron_battery_clamp_current(const vehron_battery_setup_t *s, double current_a, double soc,
                                    double dt_s);

// The limits at `soc` of a source `ocv_v` behind `r_ohm`: discharge at
// min(max_discharge_current_a, OCV/(2R)) (0 at soc <= soc_min), charge at
// max_charge_current_a (0 at soc >= soc_max), as terminal powers >= 0.
vehron_battery_limits_t vehron_battery_limits(const vehron_battery_setup_t *s, double ocv_v,
                                              double r_ohm, double soc);
#endif

#endif
