//! The aerobat CLI (under construction).
fn main() {}
