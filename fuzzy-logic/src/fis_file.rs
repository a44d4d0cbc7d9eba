//! MATLAB `.fis` text files (Fuzzy Logic Toolbox `writefis`/`readfis` format).
//!
//! The format, as `writefis` writes it:
//!
//! ```text
//! [System]
//! Name='fsmc'
//! Type='mamdani'
//! Version=2.0
//! NumInputs=1
//! NumOutputs=1
//! NumRules=3
//! AndMethod='min'
//! OrMethod='max'
//! ImpMethod='min'
//! AggMethod='max'
//! DefuzzMethod='lom'
//!
//! [Input1]
//! Name='s'
//! Range=[-1 1]
//! NumMFs=3
//! MF1='N':'trapmf',[-1 -1 -0.12 0]
//! ...
//!
//! [Output1]
//! ...
//!
//! [Rules]
//! 1, 3 (1) : 1
//! ```
//!
//! A rule line is `antecedents, consequents (weight) : connective`, with one
//! integer per input and per output (negative = NOT, 0 = don't care) and
//! connective 1 = AND, 2 = OR.
//!
//! Numbers are written like MATLAB's `mat2str` (`%.15g`: `-0.12`, `1`,
//! `1e-05`, `Inf`), with 16 or 17 significant digits only when 15 would not
//! read back as the same `f64`. So `write_fis(&parse_fis(t)?) == t` for files
//! written by MATLAB, and `parse_fis(&write_fis(&fis)) == Ok(fis)` for every
//! valid system.
//!
//! The parser accepts blank lines and `%` comment lines anywhere, `\r\n` line
//! ends, the `[System]` keys in any order (`Version` optional and ignored),
//! and commas or spaces between numbers. It never panics: every problem is a
//! [`FisParseError`] with the 1-based line number.

use crate::fis::{
    AggMethod, AndMethod, Connective, DefuzzMethod, Fis, FisKind, FuzzyVariable, ImpMethod,
    NamedMf, OrMethod, OutputMf, Rule,
};
use crate::membership::MembershipFunction;
use std::fmt::{self, Write as _};

/// A `.fis` text that cannot be read: where, what was expected, what was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FisParseError {
    /// 1-based line number (the line after the last one for a missing end).
    pub line: usize,
    /// What the parser expected there.
    pub expected: String,
    /// What it found instead.
    pub found: String,
}

impl fmt::Display for FisParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}: expected {}, found {}",
            self.line, self.expected, self.found
        )
    }
}

impl std::error::Error for FisParseError {}

fn err<T>(
    line: usize,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> Result<T, FisParseError> {
    Err(FisParseError {
        line,
        expected: expected.into(),
        found: found.into(),
    })
}

/// Shortens a line for an error message (at most 60 characters, quoted).
fn shown(text: &str) -> String {
    let mut s: String = text.chars().take(60).collect();
    if text.chars().count() > 60 {
        s.push_str("...");
    }
    format!("'{s}'")
}

/// The meaningful lines of a file: (1-based number, trimmed text).
struct Lines<'a> {
    lines: Vec<(usize, &'a str)>,
    next: usize,
    end_line: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        let mut lines = Vec::new();
        let mut count = 0;
        for (i, raw) in text.split('\n').enumerate() {
            count = i + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('%') {
                continue;
            }
            lines.push((i + 1, line));
        }
        // A trailing newline does not start a new line for error messages.
        let end_line = if text.is_empty() || text.ends_with('\n') {
            count
        } else {
            count + 1
        };
        Self {
            lines,
            next: 0,
            end_line,
        }
    }

    fn peek(&self) -> Option<(usize, &'a str)> {
        self.lines.get(self.next).copied()
    }

    fn take(&mut self, expected: &str) -> Result<(usize, &'a str), FisParseError> {
        match self.peek() {
            Some(line) => {
                self.next += 1;
                Ok(line)
            }
            None => err(self.end_line, expected, "end of file"),
        }
    }
}

/// Splits `key=value` (spaces around `=` allowed).
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (key, value) = line.split_once('=')?;
    Some((key.trim(), value.trim()))
}

/// The text between single quotes: `'abc'` -> `abc`.
fn quoted(value: &str) -> Option<&str> {
    let inner = value.strip_prefix('\'')?.strip_suffix('\'')?;
    if inner.contains('\'') {
        None
    } else {
        Some(inner)
    }
}

fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return None;
    }
    t.parse::<f64>().ok()
}

/// `[a b c]` (spaces and/or commas) -> numbers.
fn number_list(value: &str) -> Option<Vec<f64>> {
    let inner = value.trim().strip_prefix('[')?.strip_suffix(']')?;
    inner
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(parse_number)
        .collect()
}

fn parse_count(line: usize, value: &str, what: &str) -> Result<usize, FisParseError> {
    match value.trim().parse::<usize>() {
        Ok(n) => Ok(n),
        Err(_) => err(
            line,
            format!("a non-negative integer for {what}"),
            shown(value),
        ),
    }
}

#[derive(Default)]
struct SystemSection {
    name: Option<String>,
    kind: Option<FisKind>,
    inputs: Option<usize>,
    outputs: Option<usize>,
    rules: Option<usize>,
    and_method: Option<AndMethod>,
    or_method: Option<OrMethod>,
    imp_method: Option<ImpMethod>,
    agg_method: Option<AggMethod>,
    defuzz_method: Option<DefuzzMethod>,
}

fn method<T>(
    line: usize,
    key: &str,
    value: &str,
    lookup: fn(&str) -> Option<T>,
    names: &[&str],
) -> Result<T, FisParseError> {
    let expected = || {
        format!(
            "{key}= one of {}",
            names
                .iter()
                .map(|n| format!("'{n}'"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let Some(name) = quoted(value) else {
        return err(line, expected(), shown(value));
    };
    match lookup(name) {
        Some(v) => Ok(v),
        None => err(line, expected(), shown(value)),
    }
}

fn is_section_header(line: &str) -> bool {
    line.starts_with('[') && line.ends_with(']') && !line.contains('=')
}

fn parse_system(lines: &mut Lines<'_>) -> Result<(SystemSection, usize), FisParseError> {
    let (n, first) = lines.take("[System]")?;
    if first != "[System]" {
        return err(n, "[System]", shown(first));
    }
    let mut sys = SystemSection::default();
    while let Some((n, line)) = lines.peek() {
        if is_section_header(line) {
            break;
        }
        lines.next += 1;
        let Some((key, value)) = key_value(line) else {
            return err(n, "Key=value in [System]", shown(line));
        };
        let string = |what: &str| match quoted(value) {
            Some(s) => Ok(s.to_string()),
            None => err(n, format!("{what}='...' (a quoted string)"), shown(value)),
        };
        match key {
            "Name" => sys.name = Some(string("Name")?),
            "Type" => {
                let t = string("Type")?;
                sys.kind = match FisKind::from_matlab_name(&t) {
                    Some(k) => Some(k),
                    None => return err(n, "Type='mamdani' or Type='sugeno'", shown(value)),
                };
            }
            "Version" => {
                if parse_number(value).is_none() {
                    return err(n, "Version=<number>", shown(value));
                }
            }
            "NumInputs" => sys.inputs = Some(parse_count(n, value, "NumInputs")?),
            "NumOutputs" => sys.outputs = Some(parse_count(n, value, "NumOutputs")?),
            "NumRules" => sys.rules = Some(parse_count(n, value, "NumRules")?),
            "AndMethod" => {
                sys.and_method = Some(method(
                    n,
                    key,
                    value,
                    AndMethod::from_matlab_name,
                    AndMethod::all_matlab_names(),
                )?);
            }
            "OrMethod" => {
                sys.or_method = Some(method(
                    n,
                    key,
                    value,
                    OrMethod::from_matlab_name,
                    OrMethod::all_matlab_names(),
                )?);
            }
            "ImpMethod" => {
                sys.imp_method = Some(method(
                    n,
                    key,
                    value,
                    ImpMethod::from_matlab_name,
                    ImpMethod::all_matlab_names(),
                )?);
            }
            "AggMethod" => {
                sys.agg_method = Some(method(
                    n,
                    key,
                    value,
                    AggMethod::from_matlab_name,
                    AggMethod::all_matlab_names(),
                )?);
            }
            "DefuzzMethod" => {
                sys.defuzz_method = Some(method(
                    n,
                    key,
                    value,
                    DefuzzMethod::from_matlab_name,
                    DefuzzMethod::all_matlab_names(),
                )?);
            }
            _ => {
                return err(
                    n,
                    "a [System] key (Name, Type, Version, NumInputs, NumOutputs, NumRules, AndMethod, OrMethod, ImpMethod, AggMethod, DefuzzMethod)",
                    shown(key),
                );
            }
        }
    }
    let end = lines.peek().map_or(lines.end_line, |(n, _)| n);
    Ok((sys, end))
}

/// A parsed MF line: label, type name, parameters.
struct MfLine<'a> {
    label: &'a str,
    type_name: &'a str,
    params: Vec<f64>,
}

/// `MFk='label':'type',[p1 p2 ...]`.
fn parse_mf_line<'a>(n: usize, line: &'a str, k: usize) -> Result<MfLine<'a>, FisParseError> {
    let expected = format!("MF{k}='label':'type',[parameters]");
    let Some((key, value)) = line.split_once('=') else {
        return err(n, expected, shown(line));
    };
    if key.trim() != format!("MF{k}") {
        return err(n, expected, shown(line));
    }
    let value = value.trim();
    // 'label':'type',[...]
    let Some(rest) = value.strip_prefix('\'') else {
        return err(n, expected, shown(line));
    };
    let Some((label, rest)) = rest.split_once('\'') else {
        return err(n, expected, shown(line));
    };
    let Some(rest) = rest.trim_start().strip_prefix(':') else {
        return err(n, expected, shown(line));
    };
    let Some(rest) = rest.trim_start().strip_prefix('\'') else {
        return err(n, expected, shown(line));
    };
    let Some((type_name, rest)) = rest.split_once('\'') else {
        return err(n, expected, shown(line));
    };
    let Some(rest) = rest.trim_start().strip_prefix(',') else {
        return err(n, expected, shown(line));
    };
    let Some(params) = number_list(rest) else {
        return err(
            n,
            "a parameter list [p1 p2 ...] of numbers",
            shown(rest.trim()),
        );
    };
    Ok(MfLine {
        label,
        type_name,
        params,
    })
}

/// A variable section as read: name, range, and MF lines with their numbers.
type RawVariable<'a> = (String, [f64; 2], Vec<(usize, MfLine<'a>)>);

