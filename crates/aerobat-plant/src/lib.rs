//! aerobat-plant (under construction).
