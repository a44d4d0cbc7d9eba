//! A hostile FMI 2.0 host (issue 5): loads every FMU the project builds (`target/fmu/`)
//! through `dlopen`, as a foreign simulator would, and tries to make it crash: random call
//! sequences with illegal calls, NULL pointers and bad value references; hostile values and
//! parameters; mutated `.fis`, SSP and serialized-state files; many threads and many load
//! cycles; states moved between processes.
//!
//! Everything is reproducible from a seed; the binary `hostile-host` runs each FMU's share in
//! a child process so that a crash is reported with the sequence that caused it.
#![deny(missing_docs)]

pub mod checks;
pub mod child;
pub mod commands;
pub mod fmu;
pub mod host;
pub mod mutate;
pub mod rng;
pub mod runs;
pub mod sequence;
pub mod standard;
