//! The FMU's shared library, loaded with libloading, with every function of its FMI version
//! resolved up front: a missing symbol is named in the error before anything runs.

use super::ImportError;
use fmi_abi::fmi2::types as t2;
use fmi_abi::fmi3::types as t3;
use libloading::Library;
use std::path::{Path, PathBuf};

/// Declares a table of functions and its loader from (field, symbol, type) triples.
macro_rules! function_table {
    ($(#[$meta:meta])* $name:ident { $($field:ident: $symbol:literal => $ty:ty,)* }) => {
        $(#[$meta])*
        #[allow(missing_docs)]
        #[derive(Clone, Copy)]
        pub struct $name { $(pub $field: $ty,)* }

        impl $name {
            /// Resolves every function, naming the first one that is missing.
            /// `archive` is the `.fmu` and `entry` the binary's path inside it, for the error.
            pub fn load(library: &Library, archive: &Path, entry: &str) -> Result<Self, ImportError> {
                Ok($name { $(
                    // SAFETY: the symbol is looked up with the standard's function type for
                    // that name; the Library outlives the table (both are kept by the Fmu).
                    $field: *unsafe { library.get::<$ty>(concat!($symbol, "\0").as_bytes()) }
                        .map_err(|_| ImportError::MissingSymbol {
                            path: archive.to_owned(),
                            entry: entry.to_owned(),
                            symbol: $symbol,
                        })?,
                )* })
            }
        }
    };
}

function_table! {
    /// The FMI 2.0 functions common to both interfaces.
    Fmi2Functions {
        get_types_platform: "fmi2GetTypesPlatform" => t2::fmi2GetTypesPlatformTYPE,
        get_version: "fmi2GetVersion" => t2::fmi2GetVersionTYPE,
        set_debug_logging: "fmi2SetDebugLogging" => t2::fmi2SetDebugLoggingTYPE,
        instantiate: "fmi2Instantiate" => t2::fmi2InstantiateTYPE,
        free_instance: "fmi2FreeInstance" => t2::fmi2FreeInstanceTYPE,
        setup_experiment: "fmi2SetupExperiment" => t2::fmi2SetupExperimentTYPE,
        enter_initialization_mode: "fmi2EnterInitializationMode" => t2::fmi2ComponentOnlyTYPE,
        exit_initialization_mode: "fmi2ExitInitializationMode" => t2::fmi2ComponentOnlyTYPE,
        terminate: "fmi2Terminate" => t2::fmi2ComponentOnlyTYPE,
        reset: "fmi2Reset" => t2::fmi2ComponentOnlyTYPE,
        get_real: "fmi2GetReal" => t2::fmi2GetRealTYPE,
        get_integer: "fmi2GetInteger" => t2::fmi2GetIntegerTYPE,
        get_boolean: "fmi2GetBoolean" => t2::fmi2GetBooleanTYPE,
        get_string: "fmi2GetString" => t2::fmi2GetStringTYPE,
        set_real: "fmi2SetReal" => t2::fmi2SetRealTYPE,
        set_integer: "fmi2SetInteger" => t2::fmi2SetIntegerTYPE,
        set_boolean: "fmi2SetBoolean" => t2::fmi2SetBooleanTYPE,
        set_string: "fmi2SetString" => t2::fmi2SetStringTYPE,
        get_fmu_state: "fmi2GetFMUstate" => t2::fmi2GetFMUstateTYPE,
        set_fmu_state: "fmi2SetFMUstate" => t2::fmi2SetFMUstateTYPE,
        free_fmu_state: "fmi2FreeFMUstate" => t2::fmi2FreeFMUstateTYPE,
        serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => t2::fmi2SerializedFMUstateSizeTYPE,
        serialize_fmu_state: "fmi2SerializeFMUstate" => t2::fmi2SerializeFMUstateTYPE,
        deserialize_fmu_state: "fmi2DeSerializeFMUstate" => t2::fmi2DeSerializeFMUstateTYPE,
        get_directional_derivative: "fmi2GetDirectionalDerivative" => t2::fmi2GetDirectionalDerivativeTYPE,
    }
}

function_table! {
    /// The FMI 2.0 co-simulation functions.
    Fmi2CsFunctions {
        set_real_input_derivatives: "fmi2SetRealInputDerivatives" => t2::fmi2SetRealInputDerivativesTYPE,
        get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => t2::fmi2GetRealOutputDerivativesTYPE,
        do_step: "fmi2DoStep" => t2::fmi2DoStepTYPE,
        cancel_step: "fmi2CancelStep" => t2::fmi2ComponentOnlyTYPE,
        get_status: "fmi2GetStatus" => t2::fmi2GetStatusTYPE,
        get_real_status: "fmi2GetRealStatus" => t2::fmi2GetRealStatusTYPE,
        get_integer_status: "fmi2GetIntegerStatus" => t2::fmi2GetIntegerStatusTYPE,
        get_boolean_status: "fmi2GetBooleanStatus" => t2::fmi2GetBooleanStatusTYPE,
        get_string_status: "fmi2GetStringStatus" => t2::fmi2GetStringStatusTYPE,
    }
}

function_table! {
    /// The FMI 2.0 model-exchange functions.
    Fmi2MeFunctions {
        enter_event_mode: "fmi2EnterEventMode" => t2::fmi2ComponentOnlyTYPE,
        new_discrete_states: "fmi2NewDiscreteStates" => t2::fmi2NewDiscreteStatesTYPE,
        enter_continuous_time_mode: "fmi2EnterContinuousTimeMode" => t2::fmi2ComponentOnlyTYPE,
        completed_integrator_step: "fmi2CompletedIntegratorStep" => t2::fmi2CompletedIntegratorStepTYPE,
        set_time: "fmi2SetTime" => t2::fmi2SetTimeTYPE,
        set_continuous_states: "fmi2SetContinuousStates" => t2::fmi2SetContinuousStatesTYPE,
        get_derivatives: "fmi2GetDerivatives" => t2::fmi2GetRealArrayTYPE,
        get_event_indicators: "fmi2GetEventIndicators" => t2::fmi2GetRealArrayTYPE,
        get_continuous_states: "fmi2GetContinuousStates" => t2::fmi2GetRealArrayTYPE,
        get_nominals_of_continuous_states: "fmi2GetNominalsOfContinuousStates" => t2::fmi2GetRealArrayTYPE,
    }
}

function_table! {
    /// The FMI 3.0 functions common to every interface.
    Fmi3Functions {
        get_version: "fmi3GetVersion" => t3::fmi3GetVersionTYPE,
        set_debug_logging: "fmi3SetDebugLogging" => t3::fmi3SetDebugLoggingTYPE,
        free_instance: "fmi3FreeInstance" => t3::fmi3FreeInstanceTYPE,
        enter_initialization_mode: "fmi3EnterInitializationMode" => t3::fmi3EnterInitializationModeTYPE,
        exit_initialization_mode: "fmi3ExitInitializationMode" => t3::fmi3InstanceOnlyTYPE,
        enter_event_mode: "fmi3EnterEventMode" => t3::fmi3InstanceOnlyTYPE,
        terminate: "fmi3Terminate" => t3::fmi3InstanceOnlyTYPE,
        reset: "fmi3Reset" => t3::fmi3InstanceOnlyTYPE,
        get_float32: "fmi3GetFloat32" => t3::fmi3GetTYPE<f32>,
        get_float64: "fmi3GetFloat64" => t3::fmi3GetTYPE<f64>,
        get_int8: "fmi3GetInt8" => t3::fmi3GetTYPE<i8>,
        get_uint8: "fmi3GetUInt8" => t3::fmi3GetTYPE<u8>,
        get_int16: "fmi3GetInt16" => t3::fmi3GetTYPE<i16>,
        get_uint16: "fmi3GetUInt16" => t3::fmi3GetTYPE<u16>,
        get_int32: "fmi3GetInt32" => t3::fmi3GetTYPE<i32>,
        get_uint32: "fmi3GetUInt32" => t3::fmi3GetTYPE<u32>,
        get_int64: "fmi3GetInt64" => t3::fmi3GetTYPE<i64>,
        get_uint64: "fmi3GetUInt64" => t3::fmi3GetTYPE<u64>,
        get_boolean: "fmi3GetBoolean" => t3::fmi3GetTYPE<bool>,
        get_string: "fmi3GetString" => t3::fmi3GetTYPE<fmi_abi::fmi3::fmi3String>,
        get_binary: "fmi3GetBinary" => t3::fmi3GetBinaryTYPE,
        set_float32: "fmi3SetFloat32" => t3::fmi3SetTYPE<f32>,
        set_float64: "fmi3SetFloat64" => t3::fmi3SetTYPE<f64>,
        set_int8: "fmi3SetInt8" => t3::fmi3SetTYPE<i8>,
        set_uint8: "fmi3SetUInt8" => t3::fmi3SetTYPE<u8>,
        set_int16: "fmi3SetInt16" => t3::fmi3SetTYPE<i16>,
        set_uint16: "fmi3SetUInt16" => t3::fmi3SetTYPE<u16>,
        set_int32: "fmi3SetInt32" => t3::fmi3SetTYPE<i32>,
        set_uint32: "fmi3SetUInt32" => t3::fmi3SetTYPE<u32>,
        set_int64: "fmi3SetInt64" => t3::fmi3SetTYPE<i64>,
        set_uint64: "fmi3SetUInt64" => t3::fmi3SetTYPE<u64>,
        set_boolean: "fmi3SetBoolean" => t3::fmi3SetTYPE<bool>,
        set_string: "fmi3SetString" => t3::fmi3SetTYPE<fmi_abi::fmi3::fmi3String>,
        set_binary: "fmi3SetBinary" => t3::fmi3SetBinaryTYPE,
        enter_configuration_mode: "fmi3EnterConfigurationMode" => t3::fmi3InstanceOnlyTYPE,
        exit_configuration_mode: "fmi3ExitConfigurationMode" => t3::fmi3InstanceOnlyTYPE,
        update_discrete_states: "fmi3UpdateDiscreteStates" => t3::fmi3UpdateDiscreteStatesTYPE,
        get_fmu_state: "fmi3GetFMUState" => t3::fmi3GetFMUStateTYPE,
        set_fmu_state: "fmi3SetFMUState" => t3::fmi3SetFMUStateTYPE,
        free_fmu_state: "fmi3FreeFMUState" => t3::fmi3FreeFMUStateTYPE,
        serialized_fmu_state_size: "fmi3SerializedFMUStateSize" => t3::fmi3SerializedFMUStateSizeTYPE,
        serialize_fmu_state: "fmi3SerializeFMUState" => t3::fmi3SerializeFMUStateTYPE,
        deserialize_fmu_state: "fmi3DeserializeFMUState" => t3::fmi3DeserializeFMUStateTYPE,
    }
}

function_table! {
    /// The FMI 3.0 co-simulation functions.
    Fmi3CsFunctions {
        instantiate_co_simulation: "fmi3InstantiateCoSimulation" => t3::fmi3InstantiateCoSimulationTYPE,
        enter_step_mode: "fmi3EnterStepMode" => t3::fmi3InstanceOnlyTYPE,
        do_step: "fmi3DoStep" => t3::fmi3DoStepTYPE,
    }
}

function_table! {
    /// The FMI 3.0 model-exchange functions.
    Fmi3MeFunctions {
        instantiate_model_exchange: "fmi3InstantiateModelExchange" => t3::fmi3InstantiateModelExchangeTYPE,
        enter_continuous_time_mode: "fmi3EnterContinuousTimeMode" => t3::fmi3InstanceOnlyTYPE,
        completed_integrator_step: "fmi3CompletedIntegratorStep" => t3::fmi3CompletedIntegratorStepTYPE,
        set_time: "fmi3SetTime" => t3::fmi3SetTimeTYPE,
        set_continuous_states: "fmi3SetContinuousStates" => t3::fmi3SetContinuousStatesTYPE,
        get_continuous_state_derivatives: "fmi3GetContinuousStateDerivatives" => t3::fmi3GetFloat64ArrayTYPE,
        get_event_indicators: "fmi3GetEventIndicators" => t3::fmi3GetFloat64ArrayTYPE,
        get_continuous_states: "fmi3GetContinuousStates" => t3::fmi3GetFloat64ArrayTYPE,
        get_nominals_of_continuous_states: "fmi3GetNominalsOfContinuousStates" => t3::fmi3GetFloat64ArrayTYPE,
        get_number_of_event_indicators: "fmi3GetNumberOfEventIndicators" => t3::fmi3GetCountTYPE,
        get_number_of_continuous_states: "fmi3GetNumberOfContinuousStates" => t3::fmi3GetCountTYPE,
    }
}

/// The platform folder of an FMI version on this machine.
pub fn platform_folder(fmi3: bool) -> &'static str {
    if fmi3 { "x86_64-linux" } else { "linux64" }
}

/// The path of the binary inside an unpacked FMU, or an error listing what is there instead.
pub fn find(root: &Path, model_identifier: &str, fmi3: bool) -> Result<PathBuf, ImportError> {
    let folder = platform_folder(fmi3);
    let path = root
        .join("binaries")
        .join(folder)
        .join(format!("{model_identifier}.so"));
    if path.is_file() {
        return Ok(path);
    }
    let present: Vec<String> = std::fs::read_dir(root.join("binaries"))
        .map(|dirs| {
            dirs.filter_map(|d| d.ok())
                .map(|d| d.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    Err(ImportError::NoBinary {
        path: PathBuf::new(),
        expected: format!("binaries/{folder}/{model_identifier}.so"),
        present: if present.is_empty() {
            "no binaries folder".into()
        } else {
            format!("binaries/ has {}", present.join(", "))
        },
    })
}
