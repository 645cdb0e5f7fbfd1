//! The initial hypothesis by explanation-based learning (the paper's §4.1,
//! after Brown & Sammut 2012), and the "bottom clause" of any example.
//!
//! A teacher shows the robot a ground action (`position_tool(hook_n3,
//! hook_n3_handle, cube)`) and the state observed once its effect held. The
//! effect that is the concept (`tool_pose(h, b)` in the action's `add:`),
//! grounded with the action's arguments, is the example
//! (`tool_pose(hook_n3_handle, cube)`). Its explanation is what was true of
//! the objects it is about:
//!
//! 1. **Roles.** The objects of the example (the handle, the cube) and the
//!    other parts of each tool one of them is a part of (the hook). Each
//!    gets one variable, named after its part (`Handle`, `Hook`) or its sort
//!    (`Cube`).
//! 2. **Structure.** The structural facts of the domain about role objects
//!    only: the facts the compiler derives from the tool's definition
//!    (`attached`, `attached_side`, `attached_end`, `attached_angle`,
//!    `num_attachment`, `narrower`, …). Left out: facts about the tool as a
//!    whole (`part_of`, `handle_of` name the tool object, not a part),
//!    measurements (a float argument, as in `attached_at`: a number, not an
//!    enumerated value) and zero counts (`num_attachment(Hook, 0)`: the
//!    description lists the attachments a part has, not those it lacks).
//! 3. **Context.** An object of the state that is not a role but contains
//!    one is a context object (the tube): a *containment* predicate is a
//!    spatial predicate of two objects, with no enumerated argument, whose
//!    second parameter is of a specific kind (`in_tube(o: object, t:
//!    tube)`). Context objects get variables too (`Tube`).
//! 4. **Spatial literals.** Through the logic engine, in the observed state,
//!    with each enumerated argument tried over its sort's values:
//!    * each spatial predicate whose second parameter is of that specific
//!      kind, of each role object a context object contains (`in_tube`,
//!      `in_tube_side`, `in_tube_end` of the cube and the hook in the tube);
//!    * each *contact* predicate (one whose every case has an `~=`
//!      constraint: `touching`) of two role objects, stated once, from the
//!      earlier role (the tool's parts come before the object acted on: so
//!      `touching(Hook, Box, back)`, not its converse `touching(Box, Hook,
//!      front)`), and never between parts of one tool (fixed by its
//!      structure, which the structural facts already say).
//!
//! Relations that are not contact or containment (`behind`, `left_of`, …)
//! are not part of the explanation: they hold of most pairs of objects in
//! a scene, and in the teacher's state they hold only at their boundary.
//! This bias is what makes the paper's 14-literal initial hs; it is a
//! language bias of the learner (as mode declarations are in Progol), not a
//! fact of the domain.
//!
//! hs is that clause; hg is `true` with the same head.

use crate::{Background, clause};
use faber_ir::ir::{
    Clause, Demo, Domain, Example, Hypothesis, Label, LearnTask, Medium, PredKind, Rel, SortId,
    SpatialBody, State, Symbol, Term,
};
use faber_ir::span::Span;
use std::fmt;

/// Why no hypothesis could be made.
#[derive(Debug, Clone, PartialEq)]
pub enum LearnError {
    /// The learning task names a demonstration the domain does not have.
    DemoMissing {
        /// The name it gives.
        demo: String,
        /// The learning task.
        span: Option<Span>,
    },
    /// The demonstration's action is not an action of the domain (or not
    /// a ground action term).
    UnknownAction {
        /// The action as written.
        action: String,
        /// The demonstration.
        span: Option<Span>,
    },
    /// The concept is not among the effects (`add:`) of the demonstrated
    /// action.
    ConceptNotAnEffect {
        /// The concept.
        concept: String,
        /// The action's name.
        action: String,
        /// The demonstration.
        span: Option<Span>,
    },
    /// The example is not an atom of object constants.
    BadExample {
        /// What is wrong.
        message: String,
    },
    /// The logic engine failed (a limit, or a clause it cannot run).
    Engine {
        /// The engine's message.
        message: String,
    },
}

