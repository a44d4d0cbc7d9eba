//! `.fis` reading and writing: exact round trips, errors with line numbers,
//! and no panic on any input.

use fuzzy_logic::{
    AggMethod, AndMethod, Connective, DefuzzMethod, Fis, FisKind, FuzzyVariable, ImpMethod,
    MembershipFunction as M, OrMethod, OutputMf, Rule, fis_file::format_number, parse_fis,
    write_fis,
};
use proptest::prelude::*;

const FSMC: &str = include_str!("../../fmu-controller/resources/fsmc.fis");
const SMC_FUZZ: &str = include_str!("../../fmu-controller/resources/smc_fuzz.fis");

/// A two-input Sugeno file in writefis format (the layout of MATLAB's
/// shipped examples), with NOT, don't care, OR and a fractional weight.
const SUGENO: &str = "[System]
Name='two_in'
Type='sugeno'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='x'
Range=[-10 20]
NumMFs=2
MF1='A1':'gbellmf',[2 4 6]
MF2='A2':'gaussmf',[1.5 0.333333333333333]

[Input2]
Name='y'
Range=[0 10]
NumMFs=2
MF1='B1':'pimf',[1 4 5 10]
MF2='B2':'gauss2mf',[1 0 2 3]

[Output1]
Name='z'
Range=[0 20]
NumMFs=2
MF1='c':'constant',[5]
MF2='l':'linear',[1 -2.5 1e-05]

[Rules]
1 -2, 1 (1) : 1
0 2, 2 (0.5) : 2
2 1, 0 (1) : 1
";

#[test]
fn matlab_files_round_trip_exactly() {
    for text in [FSMC, SMC_FUZZ, SUGENO] {
        let fis = parse_fis(text).unwrap();
        assert_eq!(write_fis(&fis), text);
        assert_eq!(parse_fis(&write_fis(&fis)).unwrap(), fis);
    }
}

#[test]
fn sugeno_file_contents() {
    let fis = parse_fis(SUGENO).unwrap();
    assert_eq!(fis.kind, FisKind::Sugeno);
    assert_eq!(
        fis.inputs[0].mfs[1].mf,
        M::Gaussmf {
            sigma: 1.5,
            c: 0.333_333_333_333_333
        }
    );
    assert_eq!(fis.outputs[0].mfs[0].mf, OutputMf::Constant(5.0));
    assert_eq!(
        fis.outputs[0].mfs[1].mf,
        OutputMf::Linear(vec![1.0, -2.5, 1e-5])
    );
    assert_eq!(fis.rules[0], Rule::and(vec![1, -2], vec![1]));
    assert_eq!(
        fis.rules[1],
        Rule {
            weight: 0.5,
            ..Rule::or(vec![0, 2], vec![2])
        }
    );
    assert_eq!(fis.rules[2].consequent, vec![0]);
}

#[test]
fn lenient_input_is_accepted() {
    // CRLF, comments, blank lines, keys in another order, spaces and commas.
    let text = "% written by hand\r\n[System]\r\nType = 'mamdani'\r\nName='fsmc'\r\nNumInputs=1\r\nNumOutputs=1\r\nNumRules=3\r\n\
AndMethod='min'\r\nOrMethod='max'\r\nImpMethod='min'\r\nAggMethod='max'\r\nDefuzzMethod='lom'\r\n\r\n\r\n[Input1]\r\n\
Name='s'\r\nRange=[-1, 1]\r\nNumMFs=3\r\nMF1='N':'trapmf',[-1 -1 -0.12 0]\r\nMF2 = 'Z' : 'trimf' , [ -0.12  0  0.12 ]\r\n\
MF3='P':'trapmf',[0,0.12,1,1]\r\n[Output1]\r\nName='Mu'\r\nRange=[-1 1]\r\nNumMFs=3\r\nMF1='N':'trapmf',[-1 -1 -0.5 0]\r\n\
MF2='Z':'trapmf',[0 0.1 0.2 0.3]\r\nMF3='P':'trapmf',[0 0.5 1 1]\r\n[Rules]\r\n1, 3 (1) : 1\r\n2 , 2 (1):1\r\n3, 3 (1) : 1";
    assert_eq!(parse_fis(text).unwrap(), parse_fis(FSMC).unwrap());
}

fn error_of(text: &str) -> (usize, String) {
    let e = parse_fis(text).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("line {}: expected ", e.line)),
        "{shown}"
    );
    assert!(shown.contains(", found "), "{shown}");
    (e.line, shown)
}

