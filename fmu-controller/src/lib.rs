//! Fuzzy sliding-mode controllers of Liu, *Advanced Sliding Mode Control for Mechanical
//! Systems*, Ch. 9, as FMI 2.0 co-simulation models (safe Rust, exported by `fmi2-export`).
//!
//! - [`sign`]: MATLAB's `sign`.
#![deny(missing_docs)]
#![deny(unsafe_code)]

pub mod sign;

/// Log category of rule-base loading and evaluation messages.
pub const LOG_RULE_BASE: &str = "logRuleBase";
