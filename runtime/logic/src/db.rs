//! The clause store: predicates, compiled clauses, first-argument indexes.
//!
//! IR clauses ([`ir::Clause`]) are compiled into flat [`T`] code (head
//! arguments and goal arguments as contiguous blocks) and goal sequences
//! ([`Goal`]); control constructs (`,`, `;`, `->`, `\+`, `!`) become goals of
//! their own so that the machine never interprets them from terms when they
//! are written in a clause. Every predicate keeps, per first-argument key
//! (atom, integer, float, functor, list cell), the list of clauses that can
//! match it, in source order, plus the list for an unbound first argument.
//! A compiled clause records which head arguments are flat (a list cell or
//! compound of simple arguments) so that the machine unifies them without
//! its general work loop.
//!
//! The database is only changed between queries (a running query borrows it
//! immutably), so that `assertz`, `asserta` and `retract` from the learner
//! keep indexes exact without a logical-update view.

use crate::builtins::{BUILTINS, Builtin};
use crate::error::{EngineError, Result};
use crate::term::T;
use faber_compiler::ir::{self, Interner, Symbol};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The stack a recursive walk needs left before its next level (see
/// [`Database::compile_seq`]).
pub(crate) const RED_ZONE: usize = 128 * 1024;
/// The size of each stack segment such a walk adds.
pub(crate) const STACK_SEGMENT: usize = 2 * 1024 * 1024;

/// A fast non-cryptographic hasher for small integer keys (FxHash).
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher(u64);

impl Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u8(&mut self, i: u8) {
        self.write_u64(u64::from(i));
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, i: i64) {
        self.write_u64(i as u64);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
}

/// A `HashMap` with [`FxHasher`].
pub(crate) type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;
/// A `HashSet` with [`FxHasher`].
pub(crate) type FxSet<K> = std::collections::HashSet<K, BuildHasherDefault<FxHasher>>;

/// A first-argument index key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Key {
    Atom(Symbol),
    Int(i64),
    Flt(u64),
    Fun(u32),
    Lis,
}

/// One goal of a compiled body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Goal {
    /// Call a predicate: functor id, start of its argument block in the code.
    Call(u32, u32),
    /// The last call of a clause body: as `Call`, and the clause's
    /// environment is dead once the arguments are built.
    CallLast(u32, u32),
    /// `!`: cut to the clause's barrier.
    Cut,
    /// `true`.
    True,
    /// `fail`.
    Fail,
    /// `(A ; B)`: sequence ids.
    Disj(u32, u32),
    /// `(C -> T ; E)`: sequence ids.
    Ite(u32, u32, u32),
    /// `\+ G`.
    Not(u32),
    /// A variable goal: `call(X)`; code index of the term.
    CallT(u32),
}

/// What a predicate is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PredKind {
    /// Defined by clauses (or declared, with none yet).
    User,
    /// Implemented by the machine.
    Builtin(Builtin),
    /// Evaluated on the primitive state from a spatial definition.
    Spatial(u32),
    /// Nothing known: calling it is an existence error.
    Undefined,
}

/// A compiled clause.
#[derive(Debug, Clone)]
pub(crate) struct CompiledClause {
    /// Start of the head's argument block.
    pub head: u32,
    /// Number of environment slots.
    pub nvars: u32,
    /// Number of `T::First` nodes in the head: they are its variables' first
    /// occurrences, met in the order of their slots `0..firsts` as the head
    /// is unified, and each pushes its slot onto the environment (the other
    /// slots, `firsts..nvars`, are added unset after the head). 0 when the
    /// head is not flat: all slots are added unset before it.
    pub firsts: u32,
    /// Body sequence, none for a fact.
    pub body: Option<u32>,
    /// First-argument key, none when the first argument is a variable.
    pub key: Option<Key>,
    /// Bit `i` set: head argument `i` (`i < 64`) is a list cell or compound
    /// whose arguments are all simple (unified without the work loop).
    pub flat: u64,
    /// The clause as loaded.
    pub source: ir::Clause,
}

/// First-argument index of one predicate.
#[derive(Debug, Clone, Default)]
pub(crate) struct Index {
    /// `lists[0]`: every clause; `lists[1]`: clauses whose first argument is a
    /// variable; then one list per key.
    pub lists: Vec<Vec<u32>>,
    /// The list for a list-cell first argument (`lists[1]` until a clause
    /// with a list-cell first argument is added).
    pub lis: u32,
    keys: Vec<(Key, u32)>,
    map: FxMap<Key, u32>,
}

