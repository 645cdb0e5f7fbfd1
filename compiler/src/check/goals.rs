//! Existential goals, resolved at compile time:
//! `goal: out_of_tube(C) where C: cube, in_tube(C, tube);` is the goal
//! `out_of_tube(c)` for the one cube `c` that is in the tube initially.
//!
//! The planner sees only ground goals, so the compiler resolves the
//! variables against the initial state: every variable of the goal has a
//! sort (`C: cube`), the other conditions are facts (the problem's `init:`
//! atoms and the domain's facts, tool facts included) or spatial predicates
//! (evaluated on the extents of the problem's scene, `problem p in s`, as
//! the camera would see them from above), and exactly one assignment of
//! objects meets them all. Predicates defined by rules are not evaluated
//! here: that would need the engine, which the compiler does not link.

use super::Checker;
use super::clauses::{args_of, callable};
use crate::ast::{Literal, ProblemDecl, Term, TermKind};
use crate::ir::{self, Extent, ObjectId, SortId, SpatialBody};
use crate::span::Span;
use crate::terms::TermLowerer;
use std::collections::HashMap;

/// At most this many assignments are tried.
const MAX_ASSIGNMENTS: usize = 100_000;

/// A goal variable: its name and sort.
struct GoalVar {
    name: String,
    sort: SortId,
}

