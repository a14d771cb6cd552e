//! The mechanical layering check: reads every `crates/*/Cargo.toml` and reports each dependency
//! that breaks the architecture invariants of ARCHITECTURE.md ("Layering rules") — which internal crates each crate may
//! use, faer only inside aerobat-flat, and no std-only dependency in aerobat-so3, aerobat-core or
//! aerobat-control (they must stay buildable for a flight controller). A tiny line-based reader of
//! the dependency tables is enough for our manifests and keeps xtask std-only.

use std::fmt;
use std::path::Path;

/// The rule for one crate: the internal crates it may depend on, and (if restricted) the only
/// external crates it may use.
struct Rule {
    krate: &'static str,
    internal: &'static [&'static str],
    external_only: Option<&'static [&'static str]>,
}

const NO_STD_FRIENDLY: &[&str] = &["nalgebra", "thiserror", "libm", "serde"];

const RULES: &[Rule] = &[
    Rule {
        krate: "aerobat-so3",
        internal: &[],
        external_only: Some(&["nalgebra", "thiserror", "libm"]),
    },
    Rule {
        krate: "aerobat-core",
        internal: &["aerobat-so3"],
        external_only: Some(NO_STD_FRIENDLY),
    },
    Rule {
        krate: "aerobat-flat",
        internal: &["aerobat-so3", "aerobat-core"],
        external_only: None,
    },
    Rule {
        krate: "aerobat-control",
        internal: &["aerobat-so3", "aerobat-core"],
        external_only: Some(NO_STD_FRIENDLY),
    },
    Rule {
        krate: "aerobat-ffi",
        internal: &["aerobat-so3", "aerobat-core", "aerobat-control"],
        external_only: Some(&["nalgebra"]),
    },
    Rule {
        krate: "aerobat-plant",
        internal: &["aerobat-so3", "aerobat-core"],
        external_only: None,
    },
    Rule {
        krate: "aerobat-sim",
        internal: &["aerobat-so3", "aerobat-core"],
        external_only: None,
    },
    // The Python package: the library crates only, never the CLI crate `aerobat`.
    Rule {
        krate: "aerobat-py",
        internal: &[
            "aerobat-so3",
            "aerobat-core",
            "aerobat-flat",
            "aerobat-control",
            "aerobat-plant",
            "aerobat-sim",
            "aerobat-scenario",
        ],
        external_only: None,
    },
    Rule {
        krate: "aerobat-scenario",
        internal: &[
            "aerobat-so3",
            "aerobat-core",
            "aerobat-flat",
            "aerobat-control",
            "aerobat-plant",
            "aerobat-sim",
        ],
        external_only: None,
    },
    Rule {
        krate: "aerobat",
        internal: &[
            "aerobat-so3",
            "aerobat-core",
            "aerobat-flat",
            "aerobat-control",
            "aerobat-plant",
            "aerobat-sim",
            "aerobat-scenario",
        ],
        external_only: None,
    },
];

/// Crates that only aerobat-flat may use (faer appears only inside the planner).
const FLAT_ONLY: &[&str] = &["faer"];

/// One broken rule.
#[derive(Debug, PartialEq, Eq)]
pub struct Violation {
    krate: String,
    dependency: String,
    reason: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} depends on {}: {}",
            self.krate, self.dependency, self.reason
        )
    }
}

/// The normal (non-dev, non-build) dependency names of a manifest.
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut deps = Vec::new();
    let mut in_deps = false;
    for line in manifest.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            let header = line.trim_matches(|c| c == '[' || c == ']').trim();
            in_deps = header == "dependencies"
                || (header.starts_with("target.") && header.ends_with(".dependencies"));
            // `[dependencies.foo]` tables name the dependency in the header.
            if let Some(name) = header.strip_prefix("dependencies.") {
                deps.push(name.trim().to_owned());
            }
            continue;
        }
        if in_deps && !line.is_empty() {
            let key: String = line
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            if !key.is_empty() {
                deps.push(key);
            }
        }
    }
    deps
}

