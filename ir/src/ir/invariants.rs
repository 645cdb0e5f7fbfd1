//! [`Domain::check_invariants`]: what every [`Domain`] keeps, whoever built
//! it (the checker from faber source, `pddl::lower` from PDDL, and soon the
//! learner writing hypotheses).
//!
//! The invariants, each checked here:
//! - the format version is [`FORMAT_VERSION`];
//! - every [`Symbol`] in the domain was handed out by its own `symbols`
//!   table (a symbol of another table is the bug this catches first);
//! - every [`SortId`], [`PredId`] and [`ObjectId`] indexes its table;
//! - built-in sorts come first, and the sort lattice has no cycle;
//! - a predicate has one argument name slot per argument sort;
//! - in an action schema, `Var(i)` is parameter `i` (so `i` < the number of
//!   parameters);
//! - a clause's variables are numbered below its `var_names`;
//! - a spatial definition names a spatial predicate with as many
//!   parameters, and its constraints use parameters it has;
//! - a tool's structural facts are also among the domain's clauses, and a
//!   part's attachment names another part of the same tool;
//! - a problem's init and goal are ground, and the scene it runs in is one
//!   of the domain's.
//!
//! Debug builds run the check wherever a domain is made (the compiler calls
//! it with `debug_assert!`); tests call it on every domain they build.

use super::*;

impl Domain {
    /// Every broken invariant, worded for a developer (empty when the domain
    /// is sound).
    pub fn check_invariants(&self) -> Vec<String> {
        let mut cx = Cx {
            d: self,
            out: vec![],
        };
        cx.version();
        cx.sorts();
        cx.predicates();
        cx.objects();
        cx.clauses();
        cx.spatial();
        cx.tools();
        cx.actions();
        cx.world();
        cx.out
    }
}

struct Cx<'a> {
    d: &'a Domain,
    out: Vec<String>,
}

