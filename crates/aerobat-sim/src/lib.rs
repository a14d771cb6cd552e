//! aerobat-sim (under construction).
