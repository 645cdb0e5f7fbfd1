//! Terms, clauses and literals, in Prolog's conventions.
//!
//! A chain of infix operators is a term as deep as the chain is long
//! (`1 + 1 + 1` is `+(+(1, 1), 1)`, `[a, b, c]` is `'[|]'(a, '[|]'(b,
//! '[|]'(c, [])))`), and the reader takes such chains at any length. So
//! nothing here recurses down a term: [`Term::max_var`] iterates, a
//! [`Clause`] takes its terms apart without recursion when dropped, and the
//! JSON form writes a chain flat (see [`Term`]'s serialisation below), so a
//! reader needs no recursion deeper than the term's other nesting.

use super::*;
use crate::span::Span;
use serde::de::{EnumAccess, VariantAccess, Visitor};
use serde::ser::{SerializeSeq, SerializeTuple, SerializeTupleVariant};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A Prolog term.
///
/// In JSON (IR format 5) a term is an object with one key, as serde writes
/// an enum: `{"Var": 0}`, `{"Atom": 7}`, `{"Int": 3}`, `{"Float": 1.5}`,
/// `{"Str": "text"}`, `{"Compound": [f, [a1, …, an]]}`; and two flat forms
/// of the same compounds, for chains of binary compounds of at least
/// [`CHAIN_MIN`] links:
///
/// - `{"Left": [t0, [[f1, t1], [f2, t2], …, [fn, tn]]]}` is `fn(…f2(f1(t0,
///   t1), t2)…, tn)`: a chain down the first arguments, such as `1 + 2 - 3`
///   (`t0` is not a binary compound);
/// - `{"Right": [[[f1, t1], …, [fn, tn]], t]}` is `f1(t1, f2(t2, …fn(tn,
///   t)…))`: a chain down the second arguments, such as a list or `a ; b ;
///   c` (`t` is not a binary compound).
///
/// The links may mix functors. A writer may use either form for any chain
/// (this one uses `Left` where the chain down the first arguments is at
/// least as long as the other, and the compound form below [`CHAIN_MIN`]
/// links); every reader must accept all three.
#[derive(Debug)]
pub enum Term {
    /// A variable, numbered within its clause.
    Var(u32),
    /// An atom (including `[]`).
    Atom(Symbol),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string (`"..."`).
    Str(String),
    /// `f(a1, …, an)`, n ≥ 1.
    Compound(Symbol, Vec<Term>),
}

/// A Horn clause `head :- g1, …, gn`; a fact has no goals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clause {
    /// An atom or compound.
    pub head: Term,
    /// The body's goals in order (control constructs within a goal as
    /// compounds): a flat list, so a body of any length nests no deeper
    /// than its goals. Empty for a fact.
    pub body: Vec<Term>,
    /// Source names of the variables, by number (`_` for anonymous ones).
    pub var_names: Vec<Symbol>,
    /// Where it came from (none for derived structural facts).
    pub span: Option<Span>,
}

impl Term {
    /// The functor and arity of an atom or compound: `p/0` for `p`, `f/n`
    /// for `f(a1, …, an)`; `None` for other terms.
    pub fn key(&self) -> Option<(Symbol, usize)> {
        match self {
            Term::Atom(n) => Some((*n, 0)),
            Term::Compound(n, args) => Some((*n, args.len())),
            _ => None,
        }
    }

    /// The value of a number term (an integer or a float), else `None`.
    pub fn number(&self) -> Option<f64> {
        match self {
            Term::Int(i) => Some(*i as f64),
            Term::Float(x) => Some(*x),
            _ => None,
        }
    }

    /// The highest variable number in the term, if it has a variable.
    pub fn max_var(&self) -> Option<u32> {
        let mut max = None;
        let mut stack = vec![self];
        while let Some(t) = stack.pop() {
            match t {
                Term::Var(i) => max = max.max(Some(*i)),
                Term::Compound(_, a) => stack.extend(a),
                _ => {}
            }
        }
        max
    }

    /// The arguments of a compound of two arguments.
    fn binary(&self) -> Option<(Symbol, &Term, &Term)> {
        match self {
            Term::Compound(f, a) if a.len() == 2 => Some((*f, &a[0], &a[1])),
            _ => None,
        }
    }

    /// How many binary compounds follow one another down argument `side`
    /// (0 or 1) from this term.
    fn spine(&self, side: usize) -> usize {
        let mut n = 0;
        let mut t = self;
        while let Some((_, a, b)) = t.binary() {
            n += 1;
            t = if side == 0 { a } else { b };
        }
        n
    }
}

/// How deep [`Clone`] and [`PartialEq`] recurse before they go on with a
/// stack of their own (recursion is faster on the terms of most clauses).
const RECURSION: usize = 200;

