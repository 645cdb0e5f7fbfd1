//! Comparing the clauses of two checked domains (`faber diff`): their
//! hypotheses (hg and hs, and the examples behind them) and every other
//! clause (rules and facts), clause by clause and literal by literal,
//! modulo the names of variables and the order of literals.
//!
//! Two clauses are compared by matching their literals: the heads first,
//! then the body literals in two rounds, each pairing greedily the two
//! literals that agree most under the variable correspondence built so far.
//! The first round pairs only literals equal up to renaming (a variable of
//! one side stands for one variable of the other, both ways); the second
//! also pairs a constant of the first side with a variable of the second (a
//! generalisation, `right` → `Side`) and a variable with a constant (a
//! specialisation), each constant and variable keeping one counterpart
//! across the clause. Literals left unpaired were removed (first side) or
//! added (second side). The comparison knows nothing of sorts or of the
//! meaning of predicates; it is a pure function of the two domains.

use crate::ir::{self, Domain, Interner};
use crate::unlower::{self, VarNames};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// What differs between two domains' clauses.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Diff {
    /// One entry per concept with a hypothesis in either domain that
    /// differs, by concept name.
    pub hypotheses: Vec<HypothesisDiff>,
    /// One entry per predicate whose clauses (outside hypotheses) differ,
    /// by name and arity.
    pub predicates: Vec<PredicateDiff>,
}

impl Diff {
    /// True when nothing differs.
    pub fn is_empty(&self) -> bool {
        self.hypotheses.is_empty() && self.predicates.is_empty()
    }
}

/// Which side a hypothesis or clause is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Presence {
    /// In both domains.
    Both,
    /// Only in the first.
    A,
    /// Only in the second.
    B,
}

/// How the hypothesis of one concept differs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HypothesisDiff {
    /// The concept.
    pub concept: String,
    /// Whether both domains have a hypothesis for it.
    pub presence: Presence,
    /// The most general clause.
    pub hg: ClauseDiff,
    /// The most specific clause.
    pub hs: ClauseDiff,
    /// Examples only in the first domain.
    pub examples_removed: Vec<ExampleKey>,
    /// Examples only in the second domain.
    pub examples_added: Vec<ExampleKey>,
}

/// An example, as the diff names it: by trial, medium, label and atom.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ExampleKey {
    /// Trial number.
    pub trial: u32,
    /// `sim` or `real`.
    pub medium: String,
    /// `positive` or `negative`.
    pub label: String,
    /// The concept atom, as source.
    pub atom: String,
}

/// One literal and its counterpart: a generalised or specialised term.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct LiteralPair {
    /// The literal in the first clause (the head included), as source.
    pub a: String,
    /// Its counterpart in the second clause.
    pub b: String,
}

/// A constant that became a variable, or a variable that became a
/// constant, with the literals where it did.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Change {
    /// The first clause's term (`right`, or a variable's name).
    pub from: String,
    /// The second clause's term (`Side`, or a constant).
    pub to: String,
    /// The paired literals it occurs in, in the first clause's order.
    pub literals: Vec<LiteralPair>,
}

/// How two clauses differ, modulo renaming and literal order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ClauseDiff {
    /// The first clause as source (empty when absent).
    pub a: String,
    /// The second clause as source (empty when absent).
    pub b: String,
    /// Literals of the first clause without a counterpart, as source.
    pub removed: Vec<String>,
    /// Literals of the second clause without a counterpart.
    pub added: Vec<String>,
    /// Constants of the first clause that are variables in the second.
    pub generalised: Vec<Change>,
    /// Variables of the first clause that are constants in the second.
    pub specialised: Vec<Change>,
}

impl ClauseDiff {
    /// True when the two clauses are the same up to renaming and order.
    pub fn is_empty(&self) -> bool {
        self.removed.is_empty()
            && self.added.is_empty()
            && self.generalised.is_empty()
            && self.specialised.is_empty()
    }
}

/// How the clauses of one predicate differ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredicateDiff {
    /// The predicate's name.
    pub name: String,
    /// Its arity.
    pub arity: usize,
    /// Clauses of the first domain with no counterpart, as source.
    pub removed: Vec<String>,
    /// Clauses of the second domain with no counterpart.
    pub added: Vec<String>,
    /// Paired clauses that differ.
    pub changed: Vec<ClauseDiff>,
}

