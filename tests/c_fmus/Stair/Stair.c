/* Stair: a counter that steps up every second by time events (or, with `step_events`, by
 * step events from completedIntegratorStep), model exchange only, FMI 2.0 and FMI 3.0 from
 * this one file (a C test FMU on the harness). No continuous states. When `counter` reaches
 * `stop_count` (> 0) the FMU asks to terminate the simulation.
 *
 *   0 time  independent
 *   1 counter      Integer/Int32 output, discrete, start 1 (exact)
 *   2 stop_count   Integer/Int32 parameter, fixed, start 0 (never)
 *   3 step_events  Boolean parameter, fixed, start false */
#include "../harness/model.h"

#include <math.h>

typedef struct {
    double time_unused;
    int32_t counter;
    int32_t stop_count;
    bool step_events;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    SCALAR(1, "counter", T_INT32, C_OUTPUT, V_DISCRETE, Data, counter),
    SCALAR(2, "stop_count", T_INT32, C_PARAMETER, V_FIXED, Data, stop_count),
    SCALAR(3, "step_events", T_BOOLEAN, C_PARAMETER, V_FIXED, Data, step_events),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) { D(inst)->counter = 1; }

/* The time of the next step: start + counter seconds. */
static double next_step(Instance *inst) {
    return instance_start_time(inst) + (double)D(inst)->counter;
}

static bool due(Instance *inst) {
    double t = instance_time(inst);
    return t >= next_step(inst) - 1e-9 * (1.0 + fabs(t));
}

static void schedule(Instance *inst, Events *e) {
    e->next_event_time_defined = !D(inst)->step_events;
    e->next_event_time = next_step(inst);
}

static Status exit_initialization(Instance *inst, Events *e) {
    schedule(inst, e);
    return OK;
}

static Status event_update(Instance *inst, Events *e) {
    Data *d = D(inst);
    if (due(inst)) {
        d->counter++;
        if (d->stop_count > 0 && d->counter >= d->stop_count) {
            e->terminate = true;
        }
    }
    schedule(inst, e);
    return OK;
}

static Status step_completed(Instance *inst, bool *enter_event_mode) {
    *enter_event_mode = D(inst)->step_events && due(inst);
    return OK;
}

const Model MODEL = {
    .identifier = "Stair",
    .token = "{9d8c7b6a-5f4e-4d3c-8b2a-1f0e9d8c7b6a}",
    .interfaces = CAN_ME,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .exit_initialization = exit_initialization,
    .event_update = event_update,
    .step_completed = step_completed,
};