impl LearnError {
    /// An engine error, as a learner error.
    pub fn engine(e: impl fmt::Display) -> LearnError {
        LearnError::Engine {
            message: e.to_string(),
        }
    }

    /// Where the problem lies in the source, when known.
    pub fn span(&self) -> Option<Span> {
        match self {
            LearnError::DemoMissing { span, .. }
            | LearnError::UnknownAction { span, .. }
            | LearnError::ConceptNotAnEffect { span, .. } => *span,
            LearnError::BadExample { .. } | LearnError::Engine { .. } => None,
        }
    }
}

impl fmt::Display for LearnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LearnError::DemoMissing { demo, .. } => {
                write!(
                    f,
                    "the learning task's demonstration `{demo}` is not defined"
                )
            }
            LearnError::UnknownAction { action, .. } => {
                write!(
                    f,
                    "the demonstrated action `{action}` is not an action of the domain"
                )
            }
            LearnError::ConceptNotAnEffect {
                concept, action, ..
            } => write!(
                f,
                "the concept `{concept}` is not an effect of the demonstrated action `{action}`"
            ),
            LearnError::BadExample { message } => write!(f, "bad example: {message}"),
            LearnError::Engine { message } => write!(f, "the logic engine failed: {message}"),
        }
    }
}

impl std::error::Error for LearnError {}

/// The initial hypothesis of a learning task: its demonstration found by
/// name, then [`initial`].
pub fn initial_for_task(bg: &mut Background, task: &LearnTask) -> Result<Hypothesis, LearnError> {
    let d = bg.domain();
    let demo = d
        .demos
        .iter()
        .find(|x| x.name == task.demo)
        .cloned()
        .ok_or_else(|| LearnError::DemoMissing {
            demo: d.symbols.try_name(task.demo).unwrap_or("?").to_string(),
            span: task.span,
        })?;
    let concept = d
        .predicates
        .get(task.concept.0 as usize)
        .map(|p| p.name)
        .ok_or_else(|| LearnError::BadExample {
            message: "the task's concept is not a predicate of the domain".into(),
        })?;
    initial(bg, &demo, concept)
}

/// The ground example a demonstration shows: the action's `add:` effect
/// whose predicate is `concept`, with the action's arguments for its
/// parameters.
pub fn demo_example(domain: &Domain, demo: &Demo, concept: Symbol) -> Result<Term, LearnError> {
    let name = |s: Symbol| domain.symbols.try_name(s).unwrap_or("?").to_string();
    let (f, args) = match &demo.action {
        Term::Compound(f, a) => (*f, a.as_slice()),
        Term::Atom(f) => (*f, &[][..]),
        _ => {
            return Err(LearnError::UnknownAction {
                action: "?".into(),
                span: demo.span,
            });
        }
    };
    let schema = domain
        .actions
        .iter()
        .find(|a| a.name == f && a.params.len() == args.len())
        .ok_or_else(|| LearnError::UnknownAction {
            action: name(f),
            span: demo.span,
        })?;
    let effect = schema
        .add
        .iter()
        .find(|e| e.key().is_some_and(|(g, _)| g == concept))
        .ok_or_else(|| LearnError::ConceptNotAnEffect {
            concept: name(concept),
            action: name(f),
            span: demo.span,
        })?;
    let mut bad = false;
    let atom = clause::map_vars(effect, &mut |v| match args.get(v as usize) {
        Some(t) => t.clone(),
        None => {
            bad = true;
            Term::Var(v)
        }
    });
    if bad {
        return Err(LearnError::UnknownAction {
            action: name(f),
            span: demo.span,
        });
    }
    Ok(atom)
}

