//! Coverage tests: does a clause cover an example in a primitive state,
//! and how do the two boundaries of a hypothesis (its most specific clause
//! hs and most general hg) treat each of its labelled examples.
//!
//! A clause covers an example when the example unifies with its head and
//! its body then succeeds, against the database's background knowledge and
//! the state's spatial facts. A version space is consistent with its
//! examples when both boundaries cover every positive one and neither covers
//! a negative one; [`test_hypothesis`] reports each example that way, for
//! `faber test` and the learner alike.

use crate::db::{Database, Query};
use crate::error::Result;
use crate::machine::{Machine, Options};
use crate::spatial::StateIndex;
use crate::term::Cell;
use faber_compiler::ir;

/// A clause prepared for coverage tests ([`Coverer::covers`]).
#[derive(Debug, Clone)]
pub struct Coverage {
    query: Query,
    head: ir::Term,
}

/// Runs coverage tests, reusing one machine.
pub struct Coverer<'d> {
    db: &'d Database,
    opts: Options,
    m: Option<Machine<'d>>,
}

impl Coverer<'_> {
    /// True when the clause covers `example` in `state`: the example unifies
    /// with the clause's head and the body then succeeds (against the
    /// database's background knowledge and the state's spatial facts).
    pub fn covers(
        &mut self,
        cov: &Coverage,
        example: &ir::Term,
        state: &StateIndex,
    ) -> Result<bool> {
        let mut m = match self.m.take() {
            Some(mut m) => {
                m.reset(Some(state.clone()));
                m
            }
            None => Machine::new(self.db, self.opts.clone(), Some(state.clone())),
        };
        let env = m.start_query(cov.query.seq, cov.query.nvars);
        let mut vars: Vec<Option<Cell>> = (0..cov.query.nvars)
            .map(|i| Some(m.envs[(env + i) as usize]))
            .collect();
        let h = m.build_ir(&cov.head, &mut vars);
        let e = m.build_ir(example, &mut Vec::new());
        let r = if m.unify(h, e) { m.run() } else { Ok(false) };
        self.m = Some(m);
        r
    }
}

impl Database {
    /// Prepares a clause for coverage tests: its body becomes a query over
    /// the clause's variables.
    pub fn prepare_coverage(&mut self, clause: &ir::Clause) -> Result<Coverage> {
        let query = self.prepare_goals(&clause.body, &[])?;
        let mut n = query.nvars;
        let mut stack = vec![&clause.head];
        while let Some(t) = stack.pop() {
            match t {
                ir::Term::Var(v) => n = n.max(v + 1),
                ir::Term::Compound(_, a) => stack.extend(a.iter()),
                _ => {}
            }
        }
        let query = if n > query.nvars {
            Query { nvars: n, ..query }
        } else {
            query
        };
        Ok(Coverage {
            query,
            head: clause.head.clone(),
        })
    }

    /// A coverage tester with these limits.
    pub fn coverer(&self, opts: Options) -> Coverer<'_> {
        Coverer {
            db: self,
            opts,
            m: None,
        }
    }

    /// One coverage test (see [`Coverer::covers`]).
    pub fn covers(
        &mut self,
        clause: &ir::Clause,
        example: &ir::Term,
        state: &StateIndex,
    ) -> Result<bool> {
        let cov = self.prepare_coverage(clause)?;
        self.coverer(Options::default())
            .covers(&cov, example, state)
    }
}

/// How the two boundaries of a hypothesis treat one example in one state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Covered {
    /// The most specific clause covers it.
    pub hs: bool,
    /// The most general clause covers it.
    pub hg: bool,
}

impl Covered {
    /// True when this is what the label asks of a version space: a
    /// positive example covered by both boundaries, a negative one by
    /// neither.
    pub fn agrees(self, label: ir::Label) -> bool {
        match label {
            ir::Label::Positive => self.hs && self.hg,
            ir::Label::Negative => !self.hs && !self.hg,
        }
    }
}

/// One example of a hypothesis, tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExampleTest {
    /// Its index among the examples tested (the hypothesis' own for
    /// [`test_hypothesis`]).
    pub index: usize,
    /// Coverage in the state the example was observed in.
    pub own: Covered,
    /// Coverage of the same atom in the state given to
    /// [`test_hypothesis`], if one was.
    pub given: Option<Covered>,
}