/// Compares the hypotheses and the clauses of two domains.
pub fn diff_domains(a: &Domain, b: &Domain) -> Diff {
    let mut out = Diff::default();
    let mut concepts: Vec<String> = a
        .hypotheses
        .iter()
        .map(|h| a.name(h.concept).to_string())
        .chain(b.hypotheses.iter().map(|h| b.name(h.concept).to_string()))
        .collect();
    concepts.sort();
    concepts.dedup();
    for c in &concepts {
        let ha = a.hypotheses.iter().find(|h| a.name(h.concept) == c);
        let hb = b.hypotheses.iter().find(|h| b.name(h.concept) == c);
        let d = hypothesis_diff(c, ha.map(|h| (a, h)), hb.map(|h| (b, h)));
        if d.presence != Presence::Both
            || !d.hg.is_empty()
            || !d.hs.is_empty()
            || !d.examples_added.is_empty()
            || !d.examples_removed.is_empty()
        {
            out.hypotheses.push(d);
        }
    }
    out.predicates = predicates_diff(a, b);
    out
}

/// Compares two clauses (each with its domain's symbols).
pub fn diff_clauses(a: &ir::Clause, sa: &Interner, b: &ir::Clause, sb: &Interner) -> ClauseDiff {
    let (ca, cb) = (Side::new(a, sa), Side::new(b, sb));
    compare(&ca, &cb).unwrap_or_else(|| replaced(&ca, &cb))
}

fn hypothesis_diff(
    concept: &str,
    a: Option<(&Domain, &ir::Hypothesis)>,
    b: Option<(&Domain, &ir::Hypothesis)>,
) -> HypothesisDiff {
    let presence = match (a, b) {
        (Some(_), Some(_)) => Presence::Both,
        (Some(_), None) => Presence::A,
        _ => Presence::B,
    };
    let clause = |pick: fn(&ir::Hypothesis) -> &ir::Clause| -> ClauseDiff {
        match (a, b) {
            (Some((da, ha)), Some((db, hb))) => {
                diff_clauses(pick(ha), &da.symbols, pick(hb), &db.symbols)
            }
            (Some((da, ha)), None) => {
                let s = Side::new(pick(ha), &da.symbols);
                ClauseDiff {
                    a: s.text.clone(),
                    removed: s.texts[1..].to_vec(),
                    ..ClauseDiff::default()
                }
            }
            (None, Some((db, hb))) => {
                let s = Side::new(pick(hb), &db.symbols);
                ClauseDiff {
                    b: s.text.clone(),
                    added: s.texts[1..].to_vec(),
                    ..ClauseDiff::default()
                }
            }
            (None, None) => ClauseDiff::default(),
        }
    };
    let hg = clause(|h| &h.hg);
    let hs = clause(|h| &h.hs);
    let keys = |x: Option<(&Domain, &ir::Hypothesis)>| -> Vec<ExampleKey> {
        x.map(|(d, h)| h.examples.iter().map(|e| example_key(d, e)).collect())
            .unwrap_or_default()
    };
    let (ka, kb) = (keys(a), keys(b));
    HypothesisDiff {
        concept: concept.to_string(),
        presence,
        hg,
        hs,
        examples_removed: ka.iter().filter(|k| !kb.contains(k)).cloned().collect(),
        examples_added: kb.iter().filter(|k| !ka.contains(k)).cloned().collect(),
    }
}

fn example_key(d: &Domain, e: &ir::Example) -> ExampleKey {
    let medium = match e.medium {
        ir::Medium::Sim => "sim",
        ir::Medium::Real => "real",
    };
    let label = match e.label {
        ir::Label::Positive => "positive",
        ir::Label::Negative => "negative",
    };
    let atom = crate::print::term(&unlower::term(&e.atom, &d.symbols, VarNames::Letters));
    ExampleKey {
        trial: e.trial,
        medium: medium.to_string(),
        label: label.to_string(),
        atom,
    }
}

