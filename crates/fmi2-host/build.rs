//! Compiles the variadic logger shim (`csrc/logger_shim.c`): stable Rust cannot define a
//! C-variadic function, and the FMI 2.0 `fmi2CallbackLogger` is one.

fn main() {
    println!("cargo:rerun-if-changed=csrc/logger_shim.c");
    cc::Build::new()
        .file("csrc/logger_shim.c")
        .warnings(true)
        .compile("fmi2_host_logger_shim");
}
