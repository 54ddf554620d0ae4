/* The harness's version-neutral core: instances, the variable table behind every get and
 * set, the state machine, logging, memory, the co-simulation loop and the Model Exchange
 * operations. See model.h for the contract with the model. No globals but MODEL. */
#include "harness.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Inlined into the per-call paths: get, set and doStep are the hot ones. */
#define HOT static inline __attribute__((always_inline))

/* Times closer than this are the same instant. */
HOT double tolerance(double t) { return 1e-9 * (1.0 + fabs(t)); }

/* ---------------------------------------------------------------- memory and logging */

void *instance_alloc(Instance *inst, size_t size) {
    if (MODEL.uses_memory_callbacks && inst->fmi_version == 2) {
        /* As an FMU that trusts its importer would: the callback is called unchecked. */
        return inst->allocate(1, size);
    }
    return calloc(1, size);
}

void instance_free(Instance *inst, void *p) {
    if (!p) {
        return;
    }
    if (MODEL.uses_memory_callbacks && inst->fmi_version == 2) {
        inst->release(p);
        return;
    }
    free(p);
}

static int category_index(const char *category) {
    for (size_t i = 0; i < MODEL.n_categories; i++) {
        if (strcmp(MODEL.categories[i], category) == 0) {
            return (int)i;
        }
    }
    return -1;
}

static void vlog(Instance *inst, Status status, const char *category, const char *fmt,
                 va_list args) {
    if (!inst->emit) {
        return;
    }
    int i = category_index(category);
    if (status < Error && (i < 0 || !inst->log_on[i])) {
        return;
    }
    char buffer[1024];
    vsnprintf(buffer, sizeof buffer, fmt, args);
    inst->emit(inst, status, category, buffer);
}

void log_message(Instance *inst, Status status, const char *category, const char *fmt, ...) {
    va_list args;
    va_start(args, fmt);
    vlog(inst, status, category, fmt, args);
    va_end(args);
}

Status fail(Instance *inst, const char *function, const char *fmt, ...) {
    char buffer[768];
    va_list args;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    log_message(inst, Error, "logStatusError", "%s: %s", function, buffer);
    return Error;
}

Status unsupported(Instance *inst, const char *function, const char *why) {
    return fail(inst, function, "%s", why);
}

const char *state_name(const Instance *inst) {
    static const char *const fmi2[] = {"instantiated", "initializationMode", "stepComplete",
                                       "stepFailed",   "eventMode",          "continuousTimeMode",
                                       "terminated",   "error",              "configuration"};
    static const char *const fmi3[] = {"Instantiated",         "Initialization Mode",
                                       "Step Mode",            "Step Failed",
                                       "Event Mode",           "Continuous-Time Mode",
                                       "Terminated",           "Error",
                                       "Configuration Mode"};
    for (int bit = 0; bit < 9; bit++) {
        if (inst->state == (1u << bit)) {
            return inst->fmi_version == 2 ? fmi2[bit] : fmi3[bit];
        }
    }
    return "?";
}

bool bad_state(Instance *inst, const char *function, unsigned allowed) {
    if (inst->state & allowed) {
        return false;
    }
    fail(inst, function, "not allowed in state %s", state_name(inst));
    return true;
}

/* ---------------------------------------------------------------- the table */

void *model_data(Instance *inst) { return inst->data; }
double instance_time(const Instance *inst) { return inst->time; }
double instance_start_time(const Instance *inst) { return inst->start_time; }
const char *instance_resources(const Instance *inst) { return inst->resources; }

static const Variable *find(ValueReference vr) {
    for (size_t i = 0; i < MODEL.n_variables; i++) {
        if (MODEL.variables[i].vr == vr) {
            return &MODEL.variables[i];
        }
    }
    return NULL;
}

/* The variable of this value reference and type (FMI 2 value references are unique per type).
 * Tables listed in value-reference order find it at once. */
