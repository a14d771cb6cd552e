//! aerobat's developer tasks, std only: `cargo xtask verify [--quick]` runs a linear list of
//! named checks (format, lints, tests, feature builds, the examples, benches in test mode, docs,
//! layering) and stops at the
//! first failure with a hint on how to fix it; `cargo xtask layers` runs only the mechanical
//! check of the crate layering of ARCHITECTURE.md (verify also proves that the control stack
//! builds `no_std` and links into a C program, `nostd.rs`); `cargo xtask bench` runs the
//! criterion benchmarks and writes `target/bench-summary.json` and the tables of
//! `docs/performance.md` (see `bench.rs`); `cargo xtask browser` runs the headless-Chromium test
//! of the replay pages (see `browser.rs`).

mod bench;
mod browser;
mod ffi;
mod header;
mod layers;
mod nostd;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// One named step of `verify`.
struct Step {
    name: &'static str,
    /// Skipped by `--quick`.
    slow: bool,
    run: fn(&Path) -> Result<(), String>,
    hint: &'static str,
}

const STEPS: &[Step] = &[
    Step {
        name: "fmt",
        slow: false,
        run: |root| cargo(root, &["fmt", "--all", "--", "--check"], &[]),
        hint: "run `cargo fmt --all` and commit the result",
    },
    Step {
        name: "clippy",
        slow: false,
        run: |root| {
            cargo(
                root,
                &[
                    "clippy",
                    "--workspace",
                    "--all-targets",
                    "--",
                    "-D",
                    "warnings",
                ],
                &[],
            )
        },
        hint: "fix the lints above (or, if a lint is wrong for numerical code, allow it in [workspace.lints] with a reason)",
    },
    Step {
        name: "test",
        slow: false,
        run: |root| cargo(root, &["test", "--workspace"], &[]),
        hint: "a unit, integration or doc test failed; rerun it alone with `cargo test -p <crate> <name>`",
    },
    Step {
        name: "features",
        slow: false,
        // A controller-only user builds aerobat-flat without faer (`min-snap` off), and a
        // library user of the facade builds it without the CLI's dependencies (`cli` off). The
        // configuration types build without their file form (`serde` off, alone; a workspace
        // build unifies it on) and with it but without faer.
        run: |root| {
            for args in [
                &["check", "-p", "aerobat-flat", "--no-default-features"][..],
                &[
                    "check",
                    "-p",
                    "aerobat-flat",
                    "--no-default-features",
                    "--features",
                    "serde",
                ],
                &["check", "-p", "aerobat-plant"],
                &["check", "-p", "aerobat-sim"],
                &["check", "-p", "aerobat", "--no-default-features"],
            ] {
                cargo(root, args, &[])?;
            }
            Ok(())
        },
        hint: "code outside aerobat-flat's `min-snap`, a crate's `serde` or aerobat's `cli` feature uses it; gate it with #[cfg(feature = \"...\")]",
    },
    Step {
        name: "examples",
        slow: false,
        // The user-facing examples (the README's library section is the first) run to the end;
        // each asserts its own tracking error.
        run: |root| {
            for example in ["plan_and_fly", "controller_in_your_loop"] {
                cargo(root, &["run", "-p", "aerobat", "--example", example], &[])?;
            }
            Ok(())
        },
        hint: "an example of crates/aerobat/examples fails; run it with `cargo run -p aerobat --example <name>`",
    },
    Step {
        name: "benches",
        slow: true,
        // Every bench target once in test mode (criterion runs each benchmark a single time,
        // no timing); `--bench '*'` selects bench targets only, so unit tests do not run twice.
        run: |root| cargo(root, &["test", "--workspace", "--bench", "*"], &[]),
        hint: "a benchmark does not compile or panics; run it alone with `cargo test -p <crate> --bench <name>`",
    },
    Step {
        name: "doc",
        slow: true,
        run: |root| {
            // One crate at a time, each after the crates it depends on, and no `--workspace`
            // pass: rustdoc links to a dependency only if that dependency's docs exist when it
            // starts, and cargo deletes a crate's docs before regenerating them, so a parallel
            // pass (which on a clean clone re-documents every crate, its features differing
            // from the single-crate passes) renders some links literally depending on which
            // crate finished first.
            for krate in DOC_ORDER {
                cargo(
                    root,
                    &["doc", "--no-deps", "-p", krate],
                    &[("RUSTDOCFLAGS", "-D warnings")],
                )?;
            }
            let literal = literal_links(&root.join("target").join("doc"))?;
            if literal.is_empty() {
                Ok(())
            } else {
                for l in &literal {
                    eprintln!("  {l}");
                }
                Err(format!(
                    "{} intra-doc link(s) rendered literally",
                    literal.len()
                ))
            }
        },
        hint: "fix the rustdoc warnings above (broken intra-doc links, missing docs); a link \
               rendered as literal `[name]` points into a crate `--no-deps` does not document: \
               re-export the item from the crate that links to it, or link through a path \
               inside the crate",
    },
    Step {
        name: "layers",
        slow: true,
        run: |root| {
            let violations = layers::check(root)?;
            if violations.is_empty() {
                Ok(())
            } else {
                for v in &violations {
                    eprintln!("  {v}");
                }
                Err(format!("{} layering violation(s)", violations.len()))
            }
        },
        hint: "a crate depends on something the layering rules of ARCHITECTURE.md forbid; remove the dependency or move the code to the right layer",
    },
    Step {
        name: "header",
        slow: false,
        run: header::check,
        hint: "the C ABI changed: run `cargo xtask header` and commit crates/aerobat-ffi/include/aerobat.h",
    },
    Step {
        name: "nostd",
        slow: true,
        run: nostd::check,
        hint: "so3, core or control no longer build `no_std` (a std-only method or dependency; docs/embedded.md), or the system C compiler cannot link the static library; rebuild it with `cargo build --release --manifest-path crates/aerobat-ffi/nostd-check/Cargo.toml`",
    },
];