impl Index {
    fn new() -> Index {
        Index {
            lists: vec![Vec::new(), Vec::new()],
            lis: 1,
            keys: Vec::new(),
            map: FxMap::default(),
        }
    }

    fn add(&mut self, pos: u32, key: Option<Key>) {
        self.lists[0].push(pos);
        match key {
            None => {
                for l in &mut self.lists[1..] {
                    l.push(pos);
                }
            }
            Some(k) => {
                let id = match self.lookup(k) {
                    Some(id) => id,
                    None => {
                        let id = self.lists.len() as u32;
                        let base = self.lists[1].clone();
                        self.lists.push(base);
                        self.keys.push((k, id));
                        if k == Key::Lis {
                            self.lis = id;
                        }
                        // Past 8 keys, lookups go through the map: the
                        // first time, it takes every key so far.
                        if self.keys.len() > 8 {
                            if self.map.is_empty() {
                                for &(k2, id2) in &self.keys {
                                    self.map.insert(k2, id2);
                                }
                            } else {
                                self.map.insert(k, id);
                            }
                        }
                        id
                    }
                };
                self.lists[id as usize].push(pos);
            }
        }
    }

    fn lookup(&self, k: Key) -> Option<u32> {
        if self.keys.len() <= 8 {
            self.keys.iter().find(|(k2, _)| *k2 == k).map(|&(_, id)| id)
        } else {
            self.map.get(&k).copied()
        }
    }

    /// The list to try for a call whose first argument has this key.
    #[inline]
    pub fn select(&self, key: Option<Key>) -> u32 {
        match key {
            None => 0,
            Some(k) => self.lookup(k).unwrap_or(1),
        }
    }
}

/// One predicate.
#[derive(Debug, Clone)]
pub(crate) struct Pred {
    pub kind: PredKind,
    /// Defined by the engine's own library: a program's definition replaces it.
    pub library: bool,
    pub clauses: Vec<CompiledClause>,
    pub index: Index,
}

/// Pre-interned atoms the machine needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Atoms {
    pub nil: Symbol,
    pub slash: Symbol,
    pub error: Symbol,
    pub dot: Symbol,
    pub true_: Symbol,
    pub fail: Symbol,
    pub false_: Symbol,
    pub comma: Symbol,
    pub semicolon: Symbol,
    pub arrow: Symbol,
    pub not: Symbol,
    pub cut: Symbol,
    pub neck: Symbol,
    pub minus: Symbol,
    pub eq: Symbol,
    pub lt: Symbol,
    pub gt: Symbol,
    pub var_: Symbol,
    pub at: Symbol,
    pub inf: Symbol,
    pub infinite: Symbol,
    pub count: Symbol,
    pub sum: Symbol,
    pub max: Symbol,
    pub min: Symbol,
    pub bag: Symbol,
    pub set: Symbol,
}

impl Atoms {
    fn new(s: &mut Interner) -> Atoms {
        Atoms {
            nil: s.intern("[]"),
            slash: s.intern("/"),
            error: s.intern("error"),
            dot: s.intern("[|]"),
            true_: s.intern("true"),
            fail: s.intern("fail"),
            false_: s.intern("false"),
            comma: s.intern(","),
            semicolon: s.intern(";"),
            arrow: s.intern("->"),
            not: s.intern("\\+"),
            cut: s.intern("!"),
            neck: s.intern(":-"),
            minus: s.intern("-"),
            eq: s.intern("="),
            lt: s.intern("<"),
            gt: s.intern(">"),
            var_: s.intern("$VAR"),
            at: s.intern("@"),
            inf: s.intern("inf"),
            infinite: s.intern("infinite"),
            count: s.intern("count"),
            sum: s.intern("sum"),
            max: s.intern("max"),
            min: s.intern("min"),
            bag: s.intern("bag"),
            set: s.intern("set"),
        }
    }
}

/// A compiled query: the goal's code and its named variables.
#[derive(Debug, Clone)]
pub struct Query {
    pub(crate) seq: u32,
    pub(crate) nvars: u32,
    /// `(name, environment slot)` of the named variables, in order of first
    /// appearance.
    pub(crate) names: Vec<(String, u32)>,
}

