//! Lowering AST terms to IR terms: interning names, numbering variables per
//! clause and building lists from `'[|]'/2` cells. [`crate::unlower`] is the
//! inverse, for printing IR clauses.
//!
//! Deep terms: a chain of infix operators of any length is a term as deep
//! as it is long (`1 + 1 + 1` is `+(+(1, 1), 1)`). Walks that recurse call
//! [`with_stack`] at each level, which moves them onto a stack segment on
//! the heap when the thread's stack runs low; and AST clauses and spatial
//! constraints take their terms apart without recursion when dropped.

use crate::ast::{self, Expr, TermKind};
use crate::ir::{Interner, Symbol, Term};

/// The stack a recursive walk needs left before its next level.
const RED_ZONE: usize = 256 * 1024;
/// The size of each stack segment [`with_stack`] adds.
const SEGMENT: usize = 4 * 1024 * 1024;

/// Runs `f`, on a fresh stack segment on the heap when less than 256 KiB of
/// the current one is left. Each level of a recursive walk over terms calls
/// it, so that a term of any depth walks without overflowing the thread's
/// stack (the segments are freed as the walk returns).
pub fn with_stack<R>(f: impl FnOnce() -> R) -> R {
    stacker::maybe_grow(RED_ZONE, SEGMENT, f)
}

/// Moves the subterms of `t` onto `out`, leaving `t` without any.
fn take_children(t: &mut ast::Term, out: &mut Vec<ast::Term>) {
    match &mut t.kind {
        TermKind::Compound { args, .. } => out.append(args),
        TermKind::List { items, tail } => {
            out.append(items);
            if let Some(b) = tail.take() {
                out.push(*b);
            }
        }
        _ => {}
    }
}

/// Takes `t` apart without recursion (the drop glue of a term recurses
/// once per level).
fn dismantle(t: &mut ast::Term) {
    let mut stack = Vec::new();
    take_children(t, &mut stack);
    while let Some(mut t) = stack.pop() {
        take_children(&mut t, &mut stack);
    }
}

/// Drops a term that may be deep (a copy made outside a clause) without
/// recursion.
pub(crate) fn drop_term(mut t: ast::Term) {
    dismantle(&mut t);
}

impl Drop for ast::Clause {
    fn drop(&mut self) {
        dismantle(&mut self.head);
        if let Some(b) = &mut self.body {
            dismantle(b);
        }
    }
}

/// Takes an expression apart without recursion.
fn dismantle_expr(e: &mut Expr) {
    let leaf = || {
        Expr::Num(ast::Number {
            value: 0.0,
            text: String::new(),
            span: crate::ast_eq::DUMMY,
        })
    };
    let mut stack = vec![std::mem::replace(e, leaf())];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Bin(_, a, b) => {
                stack.push(*a);
                stack.push(*b);
            }
            Expr::Neg(a, _) => stack.push(*a),
            _ => {}
        }
    }
}

impl Drop for ast::Constraint {
    fn drop(&mut self) {
        if matches!(self.lhs, Expr::Bin(..) | Expr::Neg(..)) {
            dismantle_expr(&mut self.lhs);
        }
        if matches!(self.rhs, Expr::Bin(..) | Expr::Neg(..)) {
            dismantle_expr(&mut self.rhs);
        }
    }
}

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

    /// Lowers one term. Without recursion (a term may be a chain of any
    /// length): in post-order on a stack of its own, meeting variables and
    /// interning names in the order of a recursive walk (a compound's
    /// functor before its arguments, a list's tail before its items).
    pub fn lower(&mut self, t: &ast::Term) -> Term {
        /// A term to visit, or a compound or list to build from the last
        /// terms lowered.
        enum Step<'t> {
            Visit(&'t ast::Term),
            Cons,
            /// A compound: functor, arity, whether it is the reader's `,`
            Build(Symbol, usize, bool),
            List(usize),
        }
        let mut work = vec![Step::Visit(t)];
        let mut out: Vec<Term> = Vec::new();
        while let Some(step) = work.pop() {
            match step {
                Step::Visit(t) => match &t.kind {
                    TermKind::Var(v) => out.push(Term::Var(self.var(v))),
                    TermKind::Anon => out.push(Term::Var(self.fresh())),
                    TermKind::Atom(a) => out.push(Term::Atom(self.symbols.intern(a))),
                    TermKind::Int(i) => out.push(Term::Int(*i)),
                    TermKind::Float(f) => out.push(Term::Float(*f)),
                    TermKind::Str(s) => out.push(Term::Str(s.clone())),
                    TermKind::Compound { functor, args } => {
                        let f = self.symbols.intern(functor);
                        work.push(Step::Build(f, args.len(), functor == ","));
                        work.extend(args.iter().rev().map(Step::Visit));
                    }
                    TermKind::List { items, tail } => {
                        // the tail (or `[]`), then the cell functor, then the items
                        work.push(Step::List(items.len()));
                        work.extend(items.iter().rev().map(Step::Visit));
                        work.push(Step::Cons);
                        match tail {
                            Some(tail) => work.push(Step::Visit(tail)),
                            None => out.push(Term::Atom(self.symbols.intern(LIST_NIL))),
                        }
                    }
                },
                Step::Cons => {
                    self.symbols.intern(LIST_CONS);
                }
                Step::Build(f, arity, comma) => {
                    let mut args = out.split_off(out.len().saturating_sub(arity));
                    // The reader's conjunction of any length is `,`/2
                    // nested to the right, as in Prolog.
                    if comma && args.len() > 2 {
                        let mut acc = args.pop().unwrap_or(Term::Atom(f));
                        while let Some(g) = args.pop() {
                            acc = Term::Compound(f, vec![g, acc]);
                        }
                        out.push(acc);
                    } else {
                        out.push(Term::Compound(f, args));
                    }
                }
                Step::List(n) => {
                    // the tail, then the items
                    let mut parts = out.split_off(out.len().saturating_sub(n + 1));
                    let items = parts.split_off(parts.len().min(1));
                    let cons = self.symbols.intern(LIST_CONS);
                    let mut acc = parts.pop().unwrap_or(Term::Atom(cons));
                    for item in items.into_iter().rev() {
                        acc = Term::Compound(cons, vec![item, acc]);
                    }
                    out.push(acc);
                }
            }
        }
        out.pop().unwrap_or(Term::Int(0))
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
