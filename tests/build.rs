//! Builds the C shim that receives FMI 2's variadic log calls.
fn main() {
    println!("cargo:rerun-if-changed=src/fmi2_logger.c");
    cc::Build::new()
        .file("src/fmi2_logger.c")
        .warnings(true)
        .compile("fmi2_logger");
}
