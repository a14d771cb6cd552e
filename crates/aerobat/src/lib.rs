//! The aerobat facade (under construction).
