//! faber's Horn-clause engine.
//!
//! Code map (pipeline order):
//! * [`db`]: the clause store — IR clauses compiled to flat code, goal
//!   sequences for bodies, first-argument indexes, assert/retract.
//! * `machine`: iterative SLD resolution (heap, trail, environments,
//!   continuation frames, choicepoints), cut barriers, `findall`, `catch`.
//! * `builtins`, `textbi`, `arith`: built-in predicates and arithmetic;
//!   [`builtin_names`] lists them.
//! * [`spatial`]: spatial predicates evaluated on a primitive state, over
//!   objects of their parameters' sorts.
//! * [`coverage`]: coverage tests of clauses, and of a hypothesis' hs and
//!   hg on its labelled examples ([`test_hypothesis`]).
//! * [`write`]: terms as text, as SWI-Prolog's `print/1` writes them.
//! * [`toplevel`]: a goal run as a Prolog top level runs it
//!   ([`toplevel::Session`]) and answers as one prints them.
//! * [`error`]: the engine's errors (`E09xx`), as diagnostics at a span too;
//!   [`codes`]: their explanations.
//! * [`stdlib`]: `std::lists` (from `faber-stdlib`), loaded into every
//!   database.
//!
//! Entry points that read source ([`Database::consult_source`],
//! [`Database::query_source`], and their `_text` forms) return a
//! [`Reported`] value: problems are [`Diagnostic`]s with spans, engine errors
//! among them through [`EngineError::to_diagnostic`].
//!
//! Architecture invariant: this crate depends on `faber-compiler` (the IR,
//! its `SourceMap`, `Span` and `Diagnostic`, and the Prolog reader) and on
//! `faber-stdlib` (the text of `std::lists`) only — no physics, no ROS, no
//! terminal IO. A query borrows the database immutably; the database
//! changes only between queries. The database's symbol table is the table
//! of every query on it: names from elsewhere come in by name
//! ([`StateIndex::from_named`], [`StateIndex::from_state`]).
//!
//! ```
//! use faber_logic::{Database, Options};
//! let mut db = Database::new();
//! assert!(!db.consult_text("t.pl", "p(1). p(2).").has_errors());
//! let q = db.query_text("p(X), X > 1").value.expect("the goal reads");
//! let answers: Vec<_> = db.solve(&q, Options::default(), None).collect();
//! assert_eq!(answers.len(), 1);
//! ```

mod arith;
mod builtins;
pub mod codes;
pub mod coverage;
pub mod db;
pub mod error;
pub mod limits;
mod machine;
pub mod spatial;
pub mod stdlib;
pub mod term;
mod textbi;
pub mod toplevel;
pub mod write;

pub use builtins::builtin_names;
pub use coverage::{
    Boundaries, Coverage, Covered, Coverer, ExampleTest, test_examples, test_hypothesis,
};
pub use db::{Database, Query};
pub use error::{EngineError, Result};
pub use machine::Options;
pub use spatial::{ForeignSymbol, ObjectSorts, StateIndex};
pub use term::{Node, Value};

use faber_compiler::ir::{self, Symbol};
use faber_compiler::{Diagnostic, FileId, Reported, Severity, SourceMap, Span};
use machine::Machine;

/// One variable binding of an answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// The query variable's name.
    pub name: String,
    /// Its value; variables are numbered across the whole answer. In a
    /// cyclic answer, a compound named by a query variable or an `_S<n>`
    /// (see [`Binding::cycles`]) is the term `'$VAR'(Name)` where the value
    /// meets it again, so that the value is finite (`X = f(X)`).
    pub value: Value,
    /// The `% where` substitutions SWI-Prolog's top level writes after the
    /// binding, `("_S1", g('$VAR'('_S1')))` for `X = f(_S1), % where _S1 =
    /// g(_S1)`; empty unless the value is cyclic.
    pub cycles: Vec<(String, Value)>,
}

/// One answer: the bindings of the query's named variables, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Answer {
    /// Bindings in order of first appearance in the query.
    pub bindings: Vec<Binding>,
    /// The names atoms of the answer had (atoms made by the query itself
    /// are not in the database's symbol table).
    names: Vec<(Symbol, String)>,
}

impl Answer {
    /// The name of an atom in this answer.
    pub fn name<'a>(&'a self, db: &'a Database, s: Symbol) -> &'a str {
        match self.names.iter().find(|(k, _)| *k == s) {
            Some((_, n)) => n,
            None => db.symbols().name(s),
        }
    }

    /// The binding of a variable.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.bindings
            .iter()
            .find(|b| b.name == name)
            .map(|b| &b.value)
    }
}

/// The lazy sequence of answers of one query.
pub struct Solutions<'d> {
    m: Machine<'d>,
    env: u32,
    names: Vec<(String, u32)>,
    started: bool,
    done: bool,
}

