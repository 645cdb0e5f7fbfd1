//! Built-in predicates implemented by the machine.
//!
//! Term inspection and construction, unification and comparison, arithmetic,
//! control (`call/N`, `findall/3`, `forall/2`, `catch/3`, …), atoms and
//! strings, sorting, and output to the query's output buffer. Semantics
//! follow SWI-Prolog 9 (the differential tests check them); the list
//! predicates that are not built in live in `stdlib/lists.fab`.

use crate::arith::{Num, cmp_num};
use crate::error::{EngineError, Result};
use crate::machine::{Alt, BagMode, FK, Frame, Machine};
use crate::term::Cell;
use std::cmp::Ordering;

/// A built-in predicate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Builtin {
    True,
    Fail,
    Unify,
    NotUnify,
    UnifyOc,
    Eq,
    Neq,
    TLt,
    TGt,
    TLe,
    TGe,
    Compare,
    Var,
    Nonvar,
    Atom,
    Number,
    Integer,
    Float,
    Atomic,
    Compound,
    Callable,
    IsList,
    Ground,
    String,
    Is,
    NumEq,
    NumNe,
    NumLt,
    NumGt,
    NumLe,
    NumGe,
    Succ,
    Plus,
    Functor,
    Arg,
    Univ,
    CopyTerm,
    Numbervars,
    TermVariables,
    Findall,
    Findall4,
    Forall,
    AggregateAll,
    Between,
    Length,
    Sort,
    Sort4,
    Keysort,
    Call,
    Not,
    Once,
    Ignore,
    Catch,
    Throw,
    AtomCodes,
    AtomChars,
    CharCode,
    AtomLength,
    AtomNumber,
    NumberCodes,
    AtomConcat,
    AtomicListConcat2,
    AtomicListConcat3,
    UpcaseAtom,
    DowncaseAtom,
    SubAtom,
    AtomString,
    StringConcat,
    StringChars,
    StringCodes,
    StringToAtom,
    StringLength,
    NumberString,
    TermToAtom,
    Write,
    Print,
    Writeln,
    Writeq,
    WriteCanonical,
    Nl,
    Tab,
    Format1,
    Format2,
    Statistics,
    MustBe,
}

/// `(name, arity, builtin)`: every built-in predicate.
pub(crate) const BUILTINS: &[(&str, u32, Builtin)] = {
    use Builtin::*;
    &[
        ("true", 0, True),
        ("otherwise", 0, True),
        ("fail", 0, Fail),
        ("false", 0, Fail),
        ("=", 2, Unify),
        ("\\=", 2, NotUnify),
        ("unify_with_occurs_check", 2, UnifyOc),
        ("==", 2, Eq),
        ("\\==", 2, Neq),
        ("@<", 2, TLt),
        ("@>", 2, TGt),
        ("@=<", 2, TLe),
        ("@>=", 2, TGe),
        ("compare", 3, Compare),
        ("var", 1, Var),
        ("nonvar", 1, Nonvar),
        ("atom", 1, Atom),
        ("number", 1, Number),
        ("integer", 1, Integer),
        ("float", 1, Float),
        ("atomic", 1, Atomic),
        ("compound", 1, Compound),
        ("callable", 1, Callable),
        ("is_list", 1, IsList),
        ("ground", 1, Ground),
        ("string", 1, String),
        ("is", 2, Is),
        ("=:=", 2, NumEq),
        ("=\\=", 2, NumNe),
        ("<", 2, NumLt),
        (">", 2, NumGt),
        ("=<", 2, NumLe),
        (">=", 2, NumGe),
        ("succ", 2, Succ),
        ("plus", 3, Plus),
        ("functor", 3, Functor),
        ("arg", 3, Arg),
        ("=..", 2, Univ),
        ("copy_term", 2, CopyTerm),
        ("numbervars", 3, Numbervars),
        ("term_variables", 2, TermVariables),
        ("findall", 3, Findall),
        ("findall", 4, Findall4),
        ("forall", 2, Forall),
        ("aggregate_all", 3, AggregateAll),
        ("between", 3, Between),
        ("length", 2, Length),
        ("sort", 2, Sort),
        ("sort", 4, Sort4),
        ("keysort", 2, Keysort),
        ("call", 1, Call),
        ("call", 2, Call),
        ("call", 3, Call),
        ("call", 4, Call),
        ("call", 5, Call),
        ("call", 6, Call),
        ("call", 7, Call),
        ("call", 8, Call),
        ("\\+", 1, Not),
        ("not", 1, Not),
        ("once", 1, Once),
        ("ignore", 1, Ignore),
        ("catch", 3, Catch),
        ("throw", 1, Throw),
        ("atom_codes", 2, AtomCodes),
        ("atom_chars", 2, AtomChars),
        ("char_code", 2, CharCode),
        ("atom_length", 2, AtomLength),
        ("atom_number", 2, AtomNumber),
        ("number_codes", 2, NumberCodes),
        ("atom_concat", 3, AtomConcat),
        ("atomic_list_concat", 2, AtomicListConcat2),
        ("atomic_list_concat", 3, AtomicListConcat3),
        ("upcase_atom", 2, UpcaseAtom),
        ("downcase_atom", 2, DowncaseAtom),
        ("sub_atom", 5, SubAtom),
        ("atom_string", 2, AtomString),
        ("string_concat", 3, StringConcat),
        ("string_chars", 2, StringChars),
        ("string_codes", 2, StringCodes),
        ("string_to_atom", 2, StringToAtom),
        ("string_length", 2, StringLength),
        ("number_string", 2, NumberString),
        ("term_to_atom", 2, TermToAtom),
        ("write", 1, Write),
        ("print", 1, Print),
        ("writeln", 1, Writeln),
        ("writeq", 1, Writeq),
        ("write_canonical", 1, WriteCanonical),
        ("nl", 0, Nl),
        ("tab", 1, Tab),
        ("format", 1, Format1),
        ("format", 2, Format2),
        ("statistics", 2, Statistics),
        ("must_be", 2, MustBe),
    ]
};