impl Query {
    /// The named variables of the query, in order.
    pub fn var_names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(|(n, _)| n.as_str())
    }
}

/// The clause store with its symbol table.
#[derive(Debug, Clone)]
pub struct Database {
    pub(crate) syms: Interner,
    pub(crate) atoms: Atoms,
    pub(crate) functors: Vec<(Symbol, u32)>,
    functor_ids: FxMap<(Symbol, u32), u32>,
    pub(crate) preds: Vec<Pred>,
    pub(crate) code: Vec<T>,
    pub(crate) seqs: Vec<Vec<Goal>>,
    pub(crate) strings: Vec<String>,
    pub(crate) spatial: Vec<crate::spatial::Spatial>,
    /// The objects' sorts, when the database was loaded from a domain:
    /// spatial literals then range over objects of their parameters' sorts.
    pub(crate) sorts: Option<crate::spatial::ObjectSorts>,
    pub(crate) comma_f: u32,
    pub(crate) error_f: u32,
    pub(crate) fail_seq: u32,
}

impl Default for Database {
    fn default() -> Self {
        Database::new()
    }
}

/// Variable numbering of one clause during compilation.
struct VarMap {
    slots: Vec<Option<u32>>,
    next: u32,
}

impl VarMap {
    fn of(head: &ir::Term, body: &[ir::Term]) -> VarMap {
        let mut counts: Vec<u32> = Vec::new();
        let mut stack = vec![head];
        stack.extend(body);
        while let Some(t) = stack.pop() {
            match t {
                ir::Term::Var(v) => {
                    let v = *v as usize;
                    if counts.len() <= v {
                        counts.resize(v + 1, 0);
                    }
                    counts[v] += 1;
                }
                ir::Term::Compound(_, args) => stack.extend(args.iter()),
                _ => {}
            }
        }
        // slots in order of first occurrence, left to right, head first: a
        // flat head then sets slots 0, 1, 2, … in the order it is unified
        // (see `CompiledClause::firsts`)
        let mut slots = vec![None; counts.len()];
        let mut next = 0;
        let mut stack: Vec<&ir::Term> = body.iter().rev().collect();
        stack.push(head);
        while let Some(t) = stack.pop() {
            match t {
                ir::Term::Var(v) => {
                    let v = *v as usize;
                    if counts[v] > 1 && slots[v].is_none() {
                        slots[v] = Some(next);
                        next += 1;
                    }
                }
                ir::Term::Compound(_, args) => stack.extend(args.iter().rev()),
                _ => {}
            }
        }
        VarMap { slots, next }
    }

    fn node(&self, v: u32) -> T {
        match self.slots.get(v as usize).copied().flatten() {
            Some(s) => T::Var(s),
            None => T::Void,
        }
    }
}

impl Database {
    /// An empty database with the built-ins and the list library loaded.
    pub fn new() -> Database {
        Database::with_symbols(Interner::default())
    }

    /// A database that shares a symbol table (e.g. a compiled domain's), so
    /// that IR terms built against it can be loaded as they are.
    pub fn with_symbols(syms: Interner) -> Database {
        let mut db = Database::bare(syms);
        crate::stdlib::load(&mut db);
        db
    }

    /// A database with the built-ins only (no list library).
    pub fn with_symbols_bare() -> Database {
        Database::bare(Interner::default())
    }

    fn bare(mut syms: Interner) -> Database {
        let atoms = Atoms::new(&mut syms);
        let mut db = Database {
            syms,
            atoms,
            functors: Vec::new(),
            functor_ids: FxMap::default(),
            preds: Vec::new(),
            code: Vec::new(),
            seqs: Vec::new(),
            strings: Vec::new(),
            spatial: Vec::new(),
            sorts: None,
            comma_f: 0,
            error_f: 0,
            fail_seq: 0,
        };
        for &(name, arity, b) in BUILTINS {
            let s = db.syms.intern(name);
            let f = db.functor(s, arity);
            db.preds[f as usize].kind = PredKind::Builtin(b);
        }
        let comma = db.atoms.comma;
        db.comma_f = db.functor(comma, 2);
        let err = db.atoms.error;
        db.error_f = db.functor(err, 2);
        db.syms.intern("...");
        db.seqs.push(vec![Goal::Fail]);
        db.fail_seq = 0;
        db
    }

