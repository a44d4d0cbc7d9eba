//! Errors of the inference engine and the approximators.

use thiserror::Error;

/// Everything that can go wrong when a fuzzy system is checked or evaluated.
///
/// The engine never panics; every problem is reported as one of these values.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FuzzyError {
    /// The caller passed a different number of inputs than the system declares.
    #[error("fuzzy system '{system}' has {expected} input(s), but {found} value(s) were given")]
    WrongInputCount {
        /// Name of the fuzzy system.
        system: String,
        /// Number of inputs the system declares.
        expected: usize,
        /// Number of values passed.
        found: usize,
    },
    /// The caller passed a different number of output slots than the system declares.
    #[error(
        "fuzzy system '{system}' has {expected} output(s), but the output buffer holds {found}"
    )]
    WrongOutputCount {
        /// Name of the fuzzy system.
        system: String,
        /// Number of outputs the system declares.
        expected: usize,
        /// Length of the buffer passed.
        found: usize,
    },
    /// An input value is NaN or infinite.
    #[error(
        "input {index} ('{name}') of fuzzy system '{system}' is {value}; inputs must be finite numbers"
    )]
    NonFiniteInput {
        /// Name of the fuzzy system.
        system: String,
        /// 1-based input number, as in MATLAB's `[Input1]`.
        index: usize,
        /// Name of the input variable.
        name: String,
        /// The offending value (NaN or +-inf).
        value: f64,
    },
    /// A membership function has parameters `fis.c` rejects.
    #[error("invalid {mf_type} parameters {params:?}: {reason}")]
    InvalidMembership {
        /// MATLAB type name.
        mf_type: &'static str,
        /// The parameters as given.
        params: Vec<f64>,
        /// What is wrong.
        reason: String,
    },
    /// The structure of the system is inconsistent (rule indices, operator
    /// choices, ranges, output kinds, ...).
    #[error("invalid fuzzy system '{system}': {reason}")]
    InvalidSystem {
        /// Name of the fuzzy system.
        system: String,
        /// What is wrong, in words that say how to fix it.
        reason: String,
    },
    /// An [`Evaluator`](crate::Evaluator) was used with a system larger than
    /// the one it was built for (its scratch buffers would have to grow, and
    /// `eval` never allocates).
    #[error(
        "evaluator was built for a smaller system than '{system}'; build it with Evaluator::new(&fis)"
    )]
    EvaluatorMismatch {
        /// Name of the fuzzy system passed to `eval`.
        system: String,
    },
    /// A configuration value of the evaluator or approximator is unusable.
    #[error("invalid configuration: {0}")]
    InvalidConfig(String),
    /// The buffers given to [`BasisFunctions`](crate::BasisFunctions) do not
    /// match its number of inputs or rules.
    #[error(
        "basis functions expect {expected_inputs} input(s) and {expected_rules} rule slot(s), got {found_inputs} and {found_rules}"
    )]
    BasisSizeMismatch {
        /// Number of inputs of the basis.
        expected_inputs: usize,
        /// Number of rules of the basis.
        expected_rules: usize,
        /// Length of the input slice given.
        found_inputs: usize,
        /// Length of the output slice given.
        found_rules: usize,
    },
}
