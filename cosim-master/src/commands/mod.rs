//! One module per subcommand of `cosim`.

pub mod inspect;
pub mod run;