/// Tests each example of a hypothesis with its hs and hg: in the state it
/// was observed in and, when `given` is there, in that state too. The
/// hypothesis and its example states must use the database's symbols (a
/// database loaded from the hypothesis' own domain); `given` comes in by
/// name ([`StateIndex::from_state`]). An engine error (a limit of `opts`)
/// ends the test.
pub fn test_hypothesis(
    db: &mut Database,
    h: &ir::Hypothesis,
    opts: Options,
    given: Option<&StateIndex>,
) -> Result<Vec<ExampleTest>> {
    test_examples(db, h, &h.examples, opts, given)
}

/// Tests other examples of the hypothesis' concept (an example set's, a
/// test set written apart from the hypothesis) with its hs and hg, as
/// [`test_hypothesis`] tests its own.
pub fn test_examples(
    db: &mut Database,
    h: &ir::Hypothesis,
    examples: &[ir::Example],
    opts: Options,
    given: Option<&StateIndex>,
) -> Result<Vec<ExampleTest>> {
    db.prepare_boundaries(h)?.test(db, examples, opts, given)
}

/// The hs and hg of a hypothesis, prepared once for coverage tests of any
/// number of example lists ([`Boundaries::test`]).
#[derive(Debug, Clone)]
pub struct Boundaries {
    hs: Coverage,
    hg: Coverage,
}

impl Database {
    /// Prepares the hs and hg of `h` (see [`Database::prepare_coverage`]).
    pub fn prepare_boundaries(&mut self, h: &ir::Hypothesis) -> Result<Boundaries> {
        Ok(Boundaries {
            hs: self.prepare_coverage(&h.hs)?,
            hg: self.prepare_coverage(&h.hg)?,
        })
    }
}

impl Boundaries {
    /// Tests `examples` as [`test_examples`] does, on the database the
    /// boundaries were prepared in.
    pub fn test(
        &self,
        db: &Database,
        examples: &[ir::Example],
        opts: Options,
        given: Option<&StateIndex>,
    ) -> Result<Vec<ExampleTest>> {
        let mut c = db.coverer(opts);
        let mut covered = |atom: &ir::Term, state: &StateIndex| -> Result<Covered> {
            Ok(Covered {
                hs: c.covers(&self.hs, atom, state)?,
                hg: c.covers(&self.hg, atom, state)?,
            })
        };
        let mut out = Vec::with_capacity(examples.len());
        for (index, ex) in examples.iter().enumerate() {
            let own = covered(&ex.atom, &StateIndex::new(&ex.state))?;
            let given = match given {
                Some(s) => Some(covered(&ex.atom, s)?),
                None => None,
            };
            out.push(ExampleTest { index, own, given });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faber_compiler::SourceMap;
    use faber_compiler::resolve::NoFiles;

    const DOMAIN: &str = "object a, b: object;
spatial left_of(x: object, y: object) { x.xmax <= y.xmin; }
derived ahead(x: object, y: object);
state apart { a: (0.0, 0.0, 0.1, 0.1); b: (0.2, 0.0, 0.3, 0.1); }
state swapped { a: (0.2, 0.0, 0.3, 0.1); b: (0.0, 0.0, 0.1, 0.1); }
hypothesis ahead {
    hg: ahead(X, Y) :- true.
    hs: ahead(X, Y) :- left_of(X, Y).
    example 1 positive sim: ahead(a, b) in apart;
}
examples ahead {
    example 1 negative real: ahead(a, b) in swapped;
    example 2 positive real: ahead(b, a) in swapped;
}
";

    fn domain() -> ir::Domain {
        let mut sources = SourceMap::new();
        let root = sources.add("t.fab", DOMAIN);
        let faber_compiler::Reported {
            value: d,
            diagnostics: diags,
        } = faber_compiler::compile(&mut sources, root, &mut NoFiles);
        assert!(diags.iter().all(|d| !d.is_error()), "{diags:#?}");
        d.unwrap_or_default()
    }

    #[test]
    fn an_example_set_is_tested_with_the_hypothesis_of_its_concept() {
        let d = domain();
        let mut db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
        let (h, set) = (&d.hypotheses[0], &d.example_sets[0]);
        assert_eq!(set.concept, h.concept);
        let tests = test_examples(&mut db, h, &set.examples, Options::default(), None)
            .unwrap_or_else(|e| panic!("{e:?}"));
        let own: Vec<Covered> = tests.iter().map(|t| t.own).collect();
        let hg_only = Covered {
            hs: false,
            hg: true,
        };
        let both = Covered { hs: true, hg: true };
        assert_eq!(own, [hg_only, both]);
        // hg (true) covers the negative example: a disagreement
        assert!(!own[0].agrees(set.examples[0].label));
        assert!(own[1].agrees(set.examples[1].label));
        assert_eq!(tests.iter().map(|t| t.index).collect::<Vec<_>>(), [0, 1]);
    }
}