impl Solutions<'_> {
    /// Text written by `write/1`, `format/2`, … so far.
    pub fn output(&self) -> &str {
        &self.m.out
    }

    /// Takes the text written so far.
    pub fn take_output(&mut self) -> String {
        std::mem::take(&mut self.m.out)
    }

    /// Inferences used so far.
    pub fn steps(&self) -> u64 {
        self.m.steps
    }

    /// Cells on the query's heap now (16 bytes each).
    pub fn heap_cells(&self) -> usize {
        self.m.heap.len()
    }

    /// Garbage collections of the heap so far.
    pub fn collections(&self) -> u64 {
        self.m.gcs
    }

    /// After an answer: false when the query certainly has no other (no
    /// choicepoint is left), as SWI-Prolog's top level knows to end an
    /// answer with `.` instead of waiting for `;`. True means there may
    /// be one: asking for it may still give none (`false.`).
    pub fn may_have_more(&self) -> bool {
        !self.done && self.m.has_alternatives()
    }

    fn answer(&mut self) -> Answer {
        let cells: Vec<(&str, term::Cell)> = self
            .names
            .iter()
            .map(|(name, slot)| (name.as_str(), self.m.envs[(self.env + slot) as usize]))
            .collect();
        let values = self.m.extract_answer(&cells);
        let bindings: Vec<Binding> = self
            .names
            .iter()
            .zip(values)
            .map(|((name, _), (value, cycles))| Binding {
                name: name.clone(),
                value,
                cycles,
            })
            .collect();
        let n = self.m.db.symbols().len() as u32;
        let mut names = Vec::new();
        for b in &bindings {
            let values = std::iter::once(&b.value).chain(b.cycles.iter().map(|(_, v)| v));
            for node in values.flat_map(|v| &v.nodes) {
                let s = match node {
                    Node::Atom(s) => *s,
                    Node::Compound { name, .. } => *name,
                    _ => continue,
                };
                if s.0 >= n && !names.iter().any(|(k, _)| *k == s) {
                    names.push((s, self.m.atom_name(s).to_string()));
                }
            }
        }
        Answer { bindings, names }
    }
}

