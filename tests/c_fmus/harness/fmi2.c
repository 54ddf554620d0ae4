/* The FMI 2.0 glue of the harness: every function of the FMI 2.0 C API (Co-Simulation and
 * Model Exchange), each checking its instance and handing over to harness.c. */
#include "../common/fmi2_decls.h"
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void emit(Instance *inst, Status status, const char *category, const char *message) {
    fmi2CallbackLogger logger = (fmi2CallbackLogger)inst->logger;
    if (logger) {
        logger(inst->environment, inst->name, (fmi2Status)status, category, "%s", message);
    }
}

#define INSTANCE(function)                                                                   \
    Instance *inst = (Instance *)component;                                                  \
    if (!inst) {                                                                             \
        return fmi2Error;                                                                    \
    }                                                                                        \
    const char *const F = function

#define REFUSE(function, why)                                                                \
    INSTANCE(function);                                                                      \
    return (fmi2Status)unsupported(inst, F, why)

/* ---------------------------------------------------------------- common functions */

const char *fmi2GetTypesPlatform(void) { return "default"; }

const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                               size_t nCategories, const fmi2String categories[]) {
    INSTANCE("fmi2SetDebugLogging");
    return (fmi2Status)set_debug_logging(inst, F, loggingOn != fmi2False, nCategories,
                                         categories);
}

static int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* The folder of a `file:` resource URI (percent-decoded, with a trailing '/'), or NULL. */
static const char *resource_folder(const char *uri, char *out, size_t n) {
    if (!uri || strncmp(uri, "file:", 5) != 0) {
        return NULL;
    }
    const char *p = uri + 5;
    if (strncmp(p, "///", 3) == 0) {
        p += 2; /* file:///path */
    } else if (strncmp(p, "//localhost/", 12) == 0) {
        p += 11;
    }
    size_t k = 0;
    for (; *p && k + 2 < n; p++) {
        if (*p == '%' && hex_digit(p[1]) >= 0 && hex_digit(p[2]) >= 0) {
            out[k++] = (char)(hex_digit(p[1]) * 16 + hex_digit(p[2]));
            p += 2;
        } else {
            out[k++] = *p;
        }
    }
    if (k == 0 || out[k - 1] != '/') {
        out[k++] = '/';
    }
    out[k] = '\0';
    return out;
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
    (void)visible;
    if (!functions) {
        return NULL;
    }
    if (!instanceName || !*instanceName) {
        return refuse(functions, instanceName, "instanceName must be a non-empty string");
    }
    if (fmuType == fmi2CoSimulation && !(MODEL.interfaces & CAN_CS)) {
        return refuse(functions, instanceName,
                      "this FMU supports model exchange only (fmuType must be fmi2ModelExchange)");
    }
    if (fmuType == fmi2ModelExchange && !(MODEL.interfaces & CAN_ME)) {
        return refuse(functions, instanceName,
                      "this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)");
    }
    if (fmuType != fmi2CoSimulation && fmuType != fmi2ModelExchange) {
        return refuse(functions, instanceName, "unknown fmuType");
    }
    if (!fmuGUID || strcmp(fmuGUID, MODEL.token) != 0) {
        char message[256];
        snprintf(message, sizeof message,
                 "the GUID does not match this binary's %s (modelDescription.xml and binary "
                 "from different builds)",
                 MODEL.token);
        return refuse(functions, instanceName, message);
    }
    char resources[4096];
    const char *folder = resource_folder(fmuResourceLocation, resources, sizeof resources);
    Instance *inst = instance_new(instanceName, 2, fmuType == fmi2CoSimulation, emit,
                                  (void (*)(void))functions->logger, functions->componentEnvironment,
                                  functions->allocateMemory, functions->freeMemory,
                                  loggingOn != fmi2False, folder);
    if (!inst) {
        return refuse(functions, instanceName, "out of memory");
    }
    return inst;
}

