//! The one error type of the master. Every variant names the file, component
//! or variable involved and, where it helps, what to do about it.

use std::path::PathBuf;

/// A result with the master's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong while loading, wiring or running a system.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// An archive (`.fmu` or `.ssp`) could not be unpacked.
    #[error("{path}: not a readable zip archive: {source}")]
    Zip {
        /// The archive.
        path: PathBuf,
        /// The zip library's reason.
        source: zip::result::ZipError,
    },
    /// A `modelDescription.xml` is malformed or not FMI 2.0 Co-Simulation.
    #[error("{path}: {message}")]
    ModelDescription {
        /// The FMU (or its extracted XML).
        path: PathBuf,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// An SSP system file (`.ssd`, `.ssv`) is malformed or unsupported.
    #[error("{path}: {message}")]
    Ssp {
        /// The `.ssd` or `.ssv` file.
        path: PathBuf,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// The FMU's shared library could not be loaded or lacks a function.
    #[error("FMU {fmu}: {message}")]
    Load {
        /// The FMU's model identifier.
        fmu: String,
        /// What failed.
        message: String,
    },
    /// An FMI call returned fmi2Error or fmi2Fatal (or the FMU returned NULL).
    #[error("{instance} ({fmu}): {call} returned {status}{}", format_log(log))]
    Fmi {
        /// The instance (component) name.
        instance: String,
        /// The FMU's model identifier.
        fmu: String,
        /// The FMI function, e.g. `fmi2DoStep`.
        call: String,
        /// The status that was returned, e.g. `fmi2Error`.
        status: String,
        /// The messages the FMU logged during this call.
        log: Vec<String>,
    },
    /// A system references a component or variable that does not exist,
    /// connects incompatible variables, or cannot be scheduled.
    #[error("{0}")]
    System(String),
    /// A command-line or configuration value is invalid.
    #[error("{0}")]
    Config(String),
    /// Writing the results failed.
    #[error("{path}: cannot write results: {source}")]
    Csv {
        /// The output file.
        path: PathBuf,
        /// The CSV writer's reason.
        source: csv::Error,
    },
}

fn format_log(log: &[String]) -> String {
    if log.is_empty() {
        " (the FMU logged nothing)".to_string()
    } else {
        let mut out = String::from("; the FMU logged:");
        for line in log {
            out.push_str("\n  ");
            out.push_str(line);
        }
        out
    }
}

impl Error {
    /// An I/O error about `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