/// The initial hypothesis from a demonstration: hs the demonstration's
/// bottom clause ([`saturate`]), hg `true` with the same head, and the
/// demonstration as example 1 (positive, in the real world: the teacher's).
pub fn initial(
    bg: &mut Background,
    demo: &Demo,
    concept: Symbol,
) -> Result<Hypothesis, LearnError> {
    let atom = demo_example(bg.domain(), demo, concept)?;
    let hs = saturate(bg, &atom, &demo.state)?;
    let hg = clause::canonical(
        bg,
        &Clause {
            head: hs.head.clone(),
            body: Vec::new(),
            var_names: hs.var_names.clone(),
            span: None,
        },
    );
    Ok(Hypothesis {
        concept,
        hg,
        hs,
        examples: vec![Example {
            label: Label::Positive,
            trial: 1,
            medium: Medium::Real,
            atom,
            state: demo.state.clone(),
            place: None,
            tools: vec![],
            success: None,
            unexplained: None,
        }],
        span: demo.span,
    })
}

/// One object of the explanation with its variable.
struct Role {
    object: Symbol,
    var: u32,
    /// The tool it is a part of, if any.
    tool: Option<Symbol>,
}

/// The bottom clause of a ground example in a state: the head with one
/// variable per object, the structural facts of the role objects and the
/// spatial literals true of them in the state (see the module docs), with
/// the same variables. Enumerated values and numbers stay constants.
pub fn saturate(bg: &mut Background, atom: &Term, state: &State) -> Result<Clause, LearnError> {
    let Term::Compound(concept, args) = atom else {
        return Err(LearnError::BadExample {
            message: "the example is not a compound atom".into(),
        });
    };
    let (roles, mut names) = roles_of(bg, args);
    let d = bg.domain();
    let var_of = |roles: &[Role], o: Symbol| roles.iter().find(|r| r.object == o).map(|r| r.var);
    let head = Term::Compound(
        *concept,
        args.iter()
            .map(|a| match a {
                Term::Atom(o) => var_of(&roles, *o).map_or(a.clone(), Term::Var),
                t => t.clone(),
            })
            .collect(),
    );
    // Structural facts about role objects only.
    let mut lits = structural_literals(bg, &roles);
    let Spatial {
        containment,
        context: context_preds,
        contact,
    } = Spatial::of(d);
    let in_state = |o: Symbol| state.extents.iter().any(|(x, _)| *x == o);
    let fits = |o: Symbol, s: SortId| {
        d.objects
            .iter()
            .find(|x| x.name == o)
            .is_some_and(|x| d.is_subsort(x.sort, s))
    };
    let role_objs: Vec<(Symbol, u32, Option<Symbol>)> = roles
        .iter()
        .map(|r| (r.object, r.var, r.tool))
        .filter(|(o, _, _)| in_state(*o))
        .collect();
    // Context objects: the non-role objects of the state that contain a role.
    let mut contained: Vec<(Symbol, Symbol)> = Vec::new(); // (role, context)
    let candidates: Vec<Symbol> = state
        .extents
        .iter()
        .map(|(o, _)| *o)
        .filter(|o| var_of(&roles, *o).is_none())
        .collect();
    let mut queries: Vec<(Term, Term)> = Vec::new(); // (ground atom, its context object)
    let mut context: Vec<Symbol> = Vec::new();
    for (p, sorts) in &containment {
        for &(r, _, _) in &role_objs {
            for &c in &candidates {
                if !fits(c, sorts[1]) {
                    continue;
                }
                let g = Term::Compound(*p, vec![Term::Atom(r), Term::Atom(c)]);
                queries.push((g, Term::Atom(c)));
            }
        }
    }
    for (g, c) in queries {
        if bg.holds(&g, Some(state))? {
            let (Term::Compound(_, a), Term::Atom(c)) = (&g, c) else {
                continue;
            };
            if let Term::Atom(r) = a[0] {
                contained.push((r, c));
            }
            if !context.contains(&c) {
                context.push(c);
            }
        }
    }
    // Variables for context objects.
    let d = bg.domain();
    let mut ctx_vars: Vec<(Symbol, u32)> = Vec::new();
    for &c in &context {
        let base = d
            .objects
            .iter()
            .find(|x| x.name == c)
            .map_or("X".to_string(), |x| {
                d.symbols.name(d.sort(x.sort).name).to_string()
            });
        let name = bg.var_name(&base, &names);
        names.push(name);
        ctx_vars.push((c, (roles.len() + ctx_vars.len()) as u32));
    }
    let var_any = |o: Symbol| {
        var_of(&roles, o).or_else(|| ctx_vars.iter().find(|(c, _)| *c == o).map(|(_, v)| *v))
    };
    // Candidate spatial literals, ground, with their enumerated arguments
    // over their values.
    let mut ground: Vec<Term> = Vec::new();
    for (p, sorts) in &context_preds {
        for &(r, c) in &contained {
            expand(d, *p, sorts, [r, c], &mut ground);
        }
    }
    for (p, sorts) in &contact {
        for (i, &(x, _, tx)) in role_objs.iter().enumerate() {
            for &(y, _, ty) in &role_objs[i + 1..] {
                if tx.is_some() && tx == ty {
                    continue;
                }
                expand(d, *p, sorts, [x, y], &mut ground);
            }
        }
    }
    for g in ground {
        if bg.holds(&g, Some(state))? {
            lits.push(replace_objects(&g, &var_any));
        }
    }
    let c = Clause {
        head,
        body: clause::body(bg, &lits),
        var_names: names,
        span: None,
    };
    Ok(clause::canonical(bg, &c))
}