HOT const Variable *find_typed(ValueReference vr, Type type) {
    if (vr < MODEL.n_variables && MODEL.variables[vr].vr == vr && MODEL.variables[vr].type == type) {
        return &MODEL.variables[vr];
    }
    for (size_t i = 0; i < MODEL.n_variables; i++) {
        if (MODEL.variables[i].vr == vr && MODEL.variables[i].type == type) {
            return &MODEL.variables[i];
        }
    }
    return NULL;
}

HOT size_t type_size(Type t) {
    switch (t) {
    case T_FLOAT32: return sizeof(float);
    case T_FLOAT64: return sizeof(double);
    case T_INT8:
    case T_UINT8: return 1;
    case T_INT16:
    case T_UINT16: return 2;
    case T_INT32:
    case T_UINT32: return 4;
    case T_INT64:
    case T_UINT64: return 8;
    case T_BOOLEAN:
    case T_CLOCK: return sizeof(bool);
    case T_STRING: return sizeof(char *);
    case T_BINARY: return sizeof(Binary);
    }
    return 0;
}

static const char *type_name(Type t) {
    static const char *const names[] = {"Float32", "Float64", "Int8",    "UInt8",  "Int16",
                                        "UInt16",  "Int32",   "UInt32",  "Int64",  "UInt64",
                                        "Boolean", "String",  "Binary",  "Clock"};
    return names[t];
}

/* The FMI 2 name of a type where the FMU is FMI 2 (Real, Integer). */
static const char *type_label(const Instance *inst, Type t) {
    if (inst->fmi_version == 2) {
        if (t == T_FLOAT64) return "Real";
        if (t == T_INT32) return "Integer";
    }
    return type_name(t);
}

HOT void *field(Instance *inst, const Variable *v) { return (char *)inst->data + v->offset; }

/* The value of an integer structural parameter. */
static size_t structural_value(Instance *inst, ValueReference vr) {
    const Variable *p = find(vr);
    if (!p) {
        return 0;
    }
    const void *f = field(inst, p);
    switch (p->type) {
    case T_UINT64: return (size_t) * (const uint64_t *)f;
    case T_INT64: return (size_t) * (const int64_t *)f;
    case T_UINT32: return (size_t) * (const uint32_t *)f;
    case T_INT32: return (size_t) * (const int32_t *)f;
    default: return 0;
    }
}

size_t element_count(Instance *inst, const Variable *v) {
    if (v->size_vr[0] == NO_VR && v->size_vr[1] == NO_VR) {
        return v->size[0] * v->size[1];
    }
    size_t n = 1;
    for (int k = 0; k < MAX_DIMENSIONS; k++) {
        n *= v->size_vr[k] != NO_VR ? structural_value(inst, v->size_vr[k]) : v->size[k];
    }
    return n;
}

bool set_string(Instance *inst, char **f, const char *value) {
    size_t n = strlen(value) + 1;
    char *copy = instance_alloc(inst, n);
    if (!copy) {
        return false;
    }
    memcpy(copy, value, n);
    instance_free(inst, *f);
    *f = copy;
    return true;
}

bool set_binary(Instance *inst, Binary *f, const uint8_t *value, size_t size) {
    uint8_t *copy = instance_alloc(inst, size ? size : 1);
    if (!copy) {
        return false;
    }
    if (size) {
        memcpy(copy, value, size);
    }
    instance_free(inst, f->data);
    f->data = copy;
    f->size = size;
    return true;
}

static void free_owned_fields(Instance *inst) {
    for (size_t i = 0; i < MODEL.n_variables; i++) {
        const Variable *v = &MODEL.variables[i];
        if (v->type == T_STRING) {
            char **s = field(inst, v);
            instance_free(inst, *s);
            *s = NULL;
        } else if (v->type == T_BINARY) {
            Binary *b = field(inst, v);
            instance_free(inst, b->data);
            b->data = NULL;
            b->size = 0;
        }
    }
}

HOT void calculate(Instance *inst) {
    if (inst->dirty) {
        inst->dirty = false;
        if (MODEL.calculate) {
            MODEL.calculate(inst);
        }
    }
}

/* ---------------------------------------------------------------- life cycle */

