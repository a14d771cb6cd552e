//! aerobat: quadrotor trajectory tracking on SO(3) with the moving-frame controllers of Konz &
//! Rudolph — one dependency for the whole workspace, and the library behind the `aerobat` CLI.
//!
//! The workspace's crates are re-exported under short names — [`so3`] (SO(3) geometry and the
//! tilt–twist decomposition), [`flat`] (trajectories and the flatness map), [`control`] (the
//! moving-frame feedbacks and gain design), [`plant`] (the quadrotor model) and [`sim`]
//! (closed-loop simulation) — and the vocabulary types of `aerobat-core` (e.g.
//! [`RigidBodyState`], [`ReferenceSample`], [`Wrench`], the [`Plant`] and [`Controller`] traits)
//! at the top level. The CLI's own layers are public too: [`scenario`] (the crate
//! `aerobat-scenario`: scenario files, the built-in scenarios, building and running a scenario
//! ([`run`]), summaries and campaign runs), [`output`] (trace CSV, summary JSON, tables),
//! [`plot`] (SVG figures), and the 3-D pictures: [`view`] (the scene and its camera), [`pose`] (`pose.svg`, the paper's Fig. 4) and
//! [`replay`] (`replay.html`, the animated page), behind the default `cli` feature: with
//! `default-features = false` the crate is the re-exports alone and builds none of the CLI's
//! dependencies (aerobat-scenario, clap, plotters, toml, csv, indicatif, anyhow, serde).
//!
//! # Example
//! ```
//! # #[cfg(feature = "cli")] {
//! use aerobat::scenario::Scenario;
//! let paper = Scenario::resolve("paper")?;
//! assert_eq!(paper.initial_error.position.x, 1.0);
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

/// nalgebra, re-exported: the vector and matrix types of every crate's API are this version's.
#[doc(no_inline)]
pub use nalgebra;

pub use aerobat_control as control;
pub use aerobat_core::{
    Actuation, ControlError, ControlOutput, Controller, Diagnostics, FiniteCheck, ParamError,
    Plant, Reference, ReferenceError, ReferenceOrder, ReferenceSample, RigidBodyParams,
    RigidBodyState, RigidBodyTangent, STANDARD_GRAVITY, Singularity, State, Tangent, Wrench,
    standard_gravity,
};
pub use aerobat_flat as flat;
pub use aerobat_plant as plant;
pub use aerobat_sim as sim;
pub use aerobat_so3 as so3;

#[cfg(feature = "cli")]
pub mod commands;
#[cfg(feature = "cli")]
pub mod output;
#[cfg(feature = "cli")]
pub mod plot;
#[cfg(feature = "cli")]
pub mod pose;
#[cfg(feature = "cli")]
pub mod replay;
/// The scenario library (schema, built-ins, running, summaries, campaign runs), re-exported
/// at the CLI's old paths: `aerobat::scenario` is the crate `aerobat_scenario`.
#[cfg(feature = "cli")]
#[doc(inline)]
pub use aerobat_scenario as scenario;
#[cfg(feature = "cli")]
#[doc(no_inline)]
pub use aerobat_scenario::run;
#[cfg(feature = "cli")]
pub mod view;

/// The README's code blocks, compiled and run as doc tests (its library section is
/// `examples/plan_and_fly.rs`, which `tests/readme.rs` checks word for word).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