impl Iterator for Solutions<'_> {
    type Item = Result<Answer>;

    fn next(&mut self) -> Option<Result<Answer>> {
        if self.done {
            return None;
        }
        if self.started {
            self.m.failing = true;
        }
        self.started = true;
        match self.m.run() {
            Ok(true) => {
                let a = self.answer();
                // an answer too big to copy out (a cyclic one, made
                // without the occurs check) ends the query at its limit
                match self.m.take_interrupt() {
                    Some(e) => {
                        self.done = true;
                        Some(Err(e))
                    }
                    None => Some(Ok(a)),
                }
            }
            Ok(false) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// What loading a `.pl` text produced besides its clauses (the problems
/// found on the way are the diagnostics of its [`Reported`]).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct LoadReport {
    /// Output of directives.
    pub output: String,
}

/// The span of a whole text, for a problem that belongs to all of it.
fn whole(sources: &SourceMap, file: FileId) -> Span {
    Span::new(file, 0, sources.get(file).text.len())
}

/// A load problem (a clause that cannot be added, a directive that raised or
/// failed) as a warning at its clause: the rest of the program is loaded.
fn load_warning(e: &EngineError, span: Span) -> Diagnostic {
    Diagnostic {
        severity: Severity::Warning,
        ..e.to_diagnostic(span)
    }
}

impl Database {
    /// Solves a prepared query; answers come lazily, in SLD order.
    pub fn solve<'d>(
        &'d self,
        q: &Query,
        opts: Options,
        state: Option<StateIndex>,
    ) -> Solutions<'d> {
        let mut m = Machine::new(self, opts, state);
        let env = m.start_query(q.seq, q.nvars);
        Solutions {
            m,
            env,
            names: q.names.clone(),
            started: false,
            done: false,
        }
    }

    /// Reads and prepares a query goal in Edinburgh syntax (spans of the
    /// diagnostics are in `FileId(0)`; see [`Database::query_source`]).
    pub fn query_text(&mut self, text: &str) -> Reported<Query> {
        let mut sources = SourceMap::new();
        let file = sources.add("goal", text);
        self.query_source(&sources, file)
    }

    /// Reads and prepares the query goal that is file `file` of `sources`:
    /// the query, or the reader's error or the engine's (a goal that cannot
    /// be compiled: not callable, nested too deep) as a diagnostic at the
    /// goal, in that file.
    pub fn query_source(&mut self, sources: &SourceMap, file: FileId) -> Reported<Query> {
        let text = &sources.get(file).text;
        let (goal, names) =
            match faber_compiler::prolog::parse_query_at(file, text, self.symbols_mut())
                .into_result()
            {
                Ok((g, _)) => g,
                Err(ds) => return Reported::failed(ds),
            };
        match self.prepare(&goal, &names) {
            Ok(q) => Reported::new(Some(q), Vec::new()),
            Err(e) => Reported::failed(vec![e.to_diagnostic(whole(sources, file))]),
        }
    }

    /// Loads a Prolog program's text (see [`Database::consult_source`]).
    pub fn consult_text(&mut self, name: &str, text: &str) -> Reported<LoadReport> {
        let mut sources = SourceMap::new();
        let file = sources.add(name, text);
        self.consult_source(&sources, file)
    }

    /// Loads a Prolog file from a source map (spans of diagnostics point
    /// into it). Directives (`:- G.`) run when they are read, as in
    /// SWI-Prolog; `:- dynamic p/1.` declares `p/1`. Every clause that reads
    /// and compiles is loaded, so the report is there even with errors: the
    /// reader's syntax errors are errors, a clause that cannot be added or a
    /// directive that raises or fails is a warning at its clause.
    pub fn consult_source(&mut self, sources: &SourceMap, file: FileId) -> Reported<LoadReport> {
        let (clauses, mut diagnostics) =
            faber_compiler::prolog::parse_program(sources, file, self.symbols_mut());
        let mut report = LoadReport::default();
        let neck = self.atoms.neck;
        let at = |c: &ir::Clause| c.span.unwrap_or_else(|| whole(sources, file));
        let mut batch: Vec<ir::Clause> = Vec::new();
        for c in clauses {
            if c.head == ir::Term::Atom(neck) {
                self.consult_batch(&batch, at, &mut diagnostics);
                batch.clear();
                if let Some(d) = self.directive(&c, at(&c), &mut report) {
                    diagnostics.push(d);
                }
            } else {
                batch.push(c);
            }
        }
        self.consult_batch(&batch, at, &mut diagnostics);
        Reported {
            value: Some(report),
            diagnostics,
        }
    }

    /// [`Database::consult`] with each error a warning at its clause.
    fn consult_batch(
        &mut self,
        batch: &[ir::Clause],
        at: impl Fn(&ir::Clause) -> Span,
        diagnostics: &mut Vec<Diagnostic>,
    ) {
        for (i, e) in self.consult_indexed(batch) {
            diagnostics.push(load_warning(&e, at(&batch[i])));
        }
    }

    /// Runs a directive; a problem is a warning at `span`.
    fn directive(
        &mut self,
        c: &ir::Clause,
        span: Span,
        report: &mut LoadReport,
    ) -> Option<Diagnostic> {
        let dynamic = self.intern("dynamic");
        if let [ir::Term::Compound(f, args)] = c.body.as_slice()
            && *f == dynamic
            && args.len() == 1
        {
            let mut stack = vec![&args[0]];
            while let Some(t) = stack.pop() {
                match t {
                    ir::Term::Compound(op, a) if a.len() == 2 && self.syms.name(*op) == "," => {
                        stack.push(&a[1]);
                        stack.push(&a[0]);
                    }
                    ir::Term::Compound(op, a) if a.len() == 2 && self.syms.name(*op) == "/" => {
                        if let (ir::Term::Atom(n), ir::Term::Int(k)) = (&a[0], &a[1]) {
                            self.declare(*n, *k as u32);
                        }
                    }
                    _ => {}
                }
            }
            return None;
        }
        let q = match self.prepare_goals(&c.body, &c.var_names) {
            Ok(q) => q,
            Err(e) => return Some(load_warning(&e, span)),
        };
        let mut sols = self.solve(&q, Options::default(), None);
        let problem = match sols.next() {
            Some(Ok(_)) => None,
            Some(Err(e)) => {
                let d = load_warning(&e, span);
                Some(Diagnostic {
                    message: format!("directive raised: {}", d.message),
                    ..d
                })
            }
            None => Some(load_warning(
                &EngineError::Load {
                    message: "directive failed".into(),
                },
                span,
            )),
        };
        report.output.push_str(sols.output());
        problem
    }

    /// Loads a compiled domain: its clauses (derived clauses and structural
    /// facts), its declared predicates (so that one with no clauses fails
    /// rather than being unknown), its spatial definitions and the sorts of
    /// its objects (see [`Database::set_object_sorts`]).
    pub fn from_domain(d: &ir::Domain) -> std::result::Result<Database, Vec<EngineError>> {
        let mut db = Database::with_symbols(d.symbols.clone());
        db.set_object_sorts(ObjectSorts::of_domain(d));
        for def in &d.spatial {
            let Some(p) = d.predicates.get(def.pred.0 as usize) else {
                continue;
            };
            db.add_spatial(p.name, def.clone());
        }
        for p in &d.predicates {
            if p.kind != ir::PredKind::Spatial {
                db.declare(p.name, p.args.len() as u32);
            }
        }
        let errors = db.consult(&d.clauses);
        if errors.is_empty() {
            Ok(db)
        } else {
            Err(errors)
        }
    }

    /// Writes a value as `print/1` does (atoms of `answer`, if given, named
    /// from it; variables as `_G<n>`).
    pub fn write(&self, v: &Value, answer: Option<&Answer>) -> String {
        let names = |s: Symbol| match answer {
            Some(a) => a.name(self, s).to_string(),
            None => self.symbols().name(s).to_string(),
        };
        write::Writer::new(&names, true).write(v)
    }
}