void instance_reset(Instance *inst) {
    if (MODEL.release) {
        MODEL.release(inst);
    }
    free_owned_fields(inst);
    memset(inst->data, 0, MODEL.data_size);
    memset(&inst->events, 0, sizeof inst->events);
    inst->state = S_INSTANTIATED;
    inst->start_time = 0.0;
    inst->stop_defined = false;
    inst->stop_time = 0.0;
    inst->time = 0.0;
    inst->terminate_requested = false;
    inst->terminated = false;
    inst->last_step_status = OK;
    MODEL.start(inst);
    inst->dirty = true;
}

Instance *instance_new(const char *name, int fmi_version, bool co_simulation, Emit emit,
                       void (*logger)(void), void *environment, void *(*allocate)(size_t, size_t),
                       void (*release)(void *), bool logging_on, const char *resources) {
    Instance probe = {0};
    probe.fmi_version = fmi_version;
    probe.allocate = allocate;
    probe.release = release;
    Instance *inst = instance_alloc(&probe, sizeof *inst);
    if (!inst) {
        return NULL;
    }
    *inst = probe;
    inst->co_simulation = co_simulation;
    inst->emit = emit;
    inst->logger = logger;
    inst->environment = environment;
    for (size_t i = 0; i < MAX_CATEGORIES; i++) {
        inst->log_on[i] = logging_on;
    }
    size_t n_x = MODEL.n_states ? MODEL.n_states : 1;
    size_t n_z = MODEL.n_event_indicators ? MODEL.n_event_indicators : 1;
    inst->name = instance_alloc(inst, strlen(name) + 1);
    inst->data = instance_alloc(inst, MODEL.data_size ? MODEL.data_size : 1);
    inst->x = instance_alloc(inst, 2 * n_x * sizeof(double));
    inst->z = instance_alloc(inst, 2 * n_z * sizeof(double));
    if (!inst->name || !inst->data || !inst->x || !inst->z) {
        instance_delete(inst);
        return NULL;
    }
    memcpy(inst->name, name, strlen(name) + 1);
    if (resources) {
        inst->resources = instance_alloc(inst, strlen(resources) + 1);
        if (!inst->resources) {
            instance_delete(inst);
            return NULL;
        }
        memcpy(inst->resources, resources, strlen(resources) + 1);
    }
    inst->dx = inst->x + n_x;
    inst->z_previous = inst->z + n_z;
    instance_reset(inst);
    return inst;
}

void instance_delete(Instance *inst) {
    if (inst->data) {
        if (MODEL.release) {
            MODEL.release(inst);
        }
        free_owned_fields(inst);
    }
    instance_free(inst, inst->data);
    instance_free(inst, inst->x);
    instance_free(inst, inst->z);
    instance_free(inst, inst->name);
    instance_free(inst, inst->resources);
    instance_free(inst, inst);
}

Status set_debug_logging(Instance *inst, const char *function, bool on, size_t n,
                         const char *const categories[]) {
    if (n == 0) {
        for (size_t i = 0; i < MAX_CATEGORIES; i++) {
            inst->log_on[i] = on;
        }
        return OK;
    }
    if (!categories) {
        return fail(inst, function, "categories is NULL");
    }
    for (size_t k = 0; k < n; k++) {
        if (!categories[k]) {
            return fail(inst, function, "category %zu is NULL", k);
        }
        int i = category_index(categories[k]);
        if (i < 0) {
            return fail(inst, function, "unknown log category \"%s\"", categories[k]);
        }
        if (strcmp(categories[k], "logAll") == 0) {
            for (size_t j = 0; j < MAX_CATEGORIES; j++) {
                inst->log_on[j] = on;
            }
        } else {
            inst->log_on[i] = on;
        }
    }
    return OK;
}

static void read_indicators(Instance *inst, double z[]) {
    if (MODEL.n_event_indicators && MODEL.event_indicators) {
        calculate(inst);
        MODEL.event_indicators(inst, z);
    }
}

