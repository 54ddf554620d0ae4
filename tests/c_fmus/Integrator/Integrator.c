/* Integrator: y = integral of u, FMI 3.0 co-simulation (a C test FMU on the harness).
 *
 * The harness's loop integrates y' = u by explicit Euler with the fixed internal step h (each
 * communication step restarts the internal grid; its last internal step is shortened to end
 * on the communication point); n counts the internal steps. `stop_at` is a time event that
 * ends the simulation (fmi3DoStep sets terminateSimulation, returns fmi3OK); `fail_at` a time
 * event that fails (fmi3Error with a logged message; checked first when both fall together);
 * `warn` makes every successful step log a warning and return fmi3Warning.
 *
 * Value references (all unique):
 *   0 time      Float64 independent
 *   1 u         Float64 input, continuous, start 1
 *   2 y         Float64 output, continuous, calculated (0 at the start time)
 *   3 h         Float64 parameter, fixed, start 0.001 (> 0)
 *   4 k         Int32 parameter, fixed, start 2 (not used by the equations)
 *   5 n         Int32 output, discrete, calculated: internal steps so far
 *   6 positive  Boolean output, discrete, calculated: y > 0
 *   7 name      String parameter, fixed, start "int"
 *   8 stop_at   Float64 parameter, fixed, start 1e9
 *   9 fail_at   Float64 parameter, fixed, start 1e9
 *  10 warn      Boolean parameter, tunable, start false */
#include "../harness/model.h"

#include <stdio.h>

typedef struct {
    double time_unused;
    double u;
    double y;
    double h;
    int32_t k;
    int32_t n;
    bool positive;
    char *name;
    double stop_at;
    double fail_at;
    bool warn;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    SCALAR(1, "u", T_FLOAT64, C_INPUT, V_CONTINUOUS, Data, u),
    SCALAR(2, "y", T_FLOAT64, C_OUTPUT, V_CONTINUOUS, Data, y),
    SCALAR(3, "h", T_FLOAT64, C_PARAMETER, V_FIXED, Data, h),
    SCALAR(4, "k", T_INT32, C_PARAMETER, V_FIXED, Data, k),
    SCALAR(5, "n", T_INT32, C_OUTPUT, V_DISCRETE, Data, n),
    SCALAR(6, "positive", T_BOOLEAN, C_OUTPUT, V_DISCRETE, Data, positive),
    SCALAR(7, "name", T_STRING, C_PARAMETER, V_FIXED, Data, name),
    SCALAR(8, "stop_at", T_FLOAT64, C_PARAMETER, V_FIXED, Data, stop_at),
    SCALAR(9, "fail_at", T_FLOAT64, C_PARAMETER, V_FIXED, Data, fail_at),
    SCALAR(10, "warn", T_BOOLEAN, C_PARAMETER, V_TUNABLE, Data, warn),
};

static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusError"};

static void start(Instance *inst) {
    Data *d = D(inst);
    d->u = 1.0;
    d->h = 0.001;
    d->k = 2;
    d->stop_at = 1e9;
    d->fail_at = 1e9;
    set_string(inst, &d->name, "int");
}

static void calculate(Instance *inst) { D(inst)->positive = D(inst)->y > 0.0; }

static void get_states(Instance *inst, double x[]) { x[0] = D(inst)->y; }
static void set_states(Instance *inst, const double x[]) { D(inst)->y = x[0]; }
static void derivatives(Instance *inst, double dx[]) { dx[0] = D(inst)->u; }
static double internal_step(Instance *inst) { return D(inst)->h; }

static Status step_completed(Instance *inst, bool *enter_event_mode) {
    (void)enter_event_mode;
    D(inst)->n++;
    return OK;
}

static void schedule(Instance *inst, Events *e) {
    Data *d = D(inst);
    const double now = instance_time(inst);
    double next = 1e300;
    if (d->fail_at > now) next = d->fail_at;
    if (d->stop_at > now && d->stop_at < next) next = d->stop_at;
    e->next_event_time_defined = next < 1e300;
    e->next_event_time = next;
}

static Status exit_initialization(Instance *inst, Events *e) {
    schedule(inst, e);
    return OK;
}

static Status event_update(Instance *inst, Events *e) {
    Data *d = D(inst);
    const double now = instance_time(inst);
    const double eps = 1e-9 * (1.0 + (now < 0 ? -now : now));
    if (d->fail_at <= now + eps) {
        log_message(inst, Error, "logStatusError", "fmi3DoStep: fail_at = %g reached at t = %g",
                    d->fail_at, now);
        return Error;
    }
    if (d->stop_at <= now + eps) {
        log_message(inst, OK, "logEvents", "stop_at = %g reached: the simulation ends",
                    d->stop_at);
        e->terminate = true;
    }
    schedule(inst, e);
    return OK;
}

static Status communication_step_completed(Instance *inst) {
    if (D(inst)->warn) {
        log_message(inst, Warning, "logStatusWarning", "warn = true: a warning at t = %g",
                    instance_time(inst));
        return Warning;
    }
    return OK;
}

static const char *check(Instance *inst, const Variable *v, const void *value, char *why,
                         size_t n) {
    (void)inst;
    if (v->vr == 3 && !(*(const double *)value > 0.0)) {
        snprintf(why, n, "h must be > 0, not %g", *(const double *)value);
        return why;
    }
    return NULL;
}

const Model MODEL = {
    .identifier = "Integrator",
    .token = "{b2d4e6f8-1a3c-4e5f-8a7b-9c0d1e2f3a4b}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .n_states = 1,
    .start = start,
    .calculate = calculate,
    .exit_initialization = exit_initialization,
    .event_update = event_update,
    .get_states = get_states,
    .set_states = set_states,
    .derivatives = derivatives,
    .internal_step = internal_step,
    .step_completed = step_completed,
    .communication_step_completed = communication_step_completed,
    .check = check,
};
