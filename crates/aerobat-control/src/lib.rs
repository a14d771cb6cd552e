//! aerobat-control (under construction).