Status enter_initialization(Instance *inst, const char *function, double start,
                            bool stop_defined, double stop) {
    if (bad_state(inst, function, S_INSTANTIATED)) {
        return Error;
    }
    if (!isfinite(start)) {
        return fail(inst, function, "startTime is not finite");
    }
    if (stop_defined && !(stop >= start)) {
        return fail(inst, function, "stopTime %g is before startTime %g", stop, start);
    }
    inst->start_time = start;
    inst->time = start;
    inst->stop_defined = stop_defined;
    inst->stop_time = stop;
    inst->state = S_INIT;
    inst->dirty = true;
    return OK;
}

Status exit_initialization(Instance *inst, const char *function) {
    if (bad_state(inst, function, S_INIT)) {
        return Error;
    }
    Status status = OK;
    inst->dirty = true;
    calculate(inst);
    if (MODEL.exit_initialization) {
        Events e = inst->events;
        status = MODEL.exit_initialization(inst, &e);
        inst->events.next_event_time_defined = e.next_event_time_defined;
        inst->events.next_event_time = e.next_event_time;
        if (status >= Error) {
            inst->state = S_ERROR;
            return status;
        }
    }
    inst->dirty = true;
    read_indicators(inst, inst->z_previous);
    inst->state = inst->co_simulation ? S_STEP : S_EVENT;
    return status;
}

Status terminate(Instance *inst, const char *function) {
    if (bad_state(inst, function, S_STEP | S_STEP_FAILED | S_EVENT | S_CONTINUOUS)) {
        return Error;
    }
    inst->state = S_TERMINATED;
    return OK;
}

/* ---------------------------------------------------------------- get and set */

static Status unknown(Instance *inst, const char *function, ValueReference vr, Type type) {
    const Variable *v = find(vr);
    if (v) {
        return fail(inst, function, "value reference %u (%s) is no %s variable: it is a %s", vr,
                    v->name, type_label(inst, type), type_label(inst, v->type));
    }
    return fail(inst, function, "value reference %u is no %s variable of %s", vr,
                type_label(inst, type), MODEL.identifier);
}

Status get_values(Instance *inst, const char *function, Type type, const ValueReference vr[],
                  size_t nvr, void *values, size_t n_values, bool check_n, bool int_booleans) {
    if (bad_state(inst, function, S_GETTABLE)) {
        return Error;
    }
    if (nvr > 0 && (!vr || !values)) {
        return fail(inst, function, "valueReferences or values is NULL");
    }
    calculate(inst);
    if (check_n) {
        /* FMI 3: the values must hold exactly the elements of the value references. */
        size_t total = 0;
        for (size_t i = 0; i < nvr; i++) {
            const Variable *v = find_typed(vr[i], type);
            if (!v) {
                return unknown(inst, function, vr[i], type);
            }
            total += element_count(inst, v);
        }
        if (total != n_values) {
            return fail(inst, function,
                        "nValues = %zu, but the %zu value references have %zu values", n_values,
                        nvr, total);
        }
    }
    size_t k = 0;
    const size_t size = type_size(type);
    for (size_t i = 0; i < nvr; i++) {
        const Variable *v = find_typed(vr[i], type);
        if (!v) {
            return unknown(inst, function, vr[i], type);
        }
        size_t n = element_count(inst, v);
        if (type == T_FLOAT64 && n == 1 && v->causality != C_INDEPENDENT) {
            ((double *)values)[k] = *(const double *)field(inst, v);
        } else if (v->causality == C_INDEPENDENT) {
            if (type == T_FLOAT64) {
                ((double *)values)[k] = inst->time;
            } else {
                ((float *)values)[k] = (float)inst->time;
            }
        } else if (type == T_BOOLEAN && int_booleans) {
            const bool *b = field(inst, v);
            for (size_t j = 0; j < n; j++) {
                ((int *)values)[k + j] = b[j] ? 1 : 0;
            }
        } else if (type == T_STRING) {
            char *const *str = field(inst, v);
            ((const char **)values)[k] = *str ? *str : "";
        } else {
            memcpy((char *)values + k * size, field(inst, v), n * size);
        }
        k += n;
    }
    return OK;
}

