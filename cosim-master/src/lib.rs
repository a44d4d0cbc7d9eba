//! Co-simulation master (to be written).