/// The role objects of an example's arguments (each object, and every
/// part of a tool one is a part of), each with its variable, and the
/// variables' names.
fn roles_of(bg: &Background, args: &[Term]) -> (Vec<Role>, Vec<Symbol>) {
    let d = bg.domain();
    let mut roles: Vec<Role> = Vec::new();
    let mut names: Vec<Symbol> = Vec::new();
    let tool_of = |o: Symbol| {
        d.tools
            .iter()
            .find(|t| t.parts.iter().any(|p| p.object == o))
    };
    let add_role = |roles: &mut Vec<Role>, names: &mut Vec<Symbol>, o: Symbol| {
        if roles.iter().any(|r| r.object == o) {
            return;
        }
        let tool = tool_of(o);
        let base = match tool.and_then(|t| t.parts.iter().find(|p| p.object == o)) {
            Some(p) => d.symbols.name(p.name).to_string(),
            None => d
                .objects
                .iter()
                .find(|x| x.name == o)
                .map_or("X".to_string(), |x| {
                    d.symbols.name(d.sort(x.sort).name).to_string()
                }),
        };
        let name = bg.var_name(&base, names);
        names.push(name);
        roles.push(Role {
            object: o,
            var: roles.len() as u32,
            tool: tool.map(|t| t.name),
        });
    };
    let is_object = |o: Symbol| d.objects.iter().any(|x| x.name == o);
    for a in args {
        // objects get variables; enumerated values and numbers stay
        let Term::Atom(o) = a else { continue };
        if !is_object(*o) {
            continue;
        }
        add_role(&mut roles, &mut names, *o);
        if let Some(t) = tool_of(*o) {
            for p in &t.parts {
                add_role(&mut roles, &mut names, p.object);
            }
        }
    }
    (roles, names)
}

/// The structural facts about the role objects, with the roles'
/// variables (enumerated values and non-zero numbers kept).
fn structural_literals(bg: &Background, roles: &[Role]) -> Vec<Term> {
    let d = bg.domain();
    let var_of = |o: Symbol| roles.iter().find(|r| r.object == o).map(|r| r.var);
    let enum_value = |s: Symbol| {
        d.sorts
            .iter()
            .any(|x| x.values.as_ref().is_some_and(|v| v.contains(&s)))
    };
    let mut lits: Vec<Term> = Vec::new();
    for c in &d.clauses {
        if !c.is_fact() || bg.kind(&c.head) != Some(PredKind::Structural) {
            continue;
        }
        let Term::Compound(p, fargs) = &c.head else {
            continue;
        };
        let mut any_role = false;
        let mut out = Vec::with_capacity(fargs.len());
        let mut keep = true;
        for a in fargs {
            let role = match a {
                Term::Atom(o) => var_of(*o),
                _ => None,
            };
            match a {
                _ if role.is_some() => {
                    any_role = true;
                    out.extend(role.map(Term::Var));
                }
                Term::Atom(o) if enum_value(*o) => out.push(a.clone()),
                Term::Int(n) if *n != 0 => out.push(a.clone()),
                _ => keep = false,
            }
        }
        if keep && any_role {
            lits.push(Term::Compound(*p, out));
        }
    }
    lits
}

