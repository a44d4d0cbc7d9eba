//! What varies in a sweep: one [`Distribution`] per parameter, and the rule
//! that turns `(seed, run index)` into the parameter values of that run.
//!
//! # The per-run rule (also implemented by `scripts/dask_sweep.py`)
//!
//! Parameters are numbered `j = 0, 1, ...` in the order they were given.
//! For run `i` of a sweep with seed `s`:
//! * a **grid** parameter takes value number `g_j` of its list, where the
//!   grid point `g = i mod G` (G = product of the grid lengths) is written in
//!   mixed radix, the first grid parameter varying fastest;
//! * a **uniform** or **normal** parameter uses `p = unit(s, i, j)`
//!   ([`super::random`]): `low + p*(high-low)`, or
//!   `mean + inv_normal_cdf(p)*std`;
//! * a **fixed** value is the same in every run.
//!
//! So a run's values depend on nothing but `(seed, i)`; with `runs = k*G`
//! every grid point gets `k` random draws.

use std::fmt;

use super::random::{inv_normal_cdf, unit};
use crate::error::{Error, Result};
use crate::value::format_real;

/// How one parameter varies over the runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// The same value in every run.
    Fixed(f64),
    /// Uniform on `[low, high]`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Normal with mean and standard deviation (not truncated).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// Every value of a list, combined with the other grids (a full factorial).
    Grid(Vec<f64>),
}

impl Distribution {
    /// Parses `uniform:LOW:HIGH`, `normal:MEAN:STD`, `grid:START:STOP:STEP`
    /// (START, START+STEP, ..., STOP), `values:V1,V2,...` or a plain number.
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        let t = text.trim();
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("'{s}' is not a finite number"))
        };
        let fields: Vec<&str> = t.split(':').collect();
        match fields.as_slice() {
            [v] => Ok(Distribution::Fixed(number(v)?)),
            ["uniform", a, b] => {
                let (low, high) = (number(a)?, number(b)?);
                if high < low {
                    return Err(format!(
                        "uniform:{a}:{b}: the upper bound is below the lower"
                    ));
                }
                Ok(Distribution::Uniform { low, high })
            }
            ["normal", m, s] => {
                let (mean, std) = (number(m)?, number(s)?);
                if std < 0.0 {
                    return Err(format!(
                        "normal:{m}:{s}: the standard deviation is negative"
                    ));
                }
                Ok(Distribution::Normal { mean, std })
            }
            ["grid", a, b, h] => grid(number(a)?, number(b)?, number(h)?).map(Distribution::Grid),
            ["values", list] => {
                let values = list
                    .split(',')
                    .map(number)
                    .collect::<std::result::Result<Vec<_>, _>>()?;
                Ok(Distribution::Grid(values))
            }
            _ => Err(format!(
                "'{t}' is not a distribution: use uniform:LOW:HIGH, normal:MEAN:STD, \
                 grid:START:STOP:STEP, values:V1,V2,... or a number"
            )),
        }
    }

    /// Whether runs draw random numbers for it.
    pub fn is_random(&self) -> bool {
        matches!(
            self,
            Distribution::Uniform { .. } | Distribution::Normal { .. }
        )
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Distribution::Fixed(v) => write!(f, "{}", format_real(*v)),
            Distribution::Uniform { low, high } => {
                write!(f, "uniform:{}:{}", format_real(*low), format_real(*high))
            }
            Distribution::Normal { mean, std } => {
                write!(f, "normal:{}:{}", format_real(*mean), format_real(*std))
            }
            Distribution::Grid(v) => {
                let list: Vec<String> = v.iter().map(|x| format_real(*x)).collect();
                write!(f, "values:{}", list.join(","))
            }
        }
    }
}