/// Header, Name, Range, NumMFs and MF lines of `[Input k]` / `[Output k]`.
/// Returns the variable with raw MF lines and their line numbers.
fn parse_variable<'a>(
    lines: &mut Lines<'a>,
    section: &str,
) -> Result<RawVariable<'a>, FisParseError> {
    let header = format!("[{section}]");
    let (n, line) = lines.take(&header)?;
    if line != header {
        return err(n, header, shown(line));
    }
    let mut name = None;
    let mut range = None;
    let mut count = None;
    let mut header_line = n;
    while name.is_none() || range.is_none() || count.is_none() {
        let (n, line) = lines.take(&format!("Name, Range and NumMFs of {header}"))?;
        header_line = n;
        let Some((key, value)) = key_value(line) else {
            return err(
                n,
                format!("Name=, Range= or NumMFs= in {header}"),
                shown(line),
            );
        };
        match key {
            "Name" if name.is_none() => match quoted(value) {
                Some(s) => name = Some(s.to_string()),
                None => return err(n, "Name='...' (a quoted string)", shown(value)),
            },
            "Range" if range.is_none() => match number_list(value).as_deref() {
                Some(&[lo, hi]) => range = Some([lo, hi]),
                _ => return err(n, "Range=[lo hi] (two numbers)", shown(value)),
            },
            "NumMFs" if count.is_none() => count = Some(parse_count(n, value, "NumMFs")?),
            _ => {
                return err(
                    n,
                    format!("Name=, Range= or NumMFs= (once each) in {header}"),
                    shown(line),
                );
            }
        }
    }
    let (Some(name), Some(range), Some(count)) = (name, range, count) else {
        return err(
            header_line,
            "Name, Range and NumMFs",
            "an incomplete section",
        );
    };
    if !(range[0].is_finite() && range[1].is_finite() && range[0] <= range[1]) {
        return err(
            header_line,
            "a range [lo hi] with finite lo <= hi",
            format!("[{} {}]", range[0], range[1]),
        );
    }
    let mut mfs = Vec::new();
    for k in 1..=count {
        let (n, line) = lines.take(&format!("MF{k} of {header}"))?;
        mfs.push((n, parse_mf_line(n, line, k)?));
    }
    Ok((name, range, mfs))
}

