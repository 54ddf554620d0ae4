/* Counter: an FMI 2.0 co-simulation test FMU written in C (C99).
 *
 * A discrete counter that increments every `period` seconds of simulated time while the
 * input `enabled` is true; `flag` toggles at every increment and the string output `echo`
 * reads "<label>:<counter>". It can be told to end the simulation (`terminate_at`: fmi2DoStep
 * returns fmi2Discard and fmi2Terminated is true) or to discard one step (`discard_at`:
 * fmi2Discard once, the next step continues from the discard point).
 *
 * Value references (all unique):
 *   0 counter       Integer output, discrete, initial exact, start 0
 *   1 period        Real parameter, fixed, start 0.1 (> 0; < 0.01 draws a warning)
 *   2 enabled       Boolean input, discrete, start true
 *   3 flag          Boolean output, discrete, initial exact, start false
 *   4 label         String parameter, fixed, start "counter"
 *   5 echo          String output, discrete, calculated: label + ":" + counter
 *   6 terminate_at  Real parameter, fixed, start 1e9
 *   7 discard_at    Real parameter, fixed, start 1e9
 *   8 x             Real output, continuous, calculated: the FMU's time
 *
 * Compile with -DOMIT_FMI2_GET_STRING_STATUS to leave fmi2GetStringStatus out (a broken
 * binary for importer tests). No globals: all state lives in the instance. */
#include "../common/fmi2_decls.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define COUNTER_GUID "{3f1a9c52-7d4e-4b8a-9c61-5e2f0d8b7a13}"

enum {
    VR_COUNTER = 0,
    VR_PERIOD = 1,
    VR_ENABLED = 2,
    VR_FLAG = 3,
    VR_LABEL = 4,
    VR_ECHO = 5,
    VR_TERMINATE_AT = 6,
    VR_DISCARD_AT = 7,
    VR_X = 8
};

/* The co-simulation state machine of FMI 2.0 (without asynchronous steps). */
typedef enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_STEP_FAILED = 1 << 3,
    ST_TERMINATED = 1 << 4,
    ST_ERROR = 1 << 5
} State;

#define ST_ANY (ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED | ST_ERROR)
#define ST_GETTABLE (ST_INIT | ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED | ST_ERROR)

static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusDiscard",
                                         "logStatusError", "logAll"};
#define N_CATEGORIES (sizeof CATEGORIES / sizeof CATEGORIES[0])

typedef struct {
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    int log_on[N_CATEGORIES];
    State state;
    fmi2Real start_time;
    int stop_defined;
    fmi2Real stop_time;
    fmi2Real time;
    /* variables */
    fmi2Integer counter;
    fmi2Real period;
    fmi2Boolean enabled;
    fmi2Boolean flag;
    char *label;
    char *echo;
    fmi2Real terminate_at;
    fmi2Real discard_at;
    /* internal */
    long long next_tick; /* the next increment is due at start_time + next_tick * period */
    int discard_done;
    int terminated;
    fmi2Status last_step_status;
} Counter;