/// Every workspace member, each after the crates it depends on.
const DOC_ORDER: [&str; 13] = [
    "aerobat-so3",
    "aerobat-core",
    "aerobat-testkit",
    "aerobat-flat",
    "aerobat-control",
    "aerobat-plant",
    "aerobat-sim",
    "aerobat-scenario",
    "aerobat",
    "aerobat-ffi",
    "aerobat-py",
    "aerobat-tests",
    "xtask",
];

/// Intra-doc links that rustdoc resolved but could not turn into a URL (an item of a dependency
/// that `--no-deps` does not document): they render as a literal `[<code>name</code>]`. Scans the
/// HTML of the workspace's crates (`aerobat*`) under `doc`; returns "file: excerpt" per hit.
fn literal_links(doc: &Path) -> Result<Vec<String>, String> {
    let mut hits = Vec::new();
    let mut stack = Vec::new();
    let roots =
        std::fs::read_dir(doc).map_err(|e| format!("cannot read {}: {e}", doc.display()))?;
    for entry in roots.flatten() {
        if entry.file_name().to_string_lossy().starts_with("aerobat") {
            stack.push(entry.path());
        }
    }
    while let Some(path) = stack.pop() {
        if path.is_dir() {
            let entries = std::fs::read_dir(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            stack.extend(entries.flatten().map(|e| e.path()));
        } else if path.extension().is_some_and(|e| e == "html") {
            let html = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            for (at, _) in html.match_indices("[<code>") {
                let end = html[at..].find(']').map_or(html.len(), |e| at + e + 1);
                let excerpt = html.get(at..end.min(at + 120)).unwrap_or("");
                hits.push(format!("{}: {excerpt}", path.display()));
            }
        }
    }
    hits.sort();
    Ok(hits)
}

fn cargo(root: &Path, args: &[&str], envs: &[(&str, &str)]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let mut cmd = Command::new(cargo);
    cmd.args(args).current_dir(root);
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run cargo {}: {e}", args.join(" ")))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` failed ({status})", args.join(" ")))
    }
}

fn workspace_root() -> PathBuf {
    // xtask lives in <root>/xtask.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask is one level below the workspace root")
        .to_path_buf()
}

fn verify(root: &Path, quick: bool) -> ExitCode {
    let started = Instant::now();
    for step in STEPS {
        if quick && step.slow {
            println!("xtask verify: skip {} (--quick)", step.name);
            continue;
        }
        println!("xtask verify: {} ...", step.name);
        let t = Instant::now();
        if let Err(e) = (step.run)(root) {
            eprintln!("xtask verify: step `{}` failed: {e}", step.name);
            eprintln!("  how to fix: {}", step.hint);
            return ExitCode::FAILURE;
        }
        println!(
            "xtask verify: {} ok ({:.1} s)",
            step.name,
            t.elapsed().as_secs_f64()
        );
    }
    println!(
        "xtask verify: all steps passed ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    ExitCode::SUCCESS
}

const USAGE: &str = "usage: cargo xtask <verify [--quick] | layers | header | nostd | ffi | browser | bench [--peer] [--collect] [-- <filter>]>";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = workspace_root();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["verify"] => verify(&root, false),
        ["verify", "--quick"] => verify(&root, true),
        ["bench", rest @ ..] => bench::run(
            &root,
            &rest.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>(),
        ),
        ["ffi"] => match ffi::run_client(&root) {
            Ok(()) => {
                println!("ffi ok");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        },
        ["header"] => match header::write(&root) {
            Ok(()) => {
                println!("wrote {}", header::HEADER);
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        },
        ["nostd"] => match nostd::check(&root) {
            Ok(()) => {
                println!("nostd ok");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        },
        ["browser"] => match browser::test(&root) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask browser: {e}");
                ExitCode::FAILURE
            }
        },
        ["layers"] => match layers::check(&root) {
            Ok(v) if v.is_empty() => {
                println!("layers ok");
                ExitCode::SUCCESS
            }
            Ok(v) => {
                for x in v {
                    eprintln!("{x}");
                }
                ExitCode::FAILURE
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("{USAGE}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The package names of the root manifest's `members`, read line by line (xtask has no
    /// TOML parser): each member path's own `Cargo.toml` gives its `name = "…"`.
    fn member_packages(root: &Path) -> Vec<String> {
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
        let members = manifest
            .split("members = [")
            .nth(1)
            .and_then(|rest| rest.split(']').next())
            .expect("the root manifest lists its members");
        members
            .split(',')
            .map(|m| m.trim().trim_matches('"'))
            .filter(|m| !m.is_empty())
            .map(|member| {
                let own = std::fs::read_to_string(root.join(member).join("Cargo.toml")).unwrap();
                own.lines()
                    .find_map(|l| l.strip_prefix("name = \""))
                    .and_then(|l| l.strip_suffix('"'))
                    .unwrap_or_else(|| panic!("{member}/Cargo.toml names its package"))
                    .to_string()
            })
            .collect()
    }

    /// `verify`'s doc step documents exactly the workspace's members, each once: a member left
    /// out would go undocumented (its broken links unseen), and a merge that adds a member must
    /// add it here too.
    #[test]
    fn doc_order_lists_every_member_once() {
        let mut members = member_packages(&workspace_root());
        let mut listed: Vec<String> = DOC_ORDER.iter().map(|s| s.to_string()).collect();
        members.sort();
        listed.sort();
        assert_eq!(listed, members);
    }
}
