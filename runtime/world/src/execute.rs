//! The executive: a plan's steps run through a backend, each action's
//! `does:` calls grounded with the step's objects, each `solve` argument
//! turned into a pose by the spatial constraint solver.
//!
//! A `solve p(…)` argument is solved with the concept's hypothesis (the
//! first of the given hypotheses whose concept is `p`): its hg's and hs's
//! spatial literals, bound by [`crate::bind`], against the state observed
//! just before the step, with the scene's solids as obstacles. The run stops
//! at the first behaviour that fails, or the first call it cannot ground or
//! solve; the [`Trace`] says which step and why. Everything random is drawn
//! from [`Options::seed`], so a run repeats for a seed.

use crate::backend::{
    Arg, Backend, Call, CallOutcome, Failure, Pose, WorldError, check_behaviours,
};
use crate::bind;
use faber_ir::ir::Step;
use faber_ir::ir::{
    ActionSchema, BehaviourArg, BehaviourCall, Domain, Hypothesis, Scene, State, Symbol, Term,
    ToolDef,
};
use faber_solve::{Infeasible, Problem, Solution, obstacles, spatial_literals};

/// How to execute.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Options {
    /// The seed of the backend's reset and of the solver's literal order.
    pub seed: u64,
    /// The solver's yaws and margin (its seed is [`Options::seed`]).
    pub solver: faber_solve::Options,
    /// A pose given by hand: every `solve` argument takes it instead of a
    /// pose solved from a hypothesis (`faber sim --pose`); none is solved.
    pub pose: Option<Pose>,
    /// Place a tool only at the yaws the hypothesis' positive examples show
    /// their tools at ([`crate::yaw::example_yaws`], read among the
    /// solver's candidates), or when none does, the domain's
    /// demonstrations ([`crate::yaw::demo_yaws`]): the teacher's tool lay
    /// along y, so the learner's tools do. Else, and when false, at every
    /// candidate of [`Options::solver`].
    pub seen_yaws: bool,
}

/// A pose solved for a `solve` argument, with the literals it was solved
/// from and the solver's account (literals kept and dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedPose {
    /// The ground concept atom (`tool_pose(hook_n3_handle, cube)`).
    pub literal: Term,
    /// The tool placed.
    pub tool: Symbol,
    /// The state it was solved in.
    pub state: State,
    /// The hg's ground spatial literals.
    pub hg: Vec<Term>,
    /// The hs's ground spatial literals.
    pub hs: Vec<Term>,
    /// The solver's answer.
    pub solution: Solution,
}

/// One behaviour call performed.
#[derive(Debug, Clone, PartialEq)]
pub struct CallTrace {
    /// The ground call.
    pub call: Call,
    /// The poses solved for its `solve` arguments.
    pub poses: Vec<SolvedPose>,
    /// What it came to.
    pub outcome: CallOutcome,
}

/// One plan step run.
#[derive(Debug, Clone, PartialEq)]
pub struct StepTrace {
    /// The step.
    pub step: Step,
    /// Its calls, in order, up to the one that failed.
    pub calls: Vec<CallTrace>,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq)]
pub enum Halt {
    /// A behaviour failed.
    Failed(Failure),
    /// No pose makes the hypothesis' hg true.
    NoPose {
        /// The ground concept atom.
        literal: Term,
        /// Why, per yaw.
        infeasible: Infeasible,
    },
    /// No hypothesis is given for the concept of a `solve` argument.
    NoHypothesis(Symbol),
    /// No argument of the `solve` literal or the call is a tool or a part
    /// of one.
    NoTool(Term),
    /// A call argument is neither an object, a number nor a `solve`
    /// (or names a parameter the step does not bind).
    BadArgument(Term),
    /// The backend could not be observed.
    Observe(WorldError),
}

/// Where and why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The step's index in the plan (from 0).
    pub step: usize,
    /// Why.
    pub reason: Halt,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// The steps run, the last one the one it stopped at if it stopped.
    pub steps: Vec<StepTrace>,
    /// None when every step completed.
    pub stop: Option<Stop>,
}

