//! Issue 5 in CI: every built FMU against the hostile host. Each test runs one command of
//! the `hostile-host` binary (which isolates crashes in child processes) and fails on any
//! finding; `target/fmu/` must hold the FMUs (`scripts/build-fmus`).

mod support;
use support::hostile_host;

#[test]
fn fmus_are_built() {
    let fmus = hostile_host::fmu::discover().unwrap_or_else(|e| panic!("{e}"));
    assert!(!fmus.is_empty(), "{}", hostile_host::fmu::BUILD_FIRST);
}

/// 10^5 random call sequences per FMU: illegal calls answered with fmi2Error and one
/// `illegal call sequence: fmi2X in state Y` line, NULL pointers and bad value references
/// rejected with a message, no crash or hang, fmi2Reset works after every sequence.
#[test]
fn hundred_thousand_random_call_sequences_per_fmu() {
    let out = hostile_host(&["sequences", "--per-fmu", "100000", "--jobs", "2"]);
    assert!(out.contains("0 findings"), "{out}");
}

/// NaN, ±Inf, huge, denormal, negative and zero values on every parameter and input, the
/// declared bounds and just past them, and steps of 10 s to 10^6 s.
#[test]
fn hostile_values_get_defined_answers() {
    hostile_host(&["values"]);
}

/// 10^4 mutated serialized states per FMU, 10^4 mutated .fis per controller with a rule
/// base, 10^4 mutated .fis into parse_fis and 10^4 mutated .ssd files into the SSP reader.
#[test]
fn ten_thousand_hostile_files_each() {
    hostile_host(&["files", "--per-fmu", "10000"]);
}

#[test]
fn eight_threads_give_the_sequential_results_bit_for_bit() {
    hostile_host(&["threads", "--steps", "200"]);
}

#[test]
fn thousand_load_run_unload_cycles_do_not_grow_memory() {
    hostile_host(&["cycles", "--cycles", "1000"]);
}

#[test]
fn fmus_loaded_together_do_not_interfere() {
    hostile_host(&["two-fmus"]);
}

#[test]
fn states_continue_in_another_process_and_foreign_states_are_rejected() {
    hostile_host(&["portable"]);
}