void fmi2FreeInstance(fmi2Component component) {
    if (component) {
        instance_delete((Instance *)component);
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component component, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE("fmi2SetupExperiment");
    (void)toleranceDefined;
    (void)tolerance;
    if (bad_state(inst, F, S_INSTANTIATED)) {
        return fmi2Error;
    }
    if (!isfinite(startTime)) {
        return (fmi2Status)fail(inst, F, "startTime is not finite");
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        return (fmi2Status)fail(inst, F, "stopTime %g is before startTime %g", stopTime,
                                startTime);
    }
    inst->start_time = startTime;
    inst->time = startTime;
    inst->stop_defined = stopTimeDefined != fmi2False;
    inst->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
    INSTANCE("fmi2EnterInitializationMode");
    return (fmi2Status)enter_initialization(inst, F, inst->start_time, inst->stop_defined,
                                            inst->stop_time);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
    INSTANCE("fmi2ExitInitializationMode");
    return (fmi2Status)exit_initialization(inst, F);
}

fmi2Status fmi2Terminate(fmi2Component component) {
    INSTANCE("fmi2Terminate");
    return (fmi2Status)terminate(inst, F);
}

fmi2Status fmi2Reset(fmi2Component component) {
    INSTANCE("fmi2Reset");
    (void)F;
    instance_reset(inst);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    INSTANCE("fmi2GetReal");
    if (quick_get_f64(inst, vr, nvr, value)) {
        return fmi2OK;
    }
    return (fmi2Status)get_values(inst, F, T_FLOAT64, vr, nvr, value, 0, false, false);
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    INSTANCE("fmi2GetInteger");
    return (fmi2Status)get_values(inst, F, T_INT32, vr, nvr, value, 0, false, false);
}

fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    INSTANCE("fmi2GetBoolean");
    return (fmi2Status)get_values(inst, F, T_BOOLEAN, vr, nvr, value, 0, false, true);
}

fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    INSTANCE("fmi2GetString");
    return (fmi2Status)get_values(inst, F, T_STRING, vr, nvr, value, 0, false, false);
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    INSTANCE("fmi2SetReal");
    if (quick_set_f64(inst, vr, nvr, value)) {
        return fmi2OK;
    }
    return (fmi2Status)set_values(inst, F, T_FLOAT64, vr, nvr, value, 0, false, false);
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    INSTANCE("fmi2SetInteger");
    return (fmi2Status)set_values(inst, F, T_INT32, vr, nvr, value, 0, false, false);
}

fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    INSTANCE("fmi2SetBoolean");
    return (fmi2Status)set_values(inst, F, T_BOOLEAN, vr, nvr, value, 0, false, true);
}

fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    INSTANCE("fmi2SetString");
    return (fmi2Status)set_values(inst, F, T_STRING, vr, nvr, value, 0, false, false);
}

/* ---------------------------------------------------------------- not offered */

