//! Random FMI call sequences: generation, execution with checks, shrinking.

pub mod exec;
pub mod ops;

pub use exec::{Case, Finding, Stats, generate, run_case};
pub use ops::{Op, Vars};

/// The smallest sub-sequence of `case.ops` (by removing chunks, then single ops) for which
/// `fails` still holds.
pub fn shrink(case: &Case, mut fails: impl FnMut(&Case) -> bool) -> Case {
    let mut best = case.clone();
    if best.bad_instantiate.is_some() {
        let mut c = best.clone();
        c.bad_instantiate = None;
        if fails(&c) {
            best = c;
        }
    }
    let mut chunk = best.ops.len().div_ceil(2).max(1);
    loop {
        let mut i = 0;
        let mut progressed = false;
        while i < best.ops.len() {
            let mut c = best.clone();
            let end = (i + chunk).min(c.ops.len());
            c.ops.drain(i..end);
            if fails(&c) {
                best = c;
                progressed = true;
            } else {
                i += chunk;
            }
        }
        if chunk == 1 && !progressed {
            return best;
        }
        chunk = (chunk / 2).max(1);
    }
}
