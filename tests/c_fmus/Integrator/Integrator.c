/* Integrator: an FMI 3.0 co-simulation test FMU written in C (C99).
 *
 * y is the integral of the input u, by explicit Euler with the fixed internal step h (the
 * last internal step of a communication step is shortened to end on the communication
 * point); n counts the internal steps. It can request the end of the simulation (`stop_at`:
 * fmi3DoStep sets *terminateSimulation and returns fmi3OK), fail (`fail_at`: fmi3DoStep
 * returns fmi3Error with a logged message) or warn at every step (`warn`).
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
 *  10 warn      Boolean parameter, tunable, start false
 *
 * No globals: all state lives in the instance. */
#include "../common/fmi3_decls.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define INTEGRATOR_TOKEN "{b2d4e6f8-1a3c-4e5f-8a7b-9c0d1e2f3a4b}"

enum {
    VR_TIME = 0,
    VR_U = 1,
    VR_Y = 2,
    VR_H = 3,
    VR_K = 4,
    VR_N = 5,
    VR_POSITIVE = 6,
    VR_NAME = 7,
    VR_STOP_AT = 8,
    VR_FAIL_AT = 9,
    VR_WARN = 10
};

/* The co-simulation state machine of FMI 3.0 without event mode. */
typedef enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP = 1 << 2,
    ST_TERMINATED = 1 << 3,
    ST_ERROR = 1 << 4
} State;

#define ST_ANY (ST_INSTANTIATED | ST_INIT | ST_STEP | ST_TERMINATED | ST_ERROR)
#define ST_GETTABLE (ST_INIT | ST_STEP | ST_TERMINATED | ST_ERROR)
#define ST_SETTABLE (ST_INSTANTIATED | ST_INIT | ST_STEP)

static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusError"};
#define N_CATEGORIES (sizeof CATEGORIES / sizeof CATEGORIES[0])

typedef struct {
    char *instance_name;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    int log_on[N_CATEGORIES];
    State state;
    fmi3Float64 start_time;
    int stop_defined;
    fmi3Float64 stop_time;
    fmi3Float64 time;
    /* variables */
    fmi3Float64 u;
    fmi3Float64 y;
    fmi3Float64 h;
    fmi3Int32 k;
    fmi3Int32 n;
    char *name;
    fmi3Float64 stop_at;
    fmi3Float64 fail_at;
    fmi3Boolean warn;
    /* set once a step reported terminateSimulation: only fmi3Terminate may follow */
    int terminate_requested;
} Integrator;

static const char *state_name(State s) {
    switch (s) {
    case ST_INSTANTIATED: return "Instantiated";
    case ST_INIT: return "Initialization Mode";
    case ST_STEP: return "Step Mode";
    case ST_TERMINATED: return "Terminated";
    case ST_ERROR: return "Error";
    }
    return "?";
}

static int category_index(const char *category) {
    for (size_t i = 0; i < N_CATEGORIES; i++) {
        if (strcmp(CATEGORIES[i], category) == 0) {
            return (int)i;
        }
    }
    return -1;
}

/* Sends a message through logMessage: errors always, everything else only while its
 * category is enabled. */
static void log_msg(Integrator *c, fmi3Status status, const char *category, const char *fmt,
                    ...) __attribute__((format(printf, 4, 5)));
static void log_msg(Integrator *c, fmi3Status status, const char *category, const char *fmt,
                    ...) {
    if (!c->log) {
        return;
    }
    int i = category_index(category);
    if (status < fmi3Error && (i < 0 || !c->log_on[i])) {
        return;
    }
    char buffer[1024];
    va_list args;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    c->log(c->env, status, category, buffer);
}

static fmi3Status fail(Integrator *c, const char *function, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static fmi3Status fail(Integrator *c, const char *function, const char *fmt, ...) {
    char buffer[768];
    va_list args;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    log_msg(c, fmi3Error, "logStatusError", "%s: %s", function, buffer);
    return fmi3Error;
}

static int bad_state(Integrator *c, const char *function, int allowed) {
    if (c->state & allowed) {
        return 0;
    }
    fail(c, function, "not allowed in state %s", state_name(c->state));
    return 1;
}

static char *copy_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *copy = malloc(n);
    if (copy) {
        memcpy(copy, s, n);
    }
    return copy;
}

