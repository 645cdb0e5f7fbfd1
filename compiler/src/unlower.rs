//! IR terms and clauses back to the AST: the inverse of [`crate::terms`],
//! so that one printer ([`crate::print`]) writes both parsed source and
//! clauses made elsewhere (learned hypotheses).
//!
//! Names come from the clause's symbol table; lists (`'[|]'/2` cells) become
//! list syntax again, `[a, b|T]` where the tail is not `[]`. Variables are
//! named from a name table when one is given and its name is usable, and
//! otherwise `A`, `B`, … `Z`, `A1`, … (as SWI-Prolog's `numbervars`), never
//! clashing with a table name; a variable that occurs once and has no
//! name of its own is `_`. Lowering the result again ([`crate::terms`])
//! gives the same clause, up to the names of variables when they were
//! generated. The AST has no positions to give: every span is
//! [`crate::ast_eq::DUMMY`].

use crate::ast::{self, TermKind};
use crate::ast_eq::DUMMY;
use crate::ir::{self, Interner, Symbol};
use crate::terms::{LIST_CONS, LIST_NIL};

/// Where variable names come from.
#[derive(Debug, Clone, Copy)]
pub enum VarNames<'a> {
    /// `A`, `B`, … for every variable.
    Letters,
    /// The names by variable number (a clause's `var_names`); a missing,
    /// anonymous (`_`) or invalid name falls back to a letter.
    Table(&'a [Symbol]),
}

/// A clause as AST: a fact when it has no goals; a body of several goals
/// is one `,` with a goal per argument, as the reader makes it.
pub fn clause(c: &ir::Clause, symbols: &Interner, names: VarNames) -> ast::Clause {
    let terms: Vec<&ir::Term> = std::iter::once(&c.head).chain(&c.body).collect();
    let mut u = Unlowerer::new(symbols, names, &terms);
    let head = u.term(&c.head);
    let mut goals: Vec<ast::Term> = c.body.iter().map(|g| u.term(g)).collect();
    let body = match goals.len() {
        0 => None,
        1 => goals.pop(),
        _ => Some(ast::Term {
            kind: TermKind::Compound {
                functor: ",".into(),
                args: goals,
            },
            span: DUMMY,
        }),
    };
    ast::Clause {
        head,
        body,
        span: DUMMY,
    }
}

/// A term (its variables numbered as in one clause) as AST.
pub fn term(t: &ir::Term, symbols: &Interner, names: VarNames) -> ast::Term {
    Unlowerer::new(symbols, names, &[t]).term(t)
}

/// Turns the terms of one clause into AST, with one naming of variables.
struct Unlowerer<'a> {
    symbols: &'a Interner,
    /// The name of each variable by number; `None` for `_`.
    names: Vec<Option<String>>,
}

impl<'a> Unlowerer<'a> {
    /// Names the variables of `terms` (all of one clause).
    fn new(symbols: &'a Interner, names: VarNames, terms: &[&ir::Term]) -> Unlowerer<'a> {
        let mut uses: Vec<usize> = Vec::new();
        for t in terms {
            count_vars(t, &mut uses);
        }
        let given = |i: usize| -> Option<&str> {
            let VarNames::Table(table) = names else {
                return None;
            };
            let name = symbols.try_name(*table.get(i)?)?;
            is_var_name(name).then_some(name)
        };
        let mut taken: Vec<String> = Vec::new();
        let mut out: Vec<Option<String>> = vec![None; uses.len()];
        // Given names first, so that no letter takes one of them.
        for (i, slot) in out.iter_mut().enumerate() {
            if let Some(n) = given(i)
                && !taken.iter().any(|t| t == n)
            {
                taken.push(n.to_string());
                *slot = Some(n.to_string());
            }
        }
        let mut next = 0;
        for (i, slot) in out.iter_mut().enumerate() {
            if slot.is_some() || uses[i] <= 1 {
                continue;
            }
            let name = loop {
                let n = letter_name(next);
                next += 1;
                if !taken.contains(&n) {
                    break n;
                }
            };
            taken.push(name.clone());
            *slot = Some(name);
        }
        Unlowerer {
            symbols,
            names: out,
        }
    }

    fn term(&mut self, t: &ir::Term) -> ast::Term {
        crate::terms::with_stack(|| {
            let kind = match t {
                ir::Term::Var(v) => match self.names.get(*v as usize).cloned().flatten() {
                    Some(n) => TermKind::Var(n),
                    None => TermKind::Anon,
                },
                ir::Term::Atom(a) => TermKind::Atom(self.symbols.name(*a).to_string()),
                ir::Term::Int(i) => TermKind::Int(*i),
                ir::Term::Float(f) => TermKind::Float(*f),
                ir::Term::Str(s) => TermKind::Str(s.clone()),
                ir::Term::Compound(f, args) if self.is_cons(*f, args.len()) => self.list(t),
                ir::Term::Compound(f, args) => TermKind::Compound {
                    functor: self.symbols.name(*f).to_string(),
                    args: args.iter().map(|a| self.term(a)).collect(),
                },
            };
            ast::Term { kind, span: DUMMY }
        })
    }

    fn is_cons(&self, f: Symbol, arity: usize) -> bool {
        arity == 2 && self.symbols.name(f) == LIST_CONS
    }

    /// A chain of list cells: its items, and its tail unless it is `[]`.
    fn list(&mut self, mut t: &ir::Term) -> TermKind {
        let mut items = Vec::new();
        while let ir::Term::Compound(f, args) = t
            && let [head, tail] = args.as_slice()
            && self.is_cons(*f, 2)
        {
            items.push(self.term(head));
            t = tail;
        }
        let nil = matches!(t, ir::Term::Atom(a) if self.symbols.name(*a) == LIST_NIL);
        let tail = (!nil).then(|| Box::new(self.term(t)));
        TermKind::List { items, tail }
    }
}

/// Counts the occurrences of each variable (by number) in `t`.
fn count_vars(t: &ir::Term, uses: &mut Vec<usize>) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        match t {
            ir::Term::Var(v) => {
                let i = *v as usize;
                if uses.len() <= i {
                    uses.resize(i + 1, 0);
                }
                uses[i] += 1;
            }
            ir::Term::Compound(_, args) => stack.extend(args),
            _ => {}
        }
    }
}