static const char *state_name(State s) {
    switch (s) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initializationMode";
    case ST_STEP_COMPLETE: return "stepComplete";
    case ST_STEP_FAILED: return "stepFailed";
    case ST_TERMINATED: return "terminated";
    case ST_ERROR: return "error";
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

/* Sends a message to the importer's logger: errors always, everything else only while its
 * category is enabled. The message is passed as the argument of a "%s" format. */
static void log_msg(Counter *c, fmi2Status status, const char *category, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void log_msg(Counter *c, fmi2Status status, const char *category, const char *fmt, ...) {
    if (!c->logger) {
        return;
    }
    int i = category_index(category);
    if (status < fmi2Error && (i < 0 || !c->log_on[i])) {
        return;
    }
    char buffer[1024];
    va_list args;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    c->logger(c->env, c->name, status, category, "%s", buffer);
}

static fmi2Status fail(Counter *c, const char *function, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static fmi2Status fail(Counter *c, const char *function, const char *fmt, ...) {
    char buffer[768];
    va_list args;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    log_msg(c, fmi2Error, "logStatusError", "%s: %s", function, buffer);
    return fmi2Error;
}

/* Refuses a call that the instance's state does not allow. */
static int bad_state(Counter *c, const char *function, int allowed) {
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

static int update_echo(Counter *c) {
    size_t n = strlen(c->label) + 16;
    char *echo = malloc(n);
    if (!echo) {
        return 0;
    }
    snprintf(echo, n, "%s:%d", c->label, (int)c->counter);
    free(c->echo);
    c->echo = echo;
    return 1;
}

/* Puts every variable at its start value and the instance in the instantiated state. */
static int set_defaults(Counter *c) {
    free(c->label);
    free(c->echo);
    c->label = copy_string("counter");
    c->echo = NULL;
    c->state = ST_INSTANTIATED;
    c->start_time = 0.0;
    c->stop_defined = 0;
    c->stop_time = 0.0;
    c->time = 0.0;
    c->counter = 0;
    c->period = 0.1;
    c->enabled = fmi2True;
    c->flag = fmi2False;
    c->terminate_at = 1e9;
    c->discard_at = 1e9;
    c->next_tick = 1;
    c->discard_done = 0;
    c->terminated = 0;
    c->last_step_status = fmi2OK;
    return c->label != NULL && update_echo(c);
}

static void free_counter(Counter *c) {
    free(c->name);
    free(c->label);
    free(c->echo);
    free(c);
}

static double tolerance(double t) { return 1e-9 * (1.0 + fabs(t)); }

/* Makes every increment due up to time `to`. */
static void advance(Counter *c, double to) {
    for (;;) {
        double tick = c->start_time + (double)c->next_tick * c->period;
        if (tick > to + tolerance(to)) {
            break;
        }
        c->next_tick++;
        if (c->enabled) {
            c->counter++;
            c->flag = !c->flag;
            log_msg(c, fmi2OK, "logEvents", "counter = %d at t = %g", (int)c->counter, tick);
        }
    }
    update_echo(c);
}

#define COUNTER(function)                                                                    \
    Counter *c = (Counter *)component;                                                       \
    if (!c) {                                                                                \
        return fmi2Error;                                                                    \
    }                                                                                        \
    const char *const F = function

#define UNSUPPORTED(function, why)                                                           \
    COUNTER(function);                                                                       \
    return fail(c, F, "%s", why)

/* ---------------------------------------------------------------- common functions */

const char *fmi2GetTypesPlatform(void) { return "default"; }

const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                               size_t nCategories, const fmi2String categories[]) {
    COUNTER("fmi2SetDebugLogging");
    if (nCategories == 0) {
        for (size_t i = 0; i < N_CATEGORIES; i++) {
            c->log_on[i] = loggingOn != fmi2False;
        }
        return fmi2OK;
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
        if (strcmp(categories[k], "logAll") == 0) {
            for (size_t j = 0; j < N_CATEGORIES; j++) {
                c->log_on[j] = loggingOn != fmi2False;
            }
        } else {
            c->log_on[i] = loggingOn != fmi2False;
        }
    }
    return fmi2OK;
}

static fmi2Component refuse(const fmi2CallbackFunctions *functions, fmi2String name,
                            const char *message) {
    if (functions && functions->logger) {
        functions->logger(functions->componentEnvironment, name ? name : "?", fmi2Error,
                          "logStatusError", "fmi2Instantiate: %s", message);
    }
    return NULL;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    if (!functions) {
        return NULL;
    }
    if (!instanceName || !*instanceName) {
        return refuse(functions, instanceName, "instanceName must be a non-empty string");
    }
    if (fmuType != fmi2CoSimulation) {
        return refuse(functions, instanceName,
                      "Counter supports co-simulation only (fmuType must be fmi2CoSimulation)");
    }
    if (!fmuGUID || strcmp(fmuGUID, COUNTER_GUID) != 0) {
        return refuse(functions, instanceName,
                      "the GUID does not match this binary's " COUNTER_GUID
                      " (modelDescription.xml and binary from different builds)");
    }
    Counter *c = calloc(1, sizeof *c);
    if (!c) {
        return refuse(functions, instanceName, "out of memory");
    }
    c->name = copy_string(instanceName);
    c->logger = functions->logger;
    c->env = functions->componentEnvironment;
    for (size_t i = 0; i < N_CATEGORIES; i++) {
        c->log_on[i] = loggingOn != fmi2False;
    }
    if (!c->name || !set_defaults(c)) {
        free_counter(c);
        return refuse(functions, instanceName, "out of memory");
    }
    return c;
}

void fmi2FreeInstance(fmi2Component component) {
    if (component) {
        free_counter((Counter *)component);
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component component, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance_, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    COUNTER("fmi2SetupExperiment");
    (void)toleranceDefined;
    (void)tolerance_;
    if (bad_state(c, F, ST_INSTANTIATED)) {
        return fmi2Error;
    }
    if (!isfinite(startTime)) {
        return fail(c, F, "startTime is not finite");
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        return fail(c, F, "stopTime %g is before startTime %g", stopTime, startTime);
    }
    c->start_time = startTime;
    c->time = startTime;
    c->stop_defined = stopTimeDefined != fmi2False;
    c->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
    COUNTER("fmi2EnterInitializationMode");
    if (bad_state(c, F, ST_INSTANTIATED)) {
        return fmi2Error;
    }
    c->time = c->start_time;
    c->state = ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
    COUNTER("fmi2ExitInitializationMode");
    if (bad_state(c, F, ST_INIT)) {
        return fmi2Error;
    }
    c->next_tick = 1;
    update_echo(c);
    c->state = ST_STEP_COMPLETE;
    if (c->period < 0.01) {
        log_msg(c, fmi2Warning, "logStatusWarning",
                "period = %g s is below 0.01 s: expect many events per step", c->period);
        return fmi2Warning;
    }
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component component) {
    COUNTER("fmi2Terminate");
    if (bad_state(c, F, ST_STEP_COMPLETE | ST_STEP_FAILED)) {
        return fmi2Error;
    }
    c->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component component) {
    COUNTER("fmi2Reset");
    if (!set_defaults(c)) {
        c->state = ST_ERROR;
        return fail(c, F, "out of memory");
    }
    return fmi2OK;
}

/* ---------------------------------------------------------------- getters and setters */

static int bad_arrays(Counter *c, const char *F, const void *vr, size_t nvr, const void *value) {
    if (nvr > 0 && (!vr || !value)) {
        fail(c, F, "NULL array for %zu value references", nvr);
        return 1;
    }
    return 0;
}

static fmi2Status unknown_vr(Counter *c, const char *F, fmi2ValueReference vr, const char *type) {
    return fail(c, F, "no %s variable has value reference %u", type, vr);
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    COUNTER("fmi2GetReal");
    if (bad_state(c, F, ST_GETTABLE) || bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_PERIOD: value[i] = c->period; break;
        case VR_TERMINATE_AT: value[i] = c->terminate_at; break;
        case VR_DISCARD_AT: value[i] = c->discard_at; break;
        case VR_X: value[i] = c->time; break;
        default: return unknown_vr(c, F, vr[i], "Real");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    COUNTER("fmi2GetInteger");
    if (bad_state(c, F, ST_GETTABLE) || bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_COUNTER) {
            return unknown_vr(c, F, vr[i], "Integer");
        }
        value[i] = c->counter;
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    COUNTER("fmi2GetBoolean");
    if (bad_state(c, F, ST_GETTABLE) || bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_ENABLED: value[i] = c->enabled; break;
        case VR_FLAG: value[i] = c->flag; break;
        default: return unknown_vr(c, F, vr[i], "Boolean");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    COUNTER("fmi2GetString");
    if (bad_state(c, F, ST_GETTABLE) || bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_LABEL: value[i] = c->label; break;
        case VR_ECHO: value[i] = c->echo; break;
        default: return unknown_vr(c, F, vr[i], "String");
        }
    }
    return fmi2OK;
}

/* Parameters are fixed: settable before initialisation ends. The input also after. */
static int bad_set_state(Counter *c, const char *F, fmi2ValueReference vr, int is_input) {
    int allowed = ST_INSTANTIATED | ST_INIT | (is_input ? ST_STEP_COMPLETE : 0);
    if (c->state & allowed) {
        return 0;
    }
    fail(c, F, "value reference %u cannot be set in state %s (%s)", vr, state_name(c->state),
         is_input ? "input" : "fixed parameter");
    return 1;
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    COUNTER("fmi2SetReal");
    if (bad_state(c, F, ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE) ||
        bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_PERIOD:
        case VR_TERMINATE_AT:
        case VR_DISCARD_AT:
            if (bad_set_state(c, F, vr[i], 0)) {
                return fmi2Error;
            }
            if (!isfinite(value[i])) {
                return fail(c, F, "value reference %u: %g is not finite", vr[i], value[i]);
            }
            if (vr[i] == VR_PERIOD) {
                if (!(value[i] > 0.0)) {
                    return fail(c, F, "period must be > 0, not %g", value[i]);
                }
                c->period = value[i];
            } else if (vr[i] == VR_TERMINATE_AT) {
                c->terminate_at = value[i];
            } else {
                c->discard_at = value[i];
            }
            break;
        case VR_X: return fail(c, F, "x (value reference %u) is an output", vr[i]);
        default: return unknown_vr(c, F, vr[i], "Real");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    COUNTER("fmi2SetInteger");
    if (bad_state(c, F, ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE) ||
        bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == VR_COUNTER) {
            return fail(c, F, "counter (value reference %u) is an output", vr[i]);
        }
        return unknown_vr(c, F, vr[i], "Integer");
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    COUNTER("fmi2SetBoolean");
    if (bad_state(c, F, ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE) ||
        bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_ENABLED:
            if (bad_set_state(c, F, vr[i], 1)) {
                return fmi2Error;
            }
            c->enabled = value[i] != fmi2False;
            break;
        case VR_FLAG: return fail(c, F, "flag (value reference %u) is an output", vr[i]);
        default: return unknown_vr(c, F, vr[i], "Boolean");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    COUNTER("fmi2SetString");
    if (bad_state(c, F, ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE) ||
        bad_arrays(c, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_LABEL: {
            if (bad_set_state(c, F, vr[i], 0)) {
                return fmi2Error;
            }
            if (!value[i]) {
                return fail(c, F, "label: NULL string");
            }
            char *label = copy_string(value[i]);
            if (!label) {
                return fail(c, F, "out of memory");
            }
            free(c->label);
            c->label = label;
            update_echo(c);
            break;
        }
        case VR_ECHO: return fail(c, F, "echo (value reference %u) is an output", vr[i]);
        default: return unknown_vr(c, F, vr[i], "String");
        }
    }
    return fmi2OK;
}

/* ---------------------------------------------------------------- unsupported common functions */

fmi2Status fmi2GetFMUstate(fmi2Component component, fmi2FMUstate *FMUstate) {
    (void)FMUstate;
    UNSUPPORTED("fmi2GetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2SetFMUstate(fmi2Component component, fmi2FMUstate FMUstate) {
    (void)FMUstate;
    UNSUPPORTED("fmi2SetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2FreeFMUstate(fmi2Component component, fmi2FMUstate *FMUstate) {
    (void)FMUstate;
    UNSUPPORTED("fmi2FreeFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component component, fmi2FMUstate FMUstate,
                                      size_t *size) {
    (void)FMUstate;
    (void)size;
    UNSUPPORTED("fmi2SerializedFMUstateSize", "not supported (canSerializeFMUstate = false)");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component component, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size) {
    (void)FMUstate;
    (void)serializedState;
    (void)size;
    UNSUPPORTED("fmi2SerializeFMUstate", "not supported (canSerializeFMUstate = false)");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component component, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate) {
    (void)serializedState;
    (void)size;
    (void)FMUstate;
    UNSUPPORTED("fmi2DeSerializeFMUstate", "not supported (canSerializeFMUstate = false)");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component component,
                                        const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    UNSUPPORTED("fmi2GetDirectionalDerivative",
                "not supported (providesDirectionalDerivative = false)");
}

/* ---------------------------------------------------------------- model exchange (unsupported) */

#define ME_ONLY "Model Exchange is not supported by Counter"

fmi2Status fmi2EnterEventMode(fmi2Component component) {
    UNSUPPORTED("fmi2EnterEventMode", ME_ONLY);
}

fmi2Status fmi2NewDiscreteStates(fmi2Component component, fmi2EventInfo *fmi2eventInfo) {
    (void)fmi2eventInfo;
    UNSUPPORTED("fmi2NewDiscreteStates", ME_ONLY);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component component) {
    UNSUPPORTED("fmi2EnterContinuousTimeMode", ME_ONLY);
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component component,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    UNSUPPORTED("fmi2CompletedIntegratorStep", ME_ONLY);
}

fmi2Status fmi2SetTime(fmi2Component component, fmi2Real time) {
    (void)time;
    UNSUPPORTED("fmi2SetTime", ME_ONLY);
}

fmi2Status fmi2SetContinuousStates(fmi2Component component, const fmi2Real x[], size_t nx) {
    (void)x;
    (void)nx;
    UNSUPPORTED("fmi2SetContinuousStates", ME_ONLY);
}

fmi2Status fmi2GetDerivatives(fmi2Component component, fmi2Real derivatives[], size_t nx) {
    (void)derivatives;
    (void)nx;
    UNSUPPORTED("fmi2GetDerivatives", ME_ONLY);
}

fmi2Status fmi2GetEventIndicators(fmi2Component component, fmi2Real eventIndicators[],
                                  size_t ni) {
    (void)eventIndicators;
    (void)ni;
    UNSUPPORTED("fmi2GetEventIndicators", ME_ONLY);
}

fmi2Status fmi2GetContinuousStates(fmi2Component component, fmi2Real x[], size_t nx) {
    (void)x;
    (void)nx;
    UNSUPPORTED("fmi2GetContinuousStates", ME_ONLY);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component component, fmi2Real x_nominal[],
                                             size_t nx) {
    (void)x_nominal;
    (void)nx;
    UNSUPPORTED("fmi2GetNominalsOfContinuousStates", ME_ONLY);
}

/* ---------------------------------------------------------------- co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    UNSUPPORTED("fmi2SetRealInputDerivatives",
                "not supported (canInterpolateInputs = false, and Counter has no Real input)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    UNSUPPORTED("fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint) {
    COUNTER("fmi2DoStep");
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (bad_state(c, F, ST_STEP_COMPLETE)) {
        return fmi2Error;
    }
    const double t = currentCommunicationPoint;
    const double h = communicationStepSize;
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0)) {
        return fail(c, F, "communicationStepSize must be > 0 (t = %g, h = %g)", t, h);
    }
    if (fabs(t - c->time) > tolerance(c->time)) {
        return fail(c, F, "currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
                    c->time);
    }
    const double end = t + h;
    if (c->stop_defined && end > c->stop_time + tolerance(c->stop_time)) {
        return fail(c, F, "the step to %g goes past the stop time %g", end, c->stop_time);
    }
    const double eps = tolerance(end);
    const int terminate = c->terminate_at <= end + eps;
    const int discard = !c->discard_done && c->discard_at > c->time + tolerance(c->time) &&
                        c->discard_at <= end + eps;
    if (terminate && (!discard || c->terminate_at <= c->discard_at)) {
        double reached = c->terminate_at > c->time ? c->terminate_at : c->time;
        advance(c, reached);
        c->time = reached;
        c->terminated = 1;
        c->state = ST_STEP_FAILED;
        log_msg(c, fmi2Discard, "logStatusDiscard",
                "terminate_at = %g reached: the simulation ends at t = %g", c->terminate_at,
                reached);
        c->last_step_status = fmi2Discard;
        return fmi2Discard;
    }
    if (discard) {
        advance(c, c->discard_at);
        c->time = c->discard_at;
        c->discard_done = 1;
        log_msg(c, fmi2Discard, "logStatusDiscard",
                "discard_at = %g: step [%g, %g] computed up to %g only; continue from there",
                c->discard_at, t, end, c->discard_at);
        c->last_step_status = fmi2Discard;
        return fmi2Discard;
    }
    advance(c, end);
    c->time = end;
    c->last_step_status = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component component) {
    UNSUPPORTED("fmi2CancelStep", "not supported: fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetStatus(fmi2Component component, const fmi2StatusKind s, fmi2Status *value) {
    COUNTER("fmi2GetStatus");
    if (bad_state(c, F, ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)) {
        return fmi2Error;
    }
    if (!value) {
        return fail(c, F, "value is NULL");
    }
    if (s != fmi2DoStepStatus) {
        return fail(c, F, "status kind %d is not defined for fmi2Status values", (int)s);
    }
    *value = c->last_step_status;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s, fmi2Real *value) {
    COUNTER("fmi2GetRealStatus");
    if (bad_state(c, F, ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)) {
        return fmi2Error;
    }
    if (!value) {
        return fail(c, F, "value is NULL");
    }
    if (s != fmi2LastSuccessfulTime) {
        return fail(c, F, "status kind %d is not defined for Real values", (int)s);
    }
    *value = c->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Integer *value) {
    (void)s;
    (void)value;
    UNSUPPORTED("fmi2GetIntegerStatus", "FMI 2.0 defines no Integer status kinds");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Boolean *value) {
    COUNTER("fmi2GetBooleanStatus");
    if (bad_state(c, F, ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)) {
        return fmi2Error;
    }
    if (!value) {
        return fail(c, F, "value is NULL");
    }
    if (s != fmi2Terminated) {
        return fail(c, F, "status kind %d is not defined for Boolean values", (int)s);
    }
    *value = c->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

#ifndef OMIT_FMI2_GET_STRING_STATUS
fmi2Status fmi2GetStringStatus(fmi2Component component, const fmi2StatusKind s,
                               fmi2String *value) {
    (void)s;
    (void)value;
    UNSUPPORTED("fmi2GetStringStatus",
                "no pending status: fmi2DoStep never returns fmi2Pending");
}
#endif
