/* Feedthrough: every FMI 3.0 type from input to output, FMI 3.0 co-simulation (a C test FMU
 * on the harness).
 *
 * Each <Type>_input (or _continuous_input / _discrete_input) is copied to its output when the
 * outputs are read (direct feedthrough): Float32, Float64, Int8 to UInt64, Boolean, String,
 * Binary, an enumeration (Int64 with declaredType) and a fixed-size Float64 array of 3. Two
 * Float64 parameters (fixed, tunable) are copied to outputs too. Value references are in
 * the table below and modelDescription.xml. */
#include "../harness/model.h"

#include <string.h>

typedef struct {
    double time_unused;
    float f32_ci, f32_co, f32_di, f32_do;
    double fixed, fixed_out, tunable, tunable_out;
    double f64_ci, f64_co, f64_di, f64_do;
    int8_t i8_i, i8_o;
    uint8_t u8_i, u8_o;
    int16_t i16_i, i16_o;
    uint16_t u16_i, u16_o;
    int32_t i32_i, i32_o;
    uint32_t u32_i, u32_o;
    int64_t i64_i, i64_o;
    uint64_t u64_i, u64_o;
    bool b_i, b_o;
    char *s_i, *s_o;
    Binary bin_i, bin_o;
    int64_t e_i, e_o;
    double a_i[3], a_o[3];
} Data;

#define IN C_INPUT
#define OUT C_OUTPUT

static const Variable VARIABLES[] = {
    SCALAR(0, "time", T_FLOAT64, C_INDEPENDENT, V_CONTINUOUS, Data, time_unused),
    SCALAR(1, "Float32_continuous_input", T_FLOAT32, IN, V_CONTINUOUS, Data, f32_ci),
    SCALAR(2, "Float32_continuous_output", T_FLOAT32, OUT, V_CONTINUOUS, Data, f32_co),
    SCALAR(3, "Float32_discrete_input", T_FLOAT32, IN, V_DISCRETE, Data, f32_di),
    SCALAR(4, "Float32_discrete_output", T_FLOAT32, OUT, V_DISCRETE, Data, f32_do),
    SCALAR(5, "Float64_fixed_parameter", T_FLOAT64, C_PARAMETER, V_FIXED, Data, fixed),
    SCALAR(6, "Float64_fixed_output", T_FLOAT64, OUT, V_FIXED, Data, fixed_out),
    SCALAR(7, "Float64_tunable_parameter", T_FLOAT64, C_PARAMETER, V_TUNABLE, Data, tunable),
    SCALAR(8, "Float64_tunable_output", T_FLOAT64, OUT, V_TUNABLE, Data, tunable_out),
    SCALAR(9, "Float64_continuous_input", T_FLOAT64, IN, V_CONTINUOUS, Data, f64_ci),
    SCALAR(10, "Float64_continuous_output", T_FLOAT64, OUT, V_CONTINUOUS, Data, f64_co),
    SCALAR(11, "Float64_discrete_input", T_FLOAT64, IN, V_DISCRETE, Data, f64_di),
    SCALAR(12, "Float64_discrete_output", T_FLOAT64, OUT, V_DISCRETE, Data, f64_do),
    SCALAR(13, "Int8_input", T_INT8, IN, V_DISCRETE, Data, i8_i),
    SCALAR(14, "Int8_output", T_INT8, OUT, V_DISCRETE, Data, i8_o),
    SCALAR(15, "UInt8_input", T_UINT8, IN, V_DISCRETE, Data, u8_i),
    SCALAR(16, "UInt8_output", T_UINT8, OUT, V_DISCRETE, Data, u8_o),
    SCALAR(17, "Int16_input", T_INT16, IN, V_DISCRETE, Data, i16_i),
    SCALAR(18, "Int16_output", T_INT16, OUT, V_DISCRETE, Data, i16_o),
    SCALAR(19, "UInt16_input", T_UINT16, IN, V_DISCRETE, Data, u16_i),
    SCALAR(20, "UInt16_output", T_UINT16, OUT, V_DISCRETE, Data, u16_o),
    SCALAR(21, "Int32_input", T_INT32, IN, V_DISCRETE, Data, i32_i),
    SCALAR(22, "Int32_output", T_INT32, OUT, V_DISCRETE, Data, i32_o),
    SCALAR(23, "UInt32_input", T_UINT32, IN, V_DISCRETE, Data, u32_i),
    SCALAR(24, "UInt32_output", T_UINT32, OUT, V_DISCRETE, Data, u32_o),
    SCALAR(25, "Int64_input", T_INT64, IN, V_DISCRETE, Data, i64_i),
    SCALAR(26, "Int64_output", T_INT64, OUT, V_DISCRETE, Data, i64_o),
    SCALAR(27, "UInt64_input", T_UINT64, IN, V_DISCRETE, Data, u64_i),
    SCALAR(28, "UInt64_output", T_UINT64, OUT, V_DISCRETE, Data, u64_o),
    SCALAR(29, "Boolean_input", T_BOOLEAN, IN, V_DISCRETE, Data, b_i),
    SCALAR(30, "Boolean_output", T_BOOLEAN, OUT, V_DISCRETE, Data, b_o),
    SCALAR(31, "String_input", T_STRING, IN, V_DISCRETE, Data, s_i),
    SCALAR(32, "String_output", T_STRING, OUT, V_DISCRETE, Data, s_o),
    SCALAR(33, "Binary_input", T_BINARY, IN, V_DISCRETE, Data, bin_i),
    SCALAR(34, "Binary_output", T_BINARY, OUT, V_DISCRETE, Data, bin_o),
    SCALAR(35, "Enumeration_input", T_INT64, IN, V_DISCRETE, Data, e_i),
    SCALAR(36, "Enumeration_output", T_INT64, OUT, V_DISCRETE, Data, e_o),
    ARRAY(37, "Float64_array_input", T_FLOAT64, IN, V_CONTINUOUS, Data, a_i, 3, NO_VR, 1, NO_VR, 3),
    ARRAY(38, "Float64_array_output", T_FLOAT64, OUT, V_CONTINUOUS, Data, a_o, 3, NO_VR, 1, NO_VR, 3),
};

