/* The contract between a C test FMU's model and the harness (C99).
 *
 * A model is one file, <Model>/<Model>.c, that defines `const Model MODEL` and its data struct;
 * the harness does everything else once for every model: harness.c (instances, the variable
 * table behind every get and set, the state machine's masks, logging, memory, the
 * co-simulation loop with its time and state events) and fmi2.c / fmi3.c (the exports of the
 * FMI 2.0 and FMI 3.0 C APIs, Co-Simulation and Model Exchange). build.rs links a model with
 * harness.c and the glue of its FMI version.
 *
 * The model declares:
 *   - its variables: a table of value reference, name, type, causality, variability, the
 *     field of the model's data that holds the value (offsetof), and the element count (fixed,
 *     or given by structural parameters for arrays);
 *   - start(): every variable at its start value;
 *   - calculate(): the outputs from the inputs, parameters and states (called lazily before a
 *     get, after something was set or the time moved);
 *   - optionally: continuous states and their derivatives, event indicators, event_update()
 *     at time, state and step events (discrete states, the next time event, terminate), a
 *     fixed internal step for co-simulation, hooks after each internal step and each
 *     communication step, a check of values being set, and release() at freeInstance.
 *
 * Co-simulation (the harness's loop, as an FMU would integrate itself): from the FMU's time
 * to the communication point, internal steps of the model's fixed step (if any), each ending
 * early at the next time event; explicit Euler on the continuous states; after each internal
 * step the step hook, then the event indicators are compared with their previous signs and
 * event_update() runs at a time event or a sign change. event_update() may ask to terminate
 * (FMI 2: fmi2Discard with fmi2Terminated; FMI 3: terminateSimulation) or to discard the rest
 * of the step (fmi2Discard / fmi3Discard at that time, a test hook). */
#ifndef AIRMOTOR_HARNESS_MODEL_H
#define AIRMOTOR_HARNESS_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Status codes: the same values as fmi2Status and fmi3Status. */
typedef enum { OK = 0, Warning = 1, Discard = 2, Error = 3, Fatal = 4 } Status;

typedef uint32_t ValueReference;

/* The value types of FMI 3.0 (FMI 2.0 uses Float64 = Real, Int32 = Integer, Boolean, String). */
typedef enum {
    T_FLOAT32,
    T_FLOAT64,
    T_INT8,
    T_UINT8,
    T_INT16,
    T_UINT16,
    T_INT32,
    T_UINT32,
    T_INT64,
    T_UINT64,
    T_BOOLEAN, /* a bool field */
    T_STRING,  /* a char * field owned by the harness (set_string) */
    T_BINARY,  /* a Binary field owned by the harness (set_binary) */
    T_CLOCK    /* a bool field: whether the clock ticks at this event */
} Type;

typedef enum {
    C_PARAMETER,
    C_STRUCTURAL, /* FMI 3 structural parameter: settable in Instantiated / Configuration Mode */
    C_CALCULATED, /* calculated parameter: never set */
    C_INPUT,
    C_OUTPUT,
    C_LOCAL,
    C_INDEPENDENT /* the time: read from the instance, never set */
} Causality;

typedef enum { V_CONSTANT, V_FIXED, V_TUNABLE, V_DISCRETE, V_CONTINUOUS } Variability;

/* A Binary value: bytes and their number. */
typedef struct {
    uint8_t *data;
    size_t size;
} Binary;

#define NO_VR ((ValueReference)0xffffffffu)
#define MAX_DIMENSIONS 2

/* One variable of the model (one row of its table). */
typedef struct {
    ValueReference vr;
    const char *name;
    Type type;
    Causality causality;
    Variability variability;
    size_t offset; /* offsetof(the model's data, field) */
    /* Array dimensions: each is `size[k]` elements, or, where `size_vr[k]` is not NO_VR, the
     * value of that UInt64 structural parameter. A scalar has size {1, 1} and no size_vr. */
    size_t size[MAX_DIMENSIONS];
    ValueReference size_vr[MAX_DIMENSIONS];
    size_t capacity; /* elements the field holds (the largest size a structural parameter may give) */
    /* Whether the start value may be set before initialisation although the variable is not a
     * parameter or input (a state with initial = "exact", as FMI allows). */
    bool start_settable;
} Variable;

/* Table rows: a scalar, and arrays of fixed or structural size. */
#define SCALAR(vr_, name_, type_, caus_, var_, Data, field)                                  \
    {(vr_), (name_), (type_), (caus_), (var_), offsetof(Data, field), {1, 1}, {NO_VR, NO_VR}, 1, false}