    /// The symbol table.
    pub fn symbols(&self) -> &Interner {
        &self.syms
    }

    /// The symbol table, for building terms to load or query.
    pub fn symbols_mut(&mut self) -> &mut Interner {
        &mut self.syms
    }

    /// Interns a name.
    pub fn intern(&mut self, name: &str) -> Symbol {
        self.syms.intern(name)
    }

    /// The functor id of `name/arity`, created if new.
    pub(crate) fn functor(&mut self, name: Symbol, arity: u32) -> u32 {
        if let Some(&f) = self.functor_ids.get(&(name, arity)) {
            return f;
        }
        let f = self.functors.len() as u32;
        self.functors.push((name, arity));
        self.functor_ids.insert((name, arity), f);
        self.preds.push(Pred {
            kind: PredKind::Undefined,
            library: false,
            clauses: Vec::new(),
            index: Index::new(),
        });
        f
    }

    /// The functor id of `name/arity` if it exists.
    /// Marks every predicate defined so far as library.
    pub(crate) fn mark_library(&mut self) {
        for p in &mut self.preds {
            if p.kind == PredKind::User {
                p.library = true;
            }
        }
    }

    /// Registers a spatial predicate.
    pub fn add_spatial(&mut self, name: Symbol, def: ir::SpatialDef) {
        let arity = def.params.len();
        let f = self.functor(name, arity as u32);
        let i = self.spatial.len() as u32;
        self.spatial.push(crate::spatial::Spatial::new(def, arity));
        self.preds[f as usize].kind = PredKind::Spatial(i);
    }

    /// Gives the database the sorts of a domain's objects, so that an
    /// unbound object argument of a spatial literal ranges only over objects
    /// of its parameter's sort and a bound one of another sort fails, as the
    /// checker demands of clauses. [`Database::from_domain`] does this; a
    /// database without it (a Prolog program) tries every object.
    pub fn set_object_sorts(&mut self, sorts: crate::spatial::ObjectSorts) {
        self.sorts = Some(sorts);
    }

    pub(crate) fn functor_id(&self, name: Symbol, arity: u32) -> Option<u32> {
        self.functor_ids.get(&(name, arity)).copied()
    }

    /// `name/arity` as text.
    pub(crate) fn indicator(&self, f: u32) -> String {
        let (n, a) = self.functors[f as usize];
        format!("{}/{a}", crate::write::quote_atom(self.syms.name(n)))
    }

    /// Declares a predicate (so that calling it with no clauses fails rather
    /// than being an unknown-procedure error).
    pub fn declare(&mut self, name: Symbol, arity: u32) {
        let f = self.functor(name, arity);
        if self.preds[f as usize].kind == PredKind::Undefined {
            self.preds[f as usize].kind = PredKind::User;
        }
    }

    /// Adds clauses at the end of their predicates, in order; returns the
    /// errors of the clauses that could not be loaded (the others are).
    /// A program's definition of a library predicate (say `append/3`)
    /// replaces the library's, as in SWI-Prolog.
    pub fn consult(&mut self, clauses: &[ir::Clause]) -> Vec<EngineError> {
        self.consult_indexed(clauses)
            .into_iter()
            .map(|(_, e)| e)
            .collect()
    }

    /// [`Database::consult`], each error with the index of its clause.
    pub(crate) fn consult_indexed(&mut self, clauses: &[ir::Clause]) -> Vec<(usize, EngineError)> {
        let mut errors = Vec::new();
        for (i, c) in clauses.iter().enumerate() {
            if let Some(f) = self.head_functor(&c.head) {
                let (name, _) = self.functors[f as usize];
                let p = &mut self.preds[f as usize];
                // SWI-Prolog lets a program redefine these system predicates
                if let PredKind::Builtin(_) = p.kind
                    && matches!(
                        self.syms.name(name),
                        "plus" | "succ" | "must_be" | "aggregate_all"
                    )
                {
                    p.kind = PredKind::User;
                }
                if p.library {
                    p.library = false;
                    p.clauses.clear();
                    p.index = Index::new();
                }
            }
            if let Err(e) = self.assertz(c) {
                errors.push((i, e));
            }
        }
        errors
    }

