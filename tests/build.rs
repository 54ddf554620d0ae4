//! Builds the C shim that receives FMI 2's variadic log calls, and the C test FMUs of
//! `c_fmus/` as shared libraries in `OUT_DIR` (their paths reach `src/fixtures.rs` as
//! `AIRMOTOR_C_FMU_*` environment variables at compile time). Each test FMU is its model file
//! `c_fmus/<Model>/<Model>.c` linked with the harness (`c_fmus/harness/harness.c`) and the
//! glue of its FMI version (`c_fmus/harness/fmi2.c` or `fmi3.c`).

use std::path::{Path, PathBuf};

/// One shared library to build: its environment variable, file name in `OUT_DIR`, model,
/// FMI version and extra flags.
struct Library {
    env: &'static str,
    file: &'static str,
    model: &'static str,
    fmi: u8,
    defines: &'static [&'static str],
}

const LIBRARIES: &[Library] = &[
    Library {
        env: "AIRMOTOR_C_FMU_COUNTER",
        file: "Counter.so",
        model: "Counter",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_COUNTER_NO_GET_STRING_STATUS",
        file: "Counter-no-fmi2GetStringStatus.so",
        model: "Counter",
        fmi: 2,
        defines: &["-DOMIT_FMI2_GET_STRING_STATUS"],
    },
    Library {
        env: "AIRMOTOR_C_FMU_INTEGRATOR",
        file: "Integrator.so",
        model: "Integrator",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_TRIVIAL",
        file: "Trivial.so",
        model: "Trivial",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_ALLOCATOR",
        file: "Allocator.so",
        model: "Allocator",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_FEEDTHROUGH",
        file: "Feedthrough.so",
        model: "Feedthrough",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_MATRIX",
        file: "Matrix.so",
        model: "Matrix",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_BOUNCINGBALL2",
        file: "BouncingBall2.so",
        model: "BouncingBall",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_BOUNCINGBALL3",
        file: "BouncingBall3.so",
        model: "BouncingBall",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_VANDERPOL2",
        file: "VanDerPol2.so",
        model: "VanDerPol",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_VANDERPOL3",
        file: "VanDerPol3.so",
        model: "VanDerPol",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_STAIR2",
        file: "Stair2.so",
        model: "Stair",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_STAIR3",
        file: "Stair3.so",
        model: "Stair",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_DAHLQUIST2",
        file: "Dahlquist2.so",
        model: "Dahlquist",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_DAHLQUIST3",
        file: "Dahlquist3.so",
        model: "Dahlquist",
        fmi: 3,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_RESOURCE2",
        file: "Resource2.so",
        model: "Resource",
        fmi: 2,
        defines: &[],
    },
    Library {
        env: "AIRMOTOR_C_FMU_RESOURCE3",
        file: "Resource3.so",
        model: "Resource",
        fmi: 3,
        defines: &[],
    },
];

fn main() {
    println!("cargo:rerun-if-changed=src/fmi2_logger.c");
    cc::Build::new()
        .file("src/fmi2_logger.c")
        .warnings(true)
        .compile("fmi2_logger");

    // A folder: cargo rebuilds when anything below it changes.
    println!("cargo:rerun-if-changed=c_fmus");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let compiler = cc::Build::new().get_compiler();
    for lib in LIBRARIES {
        let target = out.join(lib.file);
        build_shared(&compiler, lib, &target);
        println!("cargo:rustc-env={}={}", lib.env, target.display());
    }
}

/// Compiles one FMU into a shared library; any compiler diagnostic becomes a cargo warning.
fn build_shared(compiler: &cc::Tool, lib: &Library, target: &Path) {
    let mut command = compiler.to_command();
    command
        // Link-time optimisation inlines the harness into the exports: an FMU's per-call cost
        // (what the Trivial benchmarks are about) stays close to a hand-written one's.
        .args(["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-O2", "-flto"])
        .args(["-shared", "-fPIC", "-fvisibility=hidden"])
        .args(lib.defines)
        .arg("-o")
        .arg(target)
        .arg(format!("c_fmus/{0}/{0}.c", lib.model))
        .arg("c_fmus/harness/harness.c")
        .arg(format!("c_fmus/harness/fmi{}.c", lib.fmi))
        .arg("-lm");
    let output = match command.output() {
        Ok(output) => output,
        Err(e) => panic!("running {command:?}: {e}"),
    };
    for line in String::from_utf8_lossy(&output.stderr).lines() {
        println!("cargo:warning={}: {line}", lib.file);
    }
    if !output.status.success() {
        panic!("{command:?} failed with {}", output.status);
    }
}
