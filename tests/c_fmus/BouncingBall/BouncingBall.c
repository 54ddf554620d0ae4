/* BouncingBall: a ball dropped from h = 1 m, model exchange only, FMI 2.0 and FMI 3.0 from this
 * one file (a C test FMU on the harness).
 *
 * h' = v, v' = -g while in flight. The event indicator is h: when it crosses to <= 0 with
 * v < 0 the ball bounces, v = -e v (h set to the smallest positive double); once the rebound
 * speed is below v_min it rests on the ground (h = v = 0, derivatives 0).
 *
 *   0 time  independent        1 h  Real/Float64 output, state, start 1 (exact)
 *   2 der(h) local = v         3 v  Real/Float64 output, state, start 0 (exact)
 *   4 der(v) local = -g        5 g  parameter, start 9.81
 *   6 e  parameter, start 0.7  7 v_min  parameter, start 0.1 */
#include "../harness/model.h"

#include <float.h>

typedef struct {
    double time_unused;
    double h, der_h, v, der_v, g, e, v_min;
    bool resting;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    STATE(1, "h", C_OUTPUT, Data, h),
    SCALAR(2, "der(h)", T_FLOAT64, C_LOCAL, V_CONTINUOUS, Data, der_h),
    STATE(3, "v", C_OUTPUT, Data, v),
    SCALAR(4, "der(v)", T_FLOAT64, C_LOCAL, V_CONTINUOUS, Data, der_v),
    SCALAR(5, "g", T_FLOAT64, C_PARAMETER, V_FIXED, Data, g),
    SCALAR(6, "e", T_FLOAT64, C_PARAMETER, V_TUNABLE, Data, e),
    SCALAR(7, "v_min", T_FLOAT64, C_PARAMETER, V_FIXED, Data, v_min),
};

static const char *const CATEGORIES[] = {"logEvents", "logStatusError"};

static void start(Instance *inst) {
    Data *d = D(inst);
    d->h = 1.0;
    d->g = 9.81;
    d->e = 0.7;
    d->v_min = 0.1;
}

static void derivatives(Instance *inst, double dx[]) {
    Data *d = D(inst);
    dx[0] = d->resting ? 0.0 : d->v;
    dx[1] = d->resting ? 0.0 : -d->g;
}

static void calculate(Instance *inst) {
    double dx[2];
    derivatives(inst, dx);
    D(inst)->der_h = dx[0];
    D(inst)->der_v = dx[1];
}

static void get_states(Instance *inst, double x[]) {
    x[0] = D(inst)->h;
    x[1] = D(inst)->v;
}

static void set_states(Instance *inst, const double x[]) {
    D(inst)->h = x[0];
    D(inst)->v = x[1];
}

static void event_indicators(Instance *inst, double z[]) { z[0] = D(inst)->resting ? 1.0 : D(inst)->h; }

static Status event_update(Instance *inst, Events *e) {
    Data *d = D(inst);
    if (!d->resting && d->h <= 0.0 && d->v < 0.0) {
        d->v = -d->e * d->v;
        d->h = DBL_MIN;
        if (d->v < d->v_min) {
            d->resting = true;
            d->h = 0.0;
            d->v = 0.0;
        }
        log_message(inst, OK, "logEvents", "bounce at t = %.6f: v = %g", instance_time(inst),
                    d->v);
        e->values_of_continuous_states_changed = true;
    }
    e->next_event_time_defined = false;
    return OK;
}

const Model MODEL = {
    .identifier = "BouncingBall",
    .token = "{6b3e1a9f-0c2d-4e5f-9a8b-7c6d5e4f3a2b}",
    .interfaces = CAN_ME,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .n_states = 2,
    .n_event_indicators = 1,
    .start = start,
    .calculate = calculate,
    .event_update = event_update,
    .get_states = get_states,
    .set_states = set_states,
    .derivatives = derivatives,
    .event_indicators = event_indicators,
};