/// The clauses outside hypotheses, predicate by predicate.
fn predicates_diff(a: &Domain, b: &Domain) -> Vec<PredicateDiff> {
    type Groups = Vec<((String, usize), Vec<Side>)>;
    fn group(d: &Domain) -> Groups {
        let mut out: Groups = vec![];
        for c in &d.clauses {
            let Some((f, n)) = c.head.key() else {
                continue;
            };
            let key = (d.name(f).to_string(), n);
            let side = Side::new(c, &d.symbols);
            match out.iter_mut().find(|(k, _)| *k == key) {
                Some((_, v)) => v.push(side),
                None => out.push((key, vec![side])),
            }
        }
        out
    }
    let (ga, gb) = (group(a), group(b));
    let mut keys: Vec<(String, usize)> = ga.iter().chain(&gb).map(|(k, _)| k.clone()).collect();
    keys.sort();
    keys.dedup();
    let empty: Vec<Side> = vec![];
    let mut out = vec![];
    for key in keys {
        let ca = ga
            .iter()
            .find(|(k, _)| *k == key)
            .map_or(&empty, |(_, v)| v);
        let cb = gb
            .iter()
            .find(|(k, _)| *k == key)
            .map_or(&empty, |(_, v)| v);
        let d = clauses_diff(&key, ca, cb);
        if !(d.removed.is_empty() && d.added.is_empty() && d.changed.is_empty()) {
            out.push(d);
        }
    }
    out
}

/// Pairs the clauses of one predicate: identical ones first, then each
/// remaining clause of `a` with the compatible clause of `b` that shares
/// the most literals with it.
fn clauses_diff(key: &(String, usize), a: &[Side], b: &[Side]) -> PredicateDiff {
    let mut free_b: Vec<bool> = vec![true; b.len()];
    let mut left_a: Vec<usize> = vec![];
    for (i, ca) in a.iter().enumerate() {
        let same =
            (0..b.len()).find(|&j| free_b[j] && compare(ca, &b[j]).is_some_and(|d| d.is_empty()));
        match same {
            Some(j) => free_b[j] = false,
            None => left_a.push(i),
        }
    }
    let mut changed = vec![];
    let mut removed = vec![];
    for i in left_a {
        let mut best: Option<(usize, usize, ClauseDiff)> = None;
        for j in (0..b.len()).filter(|&j| free_b[j]) {
            let Some(d) = compare(&a[i], &b[j]) else {
                continue;
            };
            let kept = a[i].body.len() - d.removed.len();
            let changes =
                d.removed.len() + d.added.len() + d.generalised.len() + d.specialised.len();
            // Facts pair only through a generalisation or specialisation.
            if kept == 0
                && a[i].body.len() + b[j].body.len() > 0
                && changes > 0
                && d.generalised.is_empty()
                && d.specialised.is_empty()
            {
                continue;
            }
            if best.as_ref().is_none_or(|(k, _, _)| kept > *k) {
                best = Some((kept, j, d));
            }
        }
        match best {
            Some((_, j, d)) => {
                free_b[j] = false;
                changed.push(d);
            }
            None => removed.push(a[i].text.clone()),
        }
    }
    let added = (0..b.len())
        .filter(|&j| free_b[j])
        .map(|j| b[j].text.clone())
        .collect();
    PredicateDiff {
        name: key.0.clone(),
        arity: key.1,
        removed,
        added,
        changed,
    }
}

// ---------------------------------------------------------------- matching

/// A constant, independent of a symbol table.
#[derive(Debug, Clone, PartialEq)]
enum Const {
    Atom(String),
    Int(i64),
    Float(u64),
    Str(String),
}

/// A term by names: what the comparison sees.
#[derive(Debug, Clone, PartialEq)]
enum T {
    Var(u32),
    Const(Const),
    Compound(String, Vec<T>),
}

impl T {
    fn of(t: &ir::Term, s: &Interner) -> T {
        let name = |sym: ir::Symbol| s.try_name(sym).unwrap_or("?").to_string();
        match t {
            ir::Term::Var(v) => T::Var(*v),
            ir::Term::Atom(a) => T::Const(Const::Atom(name(*a))),
            ir::Term::Int(i) => T::Const(Const::Int(*i)),
            ir::Term::Float(f) => T::Const(Const::Float(f.to_bits())),
            ir::Term::Str(x) => T::Const(Const::Str(x.clone())),
            ir::Term::Compound(f, args) => {
                T::Compound(name(*f), args.iter().map(|a| T::of(a, s)).collect())
            }
        }
    }

    fn key(&self) -> Option<(&str, usize)> {
        match self {
            T::Const(Const::Atom(a)) => Some((a, 0)),
            T::Compound(f, args) => Some((f, args.len())),
            _ => None,
        }
    }

