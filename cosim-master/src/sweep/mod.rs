//! Robustness sweeps: many runs of one system with parameters drawn from
//! distributions, run in parallel, each summarized by tracking and control
//! metrics.
//!
//! * [`random`]: the counter-based generator (SplitMix64 + AS241) that makes
//!   a run's parameters a function of `(seed, run index)` alone, shared bit
//!   for bit with `scripts/dask_sweep.py`;
//! * [`plan`]: distributions (uniform, normal, grid, values, fixed) and the
//!   per-run rule;
//! * [`metrics`]: the per-run summary (tracking RMS and max after settling,
//!   max |u|, total variation of u, divergence), computed while running;
//! * [`runner`]: the worker pool (one loaded system per worker, fresh
//!   instances per run, failures and panics isolated per run);
//! * [`report`]: the summary CSV; [`plot`]: histograms.
//!
//! The user documentation is `docs/sweeps.md`.

pub mod metrics;
pub mod plan;
pub mod plot;
pub mod random;
pub mod report;
pub mod runner;

pub use metrics::{MetricSpec, Metrics, Summary, Tracking};
pub use plan::{Distribution, ParamSpec, Plan};
pub use runner::{Outcome, Status, Sweep};
