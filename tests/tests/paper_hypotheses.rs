//! The paper's hypotheses against the tube_pull domain: the initial hs
//! (what was true when the teacher placed the tool) must cover the teacher's
//! own example in the observed state, and must not cover it once the scene
//! is mirrored (the cube and the tool in the tube's other half). This pins
//! the domain's geometry, the structural facts derived from its tools, the
//! spatial definitions of `std::geometry` and the engine's coverage test
//! together.

use faber_compiler::ir::{self, Extent};
use faber_logic::{Database, StateIndex};

fn domain(rel: &str) -> ir::Domain {
    faber_tests::compile_shipped(rel)
}

fn mirrored(s: &ir::State) -> ir::State {
    let mut m = s.clone();
    for (_, e) in &mut m.extents {
        *e = Extent {
            xmin: -e.xmax,
            xmax: -e.xmin,
            ..*e
        };
    }
    m
}

#[test]
fn initial_hs_covers_the_teachers_example_and_not_its_mirror() {
    let d = domain("domains/tube_pull/expected/initial.fab");
    let h = &d.hypotheses[0];
    let ex = &h.examples[0];
    assert_eq!(ex.label, ir::Label::Positive);
    let mut db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
    let here = StateIndex::new(&ex.state);
    assert!(
        db.covers(&h.hs, &ex.atom, &here).expect("no engine error"),
        "hs covers the teacher's example"
    );
    assert!(
        db.covers(&h.hg, &ex.atom, &here).expect("no engine error"),
        "hg = true covers it"
    );
    let there = StateIndex::new(&mirrored(&ex.state));
    assert!(
        !db.covers(&h.hs, &ex.atom, &there).expect("no engine error"),
        "the initial hs is specific to the right half of the tube"
    );
    assert!(db.covers(&h.hg, &ex.atom, &there).expect("no engine error"));
}

#[test]
fn final_hs_covers_the_teachers_example() {
    let d = domain("domains/tube_pull/expected/final.fab");
    let h = &d.hypotheses[0];
    let ex = &h.examples[0];
    let mut db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
    let here = StateIndex::new(&ex.state);
    assert!(db.covers(&h.hs, &ex.atom, &here).expect("no engine error"));
    assert!(db.covers(&h.hg, &ex.atom, &here).expect("no engine error"));
}