/// The values `start + k*step` (a product, not a running sum) up to `stop`;
/// the last value is `stop` itself when `(stop-start)/step` is within 1e-9
/// of an integer (as for the time grid), else the last multiple below it.
pub fn grid(start: f64, stop: f64, step: f64) -> std::result::Result<Vec<f64>, String> {
    if start == stop {
        return Ok(vec![start]);
    }
    if step.is_nan() || step <= 0.0 || stop < start {
        return Err(format!(
            "grid:{start}:{stop}:{step}: need START <= STOP and a positive STEP"
        ));
    }
    let ratio = (stop - start) / step;
    if ratio > 1e6 {
        return Err(format!(
            "grid:{start}:{stop}:{step} has more than a million values"
        ));
    }
    let mut values = Vec::new();
    if (ratio - ratio.round()).abs() <= 1e-9 * ratio.max(1.0) {
        let n = ratio.round() as usize;
        values.extend((0..n).map(|k| start + k as f64 * step));
        values.push(stop);
    } else {
        let n = ratio.floor() as usize;
        values.extend((0..=n).map(|k| start + k as f64 * step));
    }
    Ok(values)
}

/// One varied parameter: `component.variable` and its distribution.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// `component.variable`.
    pub name: String,
    /// How it varies.
    pub distribution: Distribution,
}

impl ParamSpec {
    /// Parses `component.variable=DISTRIBUTION` (see [`Distribution::parse`]).
    pub fn parse(text: &str) -> Result<Self> {
        let (name, dist) = text.split_once('=').ok_or_else(|| {
            Error::Config(format!(
                "--param '{text}': expected component.variable=DISTRIBUTION, e.g. plant.m=uniform:0.07:0.13"
            ))
        })?;
        let distribution =
            Distribution::parse(dist).map_err(|m| Error::Config(format!("--param {text}: {m}")))?;
        Ok(ParamSpec {
            name: name.trim().to_string(),
            distribution,
        })
    }
}

/// The parameters of a sweep, its seed and its number of runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The seed of every random draw.
    pub seed: u64,
    /// Number of runs (indices `0..runs`).
    pub runs: u64,
    /// The parameters, in the order given (their index `j` keys the draws).
    pub params: Vec<ParamSpec>,
}

impl Plan {
    /// A plan; `runs` defaults to the number of grid points, and is required
    /// when a parameter is random.
    pub fn new(seed: u64, runs: Option<u64>, params: Vec<ParamSpec>) -> Result<Self> {
        let mut seen = std::collections::HashSet::new();
        for p in &params {
            if !seen.insert(p.name.as_str()) {
                return Err(Error::Config(format!("--param {} is given twice", p.name)));
            }
        }
        let plan = Plan {
            seed,
            runs: 0,
            params,
        };
        let g = plan.grid_points();
        let runs = match runs {
            Some(0) => return Err(Error::Config("--runs must be at least 1".into())),
            Some(n) => n,
            None if plan.params.iter().any(|p| p.distribution.is_random()) => {
                return Err(Error::Config(
                    "a uniform or normal parameter needs --runs (how many draws)".into(),
                ));
            }
            None => g,
        };
        Ok(Plan { runs, ..plan })
    }

    /// G, the number of points of the full-factorial grid (1 without grids).
    pub fn grid_points(&self) -> u64 {
        self.params
            .iter()
            .map(|p| match &p.distribution {
                Distribution::Grid(v) => v.len() as u64,
                _ => 1,
            })
            .product()
    }

