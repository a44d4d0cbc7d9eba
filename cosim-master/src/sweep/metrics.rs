//! The summary of one run, computed while it runs (nothing is stored per
//! step): tracking error RMS and max after a settling time, max |u| and the
//! total variation of each control signal, and divergence.
//!
//! # Definitions (also implemented by `scripts/dask_sweep.py`)
//!
//! At every communication point `t_k` (including `t_0`), in this order:
//! * each tracking error is `e = signal - reference` (or `e = signal` when no
//!   reference is given, for signals that already are errors such as
//!   `ctrl.e1`); the run **diverges** at `t_k` when `e` is not finite or
//!   `|e| > diverge_above`, and stops there;
//! * when `t_k >= settle`: `sum_e2 += e*e`, `n += 1`, `max_e = max(max_e,
//!   |e|)`; at the end `rms = sqrt(sum_e2 / n)`;
//! * each control `u`: the run diverges when `u` is not finite; `max_u =
//!   max(max_u, |u|)` and, from `t_1` on, `tv += |u_k - u_{k-1}|` (over the
//!   whole run: the initial transient and chattering both count).
//!
//! A run that diverged keeps the values accumulated up to the divergence.

use crate::error::{Error, Result};
use crate::master::Observer;
use crate::system::{Port, System};
use crate::value::Value;

/// A tracking error to summarize: `signal - reference`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// Column prefix in the summary (the signal's `component.variable`).
    pub label: String,
    /// The tracked output.
    pub signal: Port,
    /// What it should follow; `None` when `signal` is itself an error.
    pub reference: Option<Port>,
}

/// What to measure in every run.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricSpec {
    /// Tracking errors.
    pub tracking: Vec<Tracking>,
    /// Control signals: `(label, port)`.
    pub controls: Vec<(String, Port)>,
    /// Errors count for RMS and max only from this time on (s).
    pub settle: f64,
    /// A run diverges when any |tracking error| exceeds this.
    pub diverge_above: f64,
}

impl MetricSpec {
    /// Resolves `--tracking SIGNAL[:REFERENCE]` and `--control SIGNAL`
    /// (`component.variable` each) against `system`.
    pub fn resolve(
        system: &System,
        tracking: &[String],
        controls: &[String],
        settle: f64,
        diverge_above: f64,
    ) -> Result<Self> {
        let mut labels = std::collections::HashSet::new();
        let mut unique = |label: &str| {
            if labels.insert(label.to_string()) {
                Ok(())
            } else {
                Err(Error::Config(format!(
                    "{label} is given twice among --tracking and --control"
                )))
            }
        };
        let mut t = Vec::new();
        for text in tracking {
            let (sig, reference) = match text.split_once(':') {
                Some((s, r)) => (s.trim(), Some(r.trim())),
                None => (text.trim(), None),
            };
            unique(sig)?;
            t.push(Tracking {
                label: sig.to_string(),
                signal: numeric(system, sig, "--tracking")?,
                reference: reference
                    .map(|r| numeric(system, r, "--tracking"))
                    .transpose()?,
            });
        }
        let mut c = Vec::new();
        for text in controls {
            unique(text.trim())?;
            c.push((
                text.trim().to_string(),
                numeric(system, text.trim(), "--control")?,
            ));
        }
        if diverge_above.is_nan() || diverge_above <= 0.0 {
            return Err(Error::Config(format!(
                "--diverge-above must be positive, not {diverge_above}"
            )));
        }
        Ok(MetricSpec {
            tracking: t,
            controls: c,
            settle,
            diverge_above,
        })
    }

    /// The variables to observe, in the order [`Metrics`] reads them:
    /// every tracking signal then its reference, then every control.
    pub fn observed(&self) -> Vec<Port> {
        let mut ports = Vec::new();
        for t in &self.tracking {
            ports.push(t.signal);
            ports.extend(t.reference);
        }
        ports.extend(self.controls.iter().map(|(_, p)| *p));
        ports
    }

    /// The summary column names, in [`Summary::values`] order:
    /// `<label>.rms`, `<label>.max` per tracking, `<label>.max_abs`,
    /// `<label>.tv` per control.
    pub fn columns(&self) -> Vec<String> {
        let mut cols = Vec::new();
        for t in &self.tracking {
            cols.push(format!("{}.rms", t.label));
            cols.push(format!("{}.max", t.label));
        }
        for (label, _) in &self.controls {
            cols.push(format!("{label}.max_abs"));
            cols.push(format!("{label}.tv"));
        }
        cols
    }
}

fn numeric(system: &System, path: &str, option: &str) -> Result<Port> {
    let port = system
        .port_by_path(path)
        .map_err(|e| Error::Config(format!("{option} {path}: {e}")))?;
    let v = system.variable(port);
    match v.var_type {
        crate::value::VarType::String | crate::value::VarType::Boolean => {
            Err(Error::Config(format!(
                "{option} {path}: the variable is {}, not a number",
                v.var_type
            )))
        }
        _ => Ok(port),
    }
}

/// The summary of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Per tracking: RMS and max |e| after the settling time, in
    /// [`MetricSpec::columns`] order, then per control max |u| and TV.
    pub values: Vec<f64>,
    /// When the run diverged (s), if it did.
    pub diverged_at: Option<f64>,
    /// Which signal diverged and its value, if it did.
    pub divergence: Option<String>,
}

#[derive(Debug, Clone, Copy, Default)]
struct ErrorAcc {
    sum_sq: f64,
    n: u64,
    max: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct ControlAcc {
    max_abs: f64,
    tv: f64,
    last: Option<f64>,
}

/// An [`Observer`] that accumulates a [`Summary`]; it must observe the ports
/// of [`MetricSpec::observed`] at every communication point (decimate 1).
#[derive(Debug)]
pub struct Metrics<'a> {
    spec: &'a MetricSpec,
    errors: Vec<ErrorAcc>,
    controls: Vec<ControlAcc>,
    diverged_at: Option<f64>,
    divergence: Option<String>,
}