impl Checker<'_> {
    /// The problem's goal with its variables replaced by the objects that
    /// meet its `where` conditions; `None` (reported) when they cannot be
    /// resolved to exactly one assignment.
    pub(super) fn resolve_goal(
        &mut self,
        p: &ProblemDecl,
        init: &[ir::Term],
        scene: Option<ir::Symbol>,
    ) -> Option<Vec<Literal>> {
        if p.goal_where.is_empty() {
            return Some(p.goal.clone());
        }
        let (vars, conds) = self.goal_vars(p)?;
        let facts = self.initial_facts(init);
        let extents = scene.map(|s| self.scene_extents(s));
        for c in &conds {
            self.condition_evaluable(c, extents.is_some())?;
        }
        let this = self.domain.problems.len();
        let choices: Vec<Vec<ObjectId>> =
            vars.iter().map(|v| self.objects_of(v.sort, this)).collect();
        let total = choices
            .iter()
            .map(Vec::len)
            .try_fold(1usize, |a, n| a.checked_mul(n));
        let where_span = p.goal_where[0]
            .span
            .to(p.goal_where[p.goal_where.len() - 1].span);
        if total.is_none_or(|t| t > MAX_ASSIGNMENTS) {
            self.err(
                "E0617",
                where_span,
                format!("too many objects to try: more than {MAX_ASSIGNMENTS} assignments"),
            );
            return None;
        }
        let mut found: Vec<Vec<ObjectId>> = vec![];
        let mut pick = vec![0usize; vars.len()];
        'all: loop {
            let assignment: Vec<ObjectId> = pick.iter().zip(&choices).map(|(i, c)| c[*i]).collect();
            if choices.iter().all(|c| !c.is_empty()) {
                let subst = self.substitution(&vars, &assignment);
                if conds
                    .iter()
                    .all(|c| self.condition_holds(c, &subst, &facts, extents.as_ref()))
                {
                    found.push(assignment);
                    if found.len() > 1 {
                        break 'all;
                    }
                }
            }
            // the next assignment, odometer-wise
            for k in (0..pick.len()).rev() {
                pick[k] += 1;
                if pick[k] < choices[k].len() {
                    continue 'all;
                }
                pick[k] = 0;
            }
            break;
        }
        match found.as_slice() {
            [one] => {
                let subst = self.substitution(&vars, one);
                Some(
                    p.goal
                        .iter()
                        .map(|l| Literal {
                            term: substitute(&l.term, &subst),
                            ..l.clone()
                        })
                        .collect(),
                )
            }
            [] => {
                self.err(
                    "E0617",
                    where_span,
                    "no objects meet these conditions in the initial state",
                )
                .help = Some("the conditions are read against `init:`, the domain's facts and the scene's extents".into());
                None
            }
            [a, b, ..] => {
                let show = |cx: &Self, o: &[ObjectId]| -> String {
                    vars.iter()
                        .zip(o)
                        .map(|(v, o)| format!("{} = {}", v.name, cx.goal_object_name(*o)))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let (sa, sb) = (show(self, a), show(self, b));
                self.err(
                    "E0617",
                    where_span,
                    format!("more than one choice meets these conditions: `{sa}` and `{sb}`"),
                )
                .help = Some("add a condition that singles one out".into());
                None
            }
        }
    }

    /// The typed variables (`V: sort`) and the other conditions of `where`;
    /// every variable of the goal and the conditions must be typed.
    fn goal_vars(&mut self, p: &ProblemDecl) -> Option<(Vec<GoalVar>, Vec<Literal>)> {
        let mut vars: Vec<GoalVar> = vec![];
        let mut conds = vec![];
        let before = self.error_count();
        for l in &p.goal_where {
            if let TermKind::Compound { functor, args } = &l.term.kind
                && functor == ":"
                && !l.negated
                && let [v, s] = args.as_slice()
                && let (TermKind::Var(name), TermKind::Atom(sort)) = (&v.kind, &s.kind)
            {
                let ident = crate::ast::Ident {
                    name: sort.clone(),
                    span: s.span,
                };
                if let Some(sort) = self.sort(&ident) {
                    vars.push(GoalVar {
                        name: name.clone(),
                        sort,
                    });
                }
                continue;
            }
            conds.push(l.clone());
        }
        let mut seen: Vec<(String, Span)> = vec![];
        for t in p.goal.iter().chain(&conds).map(|l| &l.term) {
            collect_vars(t, &mut seen);
        }
        for (v, span) in seen {
            if !vars.iter().any(|g| g.name == v) {
                self.err(
                    "E0616",
                    span,
                    format!("the goal variable `{v}` has no sort"),
                )
                .help = Some(format!("give it one in `where`: `where {v}: SORT, …`"));
            }
        }
        (self.error_count() == before).then_some((vars, conds))
    }

    /// Can the condition be evaluated at compile time? Reports why not.
    fn condition_evaluable(&mut self, c: &Literal, has_scene: bool) -> Option<()> {
        let Some((name, arity)) = callable(&c.term) else {
            self.err(
                "E0616",
                c.span,
                "a condition is an atom of a declared predicate",
            );
            return None;
        };
        let Some(pred) = self.pred_id(name, arity) else {
            self.err(
                "E0616",
                c.term.span,
                format!("`{name}/{arity}` is not a declared predicate"),
            );
            return None;
        };
        let kind = self.domain.pred(pred).kind;
        let by_rules =
            self.domain.clauses.iter().any(|cl| {
                cl.head.key() == Some((self.domain.pred(pred).name, arity)) && !cl.is_fact()
            });
        if kind == ir::PredKind::Spatial && !has_scene {
            self.err(
                "E0616",
                c.term.span,
                format!("`{name}` is spatial: the problem needs a scene to evaluate it in"),
            )
            .help = Some("name the scene: `problem NAME in SCENE { … }`".into());
            return None;
        }
        if by_rules {
            self.err(
                "E0616",
                c.term.span,
                format!("`{name}/{arity}` is defined by rules, which the compiler does not run"),
            )
            .help = Some(
                "a condition is a fact of `init:`, a fact of the domain or a spatial predicate"
                    .into(),
            );
            return None;
        }
        Some(())
    }

    /// The ground atoms true initially: the problem's `init:` and the
    /// domain's facts.
    fn initial_facts(&self, init: &[ir::Term]) -> Vec<ir::Term> {
        let facts = self
            .domain
            .clauses
            .iter()
            .filter(|c| c.is_fact())
            .map(|c| c.head.clone());
        init.iter().cloned().chain(facts).collect()
    }

    /// Each placed object's extent in the table plane (the box around its
    /// solids, as seen from above); a tool's parts by their own objects.
    fn scene_extents(&self, scene: ir::Symbol) -> HashMap<ir::Symbol, Extent> {
        let mut out: HashMap<ir::Symbol, Extent> = HashMap::new();
        let Some(sc) = self.domain.scenes.iter().find(|s| s.name == scene) else {
            return out;
        };
        let solids = self.domain.solids(sc);
        let mut nth: HashMap<usize, usize> = HashMap::new();
        for s in &solids {
            let placed = &sc.placements[s.placement];
            let k = nth.entry(s.placement).or_insert(0);
            let part = self
                .domain
                .tools
                .iter()
                .find(|t| t.name == placed.object)
                .and_then(|t| t.parts.get(*k))
                .map(|p| p.object);
            *k += 1;
            let e = bounding(&s.corners());
            for obj in std::iter::once(placed.object).chain(part) {
                let cur = out.entry(obj).or_insert(e);
                *cur = union(cur, &e);
            }
        }
        out
    }

    /// The objects of a sort this problem may use.
    fn objects_of(&self, sort: SortId, this: usize) -> Vec<ObjectId> {
        (0..self.domain.objects.len() as u32)
            .map(ObjectId)
            .filter(|o| self.subsort(self.domain.objects[o.0 as usize].sort, sort))
            .filter(|o| self.problem_may_use(*o, this))
            .collect()
    }

    fn goal_object_name(&self, o: ObjectId) -> String {
        self.domain
            .name(self.domain.objects[o.0 as usize].name)
            .to_string()
    }

    fn substitution(&self, vars: &[GoalVar], objs: &[ObjectId]) -> HashMap<String, String> {
        vars.iter()
            .zip(objs)
            .map(|(v, o)| (v.name.clone(), self.goal_object_name(*o)))
            .collect()
    }

    /// Does a condition hold for this assignment?
    fn condition_holds(
        &mut self,
        c: &Literal,
        subst: &HashMap<String, String>,
        facts: &[ir::Term],
        extents: Option<&HashMap<ir::Symbol, Extent>>,
    ) -> bool {
        let ground = substitute(&c.term, subst);
        let holds = match self.spatial_def(&ground) {
            Some(i) => extents.is_some_and(|e| self.spatial_holds(i, &ground, e)),
            None => {
                let atom = TermLowerer::new(&mut self.domain.symbols).lower(&ground);
                facts.contains(&atom)
            }
        };
        holds != c.negated
    }

    /// The index of the spatial definition of a ground atom's predicate.
    fn spatial_def(&self, t: &Term) -> Option<usize> {
        let (name, arity) = callable(t)?;
        let pred = self.pred_id(name, arity)?;
        self.domain.spatial.iter().position(|d| d.pred == pred)
    }

    fn spatial_holds(&self, i: usize, t: &Term, extents: &HashMap<ir::Symbol, Extent>) -> bool {
        let def = &self.domain.spatial[i];
        let names: Vec<Option<ir::Symbol>> = args_of(t)
            .iter()
            .map(|a| match &a.kind {
                TermKind::Atom(n) => self.domain.symbols.get(n),
                _ => None,
            })
            .collect();
        let params: Vec<Option<&Extent>> = names
            .iter()
            .map(|n| n.and_then(|n| extents.get(&n)))
            .collect();
        match &def.body {
            SpatialBody::All(cs) => ir::holds(cs, &params),
            SpatialBody::Cases { param, cases } => {
                let value = names.get(*param as usize).copied().flatten();
                cases
                    .iter()
                    .find(|(v, _)| Some(*v) == value)
                    .is_some_and(|(_, cs)| ir::holds(cs, &params))
            }
        }
    }
}