    /// The value of every parameter in run `run` (the rule in the module
    /// documentation), in parameter order.
    pub fn values(&self, run: u64) -> Vec<f64> {
        let mut g = run % self.grid_points().max(1);
        self.params
            .iter()
            .enumerate()
            .map(|(j, p)| match &p.distribution {
                Distribution::Fixed(v) => *v,
                Distribution::Uniform { low, high } => {
                    low + unit(self.seed, run, j as u64) * (high - low)
                }
                Distribution::Normal { mean, std } => {
                    mean + inv_normal_cdf(unit(self.seed, run, j as u64)) * std
                }
                Distribution::Grid(v) => {
                    let n = v.len() as u64;
                    let k = g % n;
                    g /= n;
                    v[k as usize]
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_form() {
        assert_eq!(
            Distribution::parse("uniform:0.07:0.13").unwrap(),
            Distribution::Uniform {
                low: 0.07,
                high: 0.13
            }
        );
        assert_eq!(
            Distribution::parse("normal:0.5:0.05").unwrap(),
            Distribution::Normal {
                mean: 0.5,
                std: 0.05
            }
        );
        assert_eq!(
            Distribution::parse("grid:20:30:5").unwrap(),
            Distribution::Grid(vec![20.0, 25.0, 30.0])
        );
        assert_eq!(
            Distribution::parse("values:1,0").unwrap(),
            Distribution::Grid(vec![1.0, 0.0])
        );
        assert_eq!(Distribution::parse("3").unwrap(), Distribution::Fixed(3.0));
        assert!(Distribution::parse("uniform:2:1").is_err());
        assert!(Distribution::parse("gauss:1:2").is_err());
        assert!(Distribution::parse("normal:1:-1").is_err());
    }

    #[test]
    fn grid_ends_at_stop_and_is_multiplied() {
        // 0.1 + 2*0.1 accumulated is 0.30000000000000004; the last value is stop.
        assert_eq!(grid(0.1, 0.3, 0.1).unwrap(), vec![0.1, 0.2, 0.3]);
        assert_eq!(
            grid(0.0, 1.0, 0.3).unwrap(),
            vec![0.0, 0.3, 0.6, 0.8999999999999999]
        );
        assert_eq!(grid(2.0, 2.0, 1.0).unwrap(), vec![2.0]);
    }

    #[test]
    fn grid_points_cycle_first_parameter_fastest() {
        let params = vec![
            ParamSpec::parse("a.x=values:1,2").unwrap(),
            ParamSpec::parse("a.y=uniform:0:1").unwrap(),
            ParamSpec::parse("a.z=grid:10:30:10").unwrap(),
        ];
        let plan = Plan::new(1, Some(12), params).unwrap();
        assert_eq!(plan.grid_points(), 6);
        let xz: Vec<(f64, f64)> = (0..12)
            .map(|i| {
                let v = plan.values(i);
                (v[0], v[2])
            })
            .collect();
        assert_eq!(
            &xz[..6],
            &[
                (1.0, 10.0),
                (2.0, 10.0),
                (1.0, 20.0),
                (2.0, 20.0),
                (1.0, 30.0),
                (2.0, 30.0)
            ]
        );
        assert_eq!(&xz[..6], &xz[6..]);
        // The random parameter is drawn per run, not per grid point.
        assert_ne!(plan.values(0)[1], plan.values(6)[1]);
    }

    #[test]
    fn values_depend_only_on_seed_and_run() {
        let params = vec![
            ParamSpec::parse("plant.m=uniform:0.07:0.13").unwrap(),
            ParamSpec::parse("plant.l=normal:0.5:0.05").unwrap(),
        ];
        let a = Plan::new(1, Some(1000), params.clone()).unwrap();
        let b = Plan::new(1, Some(10), params.clone()).unwrap();
        let c = Plan::new(2, Some(10), params).unwrap();
        for i in 0..10 {
            assert_eq!(a.values(i), b.values(i));
            assert_ne!(a.values(i), c.values(i));
        }
        // Sample moments of 1000 draws: mean of U(0.07, 0.13) is 0.1 (sd of the
        // mean 0.017/sqrt(1000) = 5.5e-4), of N(0.5, 0.05) is 0.5 (sd 1.6e-3).
        let (mut sm, mut sl, mut sl2) = (0.0, 0.0, 0.0);
        for i in 0..1000 {
            let v = a.values(i);
            assert!((0.07..=0.13).contains(&v[0]));
            sm += v[0];
            sl += v[1];
            sl2 += v[1] * v[1];
        }
        let (mm, ml) = (sm / 1000.0, sl / 1000.0);
        let sdl = (sl2 / 1000.0 - ml * ml).sqrt();
        assert!((mm - 0.1).abs() < 3e-3, "{mm}");
        assert!((ml - 0.5).abs() < 8e-3, "{ml}");
        assert!((sdl - 0.05).abs() < 5e-3, "{sdl}");
    }

    #[test]
    fn runs_default_to_the_grid_and_are_required_for_random_draws() {
        let g = vec![ParamSpec::parse("ctrl.c=grid:20:30:5").unwrap()];
        assert_eq!(Plan::new(0, None, g).unwrap().runs, 3);
        let r = vec![ParamSpec::parse("plant.m=uniform:0:1").unwrap()];
        assert!(Plan::new(0, None, r).is_err());
        let twice = vec![
            ParamSpec::parse("plant.m=1").unwrap(),
            ParamSpec::parse("plant.m=2").unwrap(),
        ];
        assert!(Plan::new(0, None, twice).is_err());
    }
}