impl Clone for Term {
    fn clone(&self) -> Term {
        clone_at(self, 0)
    }
}

fn clone_at(t: &Term, depth: usize) -> Term {
    match t {
        Term::Var(v) => Term::Var(*v),
        Term::Atom(a) => Term::Atom(*a),
        Term::Int(i) => Term::Int(*i),
        Term::Float(x) => Term::Float(*x),
        Term::Str(s) => Term::Str(s.clone()),
        Term::Compound(..) if depth >= RECURSION => clone_deep(t),
        Term::Compound(f, args) => {
            Term::Compound(*f, args.iter().map(|a| clone_at(a, depth + 1)).collect())
        }
    }
}

/// A copy of `t` made without recursion.
fn clone_deep(t: &Term) -> Term {
    // Post-order: a compound is built when its arguments are on `out`.
    let mut work: Vec<(&Term, bool)> = vec![(t, false)];
    let mut out: Vec<Term> = Vec::new();
    while let Some((t, args_done)) = work.pop() {
        match t {
            Term::Compound(f, args) if args_done => {
                let args = out.split_off(out.len() - args.len());
                out.push(Term::Compound(*f, args));
            }
            Term::Compound(_, args) => {
                work.push((t, true));
                work.extend(args.iter().rev().map(|a| (a, false)));
            }
            leaf => out.push(clone_at(leaf, 0)),
        }
    }
    out.pop().unwrap_or(Term::Int(0))
}

impl PartialEq for Term {
    fn eq(&self, other: &Term) -> bool {
        eq_at(self, other, 0)
    }
}

fn eq_at(a: &Term, b: &Term, depth: usize) -> bool {
    match (a, b) {
        (Term::Var(x), Term::Var(y)) => x == y,
        (Term::Atom(x), Term::Atom(y)) => x == y,
        (Term::Int(x), Term::Int(y)) => x == y,
        (Term::Float(x), Term::Float(y)) => x == y,
        (Term::Str(x), Term::Str(y)) => x == y,
        (Term::Compound(..), Term::Compound(..)) if depth >= RECURSION => eq_deep(a, b),
        (Term::Compound(f, xs), Term::Compound(g, ys)) => {
            f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| eq_at(x, y, depth + 1))
        }
        _ => false,
    }
}

/// Equality without recursion.
fn eq_deep(a: &Term, b: &Term) -> bool {
    let mut work = vec![(a, b)];
    while let Some((a, b)) = work.pop() {
        match (a, b) {
            (Term::Compound(f, xs), Term::Compound(g, ys)) => {
                if f != g || xs.len() != ys.len() {
                    return false;
                }
                work.extend(xs.iter().zip(ys));
            }
            _ if !eq_at(a, b, 0) => return false,
            _ => {}
        }
    }
    true
}

/// Takes `t` apart without recursion (the drop glue of a term recurses once
/// per level, which a chain of a million operators would overflow).
fn dismantle(t: &mut Term) {
    let Term::Compound(_, args) = t else { return };
    if args.iter().all(|a| !matches!(a, Term::Compound(..))) {
        return;
    }
    let mut stack = std::mem::take(args);
    while let Some(mut t) = stack.pop() {
        if let Term::Compound(_, args) = &mut t {
            stack.append(args);
        }
    }
}

impl Drop for Clause {
    fn drop(&mut self) {
        dismantle(&mut self.head);
        for g in &mut self.body {
            dismantle(g);
        }
    }
}

/// The fewest links of a chain of binary compounds that the JSON form
/// writes flat (see [`Term`]).
pub const CHAIN_MIN: usize = 3;

impl Serialize for Term {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Term::Var(v) => s.serialize_newtype_variant("Term", 0, "Var", v),
            Term::Atom(a) => s.serialize_newtype_variant("Term", 1, "Atom", a),
            Term::Int(i) => s.serialize_newtype_variant("Term", 2, "Int", i),
            Term::Float(x) => s.serialize_newtype_variant("Term", 3, "Float", x),
            Term::Str(t) => s.serialize_newtype_variant("Term", 4, "Str", t),
            Term::Compound(f, args) => {
                let (left, right) = (self.spine(0), self.spine(1));
                if left >= CHAIN_MIN && left >= right {
                    return s.serialize_newtype_variant("Term", 6, "Left", &Chain(self, 0));
                }
                if right >= CHAIN_MIN {
                    return s.serialize_newtype_variant("Term", 7, "Right", &Chain(self, 1));
                }
                let mut v = s.serialize_tuple_variant("Term", 5, "Compound", 2)?;
                v.serialize_field(f)?;
                v.serialize_field(args)?;
                v.end()
            }
        }
    }
}

/// A chain of binary compounds down argument 0 or 1, written flat.
struct Chain<'a>(&'a Term, usize);