/// The variables of a term, each once, in order.
fn collect_vars(t: &Term, out: &mut Vec<(String, Span)>) {
    crate::terms::with_stack(|| match &t.kind {
        TermKind::Var(v) if !out.iter().any(|(n, _)| n == v) => out.push((v.clone(), t.span)),
        TermKind::Compound { args, .. } => args.iter().for_each(|a| collect_vars(a, out)),
        TermKind::List { items, tail } => {
            items.iter().for_each(|a| collect_vars(a, out));
            if let Some(t) = tail {
                collect_vars(t, out);
            }
        }
        _ => {}
    })
}

/// The term with its variables replaced by object atoms.
fn substitute(t: &Term, subst: &HashMap<String, String>) -> Term {
    crate::terms::with_stack(|| {
        let kind = match &t.kind {
            TermKind::Var(v) => match subst.get(v) {
                Some(o) => TermKind::Atom(o.clone()),
                None => t.kind.clone(),
            },
            TermKind::Compound { functor, args } => TermKind::Compound {
                functor: functor.clone(),
                args: args.iter().map(|a| substitute(a, subst)).collect(),
            },
            TermKind::List { items, tail } => TermKind::List {
                items: items.iter().map(|a| substitute(a, subst)).collect(),
                tail: tail.as_ref().map(|t| Box::new(substitute(t, subst))),
            },
            k => k.clone(),
        };
        Term { kind, span: t.span }
    })
}

/// The axis-aligned box around points of the table plane.
fn bounding(points: &[[f64; 2]]) -> Extent {
    let mut e = Extent {
        xmin: f64::INFINITY,
        ymin: f64::INFINITY,
        xmax: f64::NEG_INFINITY,
        ymax: f64::NEG_INFINITY,
    };
    for p in points {
        e.xmin = e.xmin.min(p[0]);
        e.ymin = e.ymin.min(p[1]);
        e.xmax = e.xmax.max(p[0]);
        e.ymax = e.ymax.max(p[1]);
    }
    e
}

fn union(a: &Extent, b: &Extent) -> Extent {
    Extent {
        xmin: a.xmin.min(b.xmin),
        ymin: a.ymin.min(b.ymin),
        xmax: a.xmax.max(b.xmax),
        ymax: a.ymax.max(b.ymax),
    }
}
