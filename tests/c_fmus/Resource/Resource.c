/* Resource: reads its output from a file in its resources folder, FMI 2.0 and FMI 3.0
 * co-simulation from this one file (a C test FMU on the harness).
 *
 * At fmi2ExitInitializationMode / fmi3ExitInitializationMode it opens `y.txt` in the folder
 * the importer passed (FMI 2: a file URI, percent-encoded; FMI 3: a path) and sets the
 * Integer/Int32 output `y` to the number in it; a missing or unreadable file is an error.
 *
 *   0 time  independent      1 y  output, discrete, calculated */
#include "../harness/model.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    double time_unused;
    int32_t y;
} Data;

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    SCALAR(1, "y", T_INT32, C_OUTPUT, V_DISCRETE, Data, y),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) { (void)inst; }

static Status exit_initialization(Instance *inst, Events *e) {
    (void)e;
    const char *folder = instance_resources(inst);
    char path[4200];
    snprintf(path, sizeof path, "%sy.txt", folder ? folder : "");
    FILE *file = folder ? fopen(path, "r") : NULL;
    int value = 0;
    int read = file ? fscanf(file, "%d", &value) : 0;
    if (file) {
        fclose(file);
    }
    if (read != 1) {
        log_message(inst, Error, "logStatusError", "cannot read a number from %s", path);
        return Error;
    }
    D(inst)->y = value;
    return OK;
}

const Model MODEL = {
    .identifier = "Resource",
    .token = "{7e8f9a0b-1c2d-4e3f-8a4b-5c6d7e8f9a0b}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .exit_initialization = exit_initialization,
};