    /// Adds a clause at the end of its predicate.
    pub fn assertz(&mut self, c: &ir::Clause) -> Result<()> {
        let (f, cc) = self.compile_clause(c)?;
        let p = &mut self.preds[f as usize];
        let pos = p.clauses.len() as u32;
        let key = cc.key;
        p.clauses.push(cc);
        p.index.add(pos, key);
        Ok(())
    }

    /// Adds a clause at the front of its predicate.
    pub fn asserta(&mut self, c: &ir::Clause) -> Result<()> {
        let (f, cc) = self.compile_clause(c)?;
        self.preds[f as usize].clauses.insert(0, cc);
        self.reindex(f);
        Ok(())
    }

    /// Removes the first clause equal to `c` (same head and body, variables
    /// numbered alike); returns whether one was removed.
    pub fn retract(&mut self, c: &ir::Clause) -> bool {
        let Some(f) = self.head_functor(&c.head) else {
            return false;
        };
        let p = &mut self.preds[f as usize];
        let Some(pos) = p
            .clauses
            .iter()
            .position(|k| k.source.head == c.head && k.source.body == c.body)
        else {
            return false;
        };
        p.clauses.remove(pos);
        self.reindex(f);
        true
    }

    /// Removes every clause of `name/arity` (the predicate stays defined).
    pub fn abolish_clauses(&mut self, name: Symbol, arity: u32) {
        let f = self.functor(name, arity);
        let p = &mut self.preds[f as usize];
        p.clauses.clear();
        p.index = Index::new();
    }

    /// The clauses of `name/arity` as loaded.
    pub fn clauses(&self, name: Symbol, arity: u32) -> Vec<&ir::Clause> {
        match self.functor_id(name, arity) {
            Some(f) => self.preds[f as usize]
                .clauses
                .iter()
                .map(|c| &c.source)
                .collect(),
            None => Vec::new(),
        }
    }

    fn reindex(&mut self, f: u32) {
        let p = &mut self.preds[f as usize];
        let mut idx = Index::new();
        for (i, c) in p.clauses.iter().enumerate() {
            idx.add(i as u32, c.key);
        }
        p.index = idx;
    }

    fn head_functor(&self, head: &ir::Term) -> Option<u32> {
        match head {
            ir::Term::Atom(a) => self.functor_id(*a, 0),
            ir::Term::Compound(n, args) => self.functor_id(*n, args.len() as u32),
            _ => None,
        }
    }

    fn compile_clause(&mut self, c: &ir::Clause) -> Result<(u32, CompiledClause)> {
        let (name, args): (Symbol, &[ir::Term]) = match &c.head {
            ir::Term::Atom(a) => (*a, &[]),
            ir::Term::Compound(n, args) => (*n, args.as_slice()),
            other => {
                return Err(EngineError::Load {
                    message: format!("clause head is not callable: {other:?}"),
                });
            }
        };
        let f = self.functor(name, args.len() as u32);
        match self.preds[f as usize].kind {
            PredKind::Builtin(_) | PredKind::Spatial(_) => {
                return Err(EngineError::Load {
                    message: format!(
                        "no permission to modify static procedure `{}`",
                        self.indicator(f)
                    ),
                });
            }
            PredKind::User => {}
            PredKind::Undefined => self.preds[f as usize].kind = PredKind::User,
        }
        let vars = VarMap::of(&c.head, &c.body);
        let head = self.emit_block(args, &vars);
        let body = if c.body.is_empty() {
            None
        } else {
            let s = self.compile_goals(&c.body, &vars)?;
            if let Some(Goal::Call(f, at)) = self.seqs[s as usize].last().copied()
                && let Some(g) = self.seqs[s as usize].last_mut()
            {
                *g = Goal::CallLast(f, at);
            }
            Some(s)
        };
        let key = match args.first() {
            None => None,
            Some(_) => self.key_of(self.code[head as usize]),
        };
        let simple = |t: T| !matches!(t, T::Str(..) | T::Lis(_));
        let mut flat = 0u64;
        for i in 0..args.len().min(64) {
            let (at, n) = match self.code[head as usize + i] {
                T::Lis(at) => (at, 2),
                T::Str(f, at) => (at, self.functors[f as usize].1),
                _ => continue,
            };
            if self.code[at as usize..(at + n) as usize]
                .iter()
                .all(|&t| simple(t))
            {
                flat |= 1 << i;
            }
        }
        // A head whose arguments are all simple or flat is unified in a fixed
        // order (arguments left to right, a flat compound's arguments left to
        // right, whether it is matched or built): mark the first occurrence
        // of each variable in it.
        let all_flat = args.len() <= 64
            && (0..args.len())
                .all(|i| flat & (1 << i) != 0 || simple(self.code[head as usize + i]));
        let mut firsts = 0u32;
        if all_flat {
            let mut seen = vec![false; vars.next as usize];
            let mut marked = Vec::new();
            for i in 0..args.len() {
                let (at, n) = match self.code[head as usize + i] {
                    T::Lis(at) => (at, 2),
                    T::Str(f, at) => (at, self.functors[f as usize].1),
                    _ => (head + i as u32, 1),
                };
                for j in at..at + n {
                    if let T::Var(v) = self.code[j as usize]
                        && !seen[v as usize]
                    {
                        seen[v as usize] = true;
                        self.code[j as usize] = T::First(v);
                        marked.push((j, v));
                    }
                }
            }
            // the machine pushes a `T::First` slot onto the environment: the
            // first occurrences must come in slot order 0, 1, 2, … (they do,
            // by `VarMap::of`; if not, they stay plain variables)
            if marked.iter().enumerate().all(|(k, &(_, v))| v == k as u32) {
                firsts = marked.len() as u32;
            } else {
                for (j, v) in marked {
                    self.code[j as usize] = T::Var(v);
                }
            }
        }
        Ok((
            f,
            CompiledClause {
                head,
                nvars: vars.next,
                firsts,
                body,
                key,
                flat,
                source: c.clone(),
            },
        ))
    }