fn input_mf(n: usize, mf: &MfLine<'_>) -> Result<MembershipFunction, FisParseError> {
    let Some(expected_count) = MembershipFunction::param_count(mf.type_name) else {
        return err(
            n,
            "an MF type (trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, zmf, smf, pimf)",
            shown(mf.type_name),
        );
    };
    let Some(function) = MembershipFunction::from_params(mf.type_name, &mf.params) else {
        return err(
            n,
            format!("{expected_count} parameters for {}", mf.type_name),
            format!("{}", mf.params.len()),
        );
    };
    if let Err(e) = function.check() {
        return err(n, "valid MF parameters", e.to_string());
    }
    Ok(function)
}

fn output_mf(
    n: usize,
    mf: &MfLine<'_>,
    kind: FisKind,
    input_count: usize,
) -> Result<OutputMf, FisParseError> {
    match (kind, mf.type_name) {
        (FisKind::Sugeno, "constant") => match mf.params.as_slice() {
            [c] if !c.is_nan() => Ok(OutputMf::Constant(*c)),
            _ => err(
                n,
                "one number for a constant output",
                format!("{:?}", mf.params),
            ),
        },
        (FisKind::Sugeno, "linear") => {
            if mf.params.len() != input_count + 1 || mf.params.iter().any(|p| p.is_nan()) {
                err(
                    n,
                    format!(
                        "{} numbers for a linear output (one per input plus the constant)",
                        input_count + 1
                    ),
                    format!("{:?}", mf.params),
                )
            } else {
                Ok(OutputMf::Linear(mf.params.clone()))
            }
        }
        (FisKind::Sugeno, other) => err(
            n,
            "'constant' or 'linear' for a Sugeno output",
            shown(other),
        ),
        (FisKind::Mamdani, "constant" | "linear") => err(
            n,
            "a fuzzy set type for a Mamdani output",
            shown(mf.type_name),
        ),
        (FisKind::Mamdani, _) => input_mf(n, mf).map(OutputMf::Set),
    }
}

fn int_list(text: &str) -> Option<Vec<i32>> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<i32>().ok())
        .collect()
}

/// `a1 a2, c1 c2 (w) : k`.
fn parse_rule(n: usize, line: &str, fis: &Fis) -> Result<Rule, FisParseError> {
    let (ni, no) = (fis.inputs.len(), fis.outputs.len());
    let expected = format!("a rule 'antecedents({ni}), consequents({no}) (weight) : 1 or 2'");
    let Some((ante, rest)) = line.split_once(',') else {
        return err(n, expected, shown(line));
    };
    let Some((cons, rest)) = rest.split_once('(') else {
        return err(n, expected, shown(line));
    };
    let Some((weight, rest)) = rest.split_once(')') else {
        return err(n, expected, shown(line));
    };
    let Some(connective) = rest.trim().strip_prefix(':') else {
        return err(n, expected, shown(line));
    };
    let (Some(antecedent), Some(consequent)) = (int_list(ante), int_list(cons)) else {
        return err(n, expected, shown(line));
    };
    if antecedent.len() != ni {
        return err(
            n,
            format!("{ni} antecedent index(es)"),
            format!("{}", antecedent.len()),
        );
    }
    if consequent.len() != no {
        return err(
            n,
            format!("{no} consequent index(es)"),
            format!("{}", consequent.len()),
        );
    }
    let Some(weight) = parse_number(weight).filter(|w| w.is_finite() && *w >= 0.0) else {
        return err(
            n,
            "a finite rule weight >= 0 in parentheses",
            shown(weight.trim()),
        );
    };
    let connective = match connective.trim() {
        "1" => Connective::And,
        "2" => Connective::Or,
        other => return err(n, "connective 1 (AND) or 2 (OR) after ':'", shown(other)),
    };
    for (j, (&idx, var)) in antecedent.iter().zip(&fis.inputs).enumerate() {
        if idx.unsigned_abs() as usize > var.mfs.len() {
            return err(
                n,
                format!("an MF index of input {} within +-{}", j + 1, var.mfs.len()),
                idx.to_string(),
            );
        }
    }
    for (j, (&idx, var)) in consequent.iter().zip(&fis.outputs).enumerate() {
        if idx.unsigned_abs() as usize > var.mfs.len() {
            return err(
                n,
                format!("an MF index of output {} within +-{}", j + 1, var.mfs.len()),
                idx.to_string(),
            );
        }
        if fis.kind == FisKind::Sugeno && idx < 0 {
            return err(
                n,
                "a non-negative consequent (Sugeno systems allow no NOT)",
                idx.to_string(),
            );
        }
    }
    if antecedent.iter().all(|&i| i == 0) {
        return err(
            n,
            "at least one non-zero antecedent (a premise)",
            shown(ante.trim()),
        );
    }
    Ok(Rule {
        antecedent,
        consequent,
        weight,
        connective,
    })
}