/// The links of a chain: functor and the other argument, in order.
struct Links<'a>(Vec<(Symbol, &'a Term)>);

impl Serialize for Links<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for link in &self.0 {
            seq.serialize_element(link)?;
        }
        seq.end()
    }
}

impl Serialize for Chain<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let side = self.1;
        let mut links = Vec::new();
        let mut t = self.0;
        while let Some((f, a, b)) = t.binary() {
            let (down, other) = if side == 0 { (a, b) } else { (b, a) };
            links.push((f, other));
            t = down;
        }
        let mut tup = s.serialize_tuple(2)?;
        if side == 0 {
            // innermost first: `t0`, then the links from the bottom up
            links.reverse();
            tup.serialize_element(t)?;
            tup.serialize_element(&Links(links))?;
        } else {
            tup.serialize_element(&Links(links))?;
            tup.serialize_element(t)?;
        }
        tup.end()
    }
}

/// The keys of a term's JSON object.
#[derive(Deserialize)]
#[serde(variant_identifier)]
enum Tag {
    Var,
    Atom,
    Int,
    Float,
    Str,
    Compound,
    Left,
    Right,
}

const TAGS: &[&str] = &[
    "Var", "Atom", "Int", "Float", "Str", "Compound", "Left", "Right",
];

impl<'de> Deserialize<'de> for Term {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Term, D::Error> {
        d.deserialize_enum("Term", TAGS, TermVisitor)
    }
}

struct TermVisitor;

impl<'de> Visitor<'de> for TermVisitor {
    type Value = Term;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a term")
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Term, A::Error> {
        let (tag, v) = data.variant::<Tag>()?;
        Ok(match tag {
            Tag::Var => Term::Var(v.newtype_variant()?),
            Tag::Atom => Term::Atom(v.newtype_variant()?),
            Tag::Int => Term::Int(v.newtype_variant()?),
            Tag::Float => Term::Float(v.newtype_variant()?),
            Tag::Str => Term::Str(v.newtype_variant()?),
            Tag::Compound => {
                let (f, args): (Symbol, Vec<Term>) = v.newtype_variant()?;
                Term::Compound(f, args)
            }
            Tag::Left => {
                let (first, links): (Term, Vec<(Symbol, Term)>) = v.newtype_variant()?;
                links
                    .into_iter()
                    .fold(first, |acc, (f, t)| Term::Compound(f, vec![acc, t]))
            }
            Tag::Right => {
                let (links, last): (Vec<(Symbol, Term)>, Term) = v.newtype_variant()?;
                links
                    .into_iter()
                    .rev()
                    .fold(last, |acc, (f, t)| Term::Compound(f, vec![t, acc]))
            }
        })
    }
}

impl Clause {
    /// How many variables the clause numbers: its names, or more where a
    /// variable past them occurs (machine-made clauses may name none).
    pub fn var_count(&self) -> usize {
        let m = self
            .head
            .max_var()
            .max(self.body.iter().filter_map(Term::max_var).max());
        self.var_names.len().max(m.map_or(0, |m| m as usize + 1))
    }
}

impl Clause {
    /// Whether the clause is a fact (no goals).
    pub fn is_fact(&self) -> bool {
        self.body.is_empty()
    }

    /// The body as one goal term: `true` for a fact, the goal itself for
    /// one goal, else `,`/2 nested to the right (`comma` and `true_` are
    /// the domain's symbols for `,` and `true`). Its depth grows with the
    /// number of goals: walk [`Clause::body`] where the body may be long.
    pub fn body_term(&self, comma: Symbol, true_: Symbol) -> Term {
        conjunction(&self.body, comma, true_)
    }
}

/// The conjunction of `goals` as one term (see [`Clause::body_term`]).
pub fn conjunction(goals: &[Term], comma: Symbol, true_: Symbol) -> Term {
    let mut it = goals.iter().rev();
    let Some(last) = it.next() else {
        return Term::Atom(true_);
    };
    it.fold(last.clone(), |acc, g| {
        Term::Compound(comma, vec![g.clone(), acc])
    })
}

/// The goals of a conjunction term, in order: the arguments of `,`/2
/// nested to the right (found without recursion); none for `true`.
pub fn goals_of(t: &Term, comma: Symbol, true_: Symbol) -> Vec<Term> {
    let mut goals = Vec::new();
    let mut t = t;
    while let Term::Compound(f, args) = t
        && *f == comma
        && args.len() == 2
    {
        goals.push(args[0].clone());
        t = &args[1];
    }
    if !(goals.is_empty() && *t == Term::Atom(true_)) {
        goals.push(t.clone());
    }
    goals
}

/// A possibly negated atom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Literal {
    /// False for `not p(…)`.
    pub positive: bool,
    /// The atom (`=`/2 for equality).
    pub atom: Term,
}