    fn vars(&self, out: &mut Vec<u32>) {
        match self {
            T::Var(v) => out.push(*v),
            T::Compound(_, args) => args.iter().for_each(|a| a.vars(out)),
            T::Const(_) => {}
        }
    }
}

/// One clause prepared for comparison: its head and body literals (index
/// 0 is the head), with their source text and the names of its variables.
#[derive(Debug, Clone)]
struct Side {
    /// The head, then the body literals.
    lits: Vec<T>,
    /// The body literals (`lits[1..]`), for counting.
    body: Vec<T>,
    /// Each literal as source, with the clause's variable names.
    texts: Vec<String>,
    /// The variable names by number, as printed.
    var_names: HashMap<u32, String>,
    /// The whole clause as source.
    text: String,
}

impl Side {
    fn new(c: &ir::Clause, s: &Interner) -> Side {
        let mut all: Vec<&ir::Term> = vec![&c.head];
        for g in &c.body {
            conjuncts(g, s, &mut all);
        }
        // The clause as AST names its variables once for all its literals.
        let names = VarNames::Table(&c.var_names);
        let ast = unlower::clause(c, s, names);
        let mut asts: Vec<&crate::ast::Term> = vec![&ast.head];
        if let Some(b) = &ast.body {
            ast_conjuncts(b, &mut asts);
        }
        let texts: Vec<String> = asts.iter().map(|t| crate::print::term(t)).collect();
        let lits: Vec<T> = all.iter().map(|t| T::of(t, s)).collect();
        let mut var_names = HashMap::new();
        for (t, a) in all.iter().zip(&asts) {
            collect_names(t, a, &mut var_names);
        }
        Side {
            body: lits[1..].to_vec(),
            lits,
            texts,
            var_names,
            text: crate::print::clause(&ast),
        }
    }

    fn var_name(&self, v: u32) -> String {
        self.var_names
            .get(&v)
            .cloned()
            .unwrap_or_else(|| "_".into())
    }
}

/// The conjuncts of an AST body, as [`conjuncts`] splits the IR's.
fn ast_conjuncts<'t>(t: &'t crate::ast::Term, out: &mut Vec<&'t crate::ast::Term>) {
    match &t.kind {
        // The reader's conjunction is one `,` with a goal per argument.
        crate::ast::TermKind::Compound { functor, args } if functor == "," && args.len() >= 2 => {
            args.iter().for_each(|a| ast_conjuncts(a, out));
        }
        crate::ast::TermKind::Atom(a) if a == "true" => {}
        _ => out.push(t),
    }
}

/// The names the printer gave to the variables of `t`, read off its AST.
fn collect_names(t: &ir::Term, a: &crate::ast::Term, out: &mut HashMap<u32, String>) {
    use crate::ast::TermKind;
    match (t, &a.kind) {
        (ir::Term::Var(v), TermKind::Var(name)) => {
            out.entry(*v).or_insert_with(|| name.clone());
        }
        (ir::Term::Compound(_, args), TermKind::Compound { args: xs, .. })
            if args.len() == xs.len() =>
        {
            for (x, y) in args.iter().zip(xs) {
                collect_names(x, y, out);
            }
        }
        _ => {}
    }
}

/// The literals of a body: its conjuncts, without `true`.
fn conjuncts<'t>(t: &'t ir::Term, s: &Interner, out: &mut Vec<&'t ir::Term>) {
    match t {
        ir::Term::Compound(f, args) if args.len() == 2 && s.try_name(*f) == Some(",") => {
            conjuncts(&args[0], s, out);
            conjuncts(&args[1], s, out);
        }
        ir::Term::Atom(a) if s.try_name(*a) == Some("true") => {}
        _ => out.push(t),
    }
}

/// How loosely two terms may pair.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// Equal up to renaming.
    Exact,
    /// Also a constant against a variable.
    Loose,
}

/// The correspondence of two clauses' variables: each variable of `a` to
/// a variable or constant of `b`, and each of `b` to one of `a`.
#[derive(Debug, Clone, Default)]
struct Binding {
    ab: HashMap<u32, T>,
    ba: HashMap<u32, T>,
}