static int set_defaults(Integrator *c) {
    free(c->name);
    c->name = copy_string("int");
    c->state = ST_INSTANTIATED;
    c->start_time = 0.0;
    c->stop_defined = 0;
    c->stop_time = 0.0;
    c->time = 0.0;
    c->u = 1.0;
    c->y = 0.0;
    c->h = 0.001;
    c->k = 2;
    c->n = 0;
    c->stop_at = 1e9;
    c->fail_at = 1e9;
    c->warn = false;
    c->terminate_requested = 0;
    return c->name != NULL;
}

static void free_integrator(Integrator *c) {
    free(c->instance_name);
    free(c->name);
    free(c);
}

static double tolerance(double t) { return 1e-9 * (1.0 + fabs(t)); }

/* Explicit Euler from the FMU's time to `to` with internal steps of h, the last shortened. */
static void integrate(Integrator *c, double to) {
    double span = to - c->time;
    if (span > tolerance(to)) {
        long long m = (long long)ceil(span / c->h - 1e-9);
        if (m < 1) {
            m = 1;
        }
        for (long long i = 0; i < m; i++) {
            double dt = i < m - 1 ? c->h : span - (double)(m - 1) * c->h;
            c->y += c->u * dt;
            c->n++;
        }
    }
    c->time = to;
}

#define INTEGRATOR(function)                                                                 \
    Integrator *c = (Integrator *)instance;                                                  \
    if (!c) {                                                                                \
        return fmi3Error;                                                                    \
    }                                                                                        \
    const char *const F = function

#define UNSUPPORTED(function, why)                                                           \
    INTEGRATOR(function);                                                                    \
    return fail(c, F, "%s", why)

/* ---------------------------------------------------------------- common functions */

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    INTEGRATOR("fmi3SetDebugLogging");
    if (nCategories == 0) {
        for (size_t i = 0; i < N_CATEGORIES; i++) {
            c->log_on[i] = loggingOn;
        }
        return fmi3OK;
    }
    if (!categories) {
        return fail(c, F, "categories is NULL");
    }
    for (size_t k = 0; k < nCategories; k++) {
        if (!categories[k]) {
            return fail(c, F, "category %zu is NULL", k);
        }
        int i = category_index(categories[k]);
        if (i < 0) {
            return fail(c, F, "unknown log category \"%s\"", categories[k]);
        }
        c->log_on[i] = loggingOn;
    }
    return fmi3OK;
}

static fmi3Instance refuse(fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                           const char *function, const char *message) {
    if (log) {
        char buffer[512];
        snprintf(buffer, sizeof buffer, "%s: %s", function, message);
        log(env, fmi3Error, "logStatusError", buffer);
    }
    return NULL;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    return refuse(instanceEnvironment, logMessage, "fmi3InstantiateModelExchange",
                  "Integrator supports co-simulation only");
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    static const char F[] = "fmi3InstantiateCoSimulation";
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    if (!instanceName || !*instanceName) {
        return refuse(instanceEnvironment, logMessage, F,
                      "instanceName must be a non-empty string");
    }
    if (!instantiationToken || strcmp(instantiationToken, INTEGRATOR_TOKEN) != 0) {
        return refuse(instanceEnvironment, logMessage, F,
                      "the instantiationToken does not match this binary's " INTEGRATOR_TOKEN
                      " (modelDescription.xml and binary from different builds)");
    }
    if (eventModeUsed) {
        return refuse(instanceEnvironment, logMessage, F,
                      "eventModeUsed = true, but Integrator has no event mode (hasEventMode = "
                      "false)");
    }
    if (nRequiredIntermediateVariables > 0) {
        return refuse(instanceEnvironment, logMessage, F,
                      "Integrator provides no intermediate update");
    }
    Integrator *c = calloc(1, sizeof *c);
    if (!c) {
        return refuse(instanceEnvironment, logMessage, F, "out of memory");
    }
    c->instance_name = copy_string(instanceName);
    c->env = instanceEnvironment;
    c->log = logMessage;
    for (size_t i = 0; i < N_CATEGORIES; i++) {
        c->log_on[i] = loggingOn;
    }
    if (!c->instance_name || !set_defaults(c)) {
        free_integrator(c);
        return refuse(instanceEnvironment, logMessage, F, "out of memory");
    }
    return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    return refuse(instanceEnvironment, logMessage, "fmi3InstantiateScheduledExecution",
                  "Integrator supports co-simulation only");
}

