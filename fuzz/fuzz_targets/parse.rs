//! Fuzz target: any UTF-8 text through the parser, the printer and the
//! whole check.
//!
//! Asserts exactly what `compiler/tests/no_panic.rs` asserts for its seeded
//! inputs, by calling the same function,
//! `faber_compiler::testing::check_invariants`: no panic, every diagnostic
//! span inside the text and on char boundaries, every comment kept by the
//! printer, and for text that parses cleanly, a printed form that parses
//! back to the same tree and is a fixed point of the printer. `use`d files
//! are not found (`NoFiles`), as for the test's mutants.
#![no_main]

use faber_compiler::resolve::NoFiles;
use faber_compiler::testing::check_invariants;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(broken) = check_invariants(text, &mut NoFiles) {
        panic!("{broken}");
    }
});
