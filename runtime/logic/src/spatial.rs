//! Spatial predicates evaluated on a primitive state.
//!
//! A spatial literal is true when the linear constraints of its
//! [`ir::SpatialDef`] hold for the extents of its object arguments in the
//! state given with the query. With an enumerated-case definition the case
//! argument selects the constraints; when it is unbound the cases are tried
//! in their declared order. Unbound object arguments range over the objects
//! of the state, in the state's order. Every combination that satisfies the
//! constraints is an answer, in that order.
//!
//! Sorts hold at run time as they do in the checker: a database loaded from
//! a domain knows each object's sort ([`ObjectSorts`]), so an unbound object
//! argument ranges only over the state's objects of its parameter's sort,
//! and a bound one of another sort fails (`in_tube(cube, bench)` is false
//! when `bench` is a `table`). A database with no domain (a `.pl` program)
//! knows no sorts and tries every object.

use crate::db::Database;
use crate::error::{EngineError, Result};
use crate::machine::Machine;
use crate::term::Cell;
use faber_compiler::ir::{self, Constraint, Extent, SortId, SpatialBody, Symbol, holds};

/// The sort of each object of a domain and the sort lattice: what the
/// engine needs to keep spatial literals to objects of their parameters'
/// sorts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ObjectSorts {
    /// The sort of each object, by symbol number.
    of: Vec<Option<SortId>>,
    /// `below[sub][sup]`: `sub` is `sup` or lies below it.
    below: Vec<Vec<bool>>,
    /// `any`: every value fits it.
    any: Option<SortId>,
    /// `object`: the sort of an object the domain does not declare (one a
    /// simulator reports, say), which fits only parameters that take any
    /// object.
    object: Option<SortId>,
}

impl ObjectSorts {
    /// The objects of a domain (tools' parts among them) with their sorts,
    /// and its lattice. Symbols are the domain's, which are the database's
    /// when it was loaded from the domain.
    pub fn of_domain(d: &ir::Domain) -> ObjectSorts {
        let mut of = Vec::new();
        for o in &d.objects {
            let i = o.name.0 as usize;
            if of.len() <= i {
                of.resize(i + 1, None);
            }
            of[i] = Some(o.sort);
        }
        ObjectSorts {
            of,
            below: d.subsort_matrix(),
            any: d.sort_named("any"),
            object: d.sort_named("object"),
        }
    }

    /// The declared sort of an object, if it has one.
    pub fn sort_of(&self, o: Symbol) -> Option<SortId> {
        self.of.get(o.0 as usize).copied().flatten()
    }

    /// True when `o` may stand for a parameter of sort `s`: its sort (or,
    /// undeclared, `object`) is `s` or lies below it.
    pub fn fits(&self, o: Symbol, s: SortId) -> bool {
        if Some(s) == self.any {
            return true;
        }
        let Some(sort) = self.sort_of(o).or(self.object) else {
            return false;
        };
        self.below
            .get(sort.0 as usize)
            .and_then(|row| row.get(s.0 as usize))
            .copied()
            .unwrap_or(false)
    }
}

/// A primitive state prepared for lookups: `(object, extent)` in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateIndex {
    pub(crate) objs: Vec<(Symbol, Extent)>,
}

impl StateIndex {
    /// From an IR state whose symbols are the database's (a state of the
    /// domain the database was loaded from).
    pub fn new(state: &ir::State) -> StateIndex {
        StateIndex {
            objs: state.extents.clone(),
        }
    }

    /// From objects named in words: each name is interned in the database's
    /// table, which is the table of every query on it (a state compiled
    /// elsewhere, a simulator's objects, come in this way).
    pub fn from_named<'n>(
        db: &mut Database,
        extents: impl IntoIterator<Item = (&'n str, Extent)>,
    ) -> StateIndex {
        StateIndex::from_extents(
            extents
                .into_iter()
                .map(|(name, e)| (db.intern(name), e))
                .collect::<Vec<_>>(),
        )
    }

    /// An IR state whose symbols belong to `names` (the table of the
    /// compile that made it, not the database's), re-interned by name in the
    /// database's table. A symbol `names` did not hand out is an error here,
    /// at the boundary, rather than an object named `?`.
    pub fn from_state(
        db: &mut Database,
        state: &ir::State,
        names: &ir::Interner,
    ) -> std::result::Result<StateIndex, ForeignSymbol> {
        let named = state
            .extents
            .iter()
            .map(|&(o, e)| names.try_name(o).map(|n| (n, e)).ok_or(ForeignSymbol(o)))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        Ok(StateIndex::from_named(db, named))
    }

    /// From `(object, extent)` pairs whose symbols are the database's.
    pub fn from_extents(extents: impl IntoIterator<Item = (Symbol, Extent)>) -> StateIndex {
        StateIndex {
            objs: extents.into_iter().collect(),
        }
    }

    /// The extent of an object.
    pub fn get(&self, s: Symbol) -> Option<&Extent> {
        self.objs.iter().find(|(o, _)| *o == s).map(|(_, e)| e)
    }

