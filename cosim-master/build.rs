//! Compiles the C shim that receives the FMUs' variadic log calls.
fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new()
        .file("c/logger.c")
        .warnings(true)
        .compile("cosim_master_logger");
}
