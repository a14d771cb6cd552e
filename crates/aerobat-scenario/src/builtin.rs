//! The built-in scenarios: the TOML files of `crates/aerobat-scenario/scenarios/`, embedded in the
//! binary with `include_str!` so that `aerobat fly paper` works from any directory, and so that
//! the files users copy and edit are exactly what the built-ins run.

use super::{Scenario, ScenarioError};

/// A built-in scenario: its name and its TOML text (`aerobat list` describes it from the
/// values of the file, [`Scenario::summary`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Builtin {
    /// The name (`aerobat fly NAME`).
    pub name: &'static str,
    /// The scenario file.
    pub toml: &'static str,
}

impl Builtin {
    /// Parses and validates the embedded file.
    ///
    /// # Example
    /// ```
    /// let s = aerobat_scenario::builtin("loop").unwrap().scenario()?;
    /// assert_eq!(s.name, "loop");
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    pub fn scenario(&self) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_str(self.toml)
    }
}

/// Every built-in scenario, in the order `aerobat list` shows them.
pub const BUILTIN: [Builtin; 8] = [
    Builtin {
        name: "paper",
        toml: include_str!("../scenarios/paper.toml"),
    },
    Builtin {
        name: "paper-integral",
        toml: include_str!("../scenarios/paper-integral.toml"),
    },
    Builtin {
        name: "loop",
        toml: include_str!("../scenarios/loop.toml"),
    },
    Builtin {
        name: "barrel-roll",
        toml: include_str!("../scenarios/barrel-roll.toml"),
    },
    Builtin {
        name: "figure-eight",
        toml: include_str!("../scenarios/figure-eight.toml"),
    },
    Builtin {
        name: "waypoints",
        toml: include_str!("../scenarios/waypoints.toml"),
    },
    Builtin {
        name: "heading-flip",
        toml: include_str!("../scenarios/heading-flip.toml"),
    },
    Builtin {
        name: "hover",
        toml: include_str!("../scenarios/hover.toml"),
    },
];

/// The built-in scenario called `name`.
///
/// # Example
/// ```
/// assert!(aerobat_scenario::builtin("paper").is_some());
/// assert!(aerobat_scenario::builtin("nope").is_none());
/// ```
#[must_use]
pub fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTIN.iter().find(|b| b.name == name)
}