#[test]
fn errors_point_at_the_line() {
    // Unknown MF type on line 18.
    let bad_type = FSMC.replace(
        "'N':'trapmf',[-1 -1 -0.12 0]",
        "'N':'trapezoid',[-1 -1 -0.12 0]",
    );
    assert_eq!(error_of(&bad_type).0, 18);
    // Wrong parameter count on line 19.
    let bad_count = FSMC.replace("'trimf',[-0.12 0 0.12]", "'trimf',[-0.12 0]");
    let (line, text) = error_of(&bad_count);
    assert_eq!(line, 19);
    assert!(text.contains("3 parameters for trimf"), "{text}");
    // Unordered trimf on line 19.
    let unordered = FSMC.replace("'trimf',[-0.12 0 0.12]", "'trimf',[0.12 0 -0.12]");
    assert_eq!(error_of(&unordered).0, 19);
    // Rule index out of range on line 32.
    let bad_rule = FSMC.replace("2, 2 (1) : 1", "2, 4 (1) : 1");
    assert_eq!(error_of(&bad_rule).0, 32);
    // Bad connective.
    let bad_connective = FSMC.replace("3, 3 (1) : 1", "3, 3 (1) : 3");
    assert_eq!(error_of(&bad_connective).0, 33);
    // Unknown method on line 12.
    let bad_method = FSMC.replace("'lom'", "'median'");
    let (line, text) = error_of(&bad_method);
    assert_eq!(line, 12);
    assert!(text.contains("'centroid'"), "{text}");
    // Missing rules: the line after the end.
    let truncated = FSMC.replace("3, 3 (1) : 1\n", "");
    assert_eq!(error_of(&truncated).0, 33);
    // Extra rule.
    let extra = format!("{FSMC}1, 1 (1) : 1\n");
    assert_eq!(error_of(&extra).0, 34);
    // Not a fis file at all.
    assert_eq!(error_of("hello").0, 1);
    assert_eq!(error_of("").0, 1);
    // Sugeno NOT consequent.
    let not_consequent = SUGENO.replace("1 -2, 1 (1) : 1", "1 -2, -1 (1) : 1");
    assert_eq!(error_of(&not_consequent).0, 36);
}

#[test]
fn numbers_are_written_like_mat2str() {
    assert_eq!(format_number(-0.12), "-0.12");
    assert_eq!(format_number(1.0), "1");
    assert_eq!(format_number(-15.0), "-15");
    assert_eq!(format_number(0.0), "0");
    assert_eq!(format_number(-0.0), "0");
    assert_eq!(format_number(1e-5), "1e-05");
    assert_eq!(format_number(0.0001), "0.0001");
    assert_eq!(format_number(123456789012345.0), "123456789012345");
    assert_eq!(format_number(1e15), "1e+15");
    assert_eq!(format_number(1.0 / 3.0), "0.3333333333333333");
    assert_eq!(format_number(0.1 + 0.2), "0.30000000000000004");
    assert_eq!(format_number(f64::INFINITY), "Inf");
    assert_eq!(format_number(f64::NEG_INFINITY), "-Inf");
    assert_eq!(
        format_number(std::f64::consts::PI / 24.0),
        "0.1308996938995747"
    );
}

// ---------------------------------------------------------------- properties

fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        (-1000i32..1000).prop_map(f64::from),
        (-100_000i32..100_000).prop_map(|k| f64::from(k) / 1000.0),
    ]
}

fn label() -> impl Strategy<Value = String> {
    "[A-Za-z0-9_ ]{0,8}"
}

fn any_input_mf() -> impl Strategy<Value = M> {
    (0usize..11, prop::collection::vec(any_number(), 4)).prop_map(|(kind, mut p)| {
        let name = [
            "trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf",
            "zmf", "smf", "pimf",
        ][kind];
        let n = M::param_count(name).unwrap_or(2);
        p.truncate(n);
        if matches!(name, "trimf" | "trapmf") {
            p.sort_by(f64::total_cmp);
        }
        for v in &mut p {
            if *v == 0.0 && matches!(name, "gaussmf" | "gauss2mf" | "gbellmf") {
                *v = 1.0;
            }
        }
        M::from_params(name, &p).unwrap()
    })
}