/// The shape of a list.
pub(crate) enum ListShape {
    Proper(Vec<Cell>),
    Partial(Vec<Cell>, u32),
    Not,
}

impl Machine<'_> {
    pub(crate) fn builtin(&mut self, b: Builtin, f: u32, after: u32) -> Result<()> {
        match self.builtin_inner(b, f, after) {
            Err(e) => Err(self.fill_goal(e, f)),
            ok => ok,
        }
    }

    /// Names the goal in an error raised without one.
    fn fill_goal(&mut self, mut e: EngineError, f: u32) -> EngineError {
        let goal = match &mut e {
            EngineError::ArithType { goal, .. }
            | EngineError::Instantiation { goal }
            | EngineError::Evaluation { goal, .. }
            | EngineError::Type { goal, .. } => goal,
            _ => return e,
        };
        if goal.is_empty() && self.args.len() == self.functor_of(f).1 as usize {
            *goal = self.show_goal(f);
        }
        e
    }

    fn builtin_inner(&mut self, b: Builtin, f: u32, after: u32) -> Result<()> {
        use Builtin as B;
        let a0 = self.args.first().copied().unwrap_or(Cell::Unset);
        let a1 = self.args.get(1).copied().unwrap_or(Cell::Unset);
        let a2 = self.args.get(2).copied().unwrap_or(Cell::Unset);
        let ok = match b {
            B::True => true,
            B::Fail => false,
            B::Unify => self.unify(a0, a1),
            B::NotUnify => !self.unifiable(a0, a1),
            B::UnifyOc => {
                let old = self.opts.occurs_check;
                self.opts.occurs_check = true;
                let r = self.unify(a0, a1);
                self.opts.occurs_check = old;
                r
            }
            B::Eq => self.compare(a0, a1) == Ordering::Equal,
            B::Neq => self.compare(a0, a1) != Ordering::Equal,
            B::TLt => self.compare(a0, a1) == Ordering::Less,
            B::TGt => self.compare(a0, a1) == Ordering::Greater,
            B::TLe => self.compare(a0, a1) != Ordering::Greater,
            B::TGe => self.compare(a0, a1) != Ordering::Less,
            B::Compare => {
                let o = self.compare(a1, a2);
                let at = self.db.atoms;
                let s = match o {
                    Ordering::Less => at.lt,
                    Ordering::Equal => at.eq,
                    Ordering::Greater => at.gt,
                };
                match self.deref(a0) {
                    Cell::Ref(_) | Cell::Atom(_) => {}
                    other => {
                        let g = String::new();
                        return Err(self.type_error("atom", other, &g));
                    }
                }
                self.unify(a0, Cell::Atom(s))
            }
            B::Var => matches!(self.deref(a0), Cell::Ref(_)),
            B::Nonvar => !matches!(self.deref(a0), Cell::Ref(_)),
            // in SWI-Prolog 7+ `[]` is a reserved symbol, not an atom
            B::Atom => matches!(self.deref(a0), Cell::Atom(s) if s != self.db.atoms.nil),
            B::Number => matches!(self.deref(a0), Cell::Int(_) | Cell::Flt(_)),
            B::Integer => matches!(self.deref(a0), Cell::Int(_)),
            B::Float => matches!(self.deref(a0), Cell::Flt(_)),
            B::Atomic => matches!(
                self.deref(a0),
                Cell::Atom(_) | Cell::Int(_) | Cell::Flt(_) | Cell::Text(_)
            ),
            B::Compound => matches!(self.deref(a0), Cell::Str(_) | Cell::Lis(_)),
            B::Callable => matches!(self.deref(a0), Cell::Str(_) | Cell::Lis(_) | Cell::Atom(_)),
            B::IsList => matches!(self.list_shape(a0), ListShape::Proper(_)),
            B::Ground => self.is_ground(a0),
            B::String => matches!(self.deref(a0), Cell::Text(_)),
            B::Is => {
                let g = String::new();
                let v = self.eval(a1, &g)?;
                self.unify(a0, v.cell())
            }
            B::NumEq | B::NumNe | B::NumLt | B::NumGt | B::NumLe | B::NumGe => {
                let g = String::new();
                let x = self.eval(a0, &g)?;
                let y = self.eval(a1, &g)?;
                let nan =
                    matches!(x, Num::F(v) if v.is_nan()) || matches!(y, Num::F(v) if v.is_nan());
                let o = cmp_num(x, y);
                if nan {
                    b == B::NumNe
                } else {
                    match b {
                        B::NumEq => o == Ordering::Equal,
                        B::NumNe => o != Ordering::Equal,
                        B::NumLt => o == Ordering::Less,
                        B::NumGt => o == Ordering::Greater,
                        B::NumLe => o != Ordering::Greater,
                        _ => o != Ordering::Less,
                    }
                }
            }
            B::Succ => {
                let g = String::new();
                match (self.int_arg(a0, &g)?, self.int_arg(a1, &g)?) {
                    (Some(x), _) => {
                        if x < 0 {
                            return Err(self.domain_error("not_less_than_zero", a0, &g));
                        }
                        match x.checked_add(1) {
                            Some(y) => self.unify(a1, Cell::Int(y)),
                            None => {
                                return Err(EngineError::Evaluation {
                                    what: "int_overflow",
                                    goal: g,
                                });
                            }
                        }
                    }
                    (None, Some(y)) => {
                        if y < 0 {
                            return Err(self.domain_error("not_less_than_zero", a1, &g));
                        }
                        y > 0 && self.unify(a0, Cell::Int(y - 1))
                    }
                    (None, None) => return Err(EngineError::Instantiation { goal: g }),
                }
            }
            B::Plus => {
                let g = String::new();
                match (
                    self.int_arg(a0, &g)?,
                    self.int_arg(a1, &g)?,
                    self.int_arg(a2, &g)?,
                ) {
                    (Some(x), Some(y), _) => match x.checked_add(y) {
                        Some(z) => self.unify(a2, Cell::Int(z)),
                        None => {
                            return Err(EngineError::Evaluation {
                                what: "int_overflow",
                                goal: g,
                            });
                        }
                    },
                    (Some(x), None, Some(z)) => self.unify(a1, Cell::Int(z.wrapping_sub(x))),
                    (None, Some(y), Some(z)) => self.unify(a0, Cell::Int(z.wrapping_sub(y))),
                    _ => return Err(EngineError::Instantiation { goal: g }),
                }
            }
            B::Functor => self.bi_functor(f, a0, a1, a2)?,
            B::Arg => return self.bi_arg(f, a0, a1, a2, after),
            B::Univ => self.bi_univ(f, a0, a1)?,
            B::CopyTerm => {
                let c = self.copy_term(a0);
                self.unify(a1, c)
            }
            B::Numbervars => {
                let g = String::new();
                let Some(start) = self.int_arg(a1, &g)? else {
                    return Err(EngineError::Instantiation { goal: g });
                };
                let vars = self.term_vars(a0);
                let mut n = start;
                let vf = self.functor_id(self.db.atoms.var_, 1);
                for v in vars {
                    let p = self.heap.len() as u32;
                    self.heap.push(Cell::Fun(vf));
                    self.heap.push(Cell::Int(n));
                    self.bind(v, Cell::Str(p));
                    n += 1;
                }
                self.unify(a2, Cell::Int(n))
            }
            B::TermVariables => {
                let vars: Vec<Cell> = self.term_vars(a0).into_iter().map(Cell::Ref).collect();
                let nil = Cell::Atom(self.db.atoms.nil);
                let l = self.make_list(&vars, nil);
                self.unify(a1, l)
            }
            B::Findall => return self.start_bag(a0, a1, a2, BagMode::List, after),
            B::Findall4 => {
                let t = self.args[3];
                return self.start_bag(a0, a1, a2, BagMode::ListTail(t), after);
            }
            B::Forall => {
                // \+ (C, \+ A)
                let na = self.compound("\\+", &[a1]);
                let conj = self.compound(",", &[a0, na]);
                let g = self.compound("\\+", &[conj]);
                let b = self.cps.len() as u32;
                return self.call_term(g, b, after);
            }
            B::AggregateAll => return self.bi_aggregate(f, a0, a1, a2, after),
            B::Between => return self.bi_between(f, a0, a1, a2, after),
            B::Length => return self.bi_length(f, a0, a1, after),
            B::Sort | B::Keysort => {
                let g = String::new();
                let mut items = self.proper_list(a0, &g)?;
                match b {
                    B::Sort => self.sort_cells(&mut items, true),
                    _ => {
                        let mut keyed = Vec::with_capacity(items.len());
                        for it in items {
                            match self.as_binary(it, self.db.atoms.minus) {
                                Some((k, _)) => keyed.push((k, it)),
                                None => {
                                    let c = self.deref(it);
                                    if matches!(c, Cell::Ref(_)) {
                                        return Err(EngineError::Instantiation { goal: g });
                                    }
                                    return Err(self.type_error("pair", c, &g));
                                }
                            }
                        }
                        keyed.sort_by(|x, y| self.compare(x.0, y.0));
                        items = keyed.into_iter().map(|(_, v)| v).collect();
                    }
                }
                let nil = Cell::Atom(self.db.atoms.nil);
                let l = self.make_list(&items, nil);
                self.unify(a1, l)
            }
            B::Sort4 => {
                let g = String::new();
                let key = match self.int_arg(a0, &g)? {
                    Some(k) if k >= 0 => k as u32,
                    Some(_) => return Err(self.domain_error("not_less_than_zero", a0, &g)),
                    None => return Err(EngineError::Instantiation { goal: g }),
                };
                let order = match self.deref(a1) {
                    Cell::Atom(s) => self.atom_name(s).to_string(),
                    Cell::Ref(_) => return Err(EngineError::Instantiation { goal: g }),
                    other => return Err(self.type_error("atom", other, &g)),
                };
                let items = self.proper_list(a2, &g)?;
                let mut keyed = Vec::with_capacity(items.len());
                for it in items {
                    let k = if key == 0 {
                        it
                    } else {
                        match self.deref(it) {
                            Cell::Str(p) => {
                                let Cell::Fun(fi) = self.heap[p as usize] else {
                                    continue;
                                };
                                if self.functor_of(fi).1 < key {
                                    return Err(self.type_error("compound", it, &g));
                                }
                                self.heap[(p + key) as usize]
                            }
                            Cell::Lis(p) if key <= 2 => self.heap[(p + key - 1) as usize],
                            other => return Err(self.type_error("compound", other, &g)),
                        }
                    };
                    keyed.push((k, it));
                }
                let desc = order == "@>" || order == "@>=";
                let dedup = order == "@<" || order == "@>";
                if !matches!(order.as_str(), "@<" | "@>" | "@=<" | "@>=") {
                    return Err(self.domain_error("order", a1, &g));
                }
                keyed.sort_by(|x, y| {
                    let o = self.compare(x.0, y.0);
                    if desc { o.reverse() } else { o }
                });
                if dedup {
                    keyed.dedup_by(|x, y| self.compare(x.0, y.0) == Ordering::Equal);
                }
                let items: Vec<Cell> = keyed.into_iter().map(|(_, v)| v).collect();
                let nil = Cell::Atom(self.db.atoms.nil);
                let l = self.make_list(&items, nil);
                self.unify(self.args[3], l)
            }
            B::Call => {
                let extra: Vec<Cell> = self.args[1..].to_vec();
                if let Some(g) = self.lambda(a0, &extra)? {
                    let b = self.cps.len() as u32;
                    return self.call_term(g, b, after);
                }
                let g = self.add_args(a0, &extra)?;
                let b = self.cps.len() as u32;
                return self.call_term(g, b, after);
            }
            B::Not => {
                let g = self.compound("\\+", &[a0]);
                let b = self.cps.len() as u32;
                return self.call_term(g, b, after);
            }
            B::Once | B::Ignore => {
                let t = Cell::Atom(self.db.atoms.true_);
                let ite = self.compound("->", &[a0, t]);
                let g = if b == B::Ignore {
                    self.compound(";", &[ite, t])
                } else {
                    ite
                };
                let b = self.cps.len() as u32;
                return self.call_term(g, b, after);
            }
            B::Catch => {
                let idx = self.cps.len() as u32;
                self.push_cp(
                    Alt::Catch {
                        catcher: a1,
                        recovery: a2,
                        cutb: idx,
                    },
                    after,
                );
                let pc = self.push_frame(Frame {
                    kind: FK::PopCatch(idx),
                    env: 0,
                    cutb: idx,
                    next: after,
                });
                return self.call_term(a0, idx + 1, pc);
            }
            B::Throw => {
                if matches!(self.deref(a0), Cell::Ref(_)) {
                    return Err(EngineError::Instantiation {
                        goal: "throw(_)".into(),
                    });
                }
                return self.throw(a0);
            }
            B::Write | B::Print | B::Writeln | B::Writeq | B::WriteCanonical => {
                let quoted = matches!(b, B::Print | B::Writeq | B::WriteCanonical);
                let s = self.write_text(a0, quoted, b != B::WriteCanonical);
                self.out.push_str(&s);
                if b == B::Writeln {
                    self.out.push('\n');
                }
                true
            }
            B::Nl => {
                self.out.push('\n');
                true
            }
            B::Tab => {
                let g = String::new();
                let n = self.eval(a0, &g)?;
                if let Num::I(n) = n {
                    for _ in 0..n.max(0) {
                        self.out.push(' ');
                    }
                }
                true
            }
            B::Format1 | B::Format2 => {
                let g = String::new();
                let fmt = self
                    .text_of(a0)
                    .ok_or_else(|| self.type_error("text", a0, &g))?;
                let args = if b == B::Format2 {
                    match self.list_shape(a1) {
                        ListShape::Proper(v) => v,
                        _ => vec![a1],
                    }
                } else {
                    Vec::new()
                };
                let s = self.format(&fmt, &args, &g)?;
                self.out.push_str(&s);
                true
            }
            B::Statistics => {
                let key = match self.deref(a0) {
                    Cell::Atom(s) => self.atom_name(s).to_string(),
                    _ => String::new(),
                };
                let ms = self.start.elapsed().as_secs_f64();
                let v = match key.as_str() {
                    "cputime" | "process_cputime" | "real_time" | "walltime_s" => Cell::Flt(ms),
                    "inferences" => Cell::Int(self.steps as i64),
                    "runtime" | "walltime" | "process_runtime" => {
                        let t = Cell::Int((ms * 1000.0) as i64);
                        let nil = Cell::Atom(self.db.atoms.nil);
                        self.make_list(&[t, Cell::Int(0)], nil)
                    }
                    _ => {
                        let g = String::new();
                        return Err(self.domain_error("statistics_key", a0, &g));
                    }
                };
                self.unify(a1, v)
            }
            B::MustBe => self.bi_must_be(f, a0, a1)?,
            B::AtomConcat | B::SubAtom => return self.bi_text_nondet(b, f, after),
            _ => self.bi_text(b, f, a0, a1, a2, after)?,
        };
        if ok {
            self.k = after;
        } else {
            self.failing = true;
        }
        Ok(())
    }

    /// Unifies and undoes the bindings: true when the terms are unifiable.
    pub(crate) fn unifiable(&mut self, a: Cell, b: Cell) -> bool {
        let old_hb = self.hb;
        self.hb = self.heap.len() as u32;
        let tr = self.trail.len();
        let ok = self.unify(a, b);
        for j in tr..self.trail.len() {
            let x = self.trail[j] as usize;
            self.heap[x] = Cell::Ref(x as u32);
        }
        self.trail.truncate(tr);
        self.hb = old_hb;
        ok
    }

    pub(crate) fn domain_error(&self, expected: &'static str, c: Cell, goal: &str) -> EngineError {
        EngineError::Type {
            kind: "domain_error",
            expected,
            culprit: self.show(c),
            goal: goal.to_string(),
        }
    }

    /// An integer argument: `Some` when bound to one, `None` when unbound.
    pub(crate) fn int_arg(&self, c: Cell, goal: &str) -> Result<Option<i64>> {
        match self.deref(c) {
            Cell::Int(i) => Ok(Some(i)),
            Cell::Ref(_) => Ok(None),
            other => Err(self.type_error("integer", other, goal)),
        }
    }

    /// Builds `name(args)` on the heap.
    pub(crate) fn compound(&mut self, name: &str, args: &[Cell]) -> Cell {
        let s = self.intern(name);
        let f = self.functor_id(s, args.len() as u32);
        let p = self.heap.len() as u32;
        self.heap.push(Cell::Fun(f));
        self.heap.extend_from_slice(args);
        Cell::Str(p)
    }

    fn add_args(&mut self, g: Cell, extra: &[Cell]) -> Result<Cell> {
        if extra.is_empty() {
            return Ok(g);
        }
        match self.deref(g) {
            Cell::Atom(s) => {
                let f = self.functor_id(s, extra.len() as u32);
                let p = self.heap.len() as u32;
                self.heap.push(Cell::Fun(f));
                self.heap.extend_from_slice(extra);
                Ok(Cell::Str(p))
            }
            Cell::Str(p) => {
                let Cell::Fun(f) = self.heap[p as usize] else {
                    return Err(self.type_error("callable", g, "call/N"));
                };
                let (name, n) = self.functor_of(f);
                let nf = self.functor_id(name, n + extra.len() as u32);
                let q = self.heap.len() as u32;
                self.heap.push(Cell::Fun(nf));
                for i in 1..=n {
                    let c = self.heap[(p + i) as usize];
                    self.heap.push(c);
                }
                self.heap.extend_from_slice(extra);
                Ok(Cell::Str(q))
            }
            Cell::Lis(p) => {
                let dot = self.db.atoms.dot;
                let nf = self.functor_id(dot, 2 + extra.len() as u32);
                let q = self.heap.len() as u32;
                self.heap.push(Cell::Fun(nf));
                let (h, t) = (self.heap[p as usize], self.heap[p as usize + 1]);
                self.heap.push(h);
                self.heap.push(t);
                self.heap.extend_from_slice(extra);
                Ok(Cell::Str(q))
            }
            Cell::Ref(_) => Err(EngineError::Instantiation {
                goal: "call/N".into(),
            }),
            other => Err(self.type_error("callable", other, "call/N")),
        }
    }

    /// A `library(yall)` lambda called with `extra` arguments: `Params>>Body`
    /// or `Free/Params>>Body`. The lambda is copied (except `Free`), its
    /// parameters unified with the arguments, and the body called with the
    /// arguments left over. `None` when `g` is not a lambda.
    fn lambda(&mut self, g: Cell, extra: &[Cell]) -> Result<Option<Cell>> {
        let yall = self.intern_existing(">>");
        let slash = self.db.atoms.slash;
        let (free, lam) = match self.as_binary(g, slash) {
            Some((free, lam)) if self.as_binary(lam, yall).is_some() => (Some(free), lam),
            _ => (None, g),
        };
        if self.as_binary(lam, yall).is_none() {
            return Ok(None);
        }
        let whole = match free {
            Some(f) => self.compound("/", &[f, lam]),
            None => lam,
        };
        let copy = self.copy_term(whole);
        let lam = match (free, self.as_binary(copy, slash)) {
            (Some(f), Some((cf, cl))) => {
                if !self.unify(f, cf) {
                    return Ok(Some(Cell::Atom(self.db.atoms.fail)));
                }
                cl
            }
            _ => copy,
        };
        let Some((params, body)) = self.as_binary(lam, yall) else {
            return Ok(None);
        };
        let ps = match self.list_shape(params) {
            ListShape::Proper(v) => v,
            _ => return Err(self.type_error("lambda_parameters", params, "call/N")),
        };
        let n = ps.len().min(extra.len());
        for i in 0..n {
            if !self.unify(ps[i], extra[i]) {
                return Ok(Some(Cell::Atom(self.db.atoms.fail)));
            }
        }
        Ok(Some(self.add_args(body, &extra[n..])?))
    }

    /// Throws a ball: unwinds to the newest `catch/3` whose catcher unifies.
    pub(crate) fn throw(&mut self, ball: Cell) -> Result<()> {
        let mut block = Vec::new();
        self.copy_out(ball, &mut block);
        while let Some(top) = self.cps.len().checked_sub(1) {
            if let Alt::Catch {
                catcher,
                recovery,
                cutb,
            } = self.cps[top].alt
            {
                let k = self.cps[top].k;
                self.restore(top);
                self.pop_cp();
                let b = self.copy_in(&block);
                if self.unify(catcher, b) {
                    return self.call_term(recovery, cutb, k);
                }
                // undo the catcher's bindings by failing over to the outer catch
                continue;
            }
            self.cps.pop();
        }
        let b = self.copy_in(&block);
        Err(EngineError::Uncaught { ball: self.show(b) })
    }

    /// Standard order of terms.
    pub(crate) fn compare(&self, a: Cell, b: Cell) -> Ordering {
        let mut stack = vec![(a, b)];
        while let Some((a, b)) = stack.pop() {
            let a = self.deref(a);
            let b = self.deref(b);
            if a == b {
                continue;
            }
            let (ra, rb) = (self.rank(a), self.rank(b));
            if ra != rb {
                return ra.cmp(&rb);
            }
            let o = match (a, b) {
                (Cell::Ref(x), Cell::Ref(y)) => x.cmp(&y),
                (Cell::Int(x), Cell::Int(y)) => x.cmp(&y),
                (Cell::Int(_) | Cell::Flt(_), Cell::Int(_) | Cell::Flt(_)) => {
                    let (x, y) = (num_of(a), num_of(b));
                    match cmp_num(x, y) {
                        Ordering::Equal => {
                            // equal by value: Float < Int
                            match (a, b) {
                                (Cell::Flt(_), Cell::Int(_)) => Ordering::Less,
                                (Cell::Int(_), Cell::Flt(_)) => Ordering::Greater,
                                (Cell::Flt(x), Cell::Flt(y)) => x.total_cmp(&y),
                                _ => Ordering::Equal,
                            }
                        }
                        o => o,
                    }
                }
                (Cell::Atom(x), Cell::Atom(y)) => self.atom_name(x).cmp(self.atom_name(y)),
                (Cell::Text(x), Cell::Text(y)) => self.text(x).cmp(self.text(y)),
                _ => {
                    let (fa, na, pa) = self.compound_parts(a);
                    let (fb, nb, pb) = self.compound_parts(b);
                    let o = na
                        .cmp(&nb)
                        .then_with(|| self.atom_name(fa).cmp(self.atom_name(fb)));
                    if o == Ordering::Equal {
                        for i in (0..na).rev() {
                            stack
                                .push((self.heap[(pa + i) as usize], self.heap[(pb + i) as usize]));
                        }
                    }
                    o
                }
            };
            if o != Ordering::Equal {
                return o;
            }
        }
        Ordering::Equal
    }

    fn rank(&self, c: Cell) -> u8 {
        match c {
            Cell::Ref(_) => 0,
            // SWI-Prolog 9 puts strings before atoms
            Cell::Int(_) | Cell::Flt(_) => 1,
            Cell::Text(_) => 2,
            Cell::Atom(_) => 3,
            _ => 5,
        }
    }

    /// `(name, arity, first argument address)` of a compound cell.
    pub(crate) fn compound_parts(&self, c: Cell) -> (faber_compiler::ir::Symbol, u32, u32) {
        match c {
            Cell::Str(p) => match self.heap[p as usize] {
                Cell::Fun(f) => {
                    let (n, a) = self.functor_of(f);
                    (n, a, p + 1)
                }
                _ => (self.db.atoms.nil, 0, p),
            },
            Cell::Lis(p) => (self.db.atoms.dot, 2, p),
            _ => (self.db.atoms.nil, 0, 0),
        }
    }

    pub(crate) fn sort_cells(&self, items: &mut Vec<Cell>, dedup: bool) {
        items.sort_by(|x, y| self.compare(*x, *y));
        if dedup {
            items.dedup_by(|x, y| self.compare(*x, *y) == Ordering::Equal);
        }
    }

    pub(crate) fn list_shape(&self, c: Cell) -> ListShape {
        let mut items = Vec::new();
        let mut cur = self.deref(c);
        loop {
            match cur {
                Cell::Lis(p) => {
                    items.push(self.heap[p as usize]);
                    cur = self.deref(self.heap[p as usize + 1]);
                }
                Cell::Atom(a) if a == self.db.atoms.nil => return ListShape::Proper(items),
                Cell::Ref(v) => return ListShape::Partial(items, v),
                _ => return ListShape::Not,
            }
        }
    }

    fn proper_list(&self, c: Cell, goal: &str) -> Result<Vec<Cell>> {
        match self.list_shape(c) {
            ListShape::Proper(v) => Ok(v),
            ListShape::Partial(..) => Err(EngineError::Instantiation {
                goal: goal.to_string(),
            }),
            ListShape::Not => Err(self.type_error("list", c, goal)),
        }
    }

    fn is_ground(&self, c: Cell) -> bool {
        let mut stack = vec![c];
        while let Some(c) = stack.pop() {
            match self.deref(c) {
                Cell::Ref(_) => return false,
                t @ (Cell::Str(_) | Cell::Lis(_)) => {
                    let (_, n, p) = self.compound_parts(t);
                    for i in 0..n {
                        stack.push(self.heap[(p + i) as usize]);
                    }
                }
                _ => {}
            }
        }
        true
    }

    /// The distinct unbound variables of a term, depth-first left to right.
    pub(crate) fn term_vars(&self, c: Cell) -> Vec<u32> {
        let mut seen = crate::db::FxMap::default();
        let mut out = Vec::new();
        let mut stack = vec![c];
        while let Some(c) = stack.pop() {
            match self.deref(c) {
                Cell::Ref(v) if seen.insert(v, ()).is_none() => {
                    out.push(v);
                }
                t @ (Cell::Str(_) | Cell::Lis(_)) => {
                    let (_, n, p) = self.compound_parts(t);
                    for i in (0..n).rev() {
                        stack.push(self.heap[(p + i) as usize]);
                    }
                }
                _ => {}
            }
        }
        out
    }

    fn bi_functor(&mut self, _f: u32, t: Cell, n: Cell, a: Cell) -> Result<bool> {
        let t = self.deref(t);
        match t {
            Cell::Ref(_) => {
                let g = String::new();
                let name = self.deref(n);
                let Some(arity) = self.int_arg(a, &g)? else {
                    return Err(EngineError::Instantiation { goal: g });
                };
                if matches!(name, Cell::Ref(_)) {
                    return Err(EngineError::Instantiation { goal: g });
                }
                if arity < 0 {
                    return Err(self.domain_error("not_less_than_zero", a, &g));
                }
                if arity == 0 {
                    if matches!(name, Cell::Str(_) | Cell::Lis(_)) {
                        return Err(self.type_error("atomic", name, &g));
                    }
                    return Ok(self.unify(t, name));
                }
                let Cell::Atom(s) = name else {
                    if matches!(name, Cell::Str(_) | Cell::Lis(_)) {
                        return Err(self.type_error("atomic", name, &g));
                    }
                    return Err(self.type_error("atom", name, &g));
                };
                let c = if s == self.db.atoms.dot && arity == 2 {
                    let p = self.heap.len() as u32;
                    self.heap.push(Cell::Ref(p));
                    self.heap.push(Cell::Ref(p + 1));
                    Cell::Lis(p)
                } else {
                    let fid = self.functor_id(s, arity as u32);
                    let p = self.heap.len() as u32;
                    self.heap.push(Cell::Fun(fid));
                    for i in 0..arity as u32 {
                        self.heap.push(Cell::Ref(p + 1 + i));
                    }
                    Cell::Str(p)
                };
                Ok(self.unify(t, c))
            }
            Cell::Str(_) | Cell::Lis(_) => {
                let (name, arity, _) = self.compound_parts(t);
                Ok(self.unify(n, Cell::Atom(name)) && self.unify(a, Cell::Int(i64::from(arity))))
            }
            _ => Ok(self.unify(n, t) && self.unify(a, Cell::Int(0))),
        }
    }

    fn bi_arg(&mut self, _f: u32, n: Cell, t: Cell, a: Cell, after: u32) -> Result<()> {
        let g = String::new();
        let t = self.deref(t);
        if !matches!(t, Cell::Str(_) | Cell::Lis(_)) {
            if matches!(t, Cell::Ref(_)) {
                return Err(EngineError::Instantiation { goal: g });
            }
            return Err(self.type_error("compound", t, &g));
        }
        let (_, arity, p) = self.compound_parts(t);
        match self.int_arg(n, &g)? {
            Some(i) => {
                let ok = i >= 1 && i <= i64::from(arity) && {
                    let c = self.heap[(p + i as u32 - 1) as usize];
                    self.unify(a, c)
                };
                self.det(ok, after);
                Ok(())
            }
            None => {
                let alts = (0..arity)
                    .map(|i| vec![Cell::Int(i64::from(i) + 1), self.heap[(p + i) as usize]])
                    .collect();
                self.alternatives(vec![n, a], alts, after);
                Ok(())
            }
        }
    }

    /// Tries `args = alts[0]`, `args = alts[1]`, … on backtracking.
    pub(crate) fn alternatives(&mut self, args: Vec<Cell>, alts: Vec<Vec<Cell>>, after: u32) {
        if alts.is_empty() {
            self.failing = true;
            return;
        }
        let first = alts[0].clone();
        if alts.len() > 1 {
            self.push_cp(
                Alt::Cells {
                    args: args.clone(),
                    alts,
                    pos: 1,
                },
                after,
            );
        }
        let mut ok = true;
        for (x, y) in args.iter().zip(&first) {
            if !self.unify(*x, *y) {
                ok = false;
                break;
            }
        }
        self.det(ok, after);
    }

    pub(crate) fn det(&mut self, ok: bool, after: u32) {
        if ok {
            self.k = after;
        } else {
            self.failing = true;
        }
    }

    fn bi_univ(&mut self, _f: u32, t: Cell, l: Cell) -> Result<bool> {
        let t = self.deref(t);
        let nil = Cell::Atom(self.db.atoms.nil);
        match t {
            Cell::Str(_) | Cell::Lis(_) => {
                let (name, n, p) = self.compound_parts(t);
                let mut items = vec![Cell::Atom(name)];
                for i in 0..n {
                    items.push(self.heap[(p + i) as usize]);
                }
                let lst = self.make_list(&items, nil);
                Ok(self.unify(l, lst))
            }
            Cell::Ref(_) => {
                let g = String::new();
                let items = match self.list_shape(l) {
                    ListShape::Proper(v) => v,
                    ListShape::Partial(..) => return Err(EngineError::Instantiation { goal: g }),
                    ListShape::Not => return Err(self.type_error("list", l, &g)),
                };
                let Some(&head) = items.first() else {
                    return Err(self.domain_error("non_empty_list", nil, &g));
                };
                let head = self.deref(head);
                if items.len() == 1 {
                    if matches!(head, Cell::Ref(_)) {
                        return Err(EngineError::Instantiation { goal: g });
                    }
                    return Ok(self.unify(t, head));
                }
                let Cell::Atom(s) = head else {
                    if matches!(head, Cell::Ref(_)) {
                        return Err(EngineError::Instantiation { goal: g });
                    }
                    return Err(self.type_error("atom", head, &g));
                };
                let c = if s == self.db.atoms.dot && items.len() == 3 {
                    let p = self.heap.len() as u32;
                    self.heap.push(items[1]);
                    self.heap.push(items[2]);
                    Cell::Lis(p)
                } else {
                    let fid = self.functor_id(s, items.len() as u32 - 1);
                    let p = self.heap.len() as u32;
                    self.heap.push(Cell::Fun(fid));
                    self.heap.extend_from_slice(&items[1..]);
                    Cell::Str(p)
                };
                Ok(self.unify(t, c))
            }
            _ => {
                let lst = self.make_list(&[t], nil);
                Ok(self.unify(l, lst))
            }
        }
    }

    fn bi_between(&mut self, _f: u32, lo: Cell, hi: Cell, x: Cell, after: u32) -> Result<()> {
        let g = String::new();
        let Some(l) = self.int_arg(lo, &g)? else {
            return Err(EngineError::Instantiation { goal: g });
        };
        let h = match self.deref(hi) {
            Cell::Int(h) => Some(h),
            Cell::Atom(a) if a == self.db.atoms.inf || a == self.db.atoms.infinite => None,
            Cell::Ref(_) => return Err(EngineError::Instantiation { goal: g }),
            other => return Err(self.type_error("integer", other, &g)),
        };
        match self.deref(x) {
            Cell::Int(v) => {
                let ok = v >= l && h.is_none_or(|h| v <= h);
                self.det(ok, after);
            }
            Cell::Ref(v) => {
                if h.is_some_and(|h| l > h) {
                    self.failing = true;
                } else {
                    if h != Some(l) && l < i64::MAX {
                        self.push_cp(
                            Alt::Between {
                                var: v,
                                next: l.saturating_add(1),
                                hi: h,
                            },
                            after,
                        );
                    }
                    self.bind(v, Cell::Int(l));
                    self.k = after;
                }
            }
            other => return Err(self.type_error("integer", other, &g)),
        }
        Ok(())
    }

    fn bi_length(&mut self, _f: u32, l: Cell, n: Cell, after: u32) -> Result<()> {
        let g = String::new();
        let want = self.int_arg(n, &g)?;
        if let Some(w) = want
            && w < 0
        {
            return Err(self.domain_error("not_less_than_zero", n, &g));
        }
        match self.list_shape(l) {
            ListShape::Proper(items) => {
                let ok = self.unify(n, Cell::Int(items.len() as i64));
                self.det(ok, after);
            }
            ListShape::Partial(items, tail) => {
                let have = items.len() as i64;
                match want {
                    Some(w) => {
                        if w < have {
                            self.failing = true;
                        } else {
                            let fresh = self.fresh_list((w - have) as usize);
                            self.bind(tail, fresh);
                            self.check_resources()?;
                            self.k = after;
                        }
                    }
                    None => {
                        if let Cell::Ref(nv) = self.deref(n)
                            && nv == tail
                        {
                            return Err(self.domain_error("list", l, &g));
                        }
                        self.push_cp(
                            Alt::Length {
                                tail,
                                n,
                                prefix: have,
                                extra: 1,
                            },
                            after,
                        );
                        let nil = Cell::Atom(self.db.atoms.nil);
                        self.bind(tail, nil);
                        let ok = self.unify(n, Cell::Int(have));
                        self.det(ok, after);
                    }
                }
            }
            ListShape::Not => {
                return Err(self.type_error("list", l, &g));
            }
        }
        Ok(())
    }

    fn bi_aggregate(&mut self, _f: u32, spec: Cell, goal: Cell, r: Cell, after: u32) -> Result<()> {
        let g = String::new();
        let at = self.db.atoms;
        let spec = self.deref(spec);
        let (mode, template) = match spec {
            Cell::Atom(s) if s == at.count => (BagMode::Count, Cell::Atom(at.true_)),
            Cell::Str(p) => {
                let Cell::Fun(fi) = self.heap[p as usize] else {
                    return Err(self.domain_error("aggregate_spec", spec, &g));
                };
                let (name, n) = self.functor_of(fi);
                let arg = self.heap[p as usize + 1];
                if n != 1 {
                    return Err(self.domain_error("aggregate_spec", spec, &g));
                }
                let mode = if name == at.count {
                    BagMode::Count
                } else if name == at.sum {
                    BagMode::Sum
                } else if name == at.max {
                    BagMode::Max
                } else if name == at.min {
                    BagMode::Min
                } else if name == at.bag {
                    BagMode::List
                } else if name == at.set {
                    BagMode::Set
                } else {
                    return Err(self.domain_error("aggregate_spec", spec, &g));
                };
                (mode, arg)
            }
            Cell::Ref(_) => return Err(EngineError::Instantiation { goal: g }),
            _ => return Err(self.domain_error("aggregate_spec", spec, &g)),
        };
        self.start_bag(template, goal, r, mode, after)
    }

    fn bi_must_be(&mut self, _f: u32, ty: Cell, v: Cell) -> Result<bool> {
        let g = String::new();
        let ty_name = match self.deref(ty) {
            Cell::Atom(s) => self.atom_name(s).to_string(),
            _ => return Err(EngineError::Instantiation { goal: g }),
        };
        let c = self.deref(v);
        if matches!(c, Cell::Ref(_)) && ty_name != "var" {
            return Err(EngineError::Instantiation { goal: g });
        }
        let (ok, expected): (bool, &'static str) = match ty_name.as_str() {
            "integer" => (matches!(c, Cell::Int(_)), "integer"),
            "atom" => (matches!(c, Cell::Atom(_)), "atom"),
            "callable" => (
                matches!(c, Cell::Atom(_) | Cell::Str(_) | Cell::Lis(_)),
                "callable",
            ),
            "var" => (matches!(c, Cell::Ref(_)), "var"),
            "boolean" => (
                matches!(c, Cell::Atom(s) if s == self.db.atoms.true_ || s == self.db.atoms.false_),
                "boolean",
            ),
            "list" => (matches!(self.list_shape(c), ListShape::Proper(_)), "list"),
            "number" => (matches!(c, Cell::Int(_) | Cell::Flt(_)), "number"),
            "positive_integer" | "nonneg" => {
                if let Cell::Int(i) = c {
                    let good = if ty_name == "nonneg" { i >= 0 } else { i > 0 };
                    if !good {
                        let what = if ty_name == "nonneg" {
                            "not_less_than_zero"
                        } else {
                            "not_less_than_one"
                        };
                        return Err(self.domain_error(what, c, &g));
                    }
                    (true, "integer")
                } else {
                    (false, "integer")
                }
            }
            _ => (true, "any"),
        };
        if !ok {
            return Err(self.type_error(expected, c, &g));
        }
        Ok(true)
    }

    /// A term as `write`/`print` would write it.
    pub(crate) fn write_text(&self, c: Cell, quoted: bool, numbervars: bool) -> String {
        let v = self.extract(c, &mut Default::default());
        let names = |s| self.atom_name(s).to_string();
        let mut w = crate::write::Writer::new(&names, quoted);
        if !numbervars {
            w.ignore_numbervars = true;
        }
        w.write(&v)
    }
}

fn num_of(c: Cell) -> Num {
    match c {
        Cell::Int(i) => Num::I(i),
        Cell::Flt(x) => Num::F(x),
        _ => Num::I(0),
    }
}
