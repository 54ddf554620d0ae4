//! The host's logging callback, FMI 2 (variadic, always called with `"%s"`) or FMI 3.

use std::ffi::{CString, c_int, c_void};

pub use fmi_abi::fmi2::Fmi2Logger;
pub use fmi_abi::fmi3::Fmi3Logger;

/// Where log messages go.
#[derive(Debug, Clone, Copy)]
pub enum Logger {
    /// The host gave no callback.
    None,
    /// An FMI 2 host.
    Fmi2 {
        /// The callback.
        callback: Fmi2Logger,
        /// The host's component environment.
        environment: *mut c_void,
    },
    /// An FMI 3 host.
    Fmi3 {
        /// The callback.
        callback: Fmi3Logger,
        /// The host's instance environment.
        environment: *mut c_void,
    },
}

/// A C string from Rust text, with interior NULs replaced.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{fffd}")).unwrap_or_default()
}

impl Logger {
    /// Passes one message to the host.
    pub fn log(&self, instance_name: &CString, status: c_int, category: &str, message: &str) {
        let category = c_string(category);
        match *self {
            Logger::None => {}
            Logger::Fmi2 {
                callback,
                environment,
            } => {
                // FMI 2 reserves `#` for variable references: a literal one is written `##`.
                let message = c_string(&message.replace('#', "##"));
                // SAFETY: the host gave this callback for this instance; every pointer is a
                // valid NUL-terminated string that outlives the call, and the format "%s"
                // consumes exactly the one string argument passed.
                unsafe {
                    callback(
                        environment,
                        instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Logger::Fmi3 {
                callback,
                environment,
            } => {
                let message = c_string(message);
                // SAFETY: the host gave this callback for this instance; both strings are valid
                // and NUL-terminated for the duration of the call.
                unsafe { callback(environment, status, category.as_ptr(), message.as_ptr()) };
            }
        }
    }
}
