//! Gives the shared library the versioned name the loader asks for, from the package version:
//! before 1.0 a minor version may break the ABI (include/decayfab.h, "ABI policy"), so programs
//! linked against 0.1 ask for the 0.1 library and never pick up an incompatible 0.2.
//!
//! - Linux (ELF): SONAME `libdecayfab.so.<major>.<minor>`.
//! - macOS (Mach-O): install name `@rpath/libdecayfab.<major>.<minor>.dylib`; a program finds it
//!   through its own rpath (a plugin bundle's Frameworks folder, `-Wl,-rpath,...`).
//! - Windows: a DLL has no internal name the loader uses; the release renames cargo's
//!   `decayfab.dll` to `decayfab-<major>.<minor>.dll` and makes its import library from
//!   `packaging/gen_def.py` (docs/release.md), so nothing is set here.
//!
//! `scripts/install` installs the matching files and links.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").expect("cargo sets CARGO_PKG_VERSION_MAJOR");
    let minor = std::env::var("CARGO_PKG_VERSION_MINOR").expect("cargo sets CARGO_PKG_VERSION_MINOR");
    match target_os.as_str() {
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly" => {
            println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libdecayfab.so.{major}.{minor}");
        }
        "macos" | "ios" => {
            println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,@rpath/libdecayfab.{major}.{minor}.dylib");
        }
        _ => {}
    }
}
