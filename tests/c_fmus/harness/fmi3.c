/* The FMI 3.0 glue of the harness: every function of the FMI 3.0 C API (Model Exchange,
 * Co-Simulation without Event Mode; Scheduled Execution refused), each checking its
 * instance and handing over to harness.c. */
#include "../common/fmi3_decls.h"
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void emit(Instance *inst, Status status, const char *category, const char *message) {
    fmi3LogMessageCallback log = (fmi3LogMessageCallback)inst->logger;
    if (log) {
        log(inst->environment, (fmi3Status)status, category, message);
    }
}

#define INSTANCE(function)                                                                   \
    Instance *inst = (Instance *)instance;                                                   \
    if (!inst) {                                                                             \
        return fmi3Error;                                                                    \
    }                                                                                        \
    const char *const F = function

#define REFUSE(function, why)                                                                \
    INSTANCE(function);                                                                      \
    return (fmi3Status)unsupported(inst, F, why)

#define ME_CHECK()                                                                           \
    if (inst->co_simulation) {                                                               \
        return (fmi3Status)unsupported(inst, F, "only for Model Exchange instances");       \
    }

/* ---------------------------------------------------------------- instantiation */

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    INSTANCE("fmi3SetDebugLogging");
    return (fmi3Status)set_debug_logging(inst, F, loggingOn, nCategories, categories);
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

/* The checks every instantiate function makes; NULL if all is well. */
static const char *bad_instantiation(fmi3String name, fmi3String token, char *buffer, size_t n) {
    if (!name || !*name) {
        return "instanceName must be a non-empty string";
    }
    if (!token || strcmp(token, MODEL.token) != 0) {
        snprintf(buffer, n,
                 "the instantiationToken does not match this binary's %s (modelDescription.xml "
                 "and binary from different builds)",
                 MODEL.token);
        return buffer;
    }
    return NULL;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    const char *const F = "fmi3InstantiateModelExchange";
    (void)visible;
    char buffer[256];
    if (!(MODEL.interfaces & CAN_ME)) {
        return refuse(instanceEnvironment, logMessage, F, "this FMU is for co-simulation only");
    }
    const char *why = bad_instantiation(instanceName, instantiationToken, buffer, sizeof buffer);
    if (why) {
        return refuse(instanceEnvironment, logMessage, F, why);
    }
    Instance *inst = instance_new(instanceName, 3, false, emit, (void (*)(void))logMessage,
                                  instanceEnvironment, NULL, NULL, loggingOn, resourcePath);
    return inst ? inst : refuse(instanceEnvironment, logMessage, F, "out of memory");
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    const char *const F = "fmi3InstantiateCoSimulation";
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    char buffer[256];
    if (!(MODEL.interfaces & CAN_CS)) {
        return refuse(instanceEnvironment, logMessage, F, "this FMU is for model exchange only");
    }
    const char *why = bad_instantiation(instanceName, instantiationToken, buffer, sizeof buffer);
    if (why) {
        return refuse(instanceEnvironment, logMessage, F, why);
    }
    if (eventModeUsed) {
        return refuse(instanceEnvironment, logMessage, F,
                      "eventModeUsed = true, but this FMU has no Event Mode in co-simulation "
                      "(hasEventMode = false)");
    }
    if (nRequiredIntermediateVariables > 0) {
        return refuse(instanceEnvironment, logMessage, F,
                      "no intermediate variables (providesIntermediateUpdate = false)");
    }
    Instance *inst = instance_new(instanceName, 3, true, emit, (void (*)(void))logMessage,
                                  instanceEnvironment, NULL, NULL, loggingOn, resourcePath);
    return inst ? inst : refuse(instanceEnvironment, logMessage, F, "out of memory");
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
                  "Scheduled Execution is not supported by this FMU");
}

void fmi3FreeInstance(fmi3Instance instance) {
    if (instance) {
        instance_delete((Instance *)instance);
    }
}

/* ---------------------------------------------------------------- life cycle */

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE("fmi3EnterInitializationMode");
    (void)toleranceDefined;
    (void)tolerance;
    return (fmi3Status)enter_initialization(inst, F, startTime, stopTimeDefined, stopTime);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INSTANCE("fmi3ExitInitializationMode");
    return (fmi3Status)exit_initialization(inst, F);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    INSTANCE("fmi3EnterEventMode");
    if (inst->co_simulation) {
        return (fmi3Status)unsupported(
            inst, F, "no Event Mode in co-simulation (hasEventMode = false)");
    }
    return (fmi3Status)enter_event_mode(inst, F);
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INSTANCE("fmi3Terminate");
    return (fmi3Status)terminate(inst, F);
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INSTANCE("fmi3Reset");
    (void)F;
    instance_reset(inst);
    return fmi3OK;
}

/* ---------------------------------------------------------------- get and set */

