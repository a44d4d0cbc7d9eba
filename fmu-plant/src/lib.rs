//! Plant models (to be written).
