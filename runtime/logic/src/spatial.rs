//! Spatial predicates evaluated on a primitive state.
//!
//! A spatial literal is true when the linear constraints of its
//! [`ir::SpatialDef`] hold for the extents of its object arguments in the
//! state given with the query. With an enumerated-case definition the case
//! argument selects the constraints; when it is unbound the cases are tried
//! in their declared order. Unbound object arguments range over the objects
//! of the state, in the state's order. Every combination that satisfies the
//! constraints is an answer, in that order.

use crate::error::{EngineError, Result};
use crate::machine::Machine;
use crate::term::Cell;
use faber_compiler::ir::{self, Constraint, Extent, SpatialBody, Symbol, holds};

/// A primitive state prepared for lookups: `(object, extent)` in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateIndex {
    pub(crate) objs: Vec<(Symbol, Extent)>,
}

impl StateIndex {
    /// From an IR state.
    pub fn new(state: &ir::State) -> StateIndex {
        StateIndex {
            objs: state.extents.clone(),
        }
    }

    /// From `(object, extent)` pairs.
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
                Cell::Atom(s) => choices.push(Some(vec![s])),
                Cell::Ref(_) => {
                    if let (true, SpatialBody::Cases { cases, .. }) = (is_case, &sp.def.body) {
                        choices.push(Some(cases.iter().map(|(v, _)| *v).collect()));
                    } else {
                        choices.push(Some(state.objects().collect()));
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