/// The first step of `steps` with a `solve` argument whose concept has no
/// hypothesis in `hypotheses`, and that concept: a plan that would stop
/// there, found before anything is run (a caller without a fixed pose
/// refuses it up front rather than after the physics of the steps before).
pub fn unsolvable(
    domain: &Domain,
    steps: &[Step],
    hypotheses: &[Hypothesis],
) -> Option<(usize, Symbol)> {
    steps.iter().enumerate().find_map(|(i, step)| {
        let schema = domain.actions.get(step.schema)?;
        schema
            .does
            .iter()
            .flat_map(|d| &d.args)
            .find_map(|a| match a {
                BehaviourArg::Solve(Term::Compound(f, _) | Term::Atom(f))
                    if !hypotheses.iter().any(|h| h.concept == *f) =>
                {
                    Some((i, *f))
                }
                _ => None,
            })
    })
}

/// Runs `steps` (a plan of problem `problem`) through `backend`: checks its
/// behaviours, resets it to the problem's scene (or the domain's first),
/// then performs each step's calls; see the module documentation.
pub fn execute(
    domain: &Domain,
    problem: usize,
    steps: &[Step],
    backend: &mut dyn Backend,
    hypotheses: &[Hypothesis],
    options: &Options,
) -> Result<Trace, WorldError> {
    check_behaviours(domain, backend)?;
    let scene = scene_of(domain, problem)?;
    backend.reset(scene, options.seed)?;
    // The solver's clearance follows this backend's actuator noise.
    let options = &Options {
        solver: faber_solve::Options {
            clearance: clearance_for(backend.actuator_noise()),
            ..options.solver.clone()
        },
        ..options.clone()
    };
    let run = Run {
        domain,
        scene,
        hypotheses,
        options,
    };
    let mut trace = Trace::default();
    for (i, step) in steps.iter().enumerate() {
        let schema = domain
            .actions
            .get(step.schema)
            .ok_or(WorldError::NoSchema(step.schema))?;
        let mut done = StepTrace {
            step: step.clone(),
            calls: vec![],
        };
        let halt = run.step(schema, step, backend, &mut done.calls)?;
        trace.steps.push(done);
        if let Some(reason) = halt {
            trace.stop = Some(Stop { step: i, reason });
            break;
        }
    }
    Ok(trace)
}

/// The solver's clearance from fixed obstacles for an arm whose targets
/// have the standard deviation `actuator_noise` (metres):
/// [`faber_solve::CLEARANCE_PER_NOISE`] times it, or
/// [`faber_solve::CLEARANCE`] when the backend does not say.
pub fn clearance_for(actuator_noise: Option<f64>) -> f64 {
    actuator_noise.map_or(faber_solve::CLEARANCE, |s| {
        faber_solve::CLEARANCE_PER_NOISE * s.abs()
    })
}

/// The scene problem `index` runs in (its own, or the domain's first).
pub fn scene_of(domain: &Domain, index: usize) -> Result<&Scene, WorldError> {
    let p = domain
        .problems
        .get(index)
        .ok_or(WorldError::NoProblem(index))?;
    let named = p
        .scene
        .and_then(|s| domain.scenes.iter().find(|sc| sc.name == s));
    named.or(domain.scenes.first()).ok_or(WorldError::NoScene)
}

/// What every step of one run reads.
struct Run<'a> {
    domain: &'a Domain,
    scene: &'a Scene,
    hypotheses: &'a [Hypothesis],
    options: &'a Options,
}

