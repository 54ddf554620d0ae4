/* Matrix: y = A u with array sizes set by structural parameters, FMI 3.0 co-simulation (a C
 * test FMU on the harness).
 *
 *   0 time  Float64 independent
 *   1 m     UInt64 structural parameter, start 2 (1..8): rows of A, elements of y
 *   2 n     UInt64 structural parameter, start 3 (1..8): columns of A, elements of u
 *   3 A     Float64 parameter [m, n], fixed, start 1, 2, 3, ... (row-major)
 *   4 u     Float64 input [n], continuous, start 0
 *   5 y     Float64 output [m] = A u
 * m and n can be set in Instantiated and Configuration Mode only. */
#include "../harness/model.h"

#define MAX 8

typedef struct {
    double time_unused;
    uint64_t m, n;
    double A[MAX * MAX];
    double u[MAX];
    double y[MAX];
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    SCALAR(1, "m", T_UINT64, C_STRUCTURAL, V_FIXED, Data, m),
    SCALAR(2, "n", T_UINT64, C_STRUCTURAL, V_FIXED, Data, n),
    ARRAY(3, "A", T_FLOAT64, C_PARAMETER, V_FIXED, Data, A, 0, 1, 0, 2, MAX * MAX),
    ARRAY(4, "u", T_FLOAT64, C_INPUT, V_CONTINUOUS, Data, u, 0, 2, 1, NO_VR, MAX),
    ARRAY(5, "y", T_FLOAT64, C_OUTPUT, V_CONTINUOUS, Data, y, 0, 1, 1, NO_VR, MAX),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) {
    Data *d = D(inst);
    d->m = 2;
    d->n = 3;
    for (int k = 0; k < MAX * MAX; k++) {
        d->A[k] = k + 1;
    }
}

static void calculate(Instance *inst) {
    Data *d = D(inst);
    for (uint64_t i = 0; i < d->m; i++) {
        double sum = 0.0;
        for (uint64_t j = 0; j < d->n; j++) {
            sum += d->A[i * d->n + j] * d->u[j];
        }
        d->y[i] = sum;
    }
}

const Model MODEL = {
    .identifier = "Matrix",
    .token = "{1c2d3e4f-5a6b-4c7d-8e9f-0a1b2c3d4e5f}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .calculate = calculate,
};
