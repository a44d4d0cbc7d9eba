//! Compiles the C shim that receives the FMUs' variadic log calls (stable Rust cannot define
//! a C variadic function).
fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new()
        .file("c/logger.c")
        .warnings(true)
        .compile("hostile_host_logger");
}
