/* Dahlquist: the test equation x' = -k x, x(0) = 1, co-simulation (the harness's explicit
 * Euler with the fixed internal step 0.1) and model exchange, FMI 2.0 and FMI 3.0 from this
 * one file (a C test FMU on the harness).
 *
 *   0 time  independent     1 x  output, state, start 1 (exact)
 *   2 der(x) local = -k x   3 k  parameter, fixed, start 1 */
#include "../harness/model.h"

typedef struct {
    double time_unused;
    double x, der_x, k;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    STATE(1, "x", C_OUTPUT, Data, x),
    SCALAR(2, "der(x)", T_FLOAT64, C_LOCAL, V_CONTINUOUS, Data, der_x),
    SCALAR(3, "k", T_FLOAT64, C_PARAMETER, V_FIXED, Data, k),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) {
    D(inst)->x = 1.0;
    D(inst)->k = 1.0;
}

static void derivatives(Instance *inst, double dx[]) { dx[0] = -D(inst)->k * D(inst)->x; }
static void calculate(Instance *inst) { D(inst)->der_x = -D(inst)->k * D(inst)->x; }
static void get_states(Instance *inst, double x[]) { x[0] = D(inst)->x; }
static void set_states(Instance *inst, const double x[]) { D(inst)->x = x[0]; }
static double internal_step(Instance *inst) {
    (void)inst;
    return 0.1;
}

const Model MODEL = {
    .identifier = "Dahlquist",
    .token = "{4a5b6c7d-8e9f-4a0b-9c1d-2e3f4a5b6c7d}",
    .interfaces = CAN_CS | CAN_ME,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .n_states = 1,
    .start = start,
    .calculate = calculate,
    .get_states = get_states,
    .set_states = set_states,
    .derivatives = derivatives,
    .internal_step = internal_step,
};