void fmi3FreeInstance(fmi3Instance instance) {
    if (instance) {
        free_integrator((Integrator *)instance);
    }
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance_, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INTEGRATOR("fmi3EnterInitializationMode");
    (void)toleranceDefined;
    (void)tolerance_;
    if (bad_state(c, F, ST_INSTANTIATED)) {
        return fmi3Error;
    }
    if (!isfinite(startTime)) {
        return fail(c, F, "startTime is not finite");
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        return fail(c, F, "stopTime %g is before startTime %g", stopTime, startTime);
    }
    c->start_time = startTime;
    c->time = startTime;
    c->stop_defined = stopTimeDefined;
    c->stop_time = stopTime;
    c->state = ST_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INTEGRATOR("fmi3ExitInitializationMode");
    if (bad_state(c, F, ST_INIT)) {
        return fmi3Error;
    }
    c->state = ST_STEP;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    UNSUPPORTED("fmi3EnterEventMode", "not supported (hasEventMode = false)");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INTEGRATOR("fmi3Terminate");
    if (bad_state(c, F, ST_STEP)) {
        return fmi3Error;
    }
    c->state = ST_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INTEGRATOR("fmi3Reset");
    if (!set_defaults(c)) {
        c->state = ST_ERROR;
        return fail(c, F, "out of memory");
    }
    return fmi3OK;
}

/* ---------------------------------------------------------------- getters and setters */

static int bad_arrays(Integrator *c, const char *F, const void *vr, size_t nvr,
                      const void *values, size_t nValues) {
    if (nvr > 0 && (!vr || !values)) {
        fail(c, F, "NULL array for %zu value references", nvr);
        return 1;
    }
    if (nValues != nvr) {
        fail(c, F, "nValues = %zu, but %zu scalar variables were named", nValues, nvr);
        return 1;
    }
    return 0;
}

static fmi3Status unknown_vr(Integrator *c, const char *F, fmi3ValueReference vr,
                             const char *type) {
    return fail(c, F, "no %s variable has value reference %u", type, (unsigned)vr);
}

/* Refuses to set `vr` in the current state: fixed parameters before the end of
 * initialisation only, inputs and tunable parameters also in Step Mode. */