fn any_fis() -> impl Strategy<Value = Fis> {
    (
        any::<bool>(),
        label(),
        prop::collection::vec(
            (
                label(),
                any_number(),
                prop::collection::vec((label(), any_input_mf()), 1..4),
            ),
            1..4,
        ),
        prop::collection::vec(
            (
                label(),
                prop::collection::vec(
                    (
                        label(),
                        any_input_mf(),
                        prop::collection::vec(any_number(), 4),
                    ),
                    1..4,
                ),
            ),
            1..3,
        ),
        prop::collection::vec(
            (
                prop::collection::vec(any::<i8>(), 4),
                prop::collection::vec(any::<i8>(), 3),
                0.0..=1.0_f64,
                any::<bool>(),
            ),
            0..6,
        ),
        (0..2usize, 0..2usize, 0..2usize, 0..3usize, 0..5usize),
    )
        .prop_map(
            |(sugeno, name, inputs, outputs, rules, (and, or, imp, agg, defuzz))| {
                let mut fis = if sugeno {
                    Fis::sugeno(name)
                } else {
                    Fis::mamdani(name)
                };
                fis.and_method = [AndMethod::Min, AndMethod::Prod][and];
                fis.or_method = [OrMethod::Max, OrMethod::Probor][or];
                fis.imp_method = [ImpMethod::Min, ImpMethod::Prod][imp];
                fis.agg_method = [AggMethod::Max, AggMethod::Sum, AggMethod::Probor][agg];
                fis.defuzz_method = if sugeno {
                    [DefuzzMethod::Wtaver, DefuzzMethod::Wtsum][defuzz % 2]
                } else {
                    [
                        DefuzzMethod::Centroid,
                        DefuzzMethod::Bisector,
                        DefuzzMethod::Mom,
                        DefuzzMethod::Lom,
                        DefuzzMethod::Som,
                    ][defuzz]
                };
                for (vname, lo, mfs) in inputs {
                    let mut var = {
                        let lo = lo.clamp(-1e300, 1e300);
                        FuzzyVariable::new(vname, [lo, lo.abs() * 1.5 + 1.0])
                    };
                    for (l, mf) in mfs {
                        var = var.with_mf(l, mf);
                    }
                    fis.inputs.push(var);
                }
                let n_in = fis.inputs.len();
                for (vname, mfs) in outputs {
                    let mut var = FuzzyVariable::new(vname, [-1.5, 2.25]);
                    for (k, (l, mf, coeffs)) in mfs.into_iter().enumerate() {
                        let out = if !sugeno {
                            OutputMf::Set(mf)
                        } else if k % 2 == 0 {
                            OutputMf::Constant(coeffs[0])
                        } else {
                            OutputMf::Linear((0..=n_in).map(|i| coeffs[i % 4]).collect())
                        };
                        var = var.with_mf(l, out);
                    }
                    fis.outputs.push(var);
                }
                for (ante, cons, weight, or) in rules {
                    let mut antecedent: Vec<i32> = fis
                        .inputs
                        .iter()
                        .zip(&ante)
                        .map(|(v, &a)| i32::from(a) % (v.mfs.len() as i32 + 1))
                        .collect();
                    if antecedent.iter().all(|&a| a == 0) {
                        antecedent[0] = 1;
                    }
                    let consequent: Vec<i32> = fis
                        .outputs
                        .iter()
                        .zip(&cons)
                        .map(|(v, &c)| {
                            let c = i32::from(c) % (v.mfs.len() as i32 + 1);
                            if sugeno { c.abs() } else { c }
                        })
                        .collect();
                    let connective = if or { Connective::Or } else { Connective::And };
                    fis.rules.push(Rule {
                        antecedent,
                        consequent,
                        weight,
                        connective,
                    });
                }
                fis
            },
        )
}

/// Random edits of a real file: delete, insert or replace a character,
/// duplicate or drop a line.
fn mutated(base: &'static str) -> impl Strategy<Value = String> {
    prop::collection::vec((0..5u8, any::<usize>(), any::<char>()), 1..6).prop_map(move |edits| {
        let mut chars: Vec<char> = base.chars().collect();
        for (op, at, c) in edits {
            if chars.is_empty() {
                break;
            }
            let i = at % chars.len();
            match op {
                0 => {
                    chars.remove(i);
                }
                1 => chars.insert(i, c),
                2 => chars[i] = c,
                3 => {
                    let pool = [
                        '[', ']', '\'', ',', ':', '(', ')', '-', '0', '9', ' ', '\n', '=', 'e', '.',
                    ];
                    chars[i] = pool[at % pool.len()];
                }
                _ => {
                    let text: String = chars.iter().collect();
                    let mut lines: Vec<&str> = text.split('\n').collect();
                    let l = at % lines.len();
                    if (c as u32).is_multiple_of(2) {
                        lines.remove(l);
                    } else {
                        let dup = lines[l];
                        lines.insert(l, dup);
                    }
                    chars = lines.join("\n").chars().collect();
                }
            }
        }
        chars.into_iter().collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn write_then_parse_is_identity(fis in any_fis()) {
        prop_assert!(fis.validate().is_ok(), "{:?}", fis.validate());
        let text = write_fis(&fis);
        let parsed = parse_fis(&text);
        prop_assert_eq!(parsed.as_ref(), Ok(&fis), "{}", text);
        prop_assert_eq!(write_fis(&parsed.unwrap()), text);
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_fis(&text);
    }

    #[test]
    fn mutated_files_never_panic(text in prop_oneof![mutated(FSMC), mutated(SMC_FUZZ), mutated(SUGENO)]) {
        if let Ok(fis) = parse_fis(&text) {
            // Whatever parses is a valid system that evaluates without error.
            let inputs = vec![0.1; fis.inputs.len()];
            prop_assert!(fis.evaluate(&inputs).is_ok());
            prop_assert_eq!(parse_fis(&write_fis(&fis)), Ok(fis));
        }
    }
}