impl Binding {
    /// Extends the binding so that `x` (of `a`) pairs with `y` (of `b`);
    /// `score` counts the positions that already agreed.
    fn unify(&mut self, x: &T, y: &T, mode: Mode, score: &mut usize) -> bool {
        match (x, y) {
            (T::Var(u), T::Var(v)) => {
                let fwd = self.ab.get(u);
                let back = self.ba.get(v);
                match (fwd, back) {
                    (Some(T::Var(v2)), Some(T::Var(u2))) if v2 == v && u2 == u => {
                        *score += 1;
                        true
                    }
                    (None, None) => {
                        self.ab.insert(*u, T::Var(*v));
                        self.ba.insert(*v, T::Var(*u));
                        true
                    }
                    _ => false,
                }
            }
            (T::Const(c), T::Const(d)) => {
                if c == d {
                    *score += 1;
                }
                c == d
            }
            (T::Const(c), T::Var(v)) if mode == Mode::Loose => match self.ba.get(v) {
                Some(T::Const(c2)) => c2 == c,
                Some(_) => false,
                None => {
                    self.ba.insert(*v, T::Const(c.clone()));
                    true
                }
            },
            (T::Var(u), T::Const(c)) if mode == Mode::Loose => match self.ab.get(u) {
                Some(T::Const(c2)) => c2 == c,
                Some(_) => false,
                None => {
                    self.ab.insert(*u, T::Const(c.clone()));
                    true
                }
            },
            (T::Compound(f, xs), T::Compound(g, ys)) if f == g && xs.len() == ys.len() => xs
                .iter()
                .zip(ys)
                .all(|(a, b)| self.unify(a, b, mode, score)),
            _ => false,
        }
    }
}

/// Compares two clauses; `None` when their heads cannot pair.
fn compare(a: &Side, b: &Side) -> Option<ClauseDiff> {
    let mut bind = Binding::default();
    let mut score = 0;
    if a.lits[0].key() != b.lits[0].key()
        || !bind.unify(&a.lits[0], &b.lits[0], Mode::Loose, &mut score)
    {
        return None;
    }
    let mut pairs: Vec<(usize, usize)> = vec![(0, 0)];
    let mut free_a: Vec<usize> = (1..a.lits.len()).collect();
    let mut free_b: Vec<usize> = (1..b.lits.len()).collect();
    for mode in [Mode::Exact, Mode::Loose] {
        loop {
            let mut best: Option<(usize, usize, usize, Binding)> = None;
            for (ia, &i) in free_a.iter().enumerate() {
                for (ib, &j) in free_b.iter().enumerate() {
                    if a.lits[i].key() != b.lits[j].key() {
                        continue;
                    }
                    let mut trial = bind.clone();
                    let mut s = 0;
                    if !trial.unify(&a.lits[i], &b.lits[j], mode, &mut s) {
                        continue;
                    }
                    if best.as_ref().is_none_or(|(bs, _, _, _)| s > *bs) {
                        best = Some((s, ia, ib, trial));
                    }
                }
            }
            let Some((_, ia, ib, trial)) = best else {
                break;
            };
            bind = trial;
            pairs.push((free_a.remove(ia), free_b.remove(ib)));
        }
    }
    pairs.sort();
    let mut generalised: Vec<Change> = vec![];
    let mut specialised: Vec<Change> = vec![];
    for &(i, j) in &pairs {
        let pair = LiteralPair {
            a: a.texts[i].clone(),
            b: b.texts[j].clone(),
        };
        let mut vb = vec![];
        b.lits[j].vars(&mut vb);
        vb.dedup();
        for v in vb {
            if let Some(T::Const(c)) = bind.ba.get(&v) {
                note(&mut generalised, const_text(c), b.var_name(v), &pair);
            }
        }
        let mut va = vec![];
        a.lits[i].vars(&mut va);
        va.dedup();
        for u in va {
            if let Some(T::Const(c)) = bind.ab.get(&u) {
                note(&mut specialised, a.var_name(u), const_text(c), &pair);
            }
        }
    }
    Some(ClauseDiff {
        a: a.text.clone(),
        b: b.text.clone(),
        removed: free_a.iter().map(|&i| a.texts[i].clone()).collect(),
        added: free_b.iter().map(|&j| b.texts[j].clone()).collect(),
        generalised,
        specialised,
    })
}