/* Why `v` cannot be set now, or NULL. */
HOT const char *not_settable(Instance *inst, const Variable *v) {
    const unsigned s = inst->state;
    switch (v->causality) {
    case C_INDEPENDENT: return "the independent variable";
    case C_CALCULATED: return "a calculated parameter";
    case C_STRUCTURAL:
        return s & (S_INSTANTIATED | S_CONFIGURATION) ? NULL : "structural parameter";
    case C_PARAMETER:
        if (s & (S_INSTANTIATED | S_INIT)) return NULL;
        if (v->variability == V_TUNABLE && (s & (S_STEP | S_EVENT))) return NULL;
        return v->variability == V_TUNABLE ? "tunable parameter" : "fixed parameter";
    case C_INPUT:
        if (s & (S_INSTANTIATED | S_INIT | S_STEP | S_EVENT)) return NULL;
        if ((s & S_CONTINUOUS) && v->variability == V_CONTINUOUS) return NULL;
        return "input";
    case C_OUTPUT:
    case C_LOCAL:
        if (v->start_settable && (s & (S_INSTANTIATED | S_INIT))) return NULL;
        return v->causality == C_OUTPUT ? "an output" : "a local variable";
    }
    return "?";
}

/* Checks that a variable may be set now (and the value, for a scalar). */
HOT Status check_set(Instance *inst, const char *function, const Variable *v,
                        const void *value) {
    const char *why = not_settable(inst, v);
    if (why) {
        if (v->causality == C_OUTPUT || v->causality == C_LOCAL ||
            v->causality == C_INDEPENDENT || v->causality == C_CALCULATED) {
            return fail(inst, function, "%s (value reference %u) is %s", v->name, v->vr, why);
        }
        return fail(inst, function, "value reference %u cannot be set in state %s (%s)", v->vr,
                    state_name(inst), why);
    }
    if (MODEL.check && value) {
        char buffer[256];
        const char *problem = MODEL.check(inst, v, value, buffer, sizeof buffer);
        if (problem) {
            return fail(inst, function, "%s", problem);
        }
    }
    return OK;
}

/* A structural parameter may not give an array more elements than its field holds. */
static Status check_capacity(Instance *inst, const char *function, const Variable *p,
                             uint64_t value) {
    for (size_t i = 0; i < MODEL.n_variables; i++) {
        const Variable *v = &MODEL.variables[i];
        for (int k = 0; k < MAX_DIMENSIONS; k++) {
            if (v->size_vr[k] == p->vr && value > v->capacity) {
                return fail(inst, function, "%s = %llu: array %s holds at most %zu elements",
                            p->name, (unsigned long long)value, v->name, v->capacity);
            }
        }
    }
    return OK;
}

Status set_values(Instance *inst, const char *function, Type type, const ValueReference vr[],
                  size_t nvr, const void *values, size_t n_values, bool check_n,
                  bool int_booleans) {
    if (bad_state(inst, function,
                  S_INSTANTIATED | S_INIT | S_STEP | S_EVENT | S_CONTINUOUS | S_CONFIGURATION)) {
        return Error;
    }
    if (nvr > 0 && (!vr || !values)) {
        return fail(inst, function, "valueReferences or values is NULL");
    }
    const size_t size = type_size(type);
    size_t total = 0;
    for (size_t i = 0; check_n && i < nvr; i++) {
        const Variable *v = find_typed(vr[i], type);
        if (!v) {
            return unknown(inst, function, vr[i], type);
        }
        total += element_count(inst, v);
    }
    if (check_n && total != n_values) {
        return fail(inst, function, "nValues = %zu, but the %zu value references have %zu values",
                    n_values, nvr, total);
    }
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++) {
        const Variable *v = find_typed(vr[i], type);
        if (!v) {
            return unknown(inst, function, vr[i], type);
        }
        size_t n = element_count(inst, v);
        bool b = false;
        const void *first = (const char *)values + k * size;
        if (type == T_BOOLEAN && int_booleans) {
            b = ((const int *)values)[k] != 0;
            first = &b;
        }
        if (type == T_STRING && !((const char *const *)values)[k]) {
            return fail(inst, function, "%s: NULL string", v->name);
        }
        Status s = check_set(inst, function, v, n == 1 ? first : NULL);
        if (s != OK) {
            return s;
        }
        if (v->causality == C_STRUCTURAL) {
            uint64_t value = 0;
            if (type == T_UINT64) value = *(const uint64_t *)first;
            else if (type == T_INT64) value = (uint64_t) * (const int64_t *)first;
            else if (type == T_INT32) value = (uint64_t) * (const int32_t *)first;
            else if (type == T_UINT32) value = *(const uint32_t *)first;
            if (check_capacity(inst, function, v, value) != OK) {
                return Error;
            }
        }
        if (type == T_BOOLEAN && int_booleans) {
            bool *f = field(inst, v);
            for (size_t j = 0; j < n; j++) {
                f[j] = ((const int *)values)[k + j] != 0;
            }
        } else if (type == T_STRING) {
            if (!set_string(inst, field(inst, v), ((const char *const *)values)[k])) {
                return fail(inst, function, "out of memory");
            }
        } else if (type == T_FLOAT64 && n == 1) {
            *(double *)field(inst, v) = *(const double *)first;
        } else {
            memcpy(field(inst, v), first, n * size);
        }
        k += n;
    }
    inst->dirty = true;
    return OK;
}

