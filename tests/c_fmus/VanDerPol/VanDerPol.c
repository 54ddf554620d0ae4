/* VanDerPol: the Van der Pol oscillator, model exchange only, FMI 2.0 and FMI 3.0 from this
 * one file (a C test FMU on the harness).
 *
 * x0' = x1, x1' = mu (1 - x0^2) x1 - x0, x0(0) = 2, x1(0) = 0.
 *
 *   0 time  independent      1 x0  output, state, start 2 (exact)
 *   2 der(x0) local          3 x1  output, state, start 0 (exact)
 *   4 der(x1) local          5 mu  parameter, fixed, start 1 */
#include "../harness/model.h"

typedef struct {
    double time_unused;
    double x0, der_x0, x1, der_x1, mu;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    STATE(1, "x0", C_OUTPUT, Data, x0),
    SCALAR(2, "der(x0)", T_FLOAT64, C_LOCAL, V_CONTINUOUS, Data, der_x0),
    STATE(3, "x1", C_OUTPUT, Data, x1),
    SCALAR(4, "der(x1)", T_FLOAT64, C_LOCAL, V_CONTINUOUS, Data, der_x1),
    SCALAR(5, "mu", T_FLOAT64, C_PARAMETER, V_FIXED, Data, mu),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) {
    D(inst)->x0 = 2.0;
    D(inst)->mu = 1.0;
}

static void derivatives(Instance *inst, double dx[]) {
    Data *d = D(inst);
    dx[0] = d->x1;
    dx[1] = d->mu * (1.0 - d->x0 * d->x0) * d->x1 - d->x0;
}

static void calculate(Instance *inst) {
    double dx[2];
    derivatives(inst, dx);
    D(inst)->der_x0 = dx[0];
    D(inst)->der_x1 = dx[1];
}

static void get_states(Instance *inst, double x[]) {
    x[0] = D(inst)->x0;
    x[1] = D(inst)->x1;
}

static void set_states(Instance *inst, const double x[]) {
    D(inst)->x0 = x[0];
    D(inst)->x1 = x[1];
}

const Model MODEL = {
    .identifier = "VanDerPol",
    .token = "{2f4e6a8c-1b3d-4f5e-8a7c-9b0d1e2f3a4c}",
    .interfaces = CAN_ME,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .n_states = 2,
    .start = start,
    .calculate = calculate,
    .get_states = get_states,
    .set_states = set_states,
    .derivatives = derivatives,
};