/// The domain's spatial predicates of two objects, classified for the
/// bottom clause: `containment` (the second a proper sort, no enumerated
/// argument), `context` (the second a proper sort) and `contact` (an
/// equality in every case, the second not a proper sort).
struct Spatial {
    containment: Vec<(Symbol, Vec<SortId>)>,
    context: Vec<(Symbol, Vec<SortId>)>,
    contact: Vec<(Symbol, Vec<SortId>)>,
}

impl Spatial {
    /// The classes of `d`'s spatial predicates.
    fn of(d: &Domain) -> Spatial {
        let object_sort = d.sort_named("object");
        let is_proper = |s: SortId| object_sort.is_some_and(|o| s != o && !d.is_subsort(o, s));
        let mut containment: Vec<(Symbol, Vec<SortId>)> = Vec::new();
        let mut context_preds: Vec<(Symbol, Vec<SortId>)> = Vec::new();
        let mut contact: Vec<(Symbol, Vec<SortId>)> = Vec::new();
        for def in &d.spatial {
            let Some(p) = d.predicates.get(def.pred.0 as usize) else {
                continue;
            };
            let enums: Vec<bool> = p.args.iter().map(|s| d.sort(*s).values.is_some()).collect();
            let objs: Vec<usize> = (0..p.args.len()).filter(|i| !enums[*i]).collect();
            if objs.len() != 2 {
                continue;
            }
            let second_proper = is_proper(p.args[objs[1]]);
            if second_proper {
                context_preds.push((p.name, p.args.clone()));
                if enums.iter().all(|e| !e) {
                    containment.push((p.name, p.args.clone()));
                }
            }
            let has_eq = |cs: &[faber_ir::ir::Constraint]| cs.iter().any(|c| c.rel == Rel::Eq);
            let is_contact = match &def.body {
                SpatialBody::All(cs) => has_eq(cs),
                SpatialBody::Cases { cases, .. } => {
                    !cases.is_empty() && cases.iter().all(|(_, cs)| has_eq(cs))
                }
            };
            if is_contact && !second_proper {
                contact.push((p.name, p.args.clone()));
            }
        }
        Spatial {
            containment,
            context: context_preds,
            contact,
        }
    }
}

/// The ground atoms of `p` (argument sorts `sorts`) with `objs` as its
/// object arguments in order and every value of each enumerated argument.
fn expand(d: &Domain, p: Symbol, sorts: &[SortId], objs: [Symbol; 2], out: &mut Vec<Term>) {
    let mut partial: Vec<Vec<Term>> = vec![Vec::new()];
    let mut k = 0;
    for s in sorts {
        let next: Vec<Term> = match &d.sort(*s).values {
            Some(vals) => vals.iter().map(|v| Term::Atom(*v)).collect(),
            None => {
                let o = objs.get(k).copied();
                k += 1;
                match o {
                    Some(o) => vec![Term::Atom(o)],
                    None => vec![],
                }
            }
        };
        partial = partial
            .into_iter()
            .flat_map(|pre| {
                next.iter().map(move |n| {
                    let mut p = pre.clone();
                    p.push(n.clone());
                    p
                })
            })
            .collect();
    }
    out.extend(partial.into_iter().map(|a| Term::Compound(p, a)));
}

/// The term with each object atom that has a variable replaced by it.
fn replace_objects(t: &Term, var: &impl Fn(Symbol) -> Option<u32>) -> Term {
    match t {
        Term::Atom(o) => var(*o).map_or(t.clone(), Term::Var),
        Term::Compound(f, a) => {
            Term::Compound(*f, a.iter().map(|x| replace_objects(x, var)).collect())
        }
        t => t.clone(),
    }
}
