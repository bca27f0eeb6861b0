//! Strip the shared library on Linux: the FMUs carry it once per unit, and
//! the debug line tables of every dependency would make it hundreds of MB.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--strip-all");
    }
}