static int bad_set_state(Integrator *c, const char *F, fmi3ValueReference vr, int in_steps) {
    int allowed = ST_INSTANTIATED | ST_INIT | (in_steps ? ST_STEP : 0);
    if (c->state & allowed && !(c->state == ST_STEP && c->terminate_requested)) {
        return 0;
    }
    fail(c, F, "value reference %u cannot be set in state %s", (unsigned)vr,
         state_name(c->state));
    return 1;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    INTEGRATOR("fmi3GetFloat64");
    if (bad_state(c, F, ST_GETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_TIME: values[i] = c->time; break;
        case VR_U: values[i] = c->u; break;
        case VR_Y: values[i] = c->y; break;
        case VR_H: values[i] = c->h; break;
        case VR_STOP_AT: values[i] = c->stop_at; break;
        case VR_FAIL_AT: values[i] = c->fail_at; break;
        default: return unknown_vr(c, F, valueReferences[i], "Float64");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    INTEGRATOR("fmi3SetFloat64");
    if (bad_state(c, F, ST_SETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3ValueReference vr = valueReferences[i];
        double v = values[i];
        switch (vr) {
        case VR_U:
        case VR_H:
        case VR_STOP_AT:
        case VR_FAIL_AT:
            if (bad_set_state(c, F, vr, vr == VR_U)) {
                return fmi3Error;
            }
            if (!isfinite(v)) {
                return fail(c, F, "value reference %u: %g is not finite", (unsigned)vr, v);
            }
            if (vr == VR_U) {
                c->u = v;
            } else if (vr == VR_H) {
                if (!(v > 0.0)) {
                    return fail(c, F, "h must be > 0, not %g", v);
                }
                c->h = v;
            } else if (vr == VR_STOP_AT) {
                c->stop_at = v;
            } else {
                c->fail_at = v;
            }
            break;
        case VR_TIME: return fail(c, F, "time (value reference 0) is the independent variable");
        case VR_Y: return fail(c, F, "y (value reference %u) is an output", (unsigned)vr);
        default: return unknown_vr(c, F, vr, "Float64");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
    INTEGRATOR("fmi3GetInt32");
    if (bad_state(c, F, ST_GETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_K: values[i] = c->k; break;
        case VR_N: values[i] = c->n; break;
        default: return unknown_vr(c, F, valueReferences[i], "Int32");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
    INTEGRATOR("fmi3SetInt32");
    if (bad_state(c, F, ST_SETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_K:
            if (bad_set_state(c, F, VR_K, 0)) {
                return fmi3Error;
            }
            c->k = values[i];
            break;
        case VR_N: return fail(c, F, "n (value reference %u) is an output", (unsigned)VR_N);
        default: return unknown_vr(c, F, valueReferences[i], "Int32");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues) {
    INTEGRATOR("fmi3GetBoolean");
    if (bad_state(c, F, ST_GETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_POSITIVE: values[i] = c->y > 0.0; break;
        case VR_WARN: values[i] = c->warn; break;
        default: return unknown_vr(c, F, valueReferences[i], "Boolean");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues) {
    INTEGRATOR("fmi3SetBoolean");
    if (bad_state(c, F, ST_SETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_WARN:
            if (bad_set_state(c, F, VR_WARN, 1)) {
                return fmi3Error;
            }
            c->warn = values[i];
            break;
        case VR_POSITIVE:
            return fail(c, F, "positive (value reference %u) is an output",
                        (unsigned)VR_POSITIVE);
        default: return unknown_vr(c, F, valueReferences[i], "Boolean");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3String values[], size_t nValues) {
    INTEGRATOR("fmi3GetString");
    if (bad_state(c, F, ST_GETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_NAME) {
            return unknown_vr(c, F, valueReferences[i], "String");
        }
        values[i] = c->name;
    }
    return fmi3OK;
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3String values[], size_t nValues) {
    INTEGRATOR("fmi3SetString");
    if (bad_state(c, F, ST_SETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_NAME) {
            return unknown_vr(c, F, valueReferences[i], "String");
        }
        if (bad_set_state(c, F, VR_NAME, 0)) {
            return fmi3Error;
        }
        if (!values[i]) {
            return fail(c, F, "name: NULL string");
        }
        char *name = copy_string(values[i]);
        if (!name) {
            return fail(c, F, "out of memory");
        }
        free(c->name);
        c->name = name;
    }
    return fmi3OK;
}

/* The types Integrator has no variables of: any value reference is unknown. */
#define NO_VARIABLES(T)                                                                      \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                          size_t nValueReferences, fmi3##T values[], size_t nValues) {       \
        INTEGRATOR("fmi3Get" #T);                                                            \
        if (bad_state(c, F, ST_GETTABLE) ||                                                  \
            bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {          \
            return fmi3Error;                                                                \
        }                                                                                    \
        return nValueReferences ? unknown_vr(c, F, valueReferences[0], #T) : fmi3OK;         \
    }                                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                          size_t nValueReferences, const fmi3##T values[], size_t nValues) { \
        INTEGRATOR("fmi3Set" #T);                                                            \
        if (bad_state(c, F, ST_SETTABLE) ||                                                  \
            bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {          \
            return fmi3Error;                                                                \
        }                                                                                    \
        return nValueReferences ? unknown_vr(c, F, valueReferences[0], #T) : fmi3OK;         \
    }

NO_VARIABLES(Float32)
NO_VARIABLES(Int8)
NO_VARIABLES(UInt8)
NO_VARIABLES(Int16)
NO_VARIABLES(UInt16)
NO_VARIABLES(UInt32)
NO_VARIABLES(Int64)
NO_VARIABLES(UInt64)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
    INTEGRATOR("fmi3GetBinary");
    if (bad_state(c, F, ST_GETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    (void)valueSizes;
    return nValueReferences ? unknown_vr(c, F, valueReferences[0], "Binary") : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    INTEGRATOR("fmi3SetBinary");
    if (bad_state(c, F, ST_SETTABLE) ||
        bad_arrays(c, F, valueReferences, nValueReferences, values, nValues)) {
        return fmi3Error;
    }
    (void)valueSizes;
    return nValueReferences ? unknown_vr(c, F, valueReferences[0], "Binary") : fmi3OK;
}

#define NO_CLOCKS "not supported: Integrator has no clocks"

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)values;
    UNSUPPORTED("fmi3GetClock", NO_CLOCKS);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)values;
    UNSUPPORTED("fmi3SetClock", NO_CLOCKS);
}

/* ---------------------------------------------------------------- unsupported common functions */

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference;
    (void)nDependencies;
    UNSUPPORTED("fmi3GetNumberOfVariableDependencies",
                "not supported (providesPerElementDependencies = false)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    (void)nDependencies;
    UNSUPPORTED("fmi3GetVariableDependencies",
                "not supported (providesPerElementDependencies = false)");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    (void)FMUState;
    UNSUPPORTED("fmi3GetFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    (void)FMUState;
    UNSUPPORTED("fmi3SetFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    (void)FMUState;
    UNSUPPORTED("fmi3FreeFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size) {
    (void)FMUState;
    (void)size;
    UNSUPPORTED("fmi3SerializedFMUStateSize", "not supported (canSerializeFMUState = false)");
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
    (void)FMUState;
    (void)serializedState;
    (void)size;
    UNSUPPORTED("fmi3SerializeFMUState", "not supported (canSerializeFMUState = false)");
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
    (void)serializedState;
    (void)size;
    (void)FMUState;
    UNSUPPORTED("fmi3DeserializeFMUState", "not supported (canSerializeFMUState = false)");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance,
                                        const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    UNSUPPORTED("fmi3GetDirectionalDerivative",
                "not supported (providesDirectionalDerivatives = false)");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    UNSUPPORTED("fmi3GetAdjointDerivative",
                "not supported (providesAdjointDerivatives = false)");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    UNSUPPORTED("fmi3EnterConfigurationMode",
                "not supported: Integrator has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    UNSUPPORTED("fmi3ExitConfigurationMode",
                "not supported: Integrator has no structural parameters");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    (void)qualifiers;
    UNSUPPORTED("fmi3GetIntervalDecimal", NO_CLOCKS);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    (void)qualifiers;
    UNSUPPORTED("fmi3GetIntervalFraction", NO_CLOCKS);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    UNSUPPORTED("fmi3GetShiftDecimal", NO_CLOCKS);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    UNSUPPORTED("fmi3GetShiftFraction", NO_CLOCKS);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    UNSUPPORTED("fmi3SetIntervalDecimal", NO_CLOCKS);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    UNSUPPORTED("fmi3SetIntervalFraction", NO_CLOCKS);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    UNSUPPORTED("fmi3SetShiftDecimal", NO_CLOCKS);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    UNSUPPORTED("fmi3SetShiftFraction", NO_CLOCKS);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    UNSUPPORTED("fmi3EvaluateDiscreteStates", "not supported (hasEventMode = false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    (void)discreteStatesNeedUpdate;
    (void)terminateSimulation;
    (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged;
    (void)nextEventTimeDefined;
    (void)nextEventTime;
    UNSUPPORTED("fmi3UpdateDiscreteStates", "not supported (hasEventMode = false)");
}

/* ---------------------------------------------------------------- model exchange (unsupported) */

#define ME_ONLY "Model Exchange is not supported by Integrator"

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    UNSUPPORTED("fmi3EnterContinuousTimeMode", ME_ONLY);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    UNSUPPORTED("fmi3CompletedIntegratorStep", ME_ONLY);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    UNSUPPORTED("fmi3SetTime", ME_ONLY);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    (void)continuousStates;
    (void)nContinuousStates;
    UNSUPPORTED("fmi3SetContinuousStates", ME_ONLY);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    (void)derivatives;
    (void)nContinuousStates;
    UNSUPPORTED("fmi3GetContinuousStateDerivatives", ME_ONLY);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
    (void)eventIndicators;
    (void)nEventIndicators;
    UNSUPPORTED("fmi3GetEventIndicators", ME_ONLY);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    (void)continuousStates;
    (void)nContinuousStates;
    UNSUPPORTED("fmi3GetContinuousStates", ME_ONLY);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    (void)nominals;
    (void)nContinuousStates;
    UNSUPPORTED("fmi3GetNominalsOfContinuousStates", ME_ONLY);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    (void)nEventIndicators;
    UNSUPPORTED("fmi3GetNumberOfEventIndicators", ME_ONLY);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    (void)nContinuousStates;
    UNSUPPORTED("fmi3GetNumberOfContinuousStates", ME_ONLY);
}

/* ---------------------------------------------------------------- co-simulation */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    UNSUPPORTED("fmi3EnterStepMode",
                "not supported: without event mode, fmi3ExitInitializationMode enters Step Mode");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)orders;
    (void)values;
    (void)nValues;
    UNSUPPORTED("fmi3GetOutputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentCommunicationPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    INTEGRATOR("fmi3DoStep");
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (eventHandlingNeeded) {
        *eventHandlingNeeded = false;
    }
    if (terminateSimulation) {
        *terminateSimulation = false;
    }
    if (earlyReturn) {
        *earlyReturn = false;
    }
    if (lastSuccessfulTime) {
        *lastSuccessfulTime = c->time;
    }
    if (bad_state(c, F, ST_STEP)) {
        return fmi3Error;
    }
    if (c->terminate_requested) {
        return fail(c, F, "the FMU asked to terminate at t = %g: call fmi3Terminate", c->time);
    }
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        return fail(c, F, "an output argument is NULL");
    }
    const double t = currentCommunicationPoint;
    const double H = communicationStepSize;
    if (!isfinite(t) || !isfinite(H) || !(H > 0.0)) {
        return fail(c, F, "communicationStepSize must be > 0 (t = %g, h = %g)", t, H);
    }
    if (fabs(t - c->time) > tolerance(c->time)) {
        return fail(c, F, "currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
                    c->time);
    }
    const double end = t + H;
    if (c->stop_defined && end > c->stop_time + tolerance(c->stop_time)) {
        return fail(c, F, "the step to %g goes past the stop time %g", end, c->stop_time);
    }
    const double eps = tolerance(end);
    const int fails = c->fail_at <= end + eps;
    const int stops = c->stop_at <= end + eps;
    if (fails && (!stops || c->fail_at <= c->stop_at)) {
        double reached = c->fail_at > c->time ? c->fail_at : c->time;
        integrate(c, reached);
        *lastSuccessfulTime = reached;
        c->state = ST_ERROR;
        return fail(c, F, "fail_at = %g: the integration failed at t = %g", c->fail_at, reached);
    }
    if (stops) {
        double reached = c->stop_at > c->time ? c->stop_at : c->time;
        integrate(c, reached);
        c->terminate_requested = 1;
        *terminateSimulation = true;
        log_msg(c, fmi3OK, "logEvents", "stop_at = %g reached: terminateSimulation at t = %g",
                c->stop_at, reached);
    } else {
        integrate(c, end);
    }
    *lastSuccessfulTime = c->time;
    if (c->warn) {
        log_msg(c, fmi3Warning, "logStatusWarning", "warn = true: step [%g, %g] done, y = %g", t,
                c->time, c->y);
        return fmi3Warning;
    }
    return fmi3OK;
}

/* ---------------------------------------------------------------- scheduled execution */

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference;
    (void)activationTime;
    UNSUPPORTED("fmi3ActivateModelPartition", "Scheduled Execution is not supported by Integrator");
}