/// A name the reader takes as a named variable: `X`, `Tube`, `_Side` (not
/// `_`, which is a fresh variable at each occurrence).
fn is_var_name(name: &str) -> bool {
    let mut cs = name.chars();
    cs.next()
        .is_some_and(|c| c.is_ascii_uppercase() || c == '_')
        && name != "_"
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The `n`th generated name: `A` … `Z`, `A1` … `Z1`, `A2` …
fn letter_name(n: usize) -> String {
    let letter = char::from(b'A' + (n % 26) as u8);
    match n / 26 {
        0 => letter.to_string(),
        k => format!("{letter}{k}"),
    }
}

#[cfg(test)]
mod tests {
    //! Naming and list rules; the round trips through the printer and the
    //! compiler are in `print.rs`'s tests.

    use super::*;

    fn syms(names: &[&str]) -> (Interner, Vec<Symbol>) {
        let mut i = Interner::default();
        let s = names.iter().map(|n| i.intern(n)).collect();
        (i, s)
    }

    #[test]
    fn letters_skip_given_names_and_singletons_are_anonymous() {
        let (symbols, s) = syms(&["p", "A", "_"]);
        // p(V0, V1, V1, V2, V2): V0 once, V1 named A, V2 unnamed.
        let head = ir::Term::Compound(s[0], [0, 1, 1, 2, 2].map(ir::Term::Var).to_vec());
        let c = ir::Clause {
            head,
            body: Vec::new(),
            var_names: vec![s[2], s[1], s[2]],
            span: None,
        };
        let t = clause(&c, &symbols, VarNames::Table(&c.var_names));
        assert_eq!(crate::print::clause(&t), "p(_, A, A, B, B).");
        let t = clause(&c, &symbols, VarNames::Letters);
        assert_eq!(crate::print::clause(&t), "p(_, A, A, B, B).");
    }

    #[test]
    fn generated_names_go_past_z() {
        assert_eq!(letter_name(0), "A");
        assert_eq!(letter_name(25), "Z");
        assert_eq!(letter_name(26), "A1");
        assert_eq!(letter_name(53), "B2");
    }

    #[test]
    fn list_cells_become_list_syntax() {
        let (symbols, s) = syms(&["[|]", "[]", "a"]);
        let cons = |h, t| ir::Term::Compound(s[0], vec![h, t]);
        let closed = cons(
            ir::Term::Atom(s[2]),
            cons(ir::Term::Int(1), ir::Term::Atom(s[1])),
        );
        let t = term(&closed, &symbols, VarNames::Letters);
        assert_eq!(crate::print::term(&t), "[a, 1]");
        let open = cons(ir::Term::Atom(s[2]), ir::Term::Var(0));
        let t = term(&open, &symbols, VarNames::Letters);
        assert_eq!(crate::print::term(&t), "[a|_]");
        let t = term(&ir::Term::Atom(s[1]), &symbols, VarNames::Letters);
        assert_eq!(crate::print::term(&t), "[]");
    }
}