/// Reads a MATLAB `.fis` text. Never panics.
pub fn parse_fis(text: &str) -> Result<Fis, FisParseError> {
    let mut lines = Lines::new(text);
    let (sys, end) = parse_system(&mut lines)?;
    let missing = |key: &str| FisParseError {
        line: end,
        expected: format!("{key}= in [System]"),
        found: "no such key".into(),
    };
    let name = sys.name.ok_or_else(|| missing("Name"))?;
    let kind = sys.kind.ok_or_else(|| missing("Type"))?;
    let input_count = sys.inputs.ok_or_else(|| missing("NumInputs"))?;
    let output_count = sys.outputs.ok_or_else(|| missing("NumOutputs"))?;
    let rule_count = sys.rules.ok_or_else(|| missing("NumRules"))?;
    let mut fis = Fis {
        name,
        kind,
        and_method: sys.and_method.ok_or_else(|| missing("AndMethod"))?,
        or_method: sys.or_method.ok_or_else(|| missing("OrMethod"))?,
        imp_method: sys.imp_method.ok_or_else(|| missing("ImpMethod"))?,
        agg_method: sys.agg_method.ok_or_else(|| missing("AggMethod"))?,
        defuzz_method: sys.defuzz_method.ok_or_else(|| missing("DefuzzMethod"))?,
        inputs: Vec::new(),
        outputs: Vec::new(),
        rules: Vec::new(),
    };
    let sugeno_defuzz = matches!(
        fis.defuzz_method,
        DefuzzMethod::Wtaver | DefuzzMethod::Wtsum
    );
    if sugeno_defuzz != (kind == FisKind::Sugeno) {
        return err(
            end,
            format!(
                "a defuzzification method for a {} system",
                kind.matlab_name()
            ),
            format!("'{}'", fis.defuzz_method.matlab_name()),
        );
    }
    if input_count == 0 || output_count == 0 {
        return err(
            end,
            "NumInputs >= 1 and NumOutputs >= 1",
            format!("{input_count} and {output_count}"),
        );
    }
    for i in 1..=input_count {
        let (name, range, mf_lines) = parse_variable(&mut lines, &format!("Input{i}"))?;
        let mut var = FuzzyVariable::new(name, range);
        for (n, mf) in &mf_lines {
            var.mfs.push(NamedMf::new(mf.label, input_mf(*n, mf)?));
        }
        fis.inputs.push(var);
    }
    for i in 1..=output_count {
        let (name, range, mf_lines) = parse_variable(&mut lines, &format!("Output{i}"))?;
        let mut var = FuzzyVariable::new(name, range);
        for (n, mf) in &mf_lines {
            var.mfs.push(NamedMf::new(
                mf.label,
                output_mf(*n, mf, kind, input_count)?,
            ));
        }
        fis.outputs.push(var);
    }
    let (n, line) = lines.take("[Rules]")?;
    if line != "[Rules]" {
        return err(n, "[Rules]", shown(line));
    }
    for k in 1..=rule_count {
        let (n, line) = lines.take(&format!("rule {k} of {rule_count}"))?;
        let rule = parse_rule(n, line, &fis)?;
        fis.rules.push(rule);
    }
    if let Some((n, line)) = lines.peek() {
        return err(
            n,
            format!("end of file after {rule_count} rule(s) (NumRules)"),
            shown(line),
        );
    }
    if let Err(e) = fis.validate() {
        return err(lines.end_line, "a valid fuzzy system", e.to_string());
    }
    Ok(fis)
}

