//! The counter-based random numbers of a sweep: every number is a pure
//! function of `(seed, run, parameter)`, so a run's parameters do not depend
//! on how runs are scheduled, on how many workers there are, or on which
//! machine (Rust here, `scripts/dask_sweep.py` in Python) draws them.
//!
//! The scheme, implemented identically in both languages (only integer
//! arithmetic modulo 2^64, exact conversions, `ln` and `sqrt`):
//!
//! 1. `bits = sm(sm(sm(seed) ^ run) ^ parameter)` where `sm` is one
//!    SplitMix64 output (Steele, Lea, Flood 2014) from state `x`:
//!    `z = x + 0x9E3779B97F4A7C15; z = (z ^ z>>30) * 0xBF58476D1CE4E5B9;
//!    z = (z ^ z>>27) * 0x94D049BB133111EB; z ^ z>>31` (wrapping);
//! 2. `p = ((bits >> 12) + 0.5) * 2^-52`, a double in the open interval
//!    (0, 1), from 2^-53 to 1 - 2^-53 (exact: the sum has at most 53
//!    significant bits; with `>> 11` the largest value would round to 1);
//! 3. uniform on `[a, b]`: `a + p * (b - a)`; normal `N(mu, sigma)`:
//!    `mu + inv_normal_cdf(p) * sigma` with Wichura's AS241 (the same
//!    polynomials, in the same Horner order, as CPython's
//!    `statistics.NormalDist.inv_cdf`).

/// One SplitMix64 output from state `x` (the state advanced once).
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64 random bits of parameter `parameter` of run `run` in sweep `seed`.
pub fn bits(seed: u64, run: u64, parameter: u64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ run) ^ parameter)
}

/// The uniform number in (0, 1) of parameter `parameter` of run `run`:
/// `((bits >> 12) + 0.5) * 2^-52`, never 0 nor 1.
pub fn unit(seed: u64, run: u64, parameter: u64) -> f64 {
    to_unit(bits(seed, run, parameter))
}

/// `((bits >> 12) + 0.5) * 2^-52`.
fn to_unit(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * (1.0 / 4_503_599_627_370_496.0)
}

/// The standard normal quantile `Phi^-1(p)` for `p` in (0, 1), by Wichura's
/// algorithm AS241 (PPND16, relative accuracy about 1e-16), evaluated in the
/// same order as CPython's `statistics.NormalDist.inv_cdf`.
#[allow(clippy::excessive_precision)]
pub fn inv_normal_cdf(p: f64) -> f64 {
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        let num = (((((((2.5090809287301226727e+3 * r + 3.3430575583588128105e+4) * r
            + 6.7265770927008700853e+4)
            * r
            + 4.5921953931549871457e+4)
            * r
            + 1.3731693765509461125e+4)
            * r
            + 1.9715909503065514427e+3)
            * r
            + 1.3314166789178437745e+2)
            * r
            + 3.3871328727963666080e+0)
            * q;
        let den = ((((((5.2264952788528545610e+3 * r + 2.8729085735721942674e+4) * r
            + 3.9307895800092710610e+4)
            * r
            + 2.1213794301586595867e+4)
            * r
            + 5.3941960214247511077e+3)
            * r
            + 6.8718700749205790830e+2)
            * r
            + 4.2313330701600911252e+1)
            * r
            + 1.0;
        return num / den;
    }
    let r = if q <= 0.0 { p } else { 1.0 - p };
    let r = (-r.ln()).sqrt();
    let (num, den) = if r <= 5.0 {
        let r = r - 1.6;
        let num = ((((((7.74545014278341407640e-4 * r + 2.27238449892691845833e-2) * r
            + 2.41780725177450611770e-1)
            * r
            + 1.27045825245236838258e+0)
            * r
            + 3.64784832476320460504e+0)
            * r
            + 5.76949722146069140550e+0)
            * r
            + 4.63033784615654529590e+0)
            * r
            + 1.42343711074968357734e+0;
        let den = ((((((1.05075007164441684324e-9 * r + 5.47593808499534494600e-4) * r
            + 1.51986665636164571966e-2)
            * r
            + 1.48103976427480074590e-1)
            * r
            + 6.89767334985100004550e-1)
            * r
            + 1.67638483018380384940e+0)
            * r
            + 2.05319162663775882187e+0)
            * r
            + 1.0;
        (num, den)
    } else {
        let r = r - 5.0;
        let num = ((((((2.01033439929228813265e-7 * r + 2.71155556874348757815e-5) * r
            + 1.24266094738807843860e-3)
            * r
            + 2.65321895265761230930e-2)
            * r
            + 2.96560571828504891230e-1)
            * r
            + 1.78482653991729133580e+0)
            * r
            + 5.46378491116411436990e+0)
            * r
            + 6.65790464350110377720e+0;
        let den = ((((((2.04426310338993978564e-15 * r + 1.42151175831644588870e-7) * r
            + 1.84631831751005468180e-5)
            * r
            + 7.86869131145613259100e-4)
            * r
            + 1.48753612908506148525e-2)
            * r
            + 1.36929880922735805310e-1)
            * r
            + 5.99832206555887937690e-1)
            * r
            + 1.0;
        (num, den)
    };
    let x = num / den;
    if q < 0.0 { -x } else { x }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published outputs of SplitMix64 seeded with 1234567 (Rosetta
    /// Code, "Pseudo-random numbers/Splitmix64", generated with Vigna's
    /// `splitmix64.c`); `splitmix64` takes the state before the increment.
    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        let mut state: u64 = 1234567;
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
        ];
        for e in expected {
            assert_eq!(splitmix64(state), e);
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        }
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn unit_is_strictly_inside_zero_one() {
        for run in 0..10_000 {
            let p = unit(7, run, 3);
            assert!(p > 0.0 && p < 1.0);
        }
        // The extreme bit patterns map inside (0, 1) too.
        assert_eq!(to_unit(0), 2f64.powi(-53));
        assert_eq!(to_unit(u64::MAX), 1.0 - 2f64.powi(-53));
    }

    /// Quantiles of the standard normal from tables (Abramowitz & Stegun
    /// 26.2, and the 1e-10 tail from R's qnorm).
    #[test]
    fn normal_quantiles_match_tables() {
        let cases = [
            (0.5, 0.0),
            (0.975, 1.959963984540054),
            (0.025, -1.959963984540054),
            (0.841344746068543, 1.0),
            (0.999, 3.090232306167814),
            (1e-10, -6.361340902404056),
        ];
        for (p, z) in cases {
            let x = inv_normal_cdf(p);
            assert!(
                (x - z).abs() <= 1e-12 * z.abs().max(1.0),
                "p={p}: {x} vs {z}"
            );
        }
    }
}
