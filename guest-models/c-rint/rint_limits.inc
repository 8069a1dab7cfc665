// The pack's power limits at `soc` as statements (declares max_dis and
// max_chg, W), with `s` (const setup_t *), `e`, `r` and `soc` in scope;
// included by rint_step.inc and rint_limits() (see rint_step.inc for why
// these are statements, not a function).
    double max_dis = 0.0;
    if (soc > s->soc_min) {
        double id = s->max_discharge_current_a;
        const double peak = e / (2.0 * r);
        if (peak < id) id = peak;
        max_dis = (e - r * id) * id;
    }
    double max_chg = 0.0;
    if (soc < s->soc_max) {
        const double ic = s->max_charge_current_a;
        max_chg = (e + r * ic) * ic;
    }