/// `%.{precision}g` as C's printf writes it, except that zero (also -0) is
/// `0` and infinities are `Inf`/`-Inf`, as MATLAB writes them.
fn format_g(x: f64, precision: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "Inf".into() } else { "-Inf".into() };
    }
    let p = precision.max(1);
    let sci = format!("{:.*e}", p - 1, x);
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if exponent < -4 || exponent >= p as i32 {
        let sign = if exponent < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa), exponent.unsigned_abs())
    } else {
        let decimals = (p as i32 - 1 - exponent).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    }
}

/// A number as MATLAB's `mat2str` writes it (`%.15g`), with more digits
/// (up to 17) only if needed to read back the same `f64`.
pub fn format_number(x: f64) -> String {
    for precision in 15..=17 {
        let s = format_g(x, precision);
        if x.is_nan() || s.parse::<f64>().ok() == Some(x) || (x.is_infinite()) {
            return s;
        }
    }
    format_g(x, 17)
}

fn number_vector(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| format_number(v)).collect();
    format!("[{}]", items.join(" "))
}

fn int_vector(values: &[i32]) -> String {
    values
        .iter()
        .map(i32::to_string)
        .collect::<Vec<_>>()
        .join(" ")
}

fn write_variable<M>(
    out: &mut String,
    section: &str,
    var: &FuzzyVariable<M>,
    mf_text: impl Fn(&M) -> (String, String),
) {
    let _ = writeln!(out, "\n[{section}]");
    let _ = writeln!(out, "Name='{}'", var.name);
    let _ = writeln!(out, "Range={}", number_vector(&var.range));
    let _ = writeln!(out, "NumMFs={}", var.mfs.len());
    for (k, mf) in var.mfs.iter().enumerate() {
        let (type_name, params) = mf_text(&mf.mf);
        let _ = writeln!(out, "MF{}='{}':'{}',{}", k + 1, mf.name, type_name, params);
    }
}

/// Writes a system in the format of MATLAB's `writefis` (see the module
/// documentation). The result ends with a newline.
pub fn write_fis(fis: &Fis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "[System]");
    let _ = writeln!(out, "Name='{}'", fis.name);
    let _ = writeln!(out, "Type='{}'", fis.kind.matlab_name());
    let _ = writeln!(out, "Version=2.0");
    let _ = writeln!(out, "NumInputs={}", fis.inputs.len());
    let _ = writeln!(out, "NumOutputs={}", fis.outputs.len());
    let _ = writeln!(out, "NumRules={}", fis.rules.len());
    let _ = writeln!(out, "AndMethod='{}'", fis.and_method.matlab_name());
    let _ = writeln!(out, "OrMethod='{}'", fis.or_method.matlab_name());
    let _ = writeln!(out, "ImpMethod='{}'", fis.imp_method.matlab_name());
    let _ = writeln!(out, "AggMethod='{}'", fis.agg_method.matlab_name());
    let _ = writeln!(out, "DefuzzMethod='{}'", fis.defuzz_method.matlab_name());
    for (i, var) in fis.inputs.iter().enumerate() {
        write_variable(&mut out, &format!("Input{}", i + 1), var, |mf| {
            (mf.type_name().to_string(), number_vector(&mf.params()))
        });
    }
    for (i, var) in fis.outputs.iter().enumerate() {
        write_variable(&mut out, &format!("Output{}", i + 1), var, |mf| match mf {
            OutputMf::Set(set) => (set.type_name().to_string(), number_vector(&set.params())),
            OutputMf::Constant(c) => ("constant".to_string(), number_vector(&[*c])),
            OutputMf::Linear(p) => ("linear".to_string(), number_vector(p)),
        });
    }
    let _ = writeln!(out, "\n[Rules]");
    for rule in &fis.rules {
        let connective = match rule.connective {
            Connective::And => 1,
            Connective::Or => 2,
        };
        let _ = writeln!(
            out,
            "{}, {} ({}) : {}",
            int_vector(&rule.antecedent),
            int_vector(&rule.consequent),
            format_number(rule.weight),
            connective
        );
    }
    out
}
