//! The built-in scenarios: the TOML files of `crates/aerobat/scenarios/`, embedded in the
//! binary with `include_str!` so that `aerobat fly paper` works from any directory, and so that
//! the files users copy and edit are exactly what the built-ins run.

use super::{Scenario, ScenarioError};

/// A built-in scenario: its name, one line for `aerobat list`, and its TOML text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Builtin {
    /// The name (`aerobat fly NAME`).
    pub name: &'static str,
    /// One line.
    pub summary: &'static str,
    /// The scenario file.
    pub toml: &'static str,
}

impl Builtin {
    /// Parses and validates the embedded file.
    ///
    /// # Example
    /// ```
    /// let s = aerobat::scenario::builtin("loop").unwrap().scenario()?;
    /// assert_eq!(s.name, "loop");
    /// # Ok::<(), aerobat::scenario::ScenarioError>(())
    /// ```
    pub fn scenario(&self) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_str(self.toml)
    }
}

/// Every built-in scenario, in the order `aerobat list` shows them.
pub const BUILTIN: [Builtin; 8] = [
    Builtin {
        name: "paper",
        summary: "Fig. 4 of the paper: curtate cycloid with a climb, d(0) = (1, 0.5, 0) m, δ(0) = 0.99π, slow poles (all −1.5)",
        toml: include_str!("../../scenarios/paper.toml"),
    },
    Builtin {
        name: "paper-integral",
        summary: "the paper's scenario with integral action (5 position, 3 δ poles) and the thrust-scale estimate",
        toml: include_str!("../../scenarios/paper-integral.toml"),
    },
    Builtin {
        name: "loop",
        summary: "vertical loop of radius 1.5 m at 2 g: upside down at the top, d(0) = (1, 0.5, 0) m, δ(0) = 0.99π",
        toml: include_str!("../../scenarios/loop.toml"),
    },
    Builtin {
        name: "barrel-roll",
        summary: "helix about the direction of travel at 2 g, upside down at the top of each roll",
        toml: include_str!("../../scenarios/barrel-roll.toml"),
    },
    Builtin {
        name: "figure-eight",
        summary: "lemniscate of half-width 2 m at 1 m height, period 8 s, from a 0.5 m offset",
        toml: include_str!("../../scenarios/figure-eight.toml"),
    },
    Builtin {
        name: "waypoints",
        summary: "minimum-snap through a 3-D course of 7 waypoints (v_max 2 m/s, a_max 2 m/s²)",
        toml: include_str!("../../scenarios/waypoints.toml"),
    },
    Builtin {
        name: "heading-flip",
        summary: "hover with a heading error of 0.99π: the twist δ converges along its own ODE",
        toml: include_str!("../../scenarios/heading-flip.toml"),
    },
    Builtin {
        name: "hover",
        summary: "hover at 1 m from a 1 m offset: the designed 4th-order step response",
        toml: include_str!("../../scenarios/hover.toml"),
    },
];

/// The built-in scenario called `name`.
///
/// # Example
/// ```
/// assert!(aerobat::scenario::builtin("paper").is_some());
/// assert!(aerobat::scenario::builtin("nope").is_none());
/// ```
#[must_use]
pub fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTIN.iter().find(|b| b.name == name)
}