Status get_binaries(Instance *inst, const char *function, const ValueReference vr[], size_t nvr,
                    size_t sizes[], const uint8_t *values[], size_t n_values) {
    if (bad_state(inst, function, S_GETTABLE)) {
        return Error;
    }
    if (nvr != n_values) {
        return fail(inst, function, "nValues = %zu, but there are %zu value references", n_values,
                    nvr);
    }
    calculate(inst);
    for (size_t i = 0; i < nvr; i++) {
        const Variable *v = find_typed(vr[i], T_BINARY);
        if (!v) {
            return unknown(inst, function, vr[i], T_BINARY);
        }
        const Binary *b = field(inst, v);
        sizes[i] = b->size;
        values[i] = b->data;
    }
    return OK;
}

Status set_binaries(Instance *inst, const char *function, const ValueReference vr[], size_t nvr,
                    const size_t sizes[], const uint8_t *const values[], size_t n_values) {
    if (bad_state(inst, function, S_INSTANTIATED | S_INIT | S_STEP | S_EVENT)) {
        return Error;
    }
    if (nvr != n_values) {
        return fail(inst, function, "nValues = %zu, but there are %zu value references", n_values,
                    nvr);
    }
    for (size_t i = 0; i < nvr; i++) {
        const Variable *v = find_typed(vr[i], T_BINARY);
        if (!v) {
            return unknown(inst, function, vr[i], T_BINARY);
        }
        if (check_set(inst, function, v, NULL) != OK) {
            return Error;
        }
        if (!values[i] && sizes[i]) {
            return fail(inst, function, "%s: NULL binary of %zu bytes", v->name, sizes[i]);
        }
        if (!set_binary(inst, field(inst, v), values[i], sizes[i])) {
            return fail(inst, function, "out of memory");
        }
    }
    inst->dirty = true;
    return OK;
}

/* ---------------------------------------------------------------- events and the CS loop */

/* Runs event_update() until the model needs no further update (at most 100 times). */
static Status event_iteration(Instance *inst, const char *function, Events *out) {
    Status worst = OK;
    Events e = inst->events;
    for (int k = 0; k < 100; k++) {
        e.discrete_states_need_update = false;
        e.terminate = false;
        e.discard = false;
        e.values_of_continuous_states_changed = false;
        Status s = MODEL.event_update ? MODEL.event_update(inst, &e) : OK;
        inst->dirty = true;
        worst = s > worst ? s : worst;
        if (s >= Error || e.terminate || e.discard || !e.discrete_states_need_update) {
            break;
        }
        if (k == 99) {
            worst = fail(inst, function, "no fixed point after 100 event iterations at t = %g",
                         inst->time);
        }
    }
    inst->events.next_event_time_defined = e.next_event_time_defined;
    inst->events.next_event_time = e.next_event_time;
    if (out) {
        *out = e;
    }
    return worst;
}