    /// The objects in order.
    pub fn objects(&self) -> impl Iterator<Item = Symbol> + '_ {
        self.objs.iter().map(|(o, _)| *o)
    }
}

/// A symbol that does not belong to the table it was read with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ForeignSymbol(pub Symbol);

impl std::fmt::Display for ForeignSymbol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "symbol {} is not from the state's symbol table",
            self.0.0
        )
    }
}

impl std::error::Error for ForeignSymbol {}

/// A spatial definition registered in the database.
#[derive(Debug, Clone)]
pub(crate) struct Spatial {
    pub def: ir::SpatialDef,
    /// Which parameters denote objects (appear in some constraint).
    pub object_param: Vec<bool>,
}

impl Spatial {
    pub fn new(def: ir::SpatialDef, arity: usize) -> Spatial {
        let mut object_param = vec![false; arity];
        let mut mark = |cs: &[Constraint]| {
            for c in cs {
                for &(_, p, _) in &c.expr.terms {
                    if let Some(b) = object_param.get_mut(p as usize) {
                        *b = true;
                    }
                }
            }
        };
        match &def.body {
            SpatialBody::All(cs) => mark(cs),
            SpatialBody::Cases { cases, .. } => {
                for (_, cs) in cases {
                    mark(cs);
                }
            }
        }
        Spatial { def, object_param }
    }
}

impl Machine<'_> {
    pub(crate) fn call_spatial(&mut self, i: u32, f: u32, after: u32) -> Result<()> {
        let db = self.db;
        let sp = &db.spatial[i as usize];
        let Some(state) = self.state.take() else {
            return Err(EngineError::NoState {
                indicator: db.indicator(f),
            });
        };
        let args: Vec<Cell> = self.args.iter().map(|&c| self.deref(c)).collect();
        let n = args.len();
        // with the domain's sorts: does object `o` fit parameter `p`?
        let fits = |p: usize, o: Symbol| match (&db.sorts, sp.def.params.get(p)) {
            (Some(sorts), Some(&s)) => sorts.fits(o, s),
            _ => true,
        };
        let case_param = match &sp.def.body {
            SpatialBody::Cases { param, .. } => Some(*param as usize),
            SpatialBody::All(_) => None,
        };
        // candidate values per parameter: None = leave the argument alone
        let mut choices: Vec<Option<Vec<Symbol>>> = Vec::with_capacity(n);
        let mut dead = false;
        for (p, &a) in args.iter().enumerate() {
            let is_case = case_param == Some(p);
            if !is_case && !sp.object_param[p] {
                choices.push(None);
                continue;
            }
            match a {
                Cell::Atom(s) if is_case || fits(p, s) => choices.push(Some(vec![s])),
                Cell::Ref(_) => {
                    if let (true, SpatialBody::Cases { cases, .. }) = (is_case, &sp.def.body) {
                        choices.push(Some(cases.iter().map(|(v, _)| *v).collect()));
                    } else {
                        choices.push(Some(state.objects().filter(|&o| fits(p, o)).collect()));
                    }
                }
                _ => {
                    dead = true;
                    choices.push(Some(Vec::new()));
                }
            }
        }
        let mut alts = Vec::new();
        if !dead
            && choices
                .iter()
                .all(|c| c.as_ref().is_none_or(|v| !v.is_empty()))
        {
            let mut pos = vec![0usize; n];
            'outer: loop {
                let pick = |p: usize| choices[p].as_ref().map(|v| v[pos[p]]);
                let extents: Vec<Option<&Extent>> = (0..n)
                    .map(|p| {
                        if sp.object_param[p] {
                            pick(p).and_then(|s| state.get(s))
                        } else {
                            None
                        }
                    })
                    .collect();
                let constraints: Option<&[Constraint]> = match &sp.def.body {
                    SpatialBody::All(cs) => Some(cs),
                    SpatialBody::Cases { param, cases } => pick(*param as usize)
                        .and_then(|v| cases.iter().find(|(c, _)| *c == v))
                        .map(|(_, cs)| cs.as_slice()),
                };
                let objects_known = (0..n).all(|p| !sp.object_param[p] || extents[p].is_some());
                if let Some(cs) = constraints
                    && objects_known
                    && holds(cs, &extents)
                {
                    alts.push(
                        (0..n)
                            .map(|p| pick(p).map_or(args[p], Cell::Atom))
                            .collect::<Vec<Cell>>(),
                    );
                }
                // odometer, last parameter fastest
                let mut p = n;
                loop {
                    if p == 0 {
                        break 'outer;
                    }
                    p -= 1;
                    if let Some(v) = &choices[p] {
                        pos[p] += 1;
                        if pos[p] < v.len() {
                            break;
                        }
                        pos[p] = 0;
                    }
                }
            }
        }
        self.state = Some(state);
        let targets = args;
        self.alternatives(targets, alts, after);
        Ok(())
    }
}
