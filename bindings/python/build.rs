//! Builds the FMU's shared library (the root crate's cdylib, release, with the root's Cargo.lock)
//! so that the extension can package FMUs without a checkout: the library is embedded in it.
use std::path::PathBuf;
use std::process::Command;

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = here
        .join("../..")
        .canonicalize()
        .expect("the binding sits in the repo");
    for p in [
        "src",
        "build.rs",
        "Cargo.toml",
        "Cargo.lock",
        "modelDescription",
    ] {
        println!("cargo:rerun-if-changed={}", root.join(p).display());
    }
    // The root's own target folder: the library scripts/ build is reused, not built twice.
    let target = root.join("target");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release", "--lib", "--locked", "--quiet"])
        .arg("--manifest-path")
        .arg(root.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .current_dir(&root);
    // What the outer build sets for this script is not the root build's business: flags or a
    // target of the extension's build would make it rebuild everything (and differ from the CLI's).
    for (k, _) in std::env::vars() {
        let outer = k.starts_with("CARGO_CFG_")
            || k.starts_with("CARGO_FEATURE_")
            || k.starts_with("CARGO_PKG_")
            || matches!(
                k.as_str(),
                "CARGO_ENCODED_RUSTFLAGS"
                    | "RUSTFLAGS"
                    | "CARGO_TARGET_DIR"
                    | "CARGO_BUILD_TARGET"
                    | "CARGO_MANIFEST_DIR"
                    | "CARGO_MANIFEST_PATH"
                    | "CARGO_MANIFEST_LINKS"
                    | "CARGO_PRIMARY_PACKAGE"
                    | "OUT_DIR"
                    | "TARGET"
                    | "HOST"
                    | "PROFILE"
                    | "OPT_LEVEL"
                    | "DEBUG"
                    | "NUM_JOBS"
                    | "RUSTC_WRAPPER"
                    | "RUSTC_WORKSPACE_WRAPPER"
                    | "PYO3_BUILD_EXTENSION_MODULE"
            );
        if outer {
            cmd.env_remove(k);
        }
    }
    let status = cmd.status().expect("cargo runs");
    assert!(status.success(), "building the FMU library failed");
    let lib = target.join("release").join(if cfg!(target_os = "macos") {
        "libhydrowave.dylib"
    } else if cfg!(windows) {
        "hydrowave.dll"
    } else {
        "libhydrowave.so"
    });
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it")).join("fmu_library");
    std::fs::copy(&lib, &out).expect("the built library is there");
    println!("cargo:rerun-if-changed={}", lib.display());
}