impl Run<'_> {
    /// Performs one step's calls into `calls`; the reason if it stops.
    fn step(
        &self,
        schema: &ActionSchema,
        step: &Step,
        backend: &mut dyn Backend,
        calls: &mut Vec<CallTrace>,
    ) -> Result<Option<Halt>, WorldError> {
        let mut observed: Option<State> = None;
        for does in &schema.does {
            let (call, poses) = match self.ground(does, step, backend, &mut observed) {
                Ok(c) => c,
                Err(h) => return Ok(Some(h)),
            };
            let outcome = backend.perform(&call)?;
            let failed = match &outcome {
                CallOutcome::Failed(f) => Some(Halt::Failed(f.clone())),
                CallOutcome::Completed => None,
            };
            calls.push(CallTrace {
                call,
                poses,
                outcome,
            });
            if failed.is_some() {
                return Ok(failed);
            }
        }
        Ok(None)
    }

    /// The ground call of `does` with the step's objects, solving its
    /// `solve` arguments in the state observed (once) for the step.
    fn ground(
        &self,
        does: &BehaviourCall,
        step: &Step,
        backend: &mut dyn Backend,
        observed: &mut Option<State>,
    ) -> Result<(Call, Vec<SolvedPose>), Halt> {
        let mut args = vec![];
        let mut poses = vec![];
        for a in &does.args {
            match a {
                BehaviourArg::Term(t) => args.push(term_arg(t, step)?),
                BehaviourArg::Solve(_) if self.options.pose.is_some() => {
                    args.extend(self.options.pose.map(Arg::Pose));
                }
                BehaviourArg::Solve(lit) => {
                    let state = match observed {
                        Some(s) => s.clone(),
                        None => {
                            let s = backend.observe().map_err(Halt::Observe)?;
                            *observed = Some(s.clone());
                            s
                        }
                    };
                    let solved = self.solve(lit, does, step, state)?;
                    let s = &solved.solution;
                    args.push(Arg::Pose(Pose {
                        x: s.x,
                        y: s.y,
                        yaw: s.yaw,
                    }));
                    poses.push(solved);
                }
            }
        }
        let call = Call {
            behaviour: does.behaviour,
            args,
        };
        Ok((call, poses))
    }

    /// The pose for `solve lit`, with the concept's hypothesis.
    fn solve(
        &self,
        lit: &Term,
        does: &BehaviourCall,
        step: &Step,
        state: State,
    ) -> Result<SolvedPose, Halt> {
        let d = self.domain;
        let atom = ground_term(lit, step).ok_or_else(|| Halt::BadArgument(lit.clone()))?;
        let concept = match &atom {
            Term::Compound(f, _) | Term::Atom(f) => *f,
            t => return Err(Halt::BadArgument(t.clone())),
        };
        let h = self
            .hypotheses
            .iter()
            .find(|h| h.concept == concept)
            .ok_or(Halt::NoHypothesis(concept))?;
        let tool = tool_of(d, &atom, does, step).ok_or_else(|| Halt::NoTool(atom.clone()))?;
        pose_for(d, self.scene, h, atom, tool, state, self.options)
    }
}

/// The pose of `tool` that makes the ground concept atom `atom` true by
/// `hypothesis` in `state`, among `scene`'s solids: what a `solve`
/// argument comes to (see the module docs). Also asked before a run, to
/// know whether a tool can be placed at all.
pub fn pose_for(
    d: &Domain,
    scene: &Scene,
    hypothesis: &Hypothesis,
    atom: Term,
    tool: &ToolDef,
    state: State,
    options: &Options,
) -> Result<SolvedPose, Halt> {
    let parts: Vec<Symbol> = tool.parts.iter().map(|p| p.object).collect();
    let groundings = |c| bind::groundings(d, c, &atom, &state, &parts);
    let pairs = consistent_pairs(groundings(&hypothesis.hg), groundings(&hypothesis.hs));
    let others = State {
        name: state.name,
        extents: state
            .extents
            .iter()
            .filter(|(o, _)| !parts.contains(o))
            .cloned()
            .collect(),
    };
    let mut opts = faber_solve::Options {
        seed: options.seed,
        ..options.solver.clone()
    };
    if options.seen_yaws {
        let seen = crate::yaw::seen_yaws(d, hypothesis, &opts.yaws);
        if !seen.is_empty() {
            opts.yaws = seen;
        }
    }
    let obstacles = obstacles::from_scene(d, scene, &others);
    let ground = |c, b: &[(String, String)]| {
        let b: Vec<(&str, &str)> = b.iter().map(|(v, o)| (v.as_str(), o.as_str())).collect();
        spatial_literals(d, c, &b)
    };
    let mut best: Option<(Problem, Solution)> = None;
    let mut first_failure = None;
    for (g, h) in pairs {
        let problem = Problem {
            domain: d,
            tool,
            state: &others,
            hg: ground(&hypothesis.hg, &g),
            hs: ground(&hypothesis.hs, &h),
            obstacles: obstacles.clone(),
        };
        match faber_solve::solve(&problem, &opts) {
            Ok(s) => {
                let better = best.as_ref().is_none_or(|(_, b)| {
                    (s.kept.len(), s.slack)
                        > (b.kept.len(), b.slack + faber_solve::lp::FEASIBILITY_EPS)
                });
                if better {
                    best = Some((problem, s));
                }
            }
            Err(infeasible) => {
                first_failure.get_or_insert(infeasible);
            }
        }
    }
    match (best, first_failure) {
        (Some((problem, solution)), _) => Ok(SolvedPose {
            literal: atom,
            tool: tool.name,
            hg: problem.hg,
            hs: problem.hs,
            state,
            solution,
        }),
        (None, infeasible) => Err(Halt::NoPose {
            literal: atom,
            infeasible: infeasible.unwrap_or(Infeasible { yaws: vec![] }),
        }),
    }
}