    fn key_of(&self, t: T) -> Option<Key> {
        match t {
            T::Atom(a) => Some(Key::Atom(a)),
            T::Int(i) => Some(Key::Int(i)),
            T::Flt(x) => Some(Key::Flt(x.to_bits())),
            T::Str(f, _) => Some(Key::Fun(f)),
            T::Lis(_) => Some(Key::Lis),
            T::Var(_) | T::First(_) | T::Void | T::Text(_) => None,
        }
    }

    /// Compiles a query goal; `var_names[i]` names IR variable `i` (names
    /// starting with `_` are not reported in answers).
    pub fn prepare(&mut self, goal: &ir::Term, var_names: &[Symbol]) -> Result<Query> {
        self.prepare_goals(std::slice::from_ref(goal), var_names)
    }

    /// Compiles the conjunction of `goals` as a query (see
    /// [`Database::prepare`]); a clause body's goals, of any number.
    pub fn prepare_goals(&mut self, goals: &[ir::Term], var_names: &[Symbol]) -> Result<Query> {
        // Every query variable gets a slot so that answers can read it.
        let mut n = 0u32;
        let mut stack: Vec<&ir::Term> = goals.iter().collect();
        while let Some(t) = stack.pop() {
            match t {
                ir::Term::Var(v) => n = n.max(v + 1),
                ir::Term::Compound(_, a) => stack.extend(a.iter()),
                _ => {}
            }
        }
        n = n.max(var_names.len() as u32);
        let vars = VarMap {
            slots: (0..n).map(Some).collect(),
            next: n,
        };
        let seq = self.compile_goals(goals, &vars)?;
        let mut seen = vec![false; n as usize];
        let mut order = Vec::new();
        let mut stack: Vec<&ir::Term> = goals.iter().rev().collect();
        while let Some(t) = stack.pop() {
            match t {
                ir::Term::Var(v) if !seen[*v as usize] => {
                    seen[*v as usize] = true;
                    order.push(*v);
                }
                ir::Term::Compound(_, a) => stack.extend(a.iter().rev()),
                _ => {}
            }
        }
        let names = order
            .into_iter()
            .filter_map(|v| {
                let name = var_names
                    .get(v as usize)
                    .map(|s| self.syms.name(*s).to_string())?;
                (!name.starts_with('_')).then_some((name, v))
            })
            .collect();
        Ok(Query {
            seq,
            nvars: n,
            names,
        })
    }

