//! `fuzzy-eval`: evaluate a MATLAB `.fis` file (or one membership function)
//! from the command line, for cross-checks against other implementations.
//!
//! ```text
//! fuzzy-eval [--fired] [--points N] [--clip] SYSTEM.fis   < inputs
//! fuzzy-eval --mf TYPE P1 P2 ...                          < x values
//! ```
//!
//! Each stdin line holds one input vector (numbers separated by spaces or
//! commas; blank lines are skipped). Each output line holds the outputs with
//! 17 significant digits, separated by spaces; with `--fired`, a last column
//! is 1 when a rule fired and 0 when the range midpoint was returned. A line
//! that cannot be evaluated prints `NaN` for each output, the reason on
//! stderr, and the exit status is 1 at the end.

use fuzzy_logic::{EvalOptions, Evaluator, MembershipFunction, parse_fis};
use std::io::{self, BufRead, Write};
use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: fuzzy-eval [--fired] [--points N] [--clip] SYSTEM.fis < inputs");
    eprintln!("       fuzzy-eval --mf TYPE P1 P2 ... < x values");
    ExitCode::from(2)
}

fn numbers(line: &str) -> Result<Vec<f64>, String> {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("'{t}' is not a number"))
        })
        .collect()
}

fn format17(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.16e}")
    } else {
        format!("{x}")
    }
}

fn run_mf(args: &[String]) -> ExitCode {
    let Some((type_name, params)) = args.split_first() else {
        return usage();
    };
    let params = match numbers(&params.join(" ")) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("fuzzy-eval: {e}");
            return ExitCode::from(2);
        }
    };
    let Some(mf) = MembershipFunction::from_params(type_name, &params) else {
        eprintln!(
            "fuzzy-eval: '{type_name}' with {} parameters is not a MATLAB membership function",
            params.len()
        );
        return ExitCode::from(2);
    };
    let stdout = io::stdout();
    let mut out = stdout.lock();
    let mut failed = false;
    for line in io::stdin().lock().lines() {
        let Ok(line) = line else { break };
        if line.trim().is_empty() {
            continue;
        }
        match numbers(&line) {
            Ok(xs) => {
                let values: Vec<String> = xs.iter().map(|&x| format17(mf.eval(x))).collect();
                let _ = writeln!(out, "{}", values.join(" "));
            }
            Err(e) => {
                eprintln!("fuzzy-eval: {e}");
                failed = true;
                let _ = writeln!(out, "NaN");
            }
        }
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--mf") {
        return run_mf(&args[1..]);
    }
    let mut fired_column = false;
    let mut options = EvalOptions::default();
    let mut path = None;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--fired" => fired_column = true,
            "--clip" => options.clip_inputs = true,
            "--points" => match it.next().and_then(|n| n.parse().ok()) {
                Some(n) => options.grid_points = n,
                None => return usage(),
            },
            other if path.is_none() && !other.starts_with("--") => path = Some(other.to_string()),
            _ => return usage(),
        }
    }
    let Some(path) = path else { return usage() };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("fuzzy-eval: cannot read {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let fis = match parse_fis(&text) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("fuzzy-eval: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let mut evaluator = match Evaluator::with_options(&fis, options) {
        Ok(ev) => ev,
        Err(e) => {
            eprintln!("fuzzy-eval: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let mut outputs = vec![0.0; fis.outputs.len()];
    let stdout = io::stdout();
    let mut out = stdout.lock();
    let mut failed = false;
    for line in io::stdin().lock().lines() {
        let Ok(line) = line else { break };
        if line.trim().is_empty() {
            continue;
        }
        let result = numbers(&line).and_then(|inputs| {
            evaluator
                .try_eval(&fis, &inputs, &mut outputs)
                .map_err(|e| e.to_string())
        });
        let fired = match result {
            Ok(report) => report.any_rule_fired,
            Err(e) => {
                eprintln!("fuzzy-eval: {e}");
                failed = true;
                outputs.fill(f64::NAN);
                false
            }
        };
        let mut fields: Vec<String> = outputs.iter().map(|&y| format17(y)).collect();
        if fired_column {
            fields.push(if fired { "1" } else { "0" }.to_string());
        }
        let _ = writeln!(out, "{}", fields.join(" "));
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