#define ACCESSORS(T, TYPE, BOOLS)                                                             \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],  \
                          size_t nValueReferences, fmi3##T values[], size_t nValues) {        \
        INSTANCE("fmi3Get" #T);                                                               \
        return (fmi3Status)get_values(inst, F, TYPE, valueReferences, nValueReferences,       \
                                      (void *)values, nValues, true, BOOLS);                  \
    }                                                                                         \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],  \
                          size_t nValueReferences, const fmi3##T values[], size_t nValues) {  \
        INSTANCE("fmi3Set" #T);                                                               \
        return (fmi3Status)set_values(inst, F, TYPE, valueReferences, nValueReferences,       \
                                      (const void *)values, nValues, true, BOOLS);            \
    }
ACCESSORS(Float32, T_FLOAT32, false)
/* Float64 with the hot paths first. */
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    INSTANCE("fmi3GetFloat64");
    if (nValues == 1 && quick_get_f64(inst, valueReferences, nValueReferences, values)) {
        return fmi3OK;
    }
    return (fmi3Status)get_values(inst, F, T_FLOAT64, valueReferences, nValueReferences, values,
                                  nValues, true, false);
}
fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    INSTANCE("fmi3SetFloat64");
    if (nValues == 1 && quick_set_f64(inst, valueReferences, nValueReferences, values)) {
        return fmi3OK;
    }
    return (fmi3Status)set_values(inst, F, T_FLOAT64, valueReferences, nValueReferences, values,
                                  nValues, true, false);
}
ACCESSORS(Int8, T_INT8, false)
ACCESSORS(UInt8, T_UINT8, false)
ACCESSORS(Int16, T_INT16, false)
ACCESSORS(UInt16, T_UINT16, false)
ACCESSORS(Int32, T_INT32, false)
ACCESSORS(UInt32, T_UINT32, false)
ACCESSORS(Int64, T_INT64, false)
ACCESSORS(UInt64, T_UINT64, false)
ACCESSORS(Boolean, T_BOOLEAN, false)
ACCESSORS(String, T_STRING, false)
#undef ACCESSORS

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
    INSTANCE("fmi3GetBinary");
    return (fmi3Status)get_binaries(inst, F, valueReferences, nValueReferences, valueSizes,
                                    values, nValues);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    INSTANCE("fmi3SetBinary");
    return (fmi3Status)set_binaries(inst, F, valueReferences, nValueReferences, valueSizes,
                                    values, nValues);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
    INSTANCE("fmi3GetClock");
    return (fmi3Status)get_values(inst, F, T_CLOCK, valueReferences, nValueReferences, values, 0,
                                  false, false);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
    INSTANCE("fmi3SetClock");
    return (fmi3Status)set_values(inst, F, T_CLOCK, valueReferences, nValueReferences, values, 0,
                                  false, false);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference;
    (void)nDependencies;
    REFUSE("fmi3GetNumberOfVariableDependencies", "not supported: see the ModelStructure");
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
    REFUSE("fmi3GetVariableDependencies", "not supported: see the ModelStructure");
}