    /// Emits a block of terms contiguously; returns its start.
    fn emit_block(&mut self, terms: &[ir::Term], vars: &VarMap) -> u32 {
        let start = self.code.len();
        self.code.resize(start + terms.len(), T::Void);
        let mut work: Vec<(&ir::Term, usize)> = terms
            .iter()
            .enumerate()
            .map(|(i, t)| (t, start + i))
            .collect();
        while let Some((t, slot)) = work.pop() {
            let node = match t {
                ir::Term::Var(v) => vars.node(*v),
                ir::Term::Atom(a) => T::Atom(*a),
                ir::Term::Int(i) => T::Int(*i),
                ir::Term::Float(x) => T::Flt(*x),
                ir::Term::Str(s) => {
                    self.strings.push(s.clone());
                    T::Text(self.strings.len() as u32 - 1)
                }
                ir::Term::Compound(f, args) => {
                    let at = self.code.len();
                    self.code.resize(at + args.len(), T::Void);
                    for (i, a) in args.iter().enumerate() {
                        work.push((a, at + i));
                    }
                    if *f == self.atoms.dot && args.len() == 2 {
                        T::Lis(at as u32)
                    } else {
                        let fid = self.functor(*f, args.len() as u32);
                        T::Str(fid, at as u32)
                    }
                }
            };
            self.code[slot] = node;
        }
        start as u32
    }

    /// Compiles one control construct's argument to a sequence of its own.
    /// Control constructs nest as deep as the source does (a chain of
    /// 50,000 `->` is 50,000 levels), so each level runs on a fresh stack
    /// segment on the heap when the thread's stack runs low.
    fn compile_seq(&mut self, t: &ir::Term, vars: &VarMap) -> Result<u32> {
        stacker::maybe_grow(RED_ZONE, STACK_SEGMENT, || {
            self.compile_goals(std::slice::from_ref(t), vars)
        })
    }

    /// Compiles the conjunction of `roots` (each split further at `,`/2)
    /// to one goal sequence, without recursion down the chain.
    fn compile_goals(&mut self, roots: &[ir::Term], vars: &VarMap) -> Result<u32> {
        let mut goals = Vec::new();
        let mut stack: Vec<&ir::Term> = roots.iter().rev().collect();
        while let Some(g) = stack.pop() {
            match g {
                ir::Term::Compound(f, a) if *f == self.atoms.comma && a.len() == 2 => {
                    stack.push(&a[1]);
                    stack.push(&a[0]);
                }
                _ => goals.push(self.compile_goal(g, vars)?),
            }
        }
        if goals.is_empty() {
            goals.push(Goal::True);
        }
        self.seqs.push(goals);
        Ok(self.seqs.len() as u32 - 1)
    }

    fn compile_goal(&mut self, g: &ir::Term, vars: &VarMap) -> Result<Goal> {
        let a = self.atoms;
        Ok(match g {
            ir::Term::Var(_) => Goal::CallT(self.emit_block(std::slice::from_ref(g), vars)),
            ir::Term::Atom(s) if *s == a.cut => Goal::Cut,
            ir::Term::Atom(s) if *s == a.true_ => Goal::True,
            ir::Term::Atom(s) if *s == a.fail || *s == a.false_ => Goal::Fail,
            ir::Term::Atom(s) => Goal::Call(self.functor(*s, 0), self.code.len() as u32),
            ir::Term::Compound(f, args) => {
                if *f == a.semicolon && args.len() == 2 {
                    match &args[0] {
                        ir::Term::Compound(f2, ct) if *f2 == a.arrow && ct.len() == 2 => Goal::Ite(
                            self.compile_seq(&ct[0], vars)?,
                            self.compile_seq(&ct[1], vars)?,
                            self.compile_seq(&args[1], vars)?,
                        ),
                        _ => Goal::Disj(
                            self.compile_seq(&args[0], vars)?,
                            self.compile_seq(&args[1], vars)?,
                        ),
                    }
                } else if *f == a.arrow && args.len() == 2 {
                    Goal::Ite(
                        self.compile_seq(&args[0], vars)?,
                        self.compile_seq(&args[1], vars)?,
                        self.fail_seq,
                    )
                } else if *f == a.not && args.len() == 1 {
                    Goal::Not(self.compile_seq(&args[0], vars)?)
                } else {
                    let fid = self.functor(*f, args.len() as u32);
                    let at = self.emit_block(args, vars);
                    Goal::Call(fid, at)
                }
            }
            other => {
                return Err(EngineError::Type {
                    kind: "type_error",
                    expected: "callable",
                    culprit: format!("{other:?}"),
                    goal: "clause body".into(),
                });
            }
        })
    }
}
