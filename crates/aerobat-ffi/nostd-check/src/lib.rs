//! aerobat's C ABI (`aerobat-ffi`, header `../include/aerobat.h`) as a `#![no_std]` static
//! library: aerobat-ffi, aerobat-control, aerobat-core and aerobat-so3 without their `std`
//! feature, nalgebra without std (libm for the math), aerobat-ffi's own panic handler. Built
//! with the release profile below (opt-level 3, panic = abort, fat LTO) it is what a flight
//! controller links (docs/embedded.md). `cargo xtask nostd` (a step of `cargo xtask verify`)
//! links it into `check.c` with the system C compiler and runs it — a std anywhere in the graph
//! fails that build (std brings a second panic handler) — and, with the `panic-unreachable`
//! feature, links `check_evaluate.c` to prove that no panic is reachable from evaluation.

#![no_std]

// Linked for its `#[no_mangle]` C functions, which the static library exports.
extern crate aerobat_ffi;