/// The error the observer returns to stop a diverged run.
pub(crate) const DIVERGED: &str = "the run diverged";

impl<'a> Metrics<'a> {
    /// Fresh accumulators for one run.
    pub fn new(spec: &'a MetricSpec) -> Self {
        Metrics {
            spec,
            errors: vec![ErrorAcc::default(); spec.tracking.len()],
            controls: vec![ControlAcc::default(); spec.controls.len()],
            diverged_at: None,
            divergence: None,
        }
    }

    /// Whether the run was stopped because it diverged.
    pub fn diverged(&self) -> bool {
        self.diverged_at.is_some()
    }

    /// The summary so far (RMS is NaN when no point was after `settle`).
    pub fn summary(&self) -> Summary {
        let mut values = Vec::with_capacity(2 * (self.errors.len() + self.controls.len()));
        for e in &self.errors {
            values.push((e.sum_sq / e.n as f64).sqrt());
            values.push(e.max);
        }
        for c in &self.controls {
            values.push(c.max_abs);
            values.push(c.tv);
        }
        Summary {
            values,
            diverged_at: self.diverged_at,
            divergence: self.divergence.clone(),
        }
    }

    fn diverge(&mut self, time: f64, what: String) -> Result<()> {
        self.diverged_at = Some(time);
        self.divergence = Some(what);
        Err(Error::Config(DIVERGED.to_string()))
    }
}

fn number(v: &Value) -> f64 {
    match v {
        Value::Real(x) => *x,
        Value::Integer(i) => f64::from(*i),
        Value::Boolean(b) => f64::from(u8::from(*b)),
        Value::String(_) => f64::NAN,
    }
}

impl Observer for Metrics<'_> {
    fn observe(&mut self, time: f64, values: &[Value]) -> Result<()> {
        let spec = self.spec;
        let mut i = 0;
        for (t, acc) in spec.tracking.iter().zip(self.errors.iter_mut()) {
            let signal = number(&values[i]);
            i += 1;
            let e = match t.reference {
                Some(_) => {
                    let r = number(&values[i]);
                    i += 1;
                    signal - r
                }
                None => signal,
            };
            let a = e.abs();
            if a.is_nan() || a > spec.diverge_above {
                let what = format!(
                    "|{} error| = {} > {}",
                    t.label,
                    crate::value::format_real(a),
                    crate::value::format_real(spec.diverge_above)
                );
                return self.diverge(time, what);
            }
            if time >= spec.settle {
                acc.sum_sq += e * e;
                acc.n += 1;
                if a > acc.max {
                    acc.max = a;
                }
            }
        }
        for ((label, _), acc) in spec.controls.iter().zip(self.controls.iter_mut()) {
            let u = number(&values[i]);
            i += 1;
            if !u.is_finite() {
                let what = format!("{label} = {}", crate::value::format_real(u));
                return self.diverge(time, what);
            }
            let a = u.abs();
            if a > acc.max_abs {
                acc.max_abs = a;
            }
            if let Some(last) = acc.last {
                acc.tv += (u - last).abs();
            }
            acc.last = Some(u);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(reference: bool) -> MetricSpec {
        let p = |v| Port {
            component: 0,
            variable: v,
        };
        MetricSpec {
            tracking: vec![Tracking {
                label: "x".into(),
                signal: p(0),
                reference: reference.then(|| p(1)),
            }],
            controls: vec![("u".into(), p(2))],
            settle: 1.0,
            diverge_above: 10.0,
        }
    }

    /// e = 1, -3, 2 after settling (t >= 1): RMS = sqrt((1+9+4)/3), max 3;
    /// u = 0, 2, -1, 1: max |u| 2, TV = 2 + 3 + 2 = 7.
    #[test]
    fn hand_computed_summary() {
        let s = spec(true);
        let mut m = Metrics::new(&s);
        let rows = [
            (0.5, 100.0 - 95.0, 0.0), // before settling: e = 5 is not counted
            (1.0, 1.0, 2.0),
            (1.5, -3.0, -1.0),
            (2.0, 2.0, 1.0),
        ];
        for (t, e, u) in rows {
            let r = 0.25;
            m.observe(t, &[Value::Real(e + r), Value::Real(r), Value::Real(u)])
                .unwrap();
        }
        let sum = m.summary();
        assert_eq!(sum.values[0], (14.0f64 / 3.0).sqrt());
        assert_eq!(sum.values[1], 3.0);
        assert_eq!(sum.values[2], 2.0);
        assert_eq!(sum.values[3], 7.0);
        assert_eq!(sum.diverged_at, None);
    }

    #[test]
    fn divergence_stops_on_threshold_and_non_finite_values() {
        let s = spec(false);
        let mut m = Metrics::new(&s);
        m.observe(0.0, &[Value::Real(9.0), Value::Real(0.0)])
            .unwrap();
        assert!(
            m.observe(0.1, &[Value::Real(-10.5), Value::Real(0.0)])
                .is_err()
        );
        assert_eq!(m.summary().diverged_at, Some(0.1));
        let mut m = Metrics::new(&s);
        assert!(
            m.observe(0.0, &[Value::Real(f64::NAN), Value::Real(0.0)])
                .is_err()
        );
        let mut m = Metrics::new(&s);
        assert!(
            m.observe(0.0, &[Value::Real(0.0), Value::Real(f64::INFINITY)])
                .is_err()
        );
        assert!(m.diverged());
    }
}
