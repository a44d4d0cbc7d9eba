//! `Evaluator::eval` and `BasisFunctions::eval` do not allocate: counted
//! with a global allocator wrapper (this test binary only).

use fuzzy_logic::{
    BasisFunctions, Evaluator, book_gaussian_sets_9_3, parse_fis, switching_sets_9_5,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread only: the test harness's other threads (its main
    /// thread printing results) allocate at any time and must not be counted.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const SUGENO: &str = "[System]\nName='s'\nType='sugeno'\nVersion=2.0\nNumInputs=2\nNumOutputs=1\nNumRules=2\n\
AndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\nAggMethod='sum'\nDefuzzMethod='wtaver'\n\n[Input1]\nName='x'\n\
Range=[0 1]\nNumMFs=2\nMF1='a':'gaussmf',[0.3 0]\nMF2='b':'gaussmf',[0.3 1]\n\n[Input2]\nName='y'\nRange=[0 1]\nNumMFs=1\n\
MF1='c':'sigmf',[3 0.5]\n\n[Output1]\nName='z'\nRange=[0 1]\nNumMFs=2\nMF1='k':'constant',[2]\nMF2='l':'linear',[1 2 3]\n\n\
[Rules]\n1 1, 1 (1) : 1\n2 -1, 2 (0.5) : 2\n";

#[test]
fn evaluation_does_not_allocate() {
    let systems = [
        parse_fis(include_str!("../../fmu-controller/resources/fsmc.fis")).unwrap(),
        parse_fis(include_str!("../../fmu-controller/resources/smc_fuzz.fis")).unwrap(),
        parse_fis(SUGENO).unwrap(),
    ];
    let mut evaluators: Vec<Evaluator> = systems.iter().map(Evaluator::new).collect();
    let basis_93 = BasisFunctions::new(
        vec![book_gaussian_sets_9_3(), book_gaussian_sets_9_3()],
        0.0,
    );
    let basis_95 = BasisFunctions::new(vec![switching_sets_9_5(false)], 0.001);
    let mut xi = vec![0.0; 25];
    let mut phi = vec![0.0; 3];
    let mut out = [0.0; 1];
    let inputs = [0.3, 0.7];

    let before = allocations();
    let mut checksum = 0.0;
    for step in 0..2000 {
        let x = f64::from(step) * 1e-3 - 1.0;
        for (fis, ev) in systems.iter().zip(evaluators.iter_mut()) {
            let n = fis.inputs.len();
            let args = [x * 20.0, inputs[1]];
            let report = ev.eval(fis, &args[..n], &mut out);
            checksum += out[0] + f64::from(u8::from(report.any_rule_fired));
        }
        basis_93.eval(&[x * 0.1, -x * 0.2], &mut xi);
        basis_95.eval(&[x * 5.0], &mut phi);
        checksum += xi[12] + phi[1];
    }
    let after = allocations();
    assert!(checksum.is_finite());
    assert_eq!(
        after - before,
        0,
        "{} allocations in 2000 steps",
        after - before
    );
}