/* Whether an event indicator changed sign since the last look. */
static bool crossed(Instance *inst) {
    bool any = false;
    for (size_t i = 0; i < MODEL.n_event_indicators; i++) {
        if ((inst->z_previous[i] <= 0.0) != (inst->z[i] <= 0.0)) {
            any = true;
        }
    }
    return any;
}

/* Explicit Euler on the continuous states from the FMU's time to `to`. */
static void advance(Instance *inst, double to) {
    const double dt = to - inst->time;
    if (MODEL.n_states && MODEL.derivatives && dt > 0.0) {
        calculate(inst);
        MODEL.get_states(inst, inst->x);
        MODEL.derivatives(inst, inst->dx);
        for (size_t i = 0; i < MODEL.n_states; i++) {
            inst->x[i] += dt * inst->dx[i];
        }
        MODEL.set_states(inst, inst->x);
    }
    inst->time = to;
    inst->dirty = true;
}

Status cs_step(Instance *inst, const char *function, double t, double h, bool *terminate_out,
               double *last_successful_time) {
    *terminate_out = false;
    *last_successful_time = inst->time;
    if (bad_state(inst, function, S_STEP)) {
        return Error;
    }
    if (inst->terminate_requested) {
        return fail(inst, function,
                    "the FMU asked to end the simulation at t = %g: only %s may follow",
                    inst->time, inst->fmi_version == 2 ? "fmi2Terminate" : "fmi3Terminate");
    }
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0)) {
        return fail(inst, function, "communicationStepSize must be > 0 (t = %g, h = %g)", t, h);
    }
    if (fabs(t - inst->time) > tolerance(inst->time)) {
        return fail(inst, function, "currentCommunicationPoint %.17g is not the FMU's time %.17g",
                    t, inst->time);
    }
    const double end = t + h;
    if (inst->stop_defined && end > inst->stop_time + tolerance(inst->stop_time)) {
        return fail(inst, function, "the step to %g goes past the stop time %g", end,
                    inst->stop_time);
    }
    const double step = MODEL.internal_step ? MODEL.internal_step(inst) : 0.0;
    if (step <= 0.0 && !inst->events.next_event_time_defined && MODEL.n_states == 0 &&
        MODEL.n_event_indicators == 0 && !MODEL.step_completed) {
        /* Nothing happens inside the step: straight to its end. */
        inst->time = end;
        inst->dirty = true;
        *last_successful_time = end;
        return MODEL.communication_step_completed ? MODEL.communication_step_completed(inst) : OK;
    }
    int same_instant = 0;
    for (;;) {
        const Events *ev = &inst->events;
        bool event = ev->next_event_time_defined &&
                     ev->next_event_time <= inst->time + tolerance(inst->time);
        if (!event) {
            if (inst->time >= end - tolerance(end)) {
                break;
            }
            double target = end;
            if (step > 0.0 && inst->time + step < end - tolerance(end)) {
                target = inst->time + step;
            }
            if (ev->next_event_time_defined && ev->next_event_time <= target + tolerance(target)) {
                target = ev->next_event_time;
                event = true;
            }
            advance(inst, target);
            same_instant = 0;
            if (MODEL.step_completed) {
                bool step_event = false;
                Status s = MODEL.step_completed(inst, &step_event);
                if (s >= Error) {
                    inst->state = S_ERROR;
                    *last_successful_time = inst->time;
                    return s;
                }
                event |= step_event;
            }
            read_indicators(inst, inst->z);
            event |= crossed(inst);
        } else if (++same_instant > 1000) {
            inst->state = S_ERROR;
            return fail(inst, function, "more than 1000 events at t = %g", inst->time);
        }
        if (event) {
            Events e;
            Status s = event_iteration(inst, function, &e);
            read_indicators(inst, inst->z);
            *last_successful_time = inst->time;
            if (s >= Error) {
                inst->state = S_ERROR;
                return s;
            }
            if (e.terminate) {
                *terminate_out = true;
                inst->terminate_requested = true;
                return s;
            }
            if (e.discard) {
                return Discard;
            }
        }
        for (size_t i = 0; i < MODEL.n_event_indicators; i++) {
            inst->z_previous[i] = inst->z[i];
        }
    }
    inst->time = end;
    *last_successful_time = end;
    return MODEL.communication_step_completed ? MODEL.communication_step_completed(inst) : OK;
}