/// Records that `from` became `to` in `pair` (once per pair).
fn note(changes: &mut Vec<Change>, from: String, to: String, pair: &LiteralPair) {
    let i = match changes.iter().position(|c| c.from == from && c.to == to) {
        Some(i) => i,
        None => {
            changes.push(Change {
                from,
                to,
                literals: vec![],
            });
            changes.len() - 1
        }
    };
    if !changes[i].literals.contains(pair) {
        changes[i].literals.push(pair.clone());
    }
}

fn const_text(c: &Const) -> String {
    match c {
        Const::Atom(a) => crate::print::atom(a),
        Const::Int(i) => i.to_string(),
        Const::Float(bits) => {
            let t = crate::ast::Term {
                kind: crate::ast::TermKind::Float(f64::from_bits(*bits)),
                span: crate::ast_eq::DUMMY,
            };
            crate::print::term(&t)
        }
        Const::Str(s) => format!("{s:?}"),
    }
}

/// Two clauses whose heads do not pair: everything removed and added.
fn replaced(a: &Side, b: &Side) -> ClauseDiff {
    ClauseDiff {
        a: a.text.clone(),
        b: b.text.clone(),
        removed: a.texts.clone(),
        added: b.texts.clone(),
        ..ClauseDiff::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SourceMap;
    use crate::resolve::NoFiles;

    const BASE: &str = "sort side = left | right;\nsort end = back | front;\nobject h, b, k: object;\nderived p(x: object, y: object);\nderived q(x: object, y: object, s: side);\nderived r(x: object, y: object);\nderived e(x: object, n: end);\n";

    fn domain(src: &str) -> Domain {
        let mut sources = SourceMap::new();
        let text = format!("{BASE}{src}");
        let id = sources.add("t.fab", text);
        let r = crate::compile(&mut sources, id, &mut NoFiles);
        let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).collect();
        assert!(errors.is_empty(), "{errors:?}");
        r.value.expect("a clean domain")
    }

    fn hyp(hg: &str, hs: &str, examples: &str) -> Domain {
        domain(&format!(
            "hypothesis p {{\n    hg: {hg}\n    hs: {hs}\n{examples}}}\n"
        ))
    }

    const EX1: &str = "    example 1 positive sim: p(h, b) in { h: (0.0, 0.0, 0.1, 0.1); }\n";
    const EX2: &str = "    example 2 negative sim: p(k, b) in { k: (0.0, 0.0, 0.1, 0.1); }\n";

    #[test]
    fn renamed_variables_and_reordered_literals_are_no_difference() {
        let a = hyp(
            "p(X, Y) :- true.",
            "p(X, Y) :- q(X, Z, right), r(Z, Y), e(Y, back), q(Y, Z, left).",
            EX1,
        );
        let b = hyp(
            "p(Handle, Box) :- true.",
            "p(Handle, Box) :- q(Box, Hook, left), e(Box, back), r(Hook, Box), q(Handle, Hook, right).",
            EX1,
        );
        let d = diff_domains(&a, &b);
        assert!(d.is_empty(), "{d:#?}");
        assert!(diff_domains(&a, &a).is_empty());
    }

    #[test]
    fn constants_become_variables_and_literals_come_and_go() {
        let a = hyp(
            "p(X, Y) :- true.",
            "p(X, Y) :- q(X, Z, right), q(Y, Z, right), r(Z, Y), e(Y, back), e(Z, back).",
            EX1,
        );
        let b = hyp(
            "p(X, Y) :- q(X, Z, S).",
            "p(X, Y) :- q(X, Z, Side), q(Y, Z, Side), e(Y, End), e(Z, End), r(Y, Z).",
            &format!("{EX1}{EX2}"),
        );
        let d = diff_domains(&a, &b);
        assert!(d.predicates.is_empty(), "{:#?}", d.predicates);
        let [h] = d.hypotheses.as_slice() else {
            panic!("{d:#?}")
        };
        assert_eq!(h.concept, "p");
        assert_eq!(h.presence, Presence::Both);
        assert_eq!(h.hg.added, ["q(X, Z, S)"]);
        assert!(h.hg.removed.is_empty() && h.hg.generalised.is_empty());
        assert_eq!(h.hs.removed, ["r(Z, Y)"]);
        assert_eq!(h.hs.added, ["r(Y, Z)"]);
        let changes: Vec<(&str, &str, usize)> =
            h.hs.generalised
                .iter()
                .map(|c| (c.from.as_str(), c.to.as_str(), c.literals.len()))
                .collect();
        assert_eq!(changes, [("right", "Side", 2), ("back", "End", 2)]);
        assert_eq!(h.hs.generalised[0].literals[0].a, "q(X, Z, right)");
        assert_eq!(h.hs.generalised[0].literals[0].b, "q(X, Z, Side)");
        assert!(h.hs.specialised.is_empty());
        assert!(h.examples_removed.is_empty());
        // The other way round, the same pairs are specialisations.
        let back = diff_domains(&b, &a);
        let spec: Vec<(&str, &str)> = back.hypotheses[0]
            .hs
            .specialised
            .iter()
            .map(|c| (c.from.as_str(), c.to.as_str()))
            .collect();
        assert_eq!(spec, [("Side", "right"), ("End", "back")]);
        assert_eq!(back.hypotheses[0].hg.removed, ["q(X, Z, S)"]);
        assert_eq!(
            h.examples_added,
            [ExampleKey {
                trial: 2,
                medium: "sim".into(),
                label: "negative".into(),
                atom: "p(k, b)".into(),
            }]
        );
    }

    #[test]
    fn the_other_way_is_a_specialisation() {
        let a = hyp(
            "p(X, Y) :- true.",
            "p(X, Y) :- q(X, Y, S), e(Y, back).",
            EX1,
        );
        let b = hyp(
            "p(X, Y) :- true.",
            "p(X, Y) :- q(X, Y, left), e(Y, back).",
            EX1,
        );
        let d = diff_domains(&a, &b);
        let [h] = d.hypotheses.as_slice() else {
            panic!("{d:#?}")
        };
        assert!(h.hs.generalised.is_empty() && h.hs.removed.is_empty() && h.hs.added.is_empty());
        let [c] = h.hs.specialised.as_slice() else {
            panic!("{h:#?}")
        };
        assert_eq!((c.from.as_str(), c.to.as_str()), ("S", "left"));
        // Two different constants are not one generalised into the other.
        let c2 = hyp(
            "p(X, Y) :- true.",
            "p(X, Y) :- q(X, Y, right), e(Y, back).",
            EX1,
        );
        let d = diff_domains(&b, &c2);
        assert_eq!(d.hypotheses[0].hs.removed, ["q(X, Y, left)"]);
        assert_eq!(d.hypotheses[0].hs.added, ["q(X, Y, right)"]);
    }

    #[test]
    fn rules_and_facts_are_compared_by_predicate() {
        let a = domain("r(h, b).\nr(k, b).\np(X, Y) :- r(X, Y), q(X, Y, left).\n");
        let b = domain("r(k, b).\nr(h, k).\np(A, B) :- q(A, B, Side), r(A, B).\ne(h, back).\n");
        let d = diff_domains(&a, &b);
        assert!(d.hypotheses.is_empty());
        let names: Vec<(&str, usize)> = d
            .predicates
            .iter()
            .map(|p| (p.name.as_str(), p.arity))
            .collect();
        assert_eq!(names, [("e", 2), ("p", 2), ("r", 2)]);
        assert_eq!(d.predicates[0].added, ["e(h, back)."]);
        let p = &d.predicates[1];
        assert!(p.added.is_empty() && p.removed.is_empty());
        let [c] = p.changed.as_slice() else {
            panic!("{p:#?}")
        };
        assert_eq!(c.generalised[0].from, "left");
        assert_eq!(c.generalised[0].to, "Side");
        let r = &d.predicates[2];
        assert_eq!(r.removed, ["r(h, b)."]);
        assert_eq!(r.added, ["r(h, k)."]);
        assert!(r.changed.is_empty());
    }

    #[test]
    fn a_hypothesis_on_one_side_only_is_reported_whole() {
        let a = hyp("p(X, Y) :- true.", "p(X, Y) :- r(X, Y).", EX1);
        let b = domain("");
        let d = diff_domains(&a, &b);
        let [h] = d.hypotheses.as_slice() else {
            panic!("{d:#?}")
        };
        assert_eq!(h.presence, Presence::A);
        assert_eq!(h.hs.removed, ["r(X, Y)"]);
        assert_eq!(h.examples_removed.len(), 1);
        let back = diff_domains(&b, &a);
        assert_eq!(back.hypotheses[0].presence, Presence::B);
        assert_eq!(back.hypotheses[0].hs.added, ["r(X, Y)"]);
    }
}