/// The (hg, hs) groundings to solve: each pair whose shared variables (the
/// two clauses name the same roles alike: `Hook` in both) are bound alike,
/// hg's first; at most [`bind::MAX_GROUNDINGS`]. A tool with one hook has
/// one pair. When no pair agrees, the first of each is solved, as before
/// there were groundings, so that the solver still says what holds.
fn consistent_pairs(
    hg: Vec<bind::Grounding>,
    hs: Vec<bind::Grounding>,
) -> Vec<(bind::Grounding, bind::Grounding)> {
    let agree = |g: &[(String, String)], h: &[(String, String)]| {
        g.iter()
            .all(|(v, o)| h.iter().all(|(w, p)| v != w || o == p))
    };
    let mut out = vec![];
    for g in &hg {
        for h in &hs {
            if out.len() < bind::MAX_GROUNDINGS && agree(g, h) {
                out.push((g.clone(), h.clone()));
            }
        }
    }
    if out.is_empty() {
        out.push((
            hg.into_iter().next().unwrap_or_default(),
            hs.into_iter().next().unwrap_or_default(),
        ));
    }
    out
}

/// A parameter, constant or number as a call argument.
fn term_arg(t: &Term, step: &Step) -> Result<Arg, Halt> {
    match t {
        Term::Var(v) => step
            .args
            .get(*v as usize)
            .map(|s| Arg::Object(*s))
            .ok_or_else(|| Halt::BadArgument(t.clone())),
        Term::Atom(s) => Ok(Arg::Object(*s)),
        Term::Int(i) => Ok(Arg::Number(*i as f64)),
        Term::Float(x) => Ok(Arg::Number(*x)),
        t => Err(Halt::BadArgument(t.clone())),
    }
}

/// `t` with the schema's parameters replaced by the step's objects.
fn ground_term(t: &Term, step: &Step) -> Option<Term> {
    match t {
        Term::Var(v) => step.args.get(*v as usize).map(|s| Term::Atom(*s)),
        Term::Compound(f, args) => Some(Term::Compound(
            *f,
            args.iter()
                .map(|a| ground_term(a, step))
                .collect::<Option<_>>()?,
        )),
        t => Some(t.clone()),
    }
}

/// The tool to place: the first object of the call or of the ground
/// literal that is a tool or one of its parts.
fn tool_of<'d>(
    d: &'d Domain,
    atom: &Term,
    does: &BehaviourCall,
    step: &Step,
) -> Option<&'d ToolDef> {
    let from_call = does.args.iter().filter_map(|a| match a {
        BehaviourArg::Term(Term::Var(v)) => step.args.get(*v as usize).copied(),
        BehaviourArg::Term(Term::Atom(s)) => Some(*s),
        _ => None,
    });
    let from_atom = match atom {
        Term::Compound(_, args) => args
            .iter()
            .filter_map(|a| match a {
                Term::Atom(s) => Some(*s),
                _ => None,
            })
            .collect(),
        _ => vec![],
    };
    from_call.chain(from_atom).find_map(|o| {
        d.tools
            .iter()
            .find(|t| t.name == o || t.parts.iter().any(|p| p.object == o))
    })
}
