//! The README's library section is the `plan_and_fly` example, word for word (the example is
//! built and run by `cargo xtask verify`, the README block is compiled and run as a doc test of
//! the facade), and the exit statuses it lists are those of `aerobat --help`.

mod common;

const README: &str = include_str!("../../../README.md");
const EXAMPLE: &str = include_str!("../examples/plan_and_fly.rs");

/// The first ```rust block of the README.
fn readme_rust_block() -> &'static str {
    let start = README
        .find("```rust\n")
        .expect("the README has a rust block")
        + "```rust\n".len();
    let len = README[start..].find("```").expect("the block ends");
    &README[start..start + len]
}

#[test]
fn the_readme_library_section_is_the_example() {
    let body = &EXAMPLE[EXAMPLE
        .find("use aerobat::")
        .expect("the example has imports")..];
    assert_eq!(readme_rust_block(), body);
}

#[test]
fn the_readme_lists_the_exit_statuses_of_help() {
    let help = common::aerobat(&["--help"]).stdout;
    for code in ["0", "1", "2", "3"] {
        assert!(
            README.contains(&format!("| {code} | ")),
            "README lacks exit status {code}"
        );
        assert!(
            help.lines()
                .any(|l| l.trim_start().starts_with(&format!("{code} "))),
            "--help lacks exit status {code}"
        );
    }
}
