//! Fuzzy inference (to be written).
