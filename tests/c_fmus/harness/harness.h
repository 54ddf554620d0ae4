/* The harness's inside, shared by harness.c and the FMI 2 / FMI 3 glue (fmi2.c, fmi3.c):
 * the instance, its state machine, and the version-neutral operations the glue exports. */
#ifndef AIRMOTOR_HARNESS_H
#define AIRMOTOR_HARNESS_H

#include "model.h"

#include <math.h>

/* The states of FMI 2.0 and FMI 3.0 as bits, so that each call checks a mask of allowed ones. */
enum {
    S_INSTANTIATED = 1 << 0,
    S_INIT = 1 << 1,
    S_STEP = 1 << 2,        /* CS: stepComplete (FMI 2) / Step Mode (FMI 3) */
    S_STEP_FAILED = 1 << 3, /* FMI 2 CS: after a step that ended with terminate */
    S_EVENT = 1 << 4,       /* Event Mode */
    S_CONTINUOUS = 1 << 5,  /* Continuous-Time Mode */
    S_TERMINATED = 1 << 6,
    S_ERROR = 1 << 7,
    S_CONFIGURATION = 1 << 8 /* FMI 3 Configuration Mode */
};

#define S_GETTABLE                                                                            \
    (S_INIT | S_STEP | S_STEP_FAILED | S_EVENT | S_CONTINUOUS | S_TERMINATED | S_ERROR)
#define S_ANY (0x1ff)

#define MAX_CATEGORIES 16

/* How the glue hands a finished message to the importer's logger. */
typedef void (*Emit)(Instance *inst, Status status, const char *category, const char *message);

struct Instance {
    int fmi_version;    /* 2 or 3 */
    bool co_simulation; /* instantiated for CS (else ME) */
    char *name;
    Emit emit;
    void (*logger)(void); /* the importer's logger function (cast to the glue's type) */
    void *environment; /* the importer's environment pointer */
    void *(*allocate)(size_t, size_t); /* FMI 2 allocateMemory, NULL: calloc */
    void (*release)(void *);           /* FMI 2 freeMemory, NULL: free */
    char *resources; /* the resources folder with a trailing '/', or NULL */
    bool log_on[MAX_CATEGORIES];
    unsigned state;
    double start_time;
    bool stop_defined;
    double stop_time;
    double time;
    bool dirty; /* calculate() must run before values are read */
    Events events;
    double *x, *dx, *z, *z_previous;
    bool terminate_requested; /* CS: only terminate may follow */
    /* FMI 2 CS status queries */
    bool terminated;
    Status last_step_status;
    void *data;
};

/* Instantiates (or NULL after logging why through `emit`). */
Instance *instance_new(const char *name, int fmi_version, bool co_simulation, Emit emit,
                       void (*logger)(void), void *environment, void *(*allocate)(size_t, size_t),
                       void (*release)(void *), bool logging_on, const char *resources);
void instance_delete(Instance *inst);
void instance_reset(Instance *inst);

/* A call in a state it is not allowed in: logs and returns true. */
bool bad_state(Instance *inst, const char *function, unsigned allowed);
/* Logs "function: message" as an error and returns Error. */
Status fail(Instance *inst, const char *function, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
const char *state_name(const Instance *inst);

Status set_debug_logging(Instance *inst, const char *function, bool on, size_t n,
                         const char *const categories[]);
Status enter_initialization(Instance *inst, const char *function, double start,
                            bool stop_defined, double stop);
Status exit_initialization(Instance *inst, const char *function);
Status terminate(Instance *inst, const char *function);

/* Get and set by value reference. `values` holds elements of `type` (FMI 2 Booleans as int
 * where `int_booleans`); `n_values` is checked against the element count when `check_n`. */
Status get_values(Instance *inst, const char *function, Type type, const ValueReference vr[],
                  size_t nvr, void *values, size_t n_values, bool check_n, bool int_booleans);
Status set_values(Instance *inst, const char *function, Type type, const ValueReference vr[],
                  size_t nvr, const void *values, size_t n_values, bool check_n,
                  bool int_booleans);
Status get_binaries(Instance *inst, const char *function, const ValueReference vr[], size_t nvr,
                    size_t sizes[], const uint8_t *values[], size_t n_values);
Status set_binaries(Instance *inst, const char *function, const ValueReference vr[], size_t nvr,
                    const size_t sizes[], const uint8_t *const values[], size_t n_values);

/* The hot paths, inlined into the glue: one Float64 scalar (in table order) read, or one
 * Float64 input set while it may be, with nothing to check. True when done; otherwise the
 * glue takes get_values / set_values, which check and report everything. */
static inline const Variable *quick_variable(const ValueReference vr[], size_t nvr) {
    if (nvr != 1 || !vr || vr[0] >= MODEL.n_variables) {
        return NULL;
    }
    const Variable *v = &MODEL.variables[vr[0]];
    if (v->vr != vr[0] || v->type != T_FLOAT64 || v->size_vr[0] != NO_VR ||
        v->size_vr[1] != NO_VR || v->size[0] * v->size[1] != 1 || v->causality == C_INDEPENDENT) {
        return NULL;
    }
    return v;
}

static inline bool quick_get_f64(Instance *inst, const ValueReference vr[], size_t nvr,
                                 double *value) {
    const Variable *v = quick_variable(vr, nvr);
    if (!v || !value || !(inst->state & S_GETTABLE)) {
        return false;
    }
    if (inst->dirty) {
        inst->dirty = false;
        if (MODEL.calculate) {
            MODEL.calculate(inst);
        }
    }
    *value = *(const double *)((const char *)inst->data + v->offset);
    return true;
}

static inline bool quick_set_f64(Instance *inst, const ValueReference vr[], size_t nvr,
                                 const double *value) {
    const Variable *v = quick_variable(vr, nvr);
    if (!v || !value || MODEL.check || v->causality != C_INPUT ||
        !(inst->state & (S_INSTANTIATED | S_INIT | S_STEP | S_EVENT)) || !isfinite(*value)) {
        return false;
    }
    *(double *)((char *)inst->data + v->offset) = *value;
    inst->dirty = true;
    return true;
}

/* One communication step by the harness's loop. */
Status cs_step(Instance *inst, const char *function, double t, double h, bool *terminate,
               double *last_successful_time);

/* Model Exchange. */
Status enter_event_mode(Instance *inst, const char *function);
Status update_discrete_states(Instance *inst, const char *function, Events *out);
Status enter_continuous_time_mode(Instance *inst, const char *function);
Status completed_integrator_step(Instance *inst, const char *function, bool *enter_event_mode,
                                 bool *terminate);
Status set_time(Instance *inst, const char *function, double time);
Status set_continuous_states(Instance *inst, const char *function, const double x[], size_t n);
Status get_continuous_states(Instance *inst, const char *function, double x[], size_t n);
Status get_derivatives(Instance *inst, const char *function, double dx[], size_t n);
Status get_event_indicators(Instance *inst, const char *function, double z[], size_t n);
Status get_nominals(Instance *inst, const char *function, double nominals[], size_t n);

/* A refusal for an optional function the model does not offer (logs, Error). */
Status unsupported(Instance *inst, const char *function, const char *why);

#endif
