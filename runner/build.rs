//! Builds the C shim that receives FMI 2's variadic log calls for the importer.
fn main() {
    println!("cargo:rerun-if-changed=src/import/fmi2_logger.c");
    cc::Build::new()
        .file("src/import/fmi2_logger.c")
        .warnings(true)
        .compile("runner_fmi2_logger");
}
