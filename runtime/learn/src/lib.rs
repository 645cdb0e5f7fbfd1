//! faber's learner: the version space of a tool-use concept, as pure
//! functions over IR clauses (Wicaksono & Sammut's tool-use learning, after
//! Haber's and Brown & Sammut's learners).
//!
//! A hypothesis has two boundaries: `hs`, the most specific clause (what was
//! true every time the concept held), and `hg`, the most general one (what
//! is needed to rule out every failure seen). The modules, in the order a
//! learning run uses them:
//!
//! * [`ebl`]: the initial hypothesis from a teacher's demonstration
//!   (explanation-based learning): hs is the tool's structure and the
//!   spatial relations true when the teacher had placed it; hg is `true`.
//!   [`ebl::saturate`] makes the same "bottom clause" of any example.
//! * [`lgg`]: hs generalised with a positive example by a constrained
//!   least general generalisation.
//! * [`reduce`]: hg specialised against a negative example by
//!   negative-based reduction of hs (as in Golem).
//! * [`select`]: the tool of an experiment, chosen by structural similarity
//!   (the paper's algorithm 2).
//! * [`experiment`]: the experiment for the cube's new place (hs's
//!   constants mapped to the values that hold there, in guesses of how far
//!   the change reaches).
//! * [`scenario`]: a trial's setup and its success test, one type for every
//!   caller.
//! * [`run`]: the experiment loop (the paper's algorithm 1), a trial a
//!   step, with checkpoints and the policy that chooses experiments.
//! * [`eval`]: a learned hypothesis run on random situations without
//!   learning, with success rates and their confidence intervals.
//! * [`study`]: a study's data (one learning run per seed, evaluated on
//!   held-out scenes): a seed's result, failure causes, the summary.
//! * [`clause`]: shared helpers (a body as a list of literals, clauses built
//!   from literals, canonical variable numbering, comparison modulo
//!   renaming and literal order).
//!
//! Every function that asks whether something is true asks the logic engine
//! (`faber-logic`), loaded once with the domain in a [`Background`]; no
//! geometry is re-implemented here.
//!
//! Dependencies: `faber-ir`, the engine (`faber-logic`), `faber-compiler`
//! (its printer, for change lists), `faber-plan`, `faber-solve` and
//! `faber-world` (the `Backend` and `Worlds` traits only). Architecture
//! invariant: no physics, no simulator, no terminal, no file IO.

pub mod clause;
pub mod ebl;
pub mod eval;
pub mod experiment;
pub mod lgg;
pub mod reduce;
pub mod run;
pub mod scenario;
pub mod select;
pub mod study;

pub use ebl::LearnError;

use faber_ir::ir::{Clause, Domain, PredKind, SortId, State, Symbol, Term};
use faber_logic::{Database, Options, StateIndex};

/// How many numbered variants of each variable name are interned up front
/// (`Side`, `Side2`, … `Side6`).
const NAME_VARIANTS: usize = 6;

/// How many fallback names (`G1`, `G2`, …) are interned for variables whose
/// preferred names are all taken.
const FALLBACK_NAMES: usize = 64;

/// The learner's background knowledge: the domain (a copy whose symbol
/// table also holds the names the learner gives variables) and the logic
/// engine loaded with it.
///
/// Clauses the learner makes use this copy's symbols, which agree with the
/// original domain's for every symbol the original has (names are only
/// appended), so that atoms, states and examples of the original can be
/// used as they are. Print learned clauses with [`Background::domain`]'s
/// symbols.
pub struct Background {
    domain: Domain,
    db: Database,
    comma: Symbol,
    truth: Symbol,
    anonymous: Symbol,
    opts: Options,
}

impl std::fmt::Debug for Background {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Background")
            .field("domain", &self.domain.name)
            .finish_non_exhaustive()
    }
}

/// `snake_case` → `SnakeCase`: a variable name from a sort's or part's name.
fn camel(name: &str) -> String {
    let mut out = String::new();
    for w in name.split('_').filter(|w| !w.is_empty()) {
        let mut cs = w.chars();
        if let Some(c) = cs.next() {
            out.extend(c.to_uppercase());
            out.push_str(cs.as_str());
        }
    }
    out
}