impl Cx<'_> {
    fn fail(&mut self, msg: String) {
        self.out.push(msg);
    }

    fn symbol(&mut self, s: Symbol, what: &str) {
        if self.d.symbols.try_name(s).is_none() {
            self.fail(format!(
                "{what}: symbol {} is not from the domain's table of {} names",
                s.0,
                self.d.symbols.len()
            ));
        }
    }

    fn sort_id(&mut self, s: SortId, what: &str) {
        if s.0 as usize >= self.d.sorts.len() {
            self.fail(format!("{what}: sort id {} out of range", s.0));
        }
    }

    fn pred_id(&mut self, p: PredId, what: &str) -> bool {
        let ok = (p.0 as usize) < self.d.predicates.len();
        if !ok {
            self.fail(format!("{what}: predicate id {} out of range", p.0));
        }
        ok
    }

    /// Symbols of a term, and its variables below `vars` when given (in
    /// order, without recursion: a term may be a chain of any length).
    fn term(&mut self, t: &Term, vars: Option<usize>, what: &str) {
        let mut stack = vec![t];
        while let Some(t) = stack.pop() {
            match t {
                Term::Var(i) => {
                    if let Some(n) = vars
                        && *i as usize >= n
                    {
                        self.fail(format!("{what}: variable {i} with only {n} numbered"));
                    }
                }
                Term::Atom(s) => self.symbol(*s, what),
                Term::Compound(f, args) => {
                    self.symbol(*f, what);
                    stack.extend(args.iter().rev());
                }
                Term::Int(_) | Term::Float(_) | Term::Str(_) => {}
            }
        }
    }

    fn version(&mut self) {
        if self.d.format_version != FORMAT_VERSION {
            self.fail(format!(
                "format version {} is not {FORMAT_VERSION}",
                self.d.format_version
            ));
        }
    }

    fn sorts(&mut self) {
        let d = self.d;
        let mut seen_declared = false;
        for (i, s) in d.sorts.iter().enumerate() {
            let what = format!("sort {i}");
            self.symbol(s.name, &what);
            if s.builtin && seen_declared {
                self.fail(format!("{what}: a built-in sort after a declared one"));
            }
            seen_declared |= !s.builtin;
            for &p in &s.parents {
                self.sort_id(p, &what);
                if p.0 as usize == i {
                    self.fail(format!("{what}: its own parent"));
                }
            }
            for &v in s.values.iter().flatten() {
                self.symbol(v, &what);
            }
        }
        if !self.out.is_empty() {
            return;
        }
        for i in 0..d.sorts.len() {
            let me = SortId(i as u32);
            if d.sorts[i].parents.iter().any(|&p| d.is_subsort(p, me)) {
                self.fail(format!("sort {i}: a cycle in the sort lattice"));
            }
        }
    }

    fn predicates(&mut self) {
        for (i, p) in self.d.predicates.iter().enumerate() {
            let what = format!("predicate {i}");
            self.symbol(p.name, &what);
            for &s in &p.args {
                self.sort_id(s, &what);
            }
            if p.arg_names.len() != p.args.len() {
                self.fail(format!(
                    "{what}: {} argument names for {} arguments",
                    p.arg_names.len(),
                    p.args.len()
                ));
            }
            for n in p.arg_names.iter().flatten() {
                self.symbol(*n, &what);
            }
        }
    }

    fn objects(&mut self) {
        for (i, o) in self.d.objects.iter().enumerate() {
            let what = format!("object {i}");
            self.symbol(o.name, &what);
            self.sort_id(o.sort, &what);
        }
    }

    fn clauses(&mut self) {
        for (i, c) in self.d.clauses.iter().enumerate() {
            let what = format!("clause {i}");
            self.clause(c, &what);
        }
    }

    fn clause(&mut self, c: &Clause, what: &str) {
        let n = c.var_names.len();
        self.term(&c.head, Some(n), what);
        for g in &c.body {
            self.term(g, Some(n), what);
        }
        for &v in &c.var_names {
            self.symbol(v, what);
        }
    }

    fn spatial(&mut self) {
        for (i, s) in self.d.spatial.iter().enumerate() {
            let what = format!("spatial definition {i}");
            if !self.pred_id(s.pred, &what) {
                continue;
            }
            let p = self.d.pred(s.pred);
            if p.kind != PredKind::Spatial {
                self.fail(format!("{what}: its predicate is not spatial"));
            }
            if p.args.len() != s.params.len() {
                self.fail(format!(
                    "{what}: {} parameters for a predicate of arity {}",
                    s.params.len(),
                    p.args.len()
                ));
            }
            let arity = s.params.len();
            let check = |cs: &[Constraint], out: &mut Vec<String>| {
                for c in cs {
                    for &(_, param, _) in &c.expr.terms {
                        if param as usize >= arity {
                            out.push(format!("{what}: a constraint uses parameter {param}"));
                        }
                    }
                }
            };
            match &s.body {
                SpatialBody::All(cs) => check(cs, &mut self.out),
                SpatialBody::Cases { cases, .. } => {
                    for (_, cs) in cases {
                        check(cs, &mut self.out);
                    }
                }
            }
        }
    }

    fn tools(&mut self) {
        let d = self.d;
        for (i, t) in d.tools.iter().enumerate() {
            let what = format!("tool {i}");
            self.symbol(t.name, &what);
            for (j, p) in t.parts.iter().enumerate() {
                self.symbol(p.name, &what);
                self.symbol(p.object, &what);
                if let Some(a) = &p.attachment {
                    if a.to as usize >= t.parts.len() || a.to as usize == j {
                        self.fail(format!("{what}: part {j} is attached to part {}", a.to));
                    }
                    for s in [Some(a.end), a.side, Some(a.angle), a.lean]
                        .into_iter()
                        .flatten()
                    {
                        self.symbol(s, &what);
                    }
                }
            }
            for f in &t.facts {
                self.term(f, Some(0), &what);
                if !d.clauses.iter().any(|c| &c.head == f) {
                    self.fail(format!(
                        "{what}: a structural fact is not among the clauses"
                    ));
                }
            }
        }
    }

    fn actions(&mut self) {
        let d = self.d;
        for (i, a) in d.actions.iter().enumerate() {
            let what = format!("action {i}");
            self.symbol(a.name, &what);
            let n = a.params.len();
            for p in &a.params {
                self.symbol(p.name, &what);
                self.sort_id(p.sort, &what);
            }
            for l in &a.pre {
                self.term(&l.atom, Some(n), &what);
            }
            for t in a.add.iter().chain(&a.del) {
                self.term(t, Some(n), &what);
            }
            for call in &a.does {
                self.symbol(call.behaviour, &what);
            }
        }
        for (i, b) in d.behaviours.iter().enumerate() {
            let what = format!("behaviour {i}");
            self.symbol(b.name, &what);
            for &s in &b.params {
                self.sort_id(s, &what);
            }
        }
    }

    /// An example's atom, state and notes (symbols of this table; a
    /// success rate in 0..=1).
    fn example(&mut self, e: &Example, what: &str) {
        self.term(&e.atom, None, what);
        self.state(&e.state, what);
        for s in e.place.iter().chain(&e.tools) {
            self.symbol(*s, what);
        }
        if let Some(r) = e.success
            && !(0.0..=1.0).contains(&r)
        {
            self.fail(format!("{what}: a success rate of {r}"));
        }
    }

    fn state(&mut self, s: &State, what: &str) {
        self.symbol(s.name, what);
        for (o, _) in &s.extents {
            self.symbol(*o, what);
        }
    }

    fn world(&mut self) {
        let d = self.d;
        for (i, s) in d.scenes.iter().enumerate() {
            let what = format!("scene {i}");
            self.symbol(s.name, &what);
        }
        for (i, s) in d.states.iter().enumerate() {
            self.state(s, &format!("state {i}"));
        }
        for (i, demo) in d.demos.iter().enumerate() {
            let what = format!("demo {i}");
            self.symbol(demo.name, &what);
            self.term(&demo.action, None, &what);
            self.state(&demo.state, &what);
        }
        for (i, l) in d.learning.iter().enumerate() {
            let what = format!("learning task {i}");
            self.pred_id(l.concept, &what);
            self.symbol(l.demo, &what);
            for s in l.places.iter().chain(&l.tools) {
                self.symbol(*s, &what);
            }
            if l.offer as usize > l.tools.len() {
                self.fail(format!(
                    "{what}: offers {} tools from a pool of {}",
                    l.offer,
                    l.tools.len()
                ));
            }
        }
        for (i, h) in d.hypotheses.iter().enumerate() {
            let what = format!("hypothesis {i}");
            self.symbol(h.concept, &what);
            self.clause(&h.hg, &what);
            self.clause(&h.hs, &what);
            for e in &h.examples {
                self.example(e, &what);
            }
        }
        for (i, set) in d.example_sets.iter().enumerate() {
            let what = format!("example set {i}");
            self.symbol(set.concept, &what);
            for e in &set.examples {
                self.example(e, &what);
            }
        }
        for (i, p) in d.problems.iter().enumerate() {
            let what = format!("problem {i}");
            self.symbol(p.name, &what);
            for o in &p.objects {
                if o.0 as usize >= d.objects.len() {
                    self.fail(format!("{what}: object id {} out of range", o.0));
                }
            }
            for t in &p.init {
                self.term(t, Some(0), &what);
            }
            for l in &p.goal {
                self.term(&l.atom, Some(0), &what);
            }
            if let Some(s) = p.scene {
                self.symbol(s, &what);
                if !d.scenes.iter().any(|sc| sc.name == s) {
                    self.fail(format!("{what}: runs in a scene the domain does not have"));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    //! Each invariant can fail.
    use super::*;

    fn domain() -> Domain {
        let mut symbols = Interner::default();
        let any = symbols.intern("any");
        let block = symbols.intern("block");
        let on = symbols.intern("on");
        let a = symbols.intern("a");
        Domain {
            format_version: FORMAT_VERSION,
            symbols,
            sorts: vec![
                SortDef {
                    name: any,
                    parents: vec![],
                    values: None,
                    builtin: true,
                    span: None,
                },
                SortDef {
                    name: block,
                    parents: vec![SortId(0)],
                    values: None,
                    builtin: false,
                    span: None,
                },
            ],
            predicates: vec![PredicateDef {
                name: on,
                kind: PredKind::Derived,
                args: vec![SortId(1)],
                arg_names: vec![None],
                span: None,
            }],
            objects: vec![ObjectDef {
                name: a,
                sort: SortId(1),
                span: None,
            }],
            clauses: vec![Clause {
                head: Term::Compound(on, vec![Term::Atom(a)]),
                body: vec![Term::Atom(a)],
                var_names: vec![],
                span: None,
            }],
            ..Domain::default()
        }
    }

    #[test]
    fn a_sound_domain_keeps_every_invariant() {
        assert_eq!(domain().check_invariants(), Vec::<String>::new());
    }

    #[test]
    fn a_problem_in_a_scene_the_domain_lacks_or_with_a_variable_goal_is_found() {
        let mut d = domain();
        let p = d.symbols.intern("p");
        let on = d.predicates[0].name;
        d.problems.push(Problem {
            name: p,
            objects: vec![],
            init: vec![],
            goal: vec![Literal {
                positive: true,
                atom: Term::Compound(on, vec![Term::Var(0)]),
            }],
            scene: Some(p),
            span: None,
        });
        let found = d.check_invariants();
        assert!(found.iter().any(|m| m.contains("scene")), "{found:?}");
        assert!(found.iter().any(|m| m.contains("variable 0")), "{found:?}");
    }

    #[test]
    fn a_foreign_symbol_an_index_out_of_range_and_a_sort_cycle_are_each_found() {
        let mut d = domain();
        d.objects[0].name = Symbol(99);
        let found = d.check_invariants();
        assert!(found.iter().any(|m| m.contains("symbol 99")), "{found:?}");

        let mut d = domain();
        d.predicates[0].args[0] = SortId(7);
        let found = d.check_invariants();
        assert!(found.iter().any(|m| m.contains("sort id 7")), "{found:?}");

        let mut d = domain();
        d.sorts[0].parents.push(SortId(1));
        let found = d.check_invariants();
        assert!(found.iter().any(|m| m.contains("cycle")), "{found:?}");
    }

    #[test]
    fn a_foreign_symbol_in_an_example_set_is_found() {
        let mut d = domain();
        let name = d.objects[0].name;
        d.example_sets.push(ExampleSet {
            concept: Symbol(98),
            examples: vec![],
            span: None,
        });
        d.example_sets.push(ExampleSet {
            concept: name,
            examples: vec![Example {
                label: Label::Positive,
                trial: 1,
                medium: Medium::Real,
                atom: Term::Atom(Symbol(97)),
                state: State {
                    name,
                    extents: vec![],
                },
                place: Some(Symbol(96)),
                tools: vec![],
                success: Some(1.5),
                unexplained: None,
            }],
            span: None,
        });
        let found = d.check_invariants();
        for n in [
            "example set 0: symbol 98",
            "example set 1: symbol 97",
            "example set 1: symbol 96",
            "example set 1: a success rate of 1.5",
        ] {
            assert!(found.iter().any(|m| m.contains(n)), "{n}: {found:?}");
        }
    }

    #[test]
    fn variables_beyond_a_clause_numbering_and_built_in_sorts_late_are_found() {
        let mut d = domain();
        d.clauses[0].body = vec![Term::Var(3)];
        let found = d.check_invariants();
        assert!(found.iter().any(|m| m.contains("variable 3")), "{found:?}");

        let mut d = domain();
        d.sorts[1].builtin = true;
        d.sorts[0].builtin = false;
        let found = d.check_invariants();
        assert!(
            found.iter().any(|m| m.contains("built-in sort after")),
            "{found:?}"
        );
    }
}