fmi2Status fmi2GetFMUstate(fmi2Component component, fmi2FMUstate *FMUstate) {
    (void)FMUstate;
    REFUSE("fmi2GetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2SetFMUstate(fmi2Component component, fmi2FMUstate FMUstate) {
    (void)FMUstate;
    REFUSE("fmi2SetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2FreeFMUstate(fmi2Component component, fmi2FMUstate *FMUstate) {
    (void)FMUstate;
    REFUSE("fmi2FreeFMUstate", "not supported (canGetAndSetFMUstate = false)");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component component, fmi2FMUstate FMUstate,
                                      size_t *size) {
    (void)FMUstate;
    (void)size;
    REFUSE("fmi2SerializedFMUstateSize", "not supported (canSerializeFMUstate = false)");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component component, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size) {
    (void)FMUstate;
    (void)serializedState;
    (void)size;
    REFUSE("fmi2SerializeFMUstate", "not supported (canSerializeFMUstate = false)");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component component, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate) {
    (void)serializedState;
    (void)size;
    (void)FMUstate;
    REFUSE("fmi2DeSerializeFMUstate", "not supported (canSerializeFMUstate = false)");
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
    REFUSE("fmi2GetDirectionalDerivative",
           "not supported (providesDirectionalDerivative = false)");
}

/* ---------------------------------------------------------------- model exchange */

#define ME_CHECK()                                                                           \
    if (!(MODEL.interfaces & CAN_ME) || inst->co_simulation) {                               \
        return (fmi2Status)unsupported(inst, F, "Model Exchange is not supported by this instance"); \
    }

fmi2Status fmi2EnterEventMode(fmi2Component component) {
    INSTANCE("fmi2EnterEventMode");
    ME_CHECK();
    return (fmi2Status)enter_event_mode(inst, F);
}

fmi2Status fmi2NewDiscreteStates(fmi2Component component, fmi2EventInfo *info) {
    INSTANCE("fmi2NewDiscreteStates");
    ME_CHECK();
    if (!info) {
        return (fmi2Status)fail(inst, F, "fmi2eventInfo is NULL");
    }
    Events e;
    Status s = update_discrete_states(inst, F, &e);
    if (s < Error) {
        info->newDiscreteStatesNeeded = e.discrete_states_need_update;
        info->terminateSimulation = e.terminate;
        info->nominalsOfContinuousStatesChanged = fmi2False;
        info->valuesOfContinuousStatesChanged = e.values_of_continuous_states_changed;
        info->nextEventTimeDefined = e.next_event_time_defined;
        info->nextEventTime = e.next_event_time;
    }
    return (fmi2Status)s;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component component) {
    INSTANCE("fmi2EnterContinuousTimeMode");
    ME_CHECK();
    return (fmi2Status)enter_continuous_time_mode(inst, F);
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component component,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    INSTANCE("fmi2CompletedIntegratorStep");
    (void)noSetFMUStatePriorToCurrentPoint;
    ME_CHECK();
    if (!enterEventMode || !terminateSimulation) {
        return (fmi2Status)fail(inst, F, "enterEventMode or terminateSimulation is NULL");
    }
    bool event = false, stop = false;
    Status s = completed_integrator_step(inst, F, &event, &stop);
    *enterEventMode = event;
    *terminateSimulation = stop;
    return (fmi2Status)s;
}

fmi2Status fmi2SetTime(fmi2Component component, fmi2Real time) {
    INSTANCE("fmi2SetTime");
    ME_CHECK();
    return (fmi2Status)set_time(inst, F, time);
}

fmi2Status fmi2SetContinuousStates(fmi2Component component, const fmi2Real x[], size_t nx) {
    INSTANCE("fmi2SetContinuousStates");
    ME_CHECK();
    return (fmi2Status)set_continuous_states(inst, F, x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component component, fmi2Real derivatives[], size_t nx) {
    INSTANCE("fmi2GetDerivatives");
    ME_CHECK();
    return (fmi2Status)get_derivatives(inst, F, derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component component, fmi2Real eventIndicators[],
                                  size_t ni) {
    INSTANCE("fmi2GetEventIndicators");
    ME_CHECK();
    return (fmi2Status)get_event_indicators(inst, F, eventIndicators, ni);
}

fmi2Status fmi2GetContinuousStates(fmi2Component component, fmi2Real x[], size_t nx) {
    INSTANCE("fmi2GetContinuousStates");
    ME_CHECK();
    return (fmi2Status)get_continuous_states(inst, F, x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component component, fmi2Real x_nominal[],
                                             size_t nx) {
    INSTANCE("fmi2GetNominalsOfContinuousStates");
    ME_CHECK();
    return (fmi2Status)get_nominals(inst, F, x_nominal, nx);
}

/* ---------------------------------------------------------------- co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    REFUSE("fmi2SetRealInputDerivatives", "not supported (canInterpolateInputs = false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    REFUSE("fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint) {
    INSTANCE("fmi2DoStep");
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!inst->co_simulation) {
        return (fmi2Status)unsupported(inst, F, "the instance is for Model Exchange");
    }
    bool stop = false;
    double last = inst->time;
    Status s = cs_step(inst, F, currentCommunicationPoint, communicationStepSize, &stop, &last);
    if (stop) {
        /* FMI 2 has no terminate flag: fmi2Discard, then fmi2Terminated is true. */
        inst->terminated = true;
        inst->state = S_STEP_FAILED;
        s = Discard;
    }
    if (s <= Discard) {
        inst->last_step_status = s;
    }
    return (fmi2Status)s;
}

fmi2Status fmi2CancelStep(fmi2Component component) {
    REFUSE("fmi2CancelStep", "not supported: fmi2DoStep never returns fmi2Pending");
}

#define STATUS_QUERY(function)                                                               \
    INSTANCE(function);                                                                      \
    if (bad_state(inst, F, S_STEP | S_STEP_FAILED | S_TERMINATED)) {                         \
        return fmi2Error;                                                                    \
    }                                                                                        \
    if (!value) {                                                                            \
        return (fmi2Status)fail(inst, F, "value is NULL");                                   \
    }

fmi2Status fmi2GetStatus(fmi2Component component, const fmi2StatusKind s, fmi2Status *value) {
    STATUS_QUERY("fmi2GetStatus");
    if (s != fmi2DoStepStatus) {
        return (fmi2Status)fail(inst, F, "status kind %d is not defined for fmi2Status values",
                                (int)s);
    }
    *value = (fmi2Status)inst->last_step_status;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s, fmi2Real *value) {
    STATUS_QUERY("fmi2GetRealStatus");
    if (s != fmi2LastSuccessfulTime) {
        return (fmi2Status)fail(inst, F, "status kind %d is not defined for Real values", (int)s);
    }
    *value = inst->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Integer *value) {
    (void)s;
    (void)value;
    REFUSE("fmi2GetIntegerStatus", "FMI 2.0 defines no Integer status kinds");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Boolean *value) {
    STATUS_QUERY("fmi2GetBooleanStatus");
    if (s != fmi2Terminated) {
        return (fmi2Status)fail(inst, F, "status kind %d is not defined for Boolean values",
                                (int)s);
    }
    *value = inst->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

#ifndef OMIT_FMI2_GET_STRING_STATUS
fmi2Status fmi2GetStringStatus(fmi2Component component, const fmi2StatusKind s,
                               fmi2String *value) {
    (void)s;
    (void)value;
    REFUSE("fmi2GetStringStatus", "no pending status: fmi2DoStep never returns fmi2Pending");
}
#endif