impl Background {
    /// Copies the domain, interns the names the learner needs (`,`, `true`,
    /// variable names after the domain's sorts and tool parts) and loads the
    /// engine with it. Fails when the engine cannot load the domain's
    /// clauses.
    pub fn new(domain: &Domain) -> Result<Background, LearnError> {
        let mut domain = domain.clone();
        let comma = domain.symbols.intern(",");
        let truth = domain.symbols.intern("true");
        let anonymous = domain.symbols.intern("_");
        let mut bases: Vec<String> = domain
            .sorts
            .iter()
            .map(|s| camel(domain.symbols.name(s.name)))
            .collect();
        for t in &domain.tools {
            for p in &t.parts {
                bases.push(camel(domain.symbols.name(p.name)));
            }
        }
        bases.extend(["X".to_string(), "N".to_string()]);
        for b in bases.iter().filter(|b| !b.is_empty()) {
            domain.symbols.intern(b);
            for i in 2..=NAME_VARIANTS {
                domain.symbols.intern(&format!("{b}{i}"));
            }
        }
        for i in 1..=FALLBACK_NAMES {
            domain.symbols.intern(&format!("G{i}"));
        }
        let db = Database::from_domain(&domain).map_err(|es| LearnError::Engine {
            message: es
                .iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("; "),
        })?;
        Ok(Background {
            domain,
            db,
            comma,
            truth,
            anonymous,
            opts: Options::default(),
        })
    }

    /// The domain, with the learner's variable names in its symbol table.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The symbol of `,`.
    pub fn comma(&self) -> Symbol {
        self.comma
    }

    /// The symbol of `true`.
    pub fn truth(&self) -> Symbol {
        self.truth
    }

    /// The kind of the predicate of an atom, if the domain declares it.
    pub fn kind(&self, atom: &Term) -> Option<PredKind> {
        let (f, n) = atom.key()?;
        let p = self.domain.predicate(self.domain.symbols.try_name(f)?, n)?;
        Some(self.domain.pred(p).kind)
    }

    /// The declared argument sorts of an atom's predicate.
    pub fn arg_sorts(&self, atom: &Term) -> Option<&[SortId]> {
        let (f, n) = atom.key()?;
        let p = self.domain.predicate(self.domain.symbols.try_name(f)?, n)?;
        Some(&self.domain.pred(p).args)
    }

    /// A variable name after `base` (`Side`, then `Side2`, …) that is not in
    /// `taken`; a fallback name (`G1`, …) when all are taken or `base` was
    /// not interned, and `_` (anonymous) when even those are.
    pub fn var_name(&self, base: &str, taken: &[Symbol]) -> Symbol {
        let syms = &self.domain.symbols;
        let free = |n: &str| syms.get(n).filter(|s| !taken.contains(s));
        let base = camel(base);
        if let Some(s) = free(&base) {
            return s;
        }
        for i in 2..=NAME_VARIANTS {
            if let Some(s) = free(&format!("{base}{i}")) {
                return s;
            }
        }
        for i in 1..=FALLBACK_NAMES {
            if let Some(s) = free(&format!("G{i}")) {
                return s;
            }
        }
        self.anonymous
    }

    /// True when the conjunction `goal` (its variables existential) has a
    /// proof against the domain's facts and clauses and, when given, the
    /// state's spatial facts.
    pub fn holds(&mut self, goal: &Term, state: Option<&State>) -> Result<bool, LearnError> {
        let q = self.db.prepare(goal, &[]).map_err(LearnError::engine)?;
        let index = state.map(StateIndex::new);
        let first = self.db.solve(&q, self.opts.clone(), index).next();
        match first {
            None => Ok(false),
            Some(Ok(_)) => Ok(true),
            Some(Err(e)) => Err(LearnError::engine(e)),
        }
    }

    /// True when `clause` covers the ground atom in the state (see
    /// `faber_logic::Coverer::covers`).
    pub fn covers(
        &mut self,
        clause: &Clause,
        atom: &Term,
        state: &State,
    ) -> Result<bool, LearnError> {
        let cov = self
            .db
            .prepare_coverage(clause)
            .map_err(LearnError::engine)?;
        self.db
            .coverer(self.opts.clone())
            .covers(&cov, atom, &StateIndex::new(state))
            .map_err(LearnError::engine)
    }
}
