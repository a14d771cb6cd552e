//! aerobat-flat (under construction).
