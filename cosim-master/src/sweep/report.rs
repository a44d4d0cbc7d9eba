//! The summary CSV of a sweep: one row per run, in run order.
//!
//! Columns: `run`, `status` (`ok`, `diverged`, `failed`, `panicked`), one
//! column per parameter (`component.variable`, the value set), the metric
//! columns of [`super::MetricSpec::columns`], `diverged_at` (s, empty when
//! it did not diverge) and `message` (why it failed or diverged, on one line). Numbers are
//! spelled as Python's `repr` ([`crate::value::format_real`]), so the files
//! of `cosim sweep` and `scripts/dask_sweep.py` are byte-identical when the
//! numbers are. A failed run's metric cells are empty.

use std::path::Path;

use super::plan::Plan;
use super::runner::{Outcome, Status};
use crate::error::{Error, Result};
use crate::value::format_real;

/// The header row.
pub fn header(plan: &Plan, metric_columns: &[String]) -> Vec<String> {
    let mut h = vec!["run".to_string(), "status".to_string()];
    h.extend(plan.params.iter().map(|p| p.name.clone()));
    h.extend(metric_columns.iter().cloned());
    h.push("diverged_at".to_string());
    h.push("message".to_string());
    h
}

/// One row.
pub fn row(outcome: &Outcome, metric_columns: usize) -> Vec<String> {
    let mut r = vec![outcome.run.to_string(), outcome.status.name().to_string()];
    r.extend(outcome.params.iter().map(|v| format_real(*v)));
    if outcome.status == Status::Failed || outcome.status == Status::Panicked {
        r.extend(std::iter::repeat_n(String::new(), metric_columns));
    } else {
        r.extend(outcome.summary.values.iter().map(|v| format_real(*v)));
    }
    r.push(
        outcome
            .summary
            .diverged_at
            .map(format_real)
            .unwrap_or_default(),
    );
    r.push(one_line(&outcome.message));
    r
}

/// A message on one line: its lines trimmed and joined with spaces.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Writes only the parameters of every run: `run`, then one column per
/// parameter (what `cosim sweep --dry-run` writes).
pub fn write_plan_csv(path: &Path, plan: &Plan) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    let csv_err = |source| Error::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    let mut header = vec!["run".to_string()];
    header.extend(plan.params.iter().map(|p| p.name.clone()));
    w.write_record(&header).map_err(csv_err)?;
    for run in 0..plan.runs {
        let mut r = vec![run.to_string()];
        r.extend(plan.values(run).iter().map(|v| format_real(*v)));
        w.write_record(&r).map_err(csv_err)?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

/// Writes the summary CSV to `path` (lines end with `\n`).
pub fn write_csv(
    path: &Path,
    plan: &Plan,
    metric_columns: &[String],
    outcomes: &[Outcome],
) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    let csv_err = |source| Error::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    w.write_record(header(plan, metric_columns))
        .map_err(csv_err)?;
    for o in outcomes {
        w.write_record(row(o, metric_columns.len()))
            .map_err(csv_err)?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}
