/* Trivial: an FMI 2.0 co-simulation test FMU written in C (C99) that does as little as an
 * FMU can, so that a benchmark of an importer measures the importer (the master's work per
 * step: setting inputs, fmi2DoStep, reading outputs, recording), not the model.
 *
 * One Real input u and one Real output y = u (direct feedthrough, declared in the
 * ModelStructure); fmi2DoStep only checks its arguments and advances the time.
 *
 * Value references (all unique):
 *   0 u  Real input, continuous, start 0
 *   1 y  Real output, continuous, calculated: y = u
 *
 * The FMI 2.0 co-simulation state machine is checked (a refused call logs an error and
 * returns fmi2Error). Every function of the FMI 2.0 C API is exported; FMU states,
 * directional derivatives, input / output derivatives, asynchronous steps and Model Exchange
 * return fmi2Error with a logged message. No globals: all state lives in the instance. */
#include "../common/fmi2_decls.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TRIVIAL_GUID "{7c0e5b1a-4f2d-4e8b-b3a6-2d9f1c8e0a57}"

enum { VR_U = 0, VR_Y = 1 };

typedef enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_TERMINATED = 1 << 3,
    ST_ERROR = 1 << 4
} State;

#define ST_GETTABLE (ST_INIT | ST_STEP_COMPLETE | ST_TERMINATED | ST_ERROR)
#define ST_SETTABLE (ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE)

typedef struct {
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    int logging_on;
    State state;
    fmi2Real start_time;
    int stop_defined;
    fmi2Real stop_time;
    fmi2Real time;
    fmi2Real u;
} Trivial;

static const char *state_name(State s) {
    switch (s) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initializationMode";
    case ST_STEP_COMPLETE: return "stepComplete";
    case ST_TERMINATED: return "terminated";
    case ST_ERROR: return "error";
    }
    return "?";
}

/* Logs an error (always sent, whatever the logging settings) and returns fmi2Error. */
static fmi2Status fail(Trivial *t, const char *function, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static fmi2Status fail(Trivial *t, const char *function, const char *fmt, ...) {
    if (t->logger) {
        char buffer[768];
        va_list args;
        va_start(args, fmt);
        vsnprintf(buffer, sizeof buffer, fmt, args);
        va_end(args);
        t->logger(t->env, t->name, fmi2Error, "logStatusError", "%s: %s", function, buffer);
    }
    return fmi2Error;
}

static int bad_state(Trivial *t, const char *function, int allowed) {
    if (t->state & allowed) {
        return 0;
    }
    fail(t, function, "not allowed in state %s", state_name(t->state));
    return 1;
}

static double tolerance(double x) { return 1e-9 * (1.0 + fabs(x)); }

#define TRIVIAL(function)                                                                    \
    Trivial *t = (Trivial *)component;                                                       \
    if (!t) {                                                                                \
        return fmi2Error;                                                                    \
    }                                                                                        \
    const char *const F = function

#define UNSUPPORTED(function, why)                                                           \
    TRIVIAL(function);                                                                       \
    return fail(t, F, "%s", why)

/* ---------------------------------------------------------------- common functions */

const char *fmi2GetTypesPlatform(void) { return "default"; }

const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                               size_t nCategories, const fmi2String categories[]) {
    TRIVIAL("fmi2SetDebugLogging");
    for (size_t k = 0; k < nCategories; k++) {
        if (!categories || !categories[k] || strcmp(categories[k], "logStatusError") != 0) {
            return fail(t, F, "unknown log category (there is only logStatusError)");
        }
    }
    t->logging_on = loggingOn != fmi2False;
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
                      "Trivial supports co-simulation only (fmuType must be fmi2CoSimulation)");
    }
    if (!fmuGUID || strcmp(fmuGUID, TRIVIAL_GUID) != 0) {
        return refuse(functions, instanceName,
                      "the GUID does not match this binary's " TRIVIAL_GUID);
    }
    Trivial *t = calloc(1, sizeof *t);
    if (!t) {
        return refuse(functions, instanceName, "out of memory");
    }
    size_t n = strlen(instanceName) + 1;
    t->name = malloc(n);
    if (!t->name) {
        free(t);
        return refuse(functions, instanceName, "out of memory");
    }
    memcpy(t->name, instanceName, n);
    t->logger = functions->logger;
    t->env = functions->componentEnvironment;
    t->logging_on = loggingOn != fmi2False;
    t->state = ST_INSTANTIATED;
    return t;
}

