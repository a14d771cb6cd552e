//! aerobat: quadrotor trajectory tracking on SO(3) with the moving-frame controllers of Konz &
//! Rudolph — one dependency for the whole workspace, and the library behind the `aerobat` CLI.
//!
//! The workspace's crates are re-exported under short names — [`so3`] (SO(3) geometry and the
//! tilt–twist decomposition), [`flat`] (trajectories and the flatness map), [`control`] (the
//! moving-frame feedbacks and gain design), [`plant`] (the quadrotor model) and [`sim`]
//! (closed-loop simulation) — and the vocabulary types of `aerobat-core` (e.g.
//! [`RigidBodyState`], [`ReferenceSample`], [`Wrench`], the [`Plant`] and [`Controller`] traits)
//! at the top level. The CLI's own layers are public too: [`scenario`] (TOML scenario files and
//! the built-in scenarios), [`run`] (building and running a scenario), [`output`] (trace CSV,
//! summary JSON, tables), [`plot`] (SVG figures), and the 3-D pictures: [`view`] (the
//! `[output]` table, the scene and its camera), [`pose`] (`pose.svg`, the paper's Fig. 4) and
//! [`replay`] (`replay.html`, the animated page).
//!
//! # Example
//! ```
//! use aerobat::scenario::Scenario;
//! let paper = Scenario::resolve("paper")?;
//! assert_eq!(paper.initial_error.position.x, 1.0);
//! # Ok::<(), aerobat::scenario::ScenarioError>(())
//! ```

pub use aerobat_control as control;
pub use aerobat_core::*;
pub use aerobat_flat as flat;
pub use aerobat_plant as plant;
pub use aerobat_sim as sim;
pub use aerobat_so3 as so3;

pub mod commands;
pub mod output;
pub mod plot;
pub mod pose;
pub mod replay;
pub mod run;
pub mod scenario;
pub mod view;
