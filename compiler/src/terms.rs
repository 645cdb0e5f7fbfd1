//! Lowering AST terms to IR terms: interning names, numbering variables per
//! clause and building lists from `'[|]'/2` cells. [`crate::unlower`] is the
//! inverse, for printing IR clauses.

use crate::ast::{self, TermKind};
use crate::ir::{Interner, Symbol, Term};

/// The functor of list cells (SWI-Prolog 7's).
pub const LIST_CONS: &str = "[|]";
/// The empty list.
pub const LIST_NIL: &str = "[]";

/// Lowers the terms of one clause (or goal), numbering its variables.
pub struct TermLowerer<'a> {
    symbols: &'a mut Interner,
    vars: Vec<(String, u32)>,
    names: Vec<Symbol>,
}

impl<'a> TermLowerer<'a> {
    /// A lowerer with no variables yet.
    pub fn new(symbols: &'a mut Interner) -> TermLowerer<'a> {
        TermLowerer {
            symbols,
            vars: Vec::new(),
            names: Vec::new(),
        }
    }

    /// Pre-numbers named variables (action parameters are variables `0..n`).
    pub fn bind(&mut self, name: &str) -> u32 {
        self.var(name)
    }

    fn var(&mut self, name: &str) -> u32 {
        if let Some((_, i)) = self.vars.iter().find(|(n, _)| n == name) {
            return *i;
        }
        let i = self.names.len() as u32;
        self.vars.push((name.to_string(), i));
        self.names.push(self.symbols.intern(name));
        i
    }

    fn fresh(&mut self) -> u32 {
        let i = self.names.len() as u32;
        self.names.push(self.symbols.intern("_"));
        i
    }

    /// The variable numbered so far for `name`, if any.
    pub fn lookup(&self, name: &str) -> Option<u32> {
        self.vars.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
    }

    /// Interns a name.
    pub fn intern(&mut self, name: &str) -> Symbol {
        self.symbols.intern(name)
    }

    /// Lowers one term.
    pub fn lower(&mut self, t: &ast::Term) -> Term {
        match &t.kind {
            TermKind::Var(v) => Term::Var(self.var(v)),
            TermKind::Anon => Term::Var(self.fresh()),
            TermKind::Atom(a) => Term::Atom(self.symbols.intern(a)),
            TermKind::Int(i) => Term::Int(*i),
            TermKind::Float(f) => Term::Float(*f),
            TermKind::Str(s) => Term::Str(s.clone()),
            // The reader's conjunction of any length is `,`/2 nested to the
            // right, as in Prolog.
            TermKind::Compound { functor, args } if functor == "," && args.len() > 2 => {
                let f = self.symbols.intern(functor);
                let mut goals: Vec<Term> = args.iter().map(|a| self.lower(a)).collect();
                let mut acc = goals.pop().expect("more than two arguments");
                while let Some(g) = goals.pop() {
                    acc = Term::Compound(f, vec![g, acc]);
                }
                acc
            }
            TermKind::Compound { functor, args } => {
                let f = self.symbols.intern(functor);
                Term::Compound(f, args.iter().map(|a| self.lower(a)).collect())
            }
            TermKind::List { items, tail } => {
                let mut acc = match tail {
                    Some(t) => self.lower(t),
                    None => Term::Atom(self.symbols.intern(LIST_NIL)),
                };
                let cons = self.symbols.intern(LIST_CONS);
                let lowered: Vec<Term> = items.iter().map(|i| self.lower(i)).collect();
                for item in lowered.into_iter().rev() {
                    acc = Term::Compound(cons, vec![item, acc]);
                }
                acc
            }
        }
    }

    /// Lowers a clause body to its goals, in order: the arguments of a
    /// conjunction (`,` of any arity, and `,`/2 nested on its right), or
    /// the one goal; none for `true` (a fact).
    pub fn lower_body(&mut self, t: &ast::Term) -> Vec<Term> {
        if matches!(&t.kind, TermKind::Atom(a) if a == "true") {
            return Vec::new();
        }
        let mut goals = Vec::new();
        let mut t = t;
        while let TermKind::Compound { functor, args } = &t.kind
            && functor == ","
            && args.len() >= 2
        {
            let (last, init) = args.split_last().expect("two or more arguments");
            goals.extend(init.iter().map(|g| self.lower(g)));
            t = last;
        }
        goals.push(self.lower(t));
        goals
    }

    /// The variable names by number (consumes the lowerer).
    pub fn finish(self) -> Vec<Symbol> {
        self.names
    }
}
