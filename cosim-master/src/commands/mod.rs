//! One module per subcommand of `cosim`.

pub mod fis2fmu;
pub mod inspect;
pub mod run;
pub mod sweep;
