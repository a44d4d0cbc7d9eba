//! Controllers (to be written).
