//! The `no_std` proof of `cargo xtask verify`: builds `crates/aerobat-ffi/nostd-check` (the C
//! ABI of aerobat-ffi as a `#![no_std]` static library over aerobat-so3, aerobat-core and
//! aerobat-control without their `std` feature, with aerobat-ffi's own panic handler; release
//! profile, opt-level 3, panic = abort, fat LTO), links it into its C program `check.c` with the
//! system C compiler (`$CC`, default `cc`) and runs it. A std anywhere in the library's
//! dependency graph fails the build (std brings a second panic handler); the program fails if a
//! law misbehaves. Then it rebuilds the library with `panic-unreachable` (the panic handler
//! calls an undefined symbol) and links `check_evaluate.c`, which calls every per-period
//! function, with `-Wl,--gc-sections`: the link fails if a panic is reachable from them.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The check crate, relative to the workspace root.
pub const CRATE_DIR: &str = "crates/aerobat-ffi/nostd-check";

/// Builds the `no_std` static library and links and runs its C program.
pub fn check(root: &Path) -> Result<(), String> {
    let crate_dir = root.join(CRATE_DIR);
    let target_dir = root.join("target").join("nostd-check");
    let include = format!("-I{}", root.join("crates/aerobat-ffi/include").display());
    let library = build_staticlib(&crate_dir, &target_dir, &[])?;
    let program = target_dir.join("nostd-check");
    link_c(
        &[crate_dir.join("check.c")],
        &[library.as_path()],
        &program,
        &[&include],
        &[],
    )?;
    run(&program)?;
    let library = build_staticlib(
        &crate_dir,
        &target_dir,
        &["--features", "panic-unreachable"],
    )?;
    let program = target_dir.join("nostd-check-evaluate");
    link_c(
        &[crate_dir.join("check_evaluate.c")],
        &[library.as_path()],
        &program,
        &[&include, "-Wl,--gc-sections"],
        &[],
    )
    .map_err(|e| {
        format!("{e}: a panic is reachable from a per-period function (`aerobat_panic_is_reachable` above)")
    })?;
    run(&program)
}

/// `cargo build --release --locked` of the static library at `crate_dir` into `target_dir`;
/// returns the path of the `.a`.
pub fn build_staticlib(
    crate_dir: &Path,
    target_dir: &Path,
    extra_args: &[&str],
) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let manifest = crate_dir.join("Cargo.toml");
    let status = Command::new(cargo)
        .arg("build")
        .arg("--release")
        .arg("--locked")
        .arg("--manifest-path")
        .arg(&manifest)
        .arg("--target-dir")
        .arg(target_dir)
        .args(extra_args)
        .status()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    if !status.success() {
        return Err(format!(
            "`cargo build --release --manifest-path {}` failed ({status})",
            manifest.display()
        ));
    }
    let name = package_lib_name(&manifest)?;
    Ok(target_dir.join("release").join(format!("lib{name}.a")))
}

/// The library file stem of the package at `manifest` (its name with `-` as `_`).
fn package_lib_name(manifest: &Path) -> Result<String, String> {
    let text = std::fs::read_to_string(manifest)
        .map_err(|e| format!("cannot read {}: {e}", manifest.display()))?;
    text.lines()
        .find_map(|l| {
            let rest = l
                .trim()
                .strip_prefix("name")?
                .trim_start()
                .strip_prefix('=')?;
            Some(rest.trim().trim_matches('"').replace('-', "_"))
        })
        .ok_or_else(|| format!("{}: no package name", manifest.display()))
}

/// Compiles and links `sources` with `libraries` into `output` with the system C compiler.
/// `extra_args` come before the sources (include paths, linker options), `link_args` after the
/// libraries (system libraries they need).
pub fn link_c(
    sources: &[PathBuf],
    libraries: &[&Path],
    output: &Path,
    extra_args: &[&str],
    link_args: &[&str],
) -> Result<(), String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let status = Command::new(&cc)
        .args(["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"])
        .args(extra_args)
        .args(sources)
        .args(libraries)
        .args(link_args)
        .arg("-o")
        .arg(output)
        .status()
        .map_err(|e| format!("cannot run the C compiler `{cc}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "`{cc}` failed to build {} ({status})",
            output.display()
        ))
    }
}

/// Runs `program`, failing on a non-zero exit.
pub fn run(program: &Path) -> Result<(), String> {
    let status = Command::new(program)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", program.display()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{} failed ({status})", program.display()))
    }
}
