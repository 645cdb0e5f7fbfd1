//! Built-in predicates implemented by the machine.
//!
//! Term inspection and construction, unification and comparison, arithmetic,
//! control (`call/N`, `findall/3`, `forall/2`, `catch/3`, …), atoms and
//! strings, sorting, and output to the query's output buffer. Semantics
//! follow SWI-Prolog 9 (the differential tests check them); the list
//! predicates that are not built in live in `stdlib/lists.fab`.
//!
//! `builtin_inner` is the dispatch table: short built-ins inline, the
//! others in `bi_*` methods (here, and the text ones in `textbi.rs`). A
//! built-in raises its errors without naming the goal; [`Machine::builtin`]
//! names it, once, for all of them. [`builtin_names`] lists the table for
//! the checker's copy to be compared with.

use crate::arith::{Num, cmp_num};
use crate::error::{EngineError, Result};
use crate::machine::{Alt, BagMode, FK, Frame, Machine, WALK_TICK, seen_before};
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
    Bagof,
    Setof,
    Listing,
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
        ("bagof", 3, Bagof),
        ("setof", 3, Setof),
        ("listing", 1, Listing),
    ]
};

/// The control constructs the goal compiler handles itself (`db.rs`
/// `compile_goal`; `call/1` handles them in goal terms).
const CONTROL: &[(&str, usize)] = &[("!", 0), (",", 2), (";", 2), ("->", 2)];

/// Name and arity of every built-in predicate the engine implements: the
/// control constructs and the table above, in that order.
pub fn builtin_names() -> Vec<(&'static str, usize)> {
    CONTROL
        .iter()
        .copied()
        .chain(BUILTINS.iter().map(|&(n, a, _)| (n, a as usize)))
        .collect()
}

/// The shape of a list.
pub(crate) enum ListShape {
    Proper(Vec<Cell>),
    Partial(Vec<Cell>, u32),
    Not,
}

