/* Allocator: FMI 2.0 co-simulation through the importer's memory callbacks (a C test FMU on
 * the harness).
 *
 * canNotUseMemoryManagementFunctions is false (the FMI 2.0 default): the instance, its name,
 * strings and `blocks` blocks of `size` doubles each (allocated at
 * fmi2ExitInitializationMode) all come from the importer's allocateMemory, which is called
 * without checking it for NULL, as many exported FMUs do: an importer that passes NULL
 * crashes. `zeros` is the sum of the magnitudes of every allocated double right after
 * allocation: 0 when allocateMemory has calloc semantics. At fmi2FreeInstance the blocks go
 * back through freeMemory, except the last `leak` of them; with `double_free` the first block
 * is freed twice: an importer that counts its allocations can report both.
 *
 * Value references (Integer, Real and Boolean each unique):
 *   0 blocks       Integer parameter, fixed, start 4 (0..64)
 *   1 size         Integer parameter, fixed, start 100 (> 0): doubles per block
 *   2 leak         Integer parameter, fixed, start 0: blocks not freed at fmi2FreeInstance
 *   3 double_free  Boolean parameter, fixed, start false
 *   4 zeros        Real output, discrete, calculated
 *   5 u            Real input, continuous, start 0
 *   6 y            Real output, continuous, calculated: y = u + zeros */
#include "../harness/model.h"

#include <math.h>
#include <stdio.h>

#define MAX_BLOCKS 64

typedef struct {
    int32_t blocks;
    int32_t size;
    int32_t leak;
    bool double_free;
    double zeros;
    double u;
    double y;
    double **block; /* allocated at exit_initialization */
    int32_t allocated;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "blocks", T_INT32, C_PARAMETER, V_FIXED, Data, blocks),
    SCALAR(1, "size", T_INT32, C_PARAMETER, V_FIXED, Data, size),
    SCALAR(2, "leak", T_INT32, C_PARAMETER, V_FIXED, Data, leak),
    SCALAR(3, "double_free", T_BOOLEAN, C_PARAMETER, V_FIXED, Data, double_free),
    SCALAR(4, "zeros", T_FLOAT64, C_OUTPUT, V_DISCRETE, Data, zeros),
    SCALAR(5, "u", T_FLOAT64, C_INPUT, V_CONTINUOUS, Data, u),
    SCALAR(6, "y", T_FLOAT64, C_OUTPUT, V_CONTINUOUS, Data, y),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) {
    D(inst)->blocks = 4;
    D(inst)->size = 100;
}

static void calculate(Instance *inst) { D(inst)->y = D(inst)->u + D(inst)->zeros; }

static Status exit_initialization(Instance *inst, Events *e) {
    (void)e;
    Data *d = D(inst);
    d->block = instance_alloc(inst, MAX_BLOCKS * sizeof(double *));
    double sum = 0.0;
    for (int32_t i = 0; i < d->blocks; i++) {
        d->block[i] = instance_alloc(inst, (size_t)d->size * sizeof(double));
        d->allocated++;
        for (int32_t k = 0; k < d->size; k++) {
            sum += fabs(d->block[i][k]);
        }
    }
    d->zeros = sum;
    return OK;
}

static void release(Instance *inst) {
    Data *d = D(inst);
    if (!d->block) {
        return;
    }
    for (int32_t i = 0; i < d->allocated - d->leak; i++) {
        instance_free(inst, d->block[i]);
    }
    if (d->double_free && d->allocated > 0) {
        instance_free(inst, d->block[0]);
    }
    instance_free(inst, d->block);
    d->block = NULL;
    d->allocated = 0;
}

static const char *check(Instance *inst, const Variable *v, const void *value, char *why,
                         size_t n) {
    (void)inst;
    int32_t x = v->type == T_INT32 ? *(const int32_t *)value : 0;
    if (v->vr == 0 && (x < 0 || x > MAX_BLOCKS)) {
        snprintf(why, n, "blocks must be 0 to %d, not %d", MAX_BLOCKS, (int)x);
        return why;
    }
    if (v->vr == 1 && x <= 0) {
        snprintf(why, n, "size must be > 0, not %d", (int)x);
        return why;
    }
    return NULL;
}

const Model MODEL = {
    .identifier = "Allocator",
    .token = "{5a0c3e9d-2b71-4f68-8d4e-c19a7b6f3e20}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .uses_memory_callbacks = true,
    .start = start,
    .calculate = calculate,
    .exit_initialization = exit_initialization,
    .check = check,
    .release = release,
};