static const char *const CATEGORIES[] = {"logStatusError"};

static void start(Instance *inst) {
    Data *d = D(inst);
    set_string(inst, &d->s_i, "");
    static const uint8_t foo[] = {0x66, 0x6f, 0x6f};
    set_binary(inst, &d->bin_i, foo, sizeof foo);
    d->e_i = 1;
}

static void calculate(Instance *inst) {
    Data *d = D(inst);
    d->f32_co = d->f32_ci;
    d->f32_do = d->f32_di;
    d->fixed_out = d->fixed;
    d->tunable_out = d->tunable;
    d->f64_co = d->f64_ci;
    d->f64_do = d->f64_di;
    d->i8_o = d->i8_i;
    d->u8_o = d->u8_i;
    d->i16_o = d->i16_i;
    d->u16_o = d->u16_i;
    d->i32_o = d->i32_i;
    d->u32_o = d->u32_i;
    d->i64_o = d->i64_i;
    d->u64_o = d->u64_i;
    d->b_o = d->b_i;
    if (!d->s_o || strcmp(d->s_o, d->s_i ? d->s_i : "") != 0) {
        set_string(inst, &d->s_o, d->s_i ? d->s_i : "");
    }
    if (d->bin_o.size != d->bin_i.size ||
        (d->bin_i.size && memcmp(d->bin_o.data, d->bin_i.data, d->bin_i.size) != 0)) {
        set_binary(inst, &d->bin_o, d->bin_i.data, d->bin_i.size);
    }
    d->e_o = d->e_i;
    memcpy(d->a_o, d->a_i, sizeof d->a_o);
}

const Model MODEL = {
    .identifier = "Feedthrough",
    .token = "{8e1f5a2c-3b6d-4c7e-9f80-a1b2c3d4e5f6}",
    .interfaces = CAN_CS,
    .data_size = sizeof(Data),
    MODEL_TABLES,
    .start = start,
    .calculate = calculate,
};
