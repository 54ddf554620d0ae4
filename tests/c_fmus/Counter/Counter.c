/* Counter: a discrete counter, FMI 2.0 co-simulation (a C test FMU on the harness).
 *
 * `counter` increments every `period` seconds of simulated time (time events at
 * start + k*period) while the input `enabled` is true; `flag` toggles at every increment and
 * the string output `echo` reads "<label>:<counter>"; `x` is the FMU's time. `terminate_at`
 * ends the simulation (the step reaching it returns fmi2Discard and fmi2Terminated is true);
 * `discard_at` discards one step once (fmi2Discard, computed up to it; the next step continues
 * from there). A period below 0.01 draws a warning at fmi2ExitInitializationMode.
 *
 * Value references (all unique):
 *   0 counter       Integer output, discrete, initial exact, start 0
 *   1 period        Real parameter, fixed, start 0.1 (> 0)
 *   2 enabled       Boolean input, discrete, start true
 *   3 flag          Boolean output, discrete, initial exact, start false
 *   4 label         String parameter, fixed, start "counter"
 *   5 echo          String output, discrete, calculated: label + ":" + counter
 *   6 terminate_at  Real parameter, fixed, start 1e9
 *   7 discard_at    Real parameter, fixed, start 1e9
 *   8 x             Real output, continuous, calculated: the FMU's time */
#include "../harness/model.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    int32_t counter;
    double period;
    bool enabled;
    bool flag;
    char *label;
    char *echo;
    double terminate_at;
    double discard_at;
    double x;
    long long next_tick; /* the next increment is due at start + next_tick * period */
    bool discard_done;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "counter", T_INT32, C_OUTPUT, V_DISCRETE, Data, counter),
    SCALAR(1, "period", T_FLOAT64, C_PARAMETER, V_FIXED, Data, period),
    SCALAR(2, "enabled", T_BOOLEAN, C_INPUT, V_DISCRETE, Data, enabled),
    SCALAR(3, "flag", T_BOOLEAN, C_OUTPUT, V_DISCRETE, Data, flag),
    SCALAR(4, "label", T_STRING, C_PARAMETER, V_FIXED, Data, label),
    SCALAR(5, "echo", T_STRING, C_OUTPUT, V_DISCRETE, Data, echo),
    SCALAR(6, "terminate_at", T_FLOAT64, C_PARAMETER, V_FIXED, Data, terminate_at),
    SCALAR(7, "discard_at", T_FLOAT64, C_PARAMETER, V_FIXED, Data, discard_at),
    SCALAR(8, "x", T_FLOAT64, C_OUTPUT, V_CONTINUOUS, Data, x),
};

static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusDiscard",
                                         "logStatusError", "logAll"};

static void start(Instance *inst) {
    Data *d = D(inst);
    d->period = 0.1;
    d->enabled = true;
    d->terminate_at = 1e9;
    d->discard_at = 1e9;
    d->next_tick = 1;
    set_string(inst, &d->label, "counter");
}

static void calculate(Instance *inst) {
    Data *d = D(inst);
    char echo[64];
    snprintf(echo, sizeof echo, "%.40s:%d", d->label ? d->label : "", (int)d->counter);
    if (!d->echo || strcmp(echo, d->echo) != 0) {
        set_string(inst, &d->echo, echo);
    }
    d->x = instance_time(inst);
}

static double tick_time(Instance *inst) {
    return instance_start_time(inst) + (double)D(inst)->next_tick * D(inst)->period;
}

/* The earliest of the next increment, terminate_at and (once) discard_at. */
static void schedule(Instance *inst, Events *e) {
    Data *d = D(inst);
    const double now = instance_time(inst);
    double next = tick_time(inst);
    if (d->terminate_at > now && d->terminate_at < next) next = d->terminate_at;
    if (!d->discard_done && d->discard_at > now && d->discard_at < next) next = d->discard_at;
    e->next_event_time_defined = true;
    e->next_event_time = next;
}

static Status exit_initialization(Instance *inst, Events *e) {
    schedule(inst, e);
    if (D(inst)->period < 0.01) {
        log_message(inst, Warning, "logStatusWarning",
                    "period = %g s is below 0.01 s: many events per second", D(inst)->period);
        return Warning;
    }
    return OK;
}

static bool due(Instance *inst, double t) {
    const double now = instance_time(inst);
    return t <= now + 1e-9 * (1.0 + (now < 0 ? -now : now));
}

static Status event_update(Instance *inst, Events *e) {
    Data *d = D(inst);
    while (due(inst, tick_time(inst))) {
        double tick = tick_time(inst);
        d->next_tick++;
        if (d->enabled) {
            d->counter++;
            d->flag = !d->flag;
            log_message(inst, OK, "logEvents", "counter = %d at t = %g", (int)d->counter, tick);
        }
    }
    const double now = instance_time(inst);
    if (due(inst, d->terminate_at)) {
        log_message(inst, Discard, "logStatusDiscard",
                    "terminate_at = %g reached: the simulation ends at t = %g", d->terminate_at,
                    now);
        e->terminate = true;
    } else if (!d->discard_done && due(inst, d->discard_at)) {
        d->discard_done = true;
        log_message(inst, Discard, "logStatusDiscard",
                    "discard_at = %g: the step is computed up to %g only; continue from there",
                    d->discard_at, now);
        e->discard = true;
    }
    schedule(inst, e);
    return OK;
}

static const char *check(Instance *inst, const Variable *v, const void *value, char *why,
                         size_t n) {
    (void)inst;
    if (v->vr == 1 && !(*(const double *)value > 0.0)) {
        snprintf(why, n, "period must be > 0, not %g", *(const double *)value);
        return why;
    }
    return NULL;
}

const Model MODEL = {
    .identifier = "Counter",
    .token = "{3f1a9c52-7d4e-4b8a-9c61-5e2f0d8b7a13}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .calculate = calculate,
    .exit_initialization = exit_initialization,
    .event_update = event_update,
    .check = check,
};
