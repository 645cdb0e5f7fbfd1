//! Regression: a predicate whose clauses have more than eight distinct
//! first arguments switches its first-argument index to a hash map; the map
//! once took only the ninth key, so a call with one of the first eight
//! bound found no clause (`attached(hook_n3_handle, K)` failed in the
//! tube_pull domain, which has ten tools).

use faber_logic::{Database, Options, toplevel};

fn answers(db: &mut Database, goal: &str) -> Vec<String> {
    let q = db.query_text(goal).value.expect("goal reads");
    db.solve(&q, Options::default(), None)
        .map(|a| toplevel::format_bindings_list(db, &a.expect("no error")))
        .collect()
}

#[test]
fn every_key_is_found_whatever_the_number_of_keys() {
    for n in [1usize, 8, 9, 10, 40] {
        let program: String = (1..=n)
            .map(|i| format!("a(k{i}, v{i}).\na({i}, w{i}).\n"))
            .collect();
        let mut db = Database::new();
        let r = db.consult_text("keys.pl", &program);
        assert!(
            r.diagnostics.is_empty(),
            "program does not load: {:?}",
            r.diagnostics
        );
        for i in 1..=n {
            assert_eq!(
                answers(&mut db, &format!("a(k{i}, X)")),
                [format!("['X'=v{i}]")],
                "n = {n}, key k{i}"
            );
            assert_eq!(
                answers(&mut db, &format!("a({i}, X)")),
                [format!("['X'=w{i}]")],
                "n = {n}, key {i}"
            );
        }
        assert_eq!(
            answers(&mut db, "a(K, _)").len(),
            2 * n,
            "n = {n}: all clauses for an unbound key"
        );
        assert!(answers(&mut db, "a(nokey, _)").is_empty());
    }
}