#define STATE(vr_, name_, caus_, Data, field)                                                 \
    {(vr_), (name_), T_FLOAT64, (caus_), V_CONTINUOUS, offsetof(Data, field), {1, 1},          \
     {NO_VR, NO_VR}, 1, true}
#define ARRAY(vr_, name_, type_, caus_, var_, Data, field, n0, vr0, n1, vr1, cap)            \
    {(vr_), (name_), (type_), (caus_), (var_), offsetof(Data, field), {(n0), (n1)},            \
     {(vr0), (vr1)}, (cap), false}

typedef struct Instance Instance;

/* What event_update() reports. The harness clears every flag before the call and keeps
 * the next time event from one call to the next unless the model changes it. */
typedef struct {
    bool discrete_states_need_update; /* ME: call again before leaving Event Mode */
    bool terminate;                   /* the simulation must end here */
    bool discard;                     /* CS: end the step here with Discard (a test hook) */
    bool values_of_continuous_states_changed;
    bool next_event_time_defined;
    double next_event_time;
} Events;

/* Interfaces a model offers. */
enum { CAN_CS = 1, CAN_ME = 2 };

/* The model: its identity, table and functions (NULL where it has none). */
typedef struct {
    const char *identifier; /* modelIdentifier: the binary's name */
    const char *token;      /* GUID (FMI 2) / instantiationToken (FMI 3) */
    unsigned interfaces;    /* CAN_CS | CAN_ME */
    size_t data_size;       /* sizeof the model's data */
    const Variable *variables;
    size_t n_variables;
    const char *const *categories; /* log categories; "logStatusError" is always sent */
    size_t n_categories;
    size_t n_states;           /* continuous states (fixed) */
    size_t n_event_indicators; /* event indicators (fixed) */
    /* FMI 2: allocate the instance and everything else through the importer's
     * allocateMemory / freeMemory (canNotUseMemoryManagementFunctions = false), calling them
     * without checking them for NULL, as many exported FMUs do. */
    bool uses_memory_callbacks;

    void (*start)(Instance *);
    void (*calculate)(Instance *);
    Status (*exit_initialization)(Instance *, Events *); /* also schedules the first time event */
    Status (*event_update)(Instance *, Events *);
    void (*get_states)(Instance *, double x[]);
    void (*set_states)(Instance *, const double x[]);
    void (*derivatives)(Instance *, double dx[]);
    void (*event_indicators)(Instance *, double z[]);
    double (*internal_step)(Instance *);      /* CS: fixed internal step, 0 for none */
    Status (*step_completed)(Instance *, bool *enter_event_mode); /* after each internal / integrator step */
    Status (*communication_step_completed)(Instance *); /* CS: at the end of each successful step */
    /* A value about to be set: NULL to accept it, else what is wrong (in `why`). */
    const char *(*check)(Instance *, const Variable *, const void *value, char *why, size_t n);
    void (*release)(Instance *); /* at freeInstance and reset: free what the model allocated */
} Model;

/* The one model of this binary, defined by the model's file. */
extern const Model MODEL;

/* The table and categories of a model file that names them VARIABLES and CATEGORIES. */
#define MODEL_TABLES                                                                          \
    .variables = VARIABLES, .n_variables = sizeof VARIABLES / sizeof VARIABLES[0],           \
    .categories = CATEGORIES, .n_categories = sizeof CATEGORIES / sizeof CATEGORIES[0]

/* The data of a model file that names its data struct Data. */
#define D(inst) ((Data *)model_data(inst))

/* ---------------------------------------------------------------- what models may call */

/* The model's data (MODEL.data_size bytes, zeroed before start()). */
void *model_data(Instance *inst);
/* The current time. */
double instance_time(const Instance *inst);
/* The FMU's resources folder with a trailing '/' (FMI 2's URI decoded), or NULL. */
const char *instance_resources(const Instance *inst);
/* The start time given at initialisation. */
double instance_start_time(const Instance *inst);
/* Logs a message in `category` (sent if the category is enabled; errors always). */
void log_message(Instance *inst, Status status, const char *category, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Memory from the importer's allocateMemory (calloc semantics) or calloc; NULL-free is a no-op. */
void *instance_alloc(Instance *inst, size_t size);
void instance_free(Instance *inst, void *p);
/* Replaces a harness-owned string / binary field with a copy of `value`; false if out of memory. */
bool set_string(Instance *inst, char **field, const char *value);
bool set_binary(Instance *inst, Binary *field, const uint8_t *value, size_t size);
/* The number of elements of a variable now (structural parameters applied). */
size_t element_count(Instance *inst, const Variable *v);

#endif
