//! End-to-end tests of aerobat (shared helpers).