void fmi2FreeInstance(fmi2Component component) {
    Trivial *t = (Trivial *)component;
    if (t) {
        free(t->name);
        free(t);
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component component, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance_, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    TRIVIAL("fmi2SetupExperiment");
    (void)toleranceDefined;
    (void)tolerance_;
    if (bad_state(t, F, ST_INSTANTIATED)) {
        return fmi2Error;
    }
    if (!isfinite(startTime)) {
        return fail(t, F, "startTime is not finite");
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        return fail(t, F, "stopTime %g is before startTime %g", stopTime, startTime);
    }
    t->start_time = startTime;
    t->time = startTime;
    t->stop_defined = stopTimeDefined != fmi2False;
    t->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
    TRIVIAL("fmi2EnterInitializationMode");
    if (bad_state(t, F, ST_INSTANTIATED)) {
        return fmi2Error;
    }
    t->time = t->start_time;
    t->state = ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
    TRIVIAL("fmi2ExitInitializationMode");
    if (bad_state(t, F, ST_INIT)) {
        return fmi2Error;
    }
    t->state = ST_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component component) {
    TRIVIAL("fmi2Terminate");
    if (bad_state(t, F, ST_STEP_COMPLETE)) {
        return fmi2Error;
    }
    t->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component component) {
    TRIVIAL("fmi2Reset");
    (void)F;
    t->state = ST_INSTANTIATED;
    t->start_time = 0.0;
    t->stop_defined = 0;
    t->stop_time = 0.0;
    t->time = 0.0;
    t->u = 0.0;
    return fmi2OK;
}

/* ---------------------------------------------------------------- getters and setters */

static int bad_arrays(Trivial *t, const char *F, const void *vr, size_t nvr, const void *value) {
    if (nvr > 0 && (!vr || !value)) {
        fail(t, F, "NULL array for %zu value references", nvr);
        return 1;
    }
    return 0;
}

static fmi2Status unknown_vr(Trivial *t, const char *F, fmi2ValueReference vr, const char *type) {
    return fail(t, F, "no %s variable has value reference %u", type, vr);
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    TRIVIAL("fmi2GetReal");
    if (bad_state(t, F, ST_GETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_U && vr[i] != VR_Y) {
            return unknown_vr(t, F, vr[i], "Real");
        }
        value[i] = t->u; /* u, and y = u */
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    TRIVIAL("fmi2GetInteger");
    if (bad_state(t, F, ST_GETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "Integer");
}

fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    TRIVIAL("fmi2GetBoolean");
    if (bad_state(t, F, ST_GETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "Boolean");
}

fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    TRIVIAL("fmi2GetString");
    if (bad_state(t, F, ST_GETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "String");
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    TRIVIAL("fmi2SetReal");
    if (bad_state(t, F, ST_SETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == VR_Y) {
            return fail(t, F, "y (value reference %u) is an output", vr[i]);
        }
        if (vr[i] != VR_U) {
            return unknown_vr(t, F, vr[i], "Real");
        }
        t->u = value[i];
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    TRIVIAL("fmi2SetInteger");
    if (bad_state(t, F, ST_SETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "Integer");
}

fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    TRIVIAL("fmi2SetBoolean");
    if (bad_state(t, F, ST_SETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "Boolean");
}

fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    TRIVIAL("fmi2SetString");
    if (bad_state(t, F, ST_SETTABLE) || bad_arrays(t, F, vr, nvr, value)) {
        return fmi2Error;
    }
    return nvr == 0 ? fmi2OK : unknown_vr(t, F, vr[0], "String");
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

#define ME_ONLY "Model Exchange is not supported by Trivial"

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
    UNSUPPORTED("fmi2SetRealInputDerivatives", "not supported (canInterpolateInputs = false)");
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
    TRIVIAL("fmi2DoStep");
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (bad_state(t, F, ST_STEP_COMPLETE)) {
        return fmi2Error;
    }
    const double now = currentCommunicationPoint;
    const double h = communicationStepSize;
    if (!(h > 0.0) || !isfinite(h)) {
        return fail(t, F, "communicationStepSize must be > 0 and finite, not %g", h);
    }
    if (fabs(now - t->time) > tolerance(t->time)) {
        return fail(t, F, "currentCommunicationPoint %.17g is not the FMU's time %.17g", now,
                    t->time);
    }
    const double end = now + h;
    if (t->stop_defined && end > t->stop_time + tolerance(t->stop_time)) {
        return fail(t, F, "the step to %g goes past the stop time %g", end, t->stop_time);
    }
    t->time = end;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component component) {
    UNSUPPORTED("fmi2CancelStep", "not supported: fmi2DoStep never returns fmi2Pending");
}

static fmi2Status status_query(Trivial *t, const char *F, const void *value) {
    if (bad_state(t, F, ST_STEP_COMPLETE | ST_TERMINATED)) {
        return fmi2Error;
    }
    return value ? fmi2OK : fail(t, F, "value is NULL");
}

fmi2Status fmi2GetStatus(fmi2Component component, const fmi2StatusKind s, fmi2Status *value) {
    TRIVIAL("fmi2GetStatus");
    if (status_query(t, F, value) != fmi2OK) {
        return fmi2Error;
    }
    if (s != fmi2DoStepStatus) {
        return fail(t, F, "status kind %d is not defined for fmi2Status values", (int)s);
    }
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s, fmi2Real *value) {
    TRIVIAL("fmi2GetRealStatus");
    if (status_query(t, F, value) != fmi2OK) {
        return fmi2Error;
    }
    if (s != fmi2LastSuccessfulTime) {
        return fail(t, F, "status kind %d is not defined for Real values", (int)s);
    }
    *value = t->time;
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
    TRIVIAL("fmi2GetBooleanStatus");
    if (status_query(t, F, value) != fmi2OK) {
        return fmi2Error;
    }
    if (s != fmi2Terminated) {
        return fail(t, F, "status kind %d is not defined for Boolean values", (int)s);
    }
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component component, const fmi2StatusKind s,
                               fmi2String *value) {
    (void)s;
    (void)value;
    UNSUPPORTED("fmi2GetStringStatus", "no pending status: fmi2DoStep never returns fmi2Pending");
}