/* ---------------------------------------------------------------- not offered */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    (void)FMUState;
    REFUSE("fmi3GetFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    (void)FMUState;
    REFUSE("fmi3SetFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    (void)FMUState;
    REFUSE("fmi3FreeFMUState", "not supported (canGetAndSetFMUState = false)");
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size) {
    (void)FMUState;
    (void)size;
    REFUSE("fmi3SerializedFMUStateSize", "not supported (canSerializeFMUState = false)");
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
    (void)FMUState;
    (void)serializedState;
    (void)size;
    REFUSE("fmi3SerializeFMUState", "not supported (canSerializeFMUState = false)");
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
    (void)serializedState;
    (void)size;
    (void)FMUState;
    REFUSE("fmi3DeserializeFMUState", "not supported (canSerializeFMUState = false)");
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
    REFUSE("fmi3GetDirectionalDerivative",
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
    REFUSE("fmi3GetAdjointDerivative", "not supported (providesAdjointDerivatives = false)");
}

static bool has_structural_parameters(void) {
    for (size_t i = 0; i < MODEL.n_variables; i++) {
        if (MODEL.variables[i].causality == C_STRUCTURAL) {
            return true;
        }
    }
    return false;
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    INSTANCE("fmi3EnterConfigurationMode");
    if (bad_state(inst, F, S_INSTANTIATED)) {
        return fmi3Error;
    }
    if (!has_structural_parameters()) {
        return (fmi3Status)fail(inst, F, "this FMU has no structural parameters");
    }
    inst->state = S_CONFIGURATION;
    return fmi3OK;
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    INSTANCE("fmi3ExitConfigurationMode");
    if (bad_state(inst, F, S_CONFIGURATION)) {
        return fmi3Error;
    }
    inst->state = S_INSTANTIATED;
    return fmi3OK;
}

#define NO_CLOCK_TIMING "not supported: this FMU has no clocks with intervals or shifts"

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    (void)qualifiers;
    REFUSE("fmi3GetIntervalDecimal", NO_CLOCK_TIMING);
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
    REFUSE("fmi3GetIntervalFraction", NO_CLOCK_TIMING);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    REFUSE("fmi3GetShiftDecimal", NO_CLOCK_TIMING);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    REFUSE("fmi3GetShiftFraction", NO_CLOCK_TIMING);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
                                  const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    REFUSE("fmi3SetIntervalDecimal", NO_CLOCK_TIMING);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    REFUSE("fmi3SetIntervalFraction", NO_CLOCK_TIMING);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    REFUSE("fmi3SetShiftDecimal", NO_CLOCK_TIMING);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    REFUSE("fmi3SetShiftFraction", NO_CLOCK_TIMING);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    REFUSE("fmi3EvaluateDiscreteStates", "not supported (providesEvaluateDiscreteStates = false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    INSTANCE("fmi3UpdateDiscreteStates");
    ME_CHECK();
    Events e;
    Status s = update_discrete_states(inst, F, &e);
    if (s < Error) {
        if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = e.discrete_states_need_update;
        if (terminateSimulation) *terminateSimulation = e.terminate;
        if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = false;
        if (valuesOfContinuousStatesChanged)
            *valuesOfContinuousStatesChanged = e.values_of_continuous_states_changed;
        if (nextEventTimeDefined) *nextEventTimeDefined = e.next_event_time_defined;
        if (nextEventTime) *nextEventTime = e.next_event_time;
    }
    return (fmi3Status)s;
}

/* ---------------------------------------------------------------- model exchange */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    INSTANCE("fmi3EnterContinuousTimeMode");
    ME_CHECK();
    return (fmi3Status)enter_continuous_time_mode(inst, F);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    INSTANCE("fmi3CompletedIntegratorStep");
    (void)noSetFMUStatePriorToCurrentPoint;
    ME_CHECK();
    if (!enterEventMode || !terminateSimulation) {
        return (fmi3Status)fail(inst, F, "enterEventMode or terminateSimulation is NULL");
    }
    return (fmi3Status)completed_integrator_step(inst, F, enterEventMode, terminateSimulation);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    INSTANCE("fmi3SetTime");
    ME_CHECK();
    return (fmi3Status)set_time(inst, F, time);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE("fmi3SetContinuousStates");
    ME_CHECK();
    return (fmi3Status)set_continuous_states(inst, F, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    INSTANCE("fmi3GetContinuousStateDerivatives");
    ME_CHECK();
    return (fmi3Status)get_derivatives(inst, F, derivatives, nContinuousStates);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
    INSTANCE("fmi3GetEventIndicators");
    ME_CHECK();
    return (fmi3Status)get_event_indicators(inst, F, eventIndicators, nEventIndicators);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE("fmi3GetContinuousStates");
    ME_CHECK();
    return (fmi3Status)get_continuous_states(inst, F, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    INSTANCE("fmi3GetNominalsOfContinuousStates");
    ME_CHECK();
    return (fmi3Status)get_nominals(inst, F, nominals, nContinuousStates);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    INSTANCE("fmi3GetNumberOfEventIndicators");
    if (!nEventIndicators) {
        return (fmi3Status)fail(inst, F, "nEventIndicators is NULL");
    }
    *nEventIndicators = MODEL.n_event_indicators;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    INSTANCE("fmi3GetNumberOfContinuousStates");
    if (!nContinuousStates) {
        return (fmi3Status)fail(inst, F, "nContinuousStates is NULL");
    }
    *nContinuousStates = MODEL.n_states;
    return fmi3OK;
}

/* ---------------------------------------------------------------- co-simulation */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    REFUSE("fmi3EnterStepMode", "not allowed: eventModeUsed is false, Step Mode follows "
                                "fmi3ExitInitializationMode");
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
    REFUSE("fmi3GetOutputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentCommunicationPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    INSTANCE("fmi3DoStep");
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        return (fmi3Status)fail(inst, F, "an output argument is NULL");
    }
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    if (!inst->co_simulation) {
        *terminateSimulation = false;
        *lastSuccessfulTime = inst->time;
        return (fmi3Status)unsupported(inst, F, "the instance is for Model Exchange");
    }
    bool stop = false;
    double last = inst->time;
    Status s = cs_step(inst, F, currentCommunicationPoint, communicationStepSize, &stop, &last);
    *terminateSimulation = stop;
    *lastSuccessfulTime = last;
    return (fmi3Status)s;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference;
    (void)activationTime;
    REFUSE("fmi3ActivateModelPartition", "Scheduled Execution is not supported by this FMU");
}