impl Machine<'_> {
    /// Runs built-in `b` on `self.args`. Built-ins raise errors without
    /// naming their goal; it is named here, once, as the call `f(args)`.
    pub(crate) fn builtin(&mut self, b: Builtin, f: u32, after: u32) -> Result<()> {
        let r = self.builtin_inner(b, after);
        // a walk that ran into a limit gave up with a neutral result: the
        // limit is the error, whatever the built-in made of that result
        if let Some(e) = self.take_interrupt() {
            return Err(e);
        }
        r.map_err(|e| {
            if self.args.len() == self.functor_of(f).1 as usize {
                e.in_goal(|| self.show_goal(f))
            } else {
                e
            }
        })
    }

    /// The dispatch table: deterministic built-ins give true or false here,
    /// the others (control, nondeterminism) set the continuation themselves.
    fn builtin_inner(&mut self, b: Builtin, after: u32) -> Result<()> {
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
            B::Compare => self.bi_compare(a0, a1, a2)?,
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
                let v = self.eval(a1)?;
                self.unify(a0, v.cell())
            }
            B::NumEq | B::NumNe | B::NumLt | B::NumGt | B::NumLe | B::NumGe => {
                self.bi_num_compare(b, a0, a1)?
            }
            B::Succ => self.bi_succ(a0, a1)?,
            B::Plus => self.bi_plus(a0, a1, a2)?,
            B::Functor => self.bi_functor(a0, a1, a2)?,
            B::Arg => return self.bi_arg(a0, a1, a2, after),
            B::Univ => self.bi_univ(a0, a1)?,
            B::CopyTerm => {
                let c = self.copy_term(a0);
                self.unify(a1, c)
            }
            B::Numbervars => self.bi_numbervars(a0, a1, a2)?,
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
                return self.call_opaque(g, after);
            }
            B::AggregateAll => return self.bi_aggregate(a0, a1, a2, after),
            B::Between => return self.bi_between(a0, a1, a2, after),
            B::Length => return self.bi_length(a0, a1, after),
            B::Sort => {
                let mut items = self.proper_list(a0)?;
                self.sort_cells(&mut items, true);
                self.unify_list(a1, &items)
            }
            B::Keysort => self.bi_keysort(a0, a1)?,
            B::Sort4 => self.bi_sort4(a0, a1, a2, self.args[3])?,
            B::Call => return self.bi_call(a0, after),
            B::Not => {
                let g = self.compound("\\+", &[a0]);
                return self.call_opaque(g, after);
            }
            B::Once | B::Ignore => return self.bi_once(b == B::Ignore, a0, after),
            B::Catch => return self.bi_catch(a0, a1, a2, after),
            B::Throw => {
                if matches!(self.deref(a0), Cell::Ref(_)) {
                    return Err(EngineError::instantiation().in_goal(|| "throw(_)".into()));
                }
                return self.throw(a0);
            }
            B::Write | B::Print | B::Writeln | B::Writeq | B::WriteCanonical => {
                self.bi_write(b, a0);
                true
            }
            B::Nl => {
                self.out.push('\n');
                true
            }
            B::Tab => {
                if let Num::I(n) = self.eval(a0)? {
                    let n = usize::try_from(n).unwrap_or(0);
                    self.reserve(n / 16)?;
                    self.out.extend(std::iter::repeat_n(' ', n));
                }
                true
            }
            B::Format1 | B::Format2 => self.bi_format(b == B::Format2, a0, a1)?,
            B::Statistics => self.bi_statistics(a0, a1)?,
            B::MustBe => self.bi_must_be(a0, a1)?,
            B::Bagof | B::Setof => return self.bi_bagof(b == B::Setof, a0, a1, a2, after),
            B::Listing => self.bi_listing(a0)?,
            B::AtomConcat | B::SubAtom => return self.bi_text_nondet(b, after),
            _ => self.bi_text(b, a0, a1, a2)?,
        };
        self.det(ok, after);
        Ok(())
    }

    /// Calls a goal term opaque to cut (its own barrier), then `after`.
    fn call_opaque(&mut self, g: Cell, after: u32) -> Result<()> {
        let b = self.cps.len() as u32;
        self.call_term(g, b, after)
    }

    /// Unifies `c` with the proper list of `items`.
    fn unify_list(&mut self, c: Cell, items: &[Cell]) -> bool {
        let nil = Cell::Atom(self.db.atoms.nil);
        let l = self.make_list(items, nil);
        self.unify(c, l)
    }

    /// `compare(?Order, @X, @Y)`.
    fn bi_compare(&mut self, order: Cell, x: Cell, y: Cell) -> Result<bool> {
        let at = self.db.atoms;
        let s = match self.compare(x, y) {
            Ordering::Less => at.lt,
            Ordering::Equal => at.eq,
            Ordering::Greater => at.gt,
        };
        match self.deref(order) {
            Cell::Ref(_) | Cell::Atom(_) => Ok(self.unify(order, Cell::Atom(s))),
            other => Err(self.type_error("atom", other)),
        }
    }

    /// `=:=`, `=\=`, `<`, `>`, `=<`, `>=`: a NaN is unequal to everything.
    fn bi_num_compare(&mut self, b: Builtin, x: Cell, y: Cell) -> Result<bool> {
        use Builtin as B;
        let (x, y) = (self.eval(x)?, self.eval(y)?);
        let nan = matches!(x, Num::F(v) if v.is_nan()) || matches!(y, Num::F(v) if v.is_nan());
        if nan {
            return Ok(b == B::NumNe);
        }
        let o = cmp_num(x, y);
        Ok(match b {
            B::NumEq => o == Ordering::Equal,
            B::NumNe => o != Ordering::Equal,
            B::NumLt => o == Ordering::Less,
            B::NumGt => o == Ordering::Greater,
            B::NumLe => o != Ordering::Greater,
            _ => o != Ordering::Less,
        })
    }

    /// `succ(?X, ?Y)` on natural numbers.
    fn bi_succ(&mut self, a0: Cell, a1: Cell) -> Result<bool> {
        match (self.int_arg(a0)?, self.int_arg(a1)?) {
            (Some(x), _) => {
                if x < 0 {
                    return Err(self.domain_error("not_less_than_zero", a0));
                }
                let y = x
                    .checked_add(1)
                    .ok_or_else(|| EngineError::evaluation("int_overflow"))?;
                Ok(self.unify(a1, Cell::Int(y)))
            }
            (None, Some(y)) => {
                if y < 0 {
                    return Err(self.domain_error("not_less_than_zero", a1));
                }
                Ok(y > 0 && self.unify(a0, Cell::Int(y - 1)))
            }
            (None, None) => Err(EngineError::instantiation()),
        }
    }

    /// `plus(?X, ?Y, ?Z)`: any two bound.
    fn bi_plus(&mut self, a0: Cell, a1: Cell, a2: Cell) -> Result<bool> {
        match (self.int_arg(a0)?, self.int_arg(a1)?, self.int_arg(a2)?) {
            (Some(x), Some(y), _) => {
                let z = x
                    .checked_add(y)
                    .ok_or_else(|| EngineError::evaluation("int_overflow"))?;
                Ok(self.unify(a2, Cell::Int(z)))
            }
            (Some(x), None, Some(z)) => Ok(self.unify(a1, Cell::Int(z.wrapping_sub(x)))),
            (None, Some(y), Some(z)) => Ok(self.unify(a0, Cell::Int(z.wrapping_sub(y)))),
            _ => Err(EngineError::instantiation()),
        }
    }

    /// `numbervars(+T, +Start, -End)`: binds the variables of `T` to
    /// `'$VAR'(N)` terms.
    fn bi_numbervars(&mut self, t: Cell, start: Cell, end: Cell) -> Result<bool> {
        let Some(mut n) = self.int_arg(start)? else {
            return Err(EngineError::instantiation());
        };
        let vf = self.functor_id(self.db.atoms.var_, 1);
        for v in self.term_vars(t) {
            let p = self.heap.len() as u32;
            self.heap.push(Cell::Fun(vf));
            self.heap.push(Cell::Int(n));
            self.bind(v, Cell::Str(p));
            n += 1;
        }
        Ok(self.unify(end, Cell::Int(n)))
    }

    /// `keysort(+Pairs, -Sorted)`: stable, by key.
    fn bi_keysort(&mut self, pairs: Cell, sorted: Cell) -> Result<bool> {
        let items = self.proper_list(pairs)?;
        let mut keyed = Vec::with_capacity(items.len());
        for it in items {
            match self.as_binary(it, self.db.atoms.minus) {
                Some((k, _)) => keyed.push((k, it)),
                None => {
                    let c = self.deref(it);
                    if matches!(c, Cell::Ref(_)) {
                        return Err(EngineError::instantiation());
                    }
                    return Err(self.type_error("pair", c));
                }
            }
        }
        keyed.sort_by(|x, y| self.compare(x.0, y.0));
        let items: Vec<Cell> = keyed.into_iter().map(|(_, v)| v).collect();
        Ok(self.unify_list(sorted, &items))
    }

    /// `sort(+Key, +Order, +List, -Sorted)`: on argument `Key` of each
    /// element (0: the element), by `@<`, `@>` (removing duplicates),
    /// `@=<` or `@>=`.
    fn bi_sort4(&mut self, key: Cell, order: Cell, list: Cell, sorted: Cell) -> Result<bool> {
        let k = match self.int_arg(key)? {
            Some(k) if k >= 0 => k as u32,
            Some(_) => return Err(self.domain_error("not_less_than_zero", key)),
            None => return Err(EngineError::instantiation()),
        };
        let ord = match self.deref(order) {
            Cell::Atom(s) => self.atom_name(s).to_string(),
            Cell::Ref(_) => return Err(EngineError::instantiation()),
            other => return Err(self.type_error("atom", other)),
        };
        let items = self.proper_list(list)?;
        let mut keyed = Vec::with_capacity(items.len());
        for it in items {
            if let Some(kc) = self.sort_key(it, k)? {
                keyed.push((kc, it));
            }
        }
        let desc = ord == "@>" || ord == "@>=";
        let dedup = ord == "@<" || ord == "@>";
        if !matches!(ord.as_str(), "@<" | "@>" | "@=<" | "@>=") {
            return Err(self.domain_error("order", order));
        }
        keyed.sort_by(|x, y| {
            let o = self.compare(x.0, y.0);
            if desc { o.reverse() } else { o }
        });
        if dedup {
            keyed.dedup_by(|x, y| self.compare(x.0, y.0) == Ordering::Equal);
        }
        let items: Vec<Cell> = keyed.into_iter().map(|(_, v)| v).collect();
        Ok(self.unify_list(sorted, &items))
    }

    /// Argument `key` of `it` for `sort/4` (`it` itself for 0); `None`
    /// skips a malformed compound cell.
    fn sort_key(&self, it: Cell, key: u32) -> Result<Option<Cell>> {
        if key == 0 {
            return Ok(Some(it));
        }
        match self.deref(it) {
            Cell::Str(p) => {
                let Cell::Fun(fi) = self.heap[p as usize] else {
                    return Ok(None);
                };
                if self.functor_of(fi).1 < key {
                    return Err(self.type_error("compound", it));
                }
                Ok(Some(self.heap[(p + key) as usize]))
            }
            Cell::Lis(p) if key <= 2 => Ok(Some(self.heap[(p + key - 1) as usize])),
            other => Err(self.type_error("compound", other)),
        }
    }

    /// `call/N`: the goal with the extra arguments added (or a lambda
    /// applied to them).
    fn bi_call(&mut self, g: Cell, after: u32) -> Result<()> {
        let extra: Vec<Cell> = self.args[1..].to_vec();
        let goal = match self.lambda(g, &extra)? {
            Some(goal) => goal,
            None => self.add_args(g, &extra)?,
        };
        self.call_opaque(goal, after)
    }

    /// `once/1` as `(G -> true)`, `ignore/1` as `(G -> true ; true)`.
    fn bi_once(&mut self, ignore: bool, g: Cell, after: u32) -> Result<()> {
        let t = Cell::Atom(self.db.atoms.true_);
        let ite = self.compound("->", &[g, t]);
        let goal = if ignore {
            self.compound(";", &[ite, t])
        } else {
            ite
        };
        self.call_opaque(goal, after)
    }

    /// `catch(G, Catcher, Recovery)`: a catch choicepoint under `G`, popped
    /// by a `PopCatch` frame when `G` succeeds without choicepoints.
    fn bi_catch(&mut self, g: Cell, catcher: Cell, recovery: Cell, after: u32) -> Result<()> {
        let idx = self.cps.len() as u32;
        self.push_cp(
            Alt::Catch {
                catcher,
                recovery,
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
        self.call_term(g, idx + 1, pc)
    }

    /// `write/1`, `print/1`, `writeln/1`, `writeq/1`, `write_canonical/1`.
    fn bi_write(&mut self, b: Builtin, t: Cell) {
        use Builtin as B;
        let quoted = matches!(b, B::Print | B::Writeq | B::WriteCanonical);
        let s = self.write_text(t, quoted, b != B::WriteCanonical);
        self.out.push_str(&s);
        if b == B::Writeln {
            self.out.push('\n');
        }
    }

    /// `format/1` and `format/2` (a non-list argument is one argument).
    fn bi_format(&mut self, with_args: bool, fmt: Cell, args: Cell) -> Result<bool> {
        let text = self
            .text_of(fmt)
            .ok_or_else(|| self.type_error("text", fmt))?;
        let args = if with_args {
            match self.list_shape(args) {
                ListShape::Proper(v) => v,
                _ => vec![args],
            }
        } else {
            Vec::new()
        };
        let s = self.format(&text, &args)?;
        self.out.push_str(&s);
        Ok(true)
    }

    /// `statistics(+Key, -Value)` for the time keys and `inferences`.
    fn bi_statistics(&mut self, key: Cell, value: Cell) -> Result<bool> {
        let name = match self.deref(key) {
            Cell::Atom(s) => self.atom_name(s).to_string(),
            _ => String::new(),
        };
        let secs = self.start.elapsed().as_secs_f64();
        let v = match name.as_str() {
            "cputime" | "process_cputime" | "real_time" | "walltime_s" => Cell::Flt(secs),
            "inferences" => Cell::Int(self.steps as i64),
            "runtime" | "walltime" | "process_runtime" => {
                let t = Cell::Int((secs * 1000.0) as i64);
                let nil = Cell::Atom(self.db.atoms.nil);
                self.make_list(&[t, Cell::Int(0)], nil)
            }
            _ => return Err(self.domain_error("statistics_key", key)),
        };
        Ok(self.unify(value, v))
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

    /// A domain error about `c` (the goal is named later).
    pub(crate) fn domain_error(&self, expected: &'static str, c: Cell) -> EngineError {
        EngineError::typed("domain_error", expected, self.show(c))
    }

    /// An integer argument: `Some` when bound to one, `None` when unbound.
    pub(crate) fn int_arg(&self, c: Cell) -> Result<Option<i64>> {
        match self.deref(c) {
            Cell::Int(i) => Ok(Some(i)),
            Cell::Ref(_) => Ok(None),
            other => Err(self.type_error("integer", other)),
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
                    return Err(self.type_error("callable", g).in_goal(call_n));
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
            Cell::Ref(_) => Err(EngineError::instantiation().in_goal(call_n)),
            other => Err(self.type_error("callable", other).in_goal(call_n)),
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
            _ => return Err(self.type_error("lambda_parameters", params).in_goal(call_n)),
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
        let mut tick = 0u32;
        // pairs of compounds met, once the walk is long (cyclic terms)
        let mut seen: Option<crate::db::FxSet<u64>> = None;
        while let Some((a, b)) = stack.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                seen.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, 2 * stack.len()) {
                    return Ordering::Equal;
                }
            }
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
                    if o == Ordering::Equal && !seen_before(&mut seen, pa, pb) {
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
        let mut tick = 0u32;
        // list cells met, once the list is long: a cyclic list never ends
        let mut seen: Option<crate::db::FxSet<u32>> = None;
        loop {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                seen.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, items.len()) {
                    return ListShape::Not;
                }
            }
            match cur {
                Cell::Lis(p) if seen.as_mut().is_some_and(|s| !s.insert(p)) => {
                    return ListShape::Not;
                }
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

    fn proper_list(&self, c: Cell) -> Result<Vec<Cell>> {
        match self.list_shape(c) {
            ListShape::Proper(v) => Ok(v),
            ListShape::Partial(..) => Err(EngineError::instantiation()),
            ListShape::Not => Err(self.type_error("list", c)),
        }
    }

    fn is_ground(&self, c: Cell) -> bool {
        let mut stack = vec![c];
        let mut tick = 0u32;
        // compounds met, once the walk is long (shared and cyclic terms)
        let mut seen: Option<crate::db::FxSet<u32>> = None;
        while let Some(c) = stack.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                seen.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, stack.len()) {
                    return false;
                }
            }
            match self.deref(c) {
                Cell::Ref(_) => return false,
                t @ (Cell::Str(_) | Cell::Lis(_)) => {
                    let (_, n, p) = self.compound_parts(t);
                    if seen.as_mut().is_some_and(|s| !s.insert(p)) {
                        continue;
                    }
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
        let mut tick = 0u32;
        // compounds met, once the walk is long (shared and cyclic terms)
        let mut met: Option<crate::db::FxSet<u32>> = None;
        while let Some(c) = stack.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                met.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, stack.len() + 2 * out.len()) {
                    break;
                }
            }
            match self.deref(c) {
                Cell::Ref(v) if seen.insert(v, ()).is_none() => {
                    out.push(v);
                }
                t @ (Cell::Str(_) | Cell::Lis(_)) => {
                    let (_, n, p) = self.compound_parts(t);
                    if met.as_mut().is_some_and(|s| !s.insert(p)) {
                        continue;
                    }
                    for i in (0..n).rev() {
                        stack.push(self.heap[(p + i) as usize]);
                    }
                }
                _ => {}
            }
        }
        out
    }

    fn bi_functor(&mut self, t: Cell, n: Cell, a: Cell) -> Result<bool> {
        let t = self.deref(t);
        match t {
            Cell::Ref(_) => {
                let name = self.deref(n);
                let Some(arity) = self.int_arg(a)? else {
                    return Err(EngineError::instantiation());
                };
                if matches!(name, Cell::Ref(_)) {
                    return Err(EngineError::instantiation());
                }
                if arity < 0 {
                    return Err(self.domain_error("not_less_than_zero", a));
                }
                self.reserve(usize::try_from(arity).unwrap_or(usize::MAX))?;
                if arity == 0 {
                    if matches!(name, Cell::Str(_) | Cell::Lis(_)) {
                        return Err(self.type_error("atomic", name));
                    }
                    return Ok(self.unify(t, name));
                }
                let Cell::Atom(s) = name else {
                    if matches!(name, Cell::Str(_) | Cell::Lis(_)) {
                        return Err(self.type_error("atomic", name));
                    }
                    return Err(self.type_error("atom", name));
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

    fn bi_arg(&mut self, n: Cell, t: Cell, a: Cell, after: u32) -> Result<()> {
        let t = self.deref(t);
        if !matches!(t, Cell::Str(_) | Cell::Lis(_)) {
            if matches!(t, Cell::Ref(_)) {
                return Err(EngineError::instantiation());
            }
            return Err(self.type_error("compound", t));
        }
        let (_, arity, p) = self.compound_parts(t);
        match self.int_arg(n)? {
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

    fn bi_univ(&mut self, t: Cell, l: Cell) -> Result<bool> {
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
                let items = match self.list_shape(l) {
                    ListShape::Proper(v) => v,
                    ListShape::Partial(..) => return Err(EngineError::instantiation()),
                    ListShape::Not => return Err(self.type_error("list", l)),
                };
                let Some(&head) = items.first() else {
                    return Err(self.domain_error("non_empty_list", nil));
                };
                let head = self.deref(head);
                if items.len() == 1 {
                    if matches!(head, Cell::Ref(_)) {
                        return Err(EngineError::instantiation());
                    }
                    return Ok(self.unify(t, head));
                }
                let Cell::Atom(s) = head else {
                    if matches!(head, Cell::Ref(_)) {
                        return Err(EngineError::instantiation());
                    }
                    return Err(self.type_error("atom", head));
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

    fn bi_between(&mut self, lo: Cell, hi: Cell, x: Cell, after: u32) -> Result<()> {
        let Some(l) = self.int_arg(lo)? else {
            return Err(EngineError::instantiation());
        };
        let h = match self.deref(hi) {
            Cell::Int(h) => Some(h),
            Cell::Atom(a) if a == self.db.atoms.inf || a == self.db.atoms.infinite => None,
            Cell::Ref(_) => return Err(EngineError::instantiation()),
            other => return Err(self.type_error("integer", other)),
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
            other => return Err(self.type_error("integer", other)),
        }
        Ok(())
    }

    fn bi_length(&mut self, l: Cell, n: Cell, after: u32) -> Result<()> {
        let want = self.int_arg(n)?;
        if let Some(w) = want
            && w < 0
        {
            return Err(self.domain_error("not_less_than_zero", n));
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
                            let fresh =
                                self.fresh_list(usize::try_from(w - have).unwrap_or(usize::MAX))?;
                            self.bind(tail, fresh);
                            self.check_resources()?;
                            self.k = after;
                        }
                    }
                    None => {
                        if let Cell::Ref(nv) = self.deref(n)
                            && nv == tail
                        {
                            return Err(self.domain_error("list", l));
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
                return Err(self.type_error("list", l));
            }
        }
        Ok(())
    }

    fn bi_aggregate(&mut self, spec: Cell, goal: Cell, r: Cell, after: u32) -> Result<()> {
        let at = self.db.atoms;
        let spec = self.deref(spec);
        let (mode, template) = match spec {
            Cell::Atom(s) if s == at.count => (BagMode::Count, Cell::Atom(at.true_)),
            Cell::Str(p) => {
                let Cell::Fun(fi) = self.heap[p as usize] else {
                    return Err(self.domain_error("aggregate_spec", spec));
                };
                let (name, n) = self.functor_of(fi);
                let arg = self.heap[p as usize + 1];
                if n != 1 {
                    return Err(self.domain_error("aggregate_spec", spec));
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
                    return Err(self.domain_error("aggregate_spec", spec));
                };
                (mode, arg)
            }
            Cell::Ref(_) => return Err(EngineError::instantiation()),
            _ => return Err(self.domain_error("aggregate_spec", spec)),
        };
        self.start_bag(template, goal, r, mode, after)
    }

    fn bi_must_be(&mut self, ty: Cell, v: Cell) -> Result<bool> {
        let ty_name = match self.deref(ty) {
            Cell::Atom(s) => self.atom_name(s).to_string(),
            _ => return Err(EngineError::instantiation()),
        };
        let c = self.deref(v);
        if matches!(c, Cell::Ref(_)) && ty_name != "var" {
            return Err(EngineError::instantiation());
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
                        return Err(self.domain_error(what, c));
                    }
                    (true, "integer")
                } else {
                    (false, "integer")
                }
            }
            _ => (true, "any"),
        };
        if !ok {
            return Err(self.type_error(expected, c));
        }
        Ok(true)
    }

    /// `bagof/3` and `setof/3`: `V^` prefixes of the goal stripped, the
    /// witness (the goal's variables that are neither in the template nor
    /// quantified) found here, the grouping done by `'$bag_pick'/4`
    /// (`stdlib::BAGS`), as SWI-Prolog's `boot/bags.pl` does it.
    fn bi_bagof(
        &mut self,
        set: bool,
        templ: Cell,
        goal: Cell,
        list: Cell,
        after: u32,
    ) -> Result<()> {
        let mut g = self.deref(goal);
        let mut bound = vec![templ];
        while let Cell::Str(p) = g
            && let Cell::Fun(f) = self.heap[p as usize]
            && {
                let (n, a) = self.functor_of(f);
                a == 2 && self.atom_name(n) == "^"
            }
        {
            bound.push(self.heap[p as usize + 1]);
            g = self.deref(self.heap[p as usize + 2]);
        }
        match g {
            Cell::Ref(_) => return Err(EngineError::instantiation()),
            Cell::Str(_) | Cell::Lis(_) | Cell::Atom(_) => {}
            other => return Err(self.type_error("callable", other)),
        }
        let mut excluded = crate::db::FxMap::default();
        for &b in &bound {
            for v in self.term_vars(b) {
                excluded.insert(v, ());
            }
        }
        let witness: Vec<Cell> = self
            .term_vars(g)
            .into_iter()
            .filter(|v| !excluded.contains_key(v))
            .map(Cell::Ref)
            .collect();
        let nil = Cell::Atom(self.db.atoms.nil);
        let call = if witness.is_empty() {
            let all = self.new_var();
            let found = self.compound("findall", &[templ, g, all]);
            let some = self.compound("\\==", &[all, nil]);
            let out = if set {
                self.compound("sort", &[all, list])
            } else {
                self.compound("=", &[all, list])
            };
            let rest = self.compound(",", &[some, out]);
            self.compound(",", &[found, rest])
        } else {
            let w = self.compound("v", &witness);
            let pair = self.compound("-", &[w, templ]);
            let pairs = self.new_var();
            let found = self.compound("findall", &[pair, g, pairs]);
            let mode = Cell::Atom(if set {
                self.db.atoms.set
            } else {
                self.db.atoms.bag
            });
            let pick = self.compound("$bag_pick", &[pairs, w, list, mode]);
            self.compound(",", &[found, pick])
        };
        self.call_opaque(call, after)
    }

    /// `listing(+Spec)`: the clauses of `Name` (every arity) or
    /// `Name/Arity`, laid out as SWI-Prolog lists them
    /// ([`crate::write::ClauseLayout`]), a blank line after each predicate.
    /// The engine's library is not listed; a predicate with no clauses
    /// lists nothing.
    fn bi_listing(&mut self, spec: Cell) -> Result<bool> {
        let (name, arity) = match self.deref(spec) {
            Cell::Atom(s) => (s, None),
            Cell::Str(p) => {
                let Cell::Fun(f) = self.heap[p as usize] else {
                    return Err(self.type_error("predicate_indicator", spec));
                };
                let (n, a) = self.functor_of(f);
                let (pn, pa) = (
                    self.deref(self.heap[p as usize + 1]),
                    self.deref(self.heap[p as usize + 2]),
                );
                match (self.atom_name(n), a, pn, pa) {
                    ("/", 2, Cell::Atom(s), Cell::Int(k)) if k >= 0 => (s, Some(k as u32)),
                    ("/", 2, Cell::Ref(_), _) | ("/", 2, _, Cell::Ref(_)) => {
                        return Err(EngineError::instantiation());
                    }
                    _ => return Err(self.type_error("predicate_indicator", spec)),
                }
            }
            Cell::Ref(_) => return Err(EngineError::instantiation()),
            other => return Err(self.type_error("predicate_indicator", other)),
        };
        let mut preds: Vec<u32> = self
            .db
            .functors
            .iter()
            .enumerate()
            .filter(|&(f, &(n, a))| {
                n == name
                    && arity.is_none_or(|k| k == a)
                    && !self.db.preds[f].library
                    && !self.db.preds[f].clauses.is_empty()
            })
            .map(|(f, _)| f as u32)
            .collect();
        preds.sort_by_key(|&f| self.db.functors[f as usize].1);
        let mut text = String::new();
        for f in preds {
            for c in &self.db.preds[f as usize].clauses {
                text.push_str(&self.listing_clause(&c.source));
            }
            text.push('\n');
        }
        self.out.push_str(&text);
        Ok(true)
    }

    /// One clause as `listing/1` writes it: variables by their source
    /// names, `_` for one that occurs once without a name, `A`, `B`, … for
    /// the other nameless ones.
    fn listing_clause(&self, c: &faber_compiler::ir::Clause) -> String {
        let db = self.db;
        use faber_compiler::ir::Term;
        let body = match c.body.as_slice() {
            [] => None,
            [g] => Some(g.clone()),
            gs => Some(Term::Compound(db.atoms.comma, gs.to_vec())),
        };
        let has_body = body.is_some();
        let mut parts = vec![c.head.clone()];
        parts.extend(body);
        let whole = Term::Compound(db.atoms.neck, parts);
        let v = crate::write::value_of(&whole);
        let mut counts: std::collections::HashMap<u32, usize> = Default::default();
        let mut order = Vec::new();
        for n in &v.nodes {
            if let crate::term::Node::Var(x) = n {
                let k = counts.entry(*x).or_insert(0);
                if *k == 0 {
                    order.push(*x);
                }
                *k += 1;
            }
        }
        let source = |x: u32| -> Option<String> {
            let s = c.var_names.get(x as usize)?;
            let name = db.syms.try_name(*s)?;
            (name != "_").then(|| name.to_string())
        };
        let taken: Vec<String> = order.iter().filter_map(|&x| source(x)).collect();
        let mut names: std::collections::HashMap<u32, String> = Default::default();
        let mut next = 0usize;
        for &x in &order {
            let name = match source(x) {
                Some(n) => n,
                None if counts.get(&x).copied().unwrap_or(0) < 2 => "_".to_string(),
                None => loop {
                    let letter = (b'A' + (next % 26) as u8) as char;
                    let n = if next >= 26 {
                        format!("{letter}{}", next / 26)
                    } else {
                        letter.to_string()
                    };
                    next += 1;
                    if !taken.contains(&n) {
                        break n;
                    }
                },
            };
            names.insert(x, name);
        }
        let var_name = |x: u32| names.get(&x).cloned().unwrap_or_else(|| "_".into());
        let atom_names = |s| self.atom_name(s).to_string();
        let layout = crate::write::ClauseLayout::new(&atom_names, &var_name);
        let args = v.arg_indices(0);
        layout.clause(&v, args.start, has_body.then_some(args.start + 1))
    }

    /// A term as `write`/`print` would write it.
    pub(crate) fn write_text(&self, c: Cell, quoted: bool, numbervars: bool) -> String {
        self.write_cell(c, quoted, numbervars, None)
    }
}

/// The goal named in errors of `call/N`'s goal argument.
fn call_n() -> String {
    "call/N".into()
}

fn num_of(c: Cell) -> Num {
    match c {
        Cell::Int(i) => Num::I(i),
        Cell::Flt(x) => Num::F(x),
        _ => Num::I(0),
    }
}