fn package_name(manifest: &str) -> Option<String> {
    let mut in_package = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_package = line == "[package]";
            continue;
        }
        if let (true, Some(rest)) = (in_package, line.strip_prefix("name")) {
            let value = rest.trim_start().strip_prefix('=')?.trim();
            return Some(value.trim_matches('"').to_owned());
        }
    }
    None
}

/// Checks one manifest's text against the rules.
fn check_manifest(manifest: &str) -> Result<Vec<Violation>, String> {
    let name = package_name(manifest).ok_or("manifest without [package] name")?;
    let rule = RULES
        .iter()
        .find(|r| r.krate == name)
        .ok_or_else(|| format!("crate {name} has no layering rule in xtask/src/layers.rs; add one (and to ARCHITECTURE.md)"))?;
    let mut violations = Vec::new();
    for dep in normal_dependencies(manifest) {
        let violation = |reason: &str| Violation {
            krate: name.clone(),
            dependency: dep.clone(),
            reason: reason.to_owned(),
        };
        if dep.starts_with("aerobat") {
            if !rule.internal.contains(&dep.as_str()) {
                violations.push(violation(
                    "not allowed by the layering rules of ARCHITECTURE.md",
                ));
            }
        } else if FLAT_ONLY.contains(&dep.as_str()) && name != "aerobat-flat" {
            violations.push(violation("faer is confined to aerobat-flat"));
        } else if let Some(allowed) = rule.external_only
            && !allowed.contains(&dep.as_str())
        {
            violations.push(violation(
                "this crate must stay free of std-only and heavy dependencies",
            ));
        }
    }
    Ok(violations)
}

/// Checks every `crates/*/Cargo.toml` under `root`.
pub fn check(root: &Path) -> Result<Vec<Violation>, String> {
    let crates = root.join("crates");
    let mut entries: Vec<_> = std::fs::read_dir(&crates)
        .map_err(|e| format!("cannot read {}: {e}", crates.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path().join("Cargo.toml"))
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    if entries.is_empty() {
        return Err(format!("no crates under {}", crates.display()));
    }
    let mut all = Vec::new();
    for path in entries {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        all.extend(check_manifest(&text).map_err(|e| format!("{}: {e}", path.display()))?);
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_real_tree_has_no_violations() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .expect("root");
        let violations = check(root).expect("manifests readable");
        assert!(violations.is_empty(), "{violations:?}");
    }

    #[test]
    fn a_wrong_dependency_is_caught() {
        let sim_on_plant = "[package]\nname = \"aerobat-sim\"\n\n[dependencies]\naerobat-core.workspace = true\naerobat-plant = { path = \"../aerobat-plant\" }\n\n[dev-dependencies]\naerobat-control.workspace = true\n";
        let v = check_manifest(sim_on_plant).expect("parses");
        assert_eq!(v.len(), 1, "{v:?}");
        assert_eq!(v[0].dependency, "aerobat-plant");

        let control_on_faer = "[package]\nname = \"aerobat-control\"\n[dependencies]\nfaer.workspace = true\nrayon = \"1\"\nnalgebra.workspace = true\n";
        let v = check_manifest(control_on_faer).expect("parses");
        let deps: Vec<_> = v.iter().map(|x| x.dependency.as_str()).collect();
        assert_eq!(deps, ["faer", "rayon"]);

        let table_form = "[package]\nname = \"aerobat-so3\"\n[dependencies.aerobat-core]\npath = \"../aerobat-core\"\n";
        assert_eq!(check_manifest(table_form).expect("parses").len(), 1);

        // The Python package may not reach the CLI crate.
        let py_on_cli = "[package]\nname = \"aerobat-py\"\n[dependencies]\naerobat-control.workspace = true\naerobat = { workspace = true, features = [\"cli\"] }\n";
        let v = check_manifest(py_on_cli).expect("parses");
        assert_eq!(v.len(), 1, "{v:?}");
        assert_eq!(v[0].dependency, "aerobat");

        let unknown = "[package]\nname = \"aerobat-new\"\n";
        assert!(check_manifest(unknown).is_err());
    }
}