/* ---------------------------------------------------------------- Model Exchange */

Status enter_event_mode(Instance *inst, const char *function) {
    if (bad_state(inst, function, S_EVENT | S_CONTINUOUS)) {
        return Error;
    }
    inst->state = S_EVENT;
    return OK;
}

Status update_discrete_states(Instance *inst, const char *function, Events *out) {
    if (bad_state(inst, function, S_EVENT)) {
        return Error;
    }
    calculate(inst);
    Status s = event_iteration(inst, function, out);
    /* The importer iterates: report the model's own wish (event_iteration stopped early only
     * on terminate or error). */
    if (s >= Error) {
        inst->state = S_ERROR;
    }
    return s;
}

Status enter_continuous_time_mode(Instance *inst, const char *function) {
    if (bad_state(inst, function, S_EVENT)) {
        return Error;
    }
    inst->state = S_CONTINUOUS;
    return OK;
}

Status completed_integrator_step(Instance *inst, const char *function, bool *enter_event_mode_,
                                 bool *terminate_) {
    if (bad_state(inst, function, S_CONTINUOUS)) {
        return Error;
    }
    *enter_event_mode_ = false;
    *terminate_ = false;
    if (MODEL.step_completed) {
        Status s = MODEL.step_completed(inst, enter_event_mode_);
        if (s >= Error) {
            inst->state = S_ERROR;
        }
        return s;
    }
    return OK;
}

Status set_time(Instance *inst, const char *function, double time) {
    if (bad_state(inst, function, S_EVENT | S_CONTINUOUS)) {
        return Error;
    }
    inst->time = time;
    inst->dirty = true;
    return OK;
}

static Status check_count(Instance *inst, const char *function, const char *what, size_t n,
                          size_t expected) {
    if (n != expected) {
        return fail(inst, function, "%s = %zu, but %s has %zu", what, n, MODEL.identifier,
                    expected);
    }
    return OK;
}

Status set_continuous_states(Instance *inst, const char *function, const double x[], size_t n) {
    if (bad_state(inst, function, S_CONTINUOUS | S_EVENT | S_INIT) ||
        check_count(inst, function, "nx", n, MODEL.n_states) != OK) {
        return Error;
    }
    if (n) {
        MODEL.set_states(inst, x);
    }
    inst->dirty = true;
    return OK;
}

Status get_continuous_states(Instance *inst, const char *function, double x[], size_t n) {
    if (bad_state(inst, function, S_GETTABLE) ||
        check_count(inst, function, "nx", n, MODEL.n_states) != OK) {
        return Error;
    }
    if (n) {
        MODEL.get_states(inst, x);
    }
    return OK;
}

Status get_derivatives(Instance *inst, const char *function, double dx[], size_t n) {
    if (bad_state(inst, function, S_GETTABLE) ||
        check_count(inst, function, "nx", n, MODEL.n_states) != OK) {
        return Error;
    }
    if (n) {
        calculate(inst);
        MODEL.derivatives(inst, dx);
    }
    return OK;
}

Status get_event_indicators(Instance *inst, const char *function, double z[], size_t n) {
    if (bad_state(inst, function, S_GETTABLE) ||
        check_count(inst, function, "ni", n, MODEL.n_event_indicators) != OK) {
        return Error;
    }
    read_indicators(inst, z);
    return OK;
}

Status get_nominals(Instance *inst, const char *function, double nominals[], size_t n) {
    if (bad_state(inst, function, S_GETTABLE | S_INSTANTIATED) ||
        check_count(inst, function, "nx", n, MODEL.n_states) != OK) {
        return Error;
    }
    for (size_t i = 0; i < n; i++) {
        nominals[i] = 1.0;
    }
    return OK;
}
