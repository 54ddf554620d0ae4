/* Trivial: y = u and nothing else, FMI 2.0 co-simulation (a C test FMU on the harness) that
 * does as little as an FMU can, so that a benchmark of an importer measures the importer (the
 * master's work per step: setting inputs, fmi2DoStep, reading outputs, recording), not the
 * model: fmi2DoStep only checks its arguments and advances the time.
 *
 * Value references (all unique):
 *   0 u  Real input, continuous, start 0
 *   1 y  Real output, continuous, calculated: y = u (direct feedthrough) */
#include "../harness/model.h"

typedef struct {
    double u;
    double y;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "u", T_FLOAT64, C_INPUT, V_CONTINUOUS, Data, u),
    SCALAR(1, "y", T_FLOAT64, C_OUTPUT, V_CONTINUOUS, Data, y),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) { D(inst)->u = 0.0; }

static void calculate(Instance *inst) { D(inst)->y = D(inst)->u; }

const Model MODEL = {
    .identifier = "Trivial",
    .token = "{7c0e5b1a-4f2d-4e8b-b3a6-2d9f1c8e0a57}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .calculate = calculate,
};
