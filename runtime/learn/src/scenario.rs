//! The scenario of a trial: everything about how a trial is set up and
//! judged, in one place, for every caller (`faber sim`, `demo`, `perceive`,
//! `eval`, `learn`, the learning study and the physics tests).
//!
//! A [`Scenario`] owns, once:
//! - the **problem** planned and the **scene** it runs in (by name, else
//!   the problem's, else the domain's first; for a learning task, the
//!   demonstration's);
//! - the **roles** of the scene's objects ([`faber_ir::roles`]): the
//!   target object (the task's object, else the scene's first cube), its
//!   container (the scene's first tube), the tools;
//! - the **places** the target is put at (the `place_centre(P, X, Y)`
//!   facts, restricted to the task's `places`);
//! - the **tools** on offer: the task's pool (restricted to the tools
//!   placed in the scene) and how many a trial offers; a trial's scene
//!   with only the offered tools on the table ([`Scenario::trial_scene`]),
//!   and the domain a trial plans in with one tool ([`Scenario::trial_domain`]);
//! - the **success test** of a trial ([`Scenario::judge`]): the problem's
//!   goal holds in a state (the perceived one for the learner, the true one
//!   beside it in `faber sim`), each goal literal by its predicate's
//!   numeric meaning (its `spatial` definition). An existential goal
//!   (`where C: cube, in_tube(C, tube)`) was bound by the compiler to the
//!   object that meets it, so the target is the goal's object, not the
//!   scene's first cube.
//!
//! The robot's file (the scene's URDF) is read by the caller (the driver
//! reads files; this crate does no IO) and handed to the world.
//!
//! A goal literal is judged only by a spatial meaning: a goal of a fluent
//! or derived predicate (which no camera sees) cannot be judged, and
//! [`Scenario::judge`] says which literal and why.

use crate::{LearnError, ebl};
use faber_ir::ir::{Domain, LearnTask, Literal, Scene, Shape, State, Symbol, Term, Unjudged};
use faber_ir::roles::{Role, with_role};

/// A place the target is put at: a `place_centre(P, X, Y)` fact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// Its name (`right_back`).
    pub name: Symbol,
    /// The target's centre there (metres).
    pub x: f64,
    /// See [`Place::x`].
    pub y: f64,
}

/// Why a scenario cannot be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioError {
    /// No item of this kind has this name.
    Unknown {
        /// What was looked for: `problem`, `scene`, `tool`, `place`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names there are.
        known: Vec<String>,
    },
    /// The domain has no item of this kind at all (`problem`, `scene`,
    /// `learning task`).
    None(&'static str),
    /// The domain gives no places (`place_centre(P, X, Y)` facts).
    NoPlaces,
    /// The scene has no target object.
    NoTarget {
        /// The scene.
        scene: String,
    },
    /// The task's demonstration is missing or names no object.
    Demo(String),
    /// From the learner.
    Learn(LearnError),
    /// The problem's goal cannot be judged on what the robot sees.
    Goal(Unjudgeable),
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScenarioError::Unknown { what, name, known } if known.is_empty() => {
                write!(f, "no {what} `{name}`: the domain has none")
            }
            ScenarioError::Unknown { what, name, known } => {
                write!(f, "no {what} `{name}`; there are: {}", known.join(", "))
            }
            ScenarioError::None("problem") => write!(f, "the domain has no `problem` item"),
            ScenarioError::None("scene") => write!(f, "the domain has no `scene`"),
            ScenarioError::None(what) => write!(f, "the domain has no {what}"),
            ScenarioError::NoPlaces => write!(
                f,
                "the domain gives no places for the target object (`place_centre(P, X, Y)` facts)"
            ),
            ScenarioError::NoTarget { scene } => {
                write!(
                    f,
                    "scene `{scene}` has no target object (a box on the table) to move"
                )
            }
            ScenarioError::Demo(m) => write!(f, "{m}"),
            ScenarioError::Learn(e) => write!(f, "{e}"),
            ScenarioError::Goal(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// How a trial ended, judged from a state: whether the problem's goal
/// holds, literal by literal.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// Every goal literal holds.
    pub achieved: bool,
    /// Each goal literal and whether it holds.
    pub literals: Vec<(Literal, bool)>,
}

/// Why a state cannot be judged.
#[derive(Debug, Clone, PartialEq)]
pub enum Unjudgeable {
    /// The scenario has no problem, hence no goal.
    NoGoal,
    /// A goal literal's predicate has no numeric meaning.
    NoMeaning {
        /// The literal, as written.
        literal: String,
        /// What its predicate is (`fluent`, `derived`, …).
        kind: &'static str,
    },
    /// The state does not show an object a goal literal names.
    NotSeen {
        /// The literal.
        literal: String,
        /// The object.
        object: String,
    },
}

impl std::fmt::Display for Unjudgeable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unjudgeable::NoGoal => write!(f, "there is no problem, so no goal to judge by"),
            Unjudgeable::NoMeaning { literal, kind } => write!(
                f,
                "the goal `{literal}` cannot be seen: its predicate is {kind}, with no numeric meaning (declare it `spatial` with a body to judge trials by it)"
            ),
            Unjudgeable::NotSeen { literal, object } => {
                write!(
                    f,
                    "the goal `{literal}` cannot be judged: `{object}` is not seen"
                )
            }
        }
    }
}

/// A trial's setup and its success test (see the module's doc).
#[derive(Debug, Clone)]
pub struct Scenario {
    domain: Domain,
    problem: Option<usize>,
    scene: usize,
    task: Option<usize>,
    target: Option<Symbol>,
    container: Option<Symbol>,
    goal: Vec<Literal>,
    places: Vec<Place>,
    pool: Vec<Symbol>,
    offer: usize,
}

/// The index of the item of `items` named `wanted` (`name` gives an item's
/// name), or [`ScenarioError::Unknown`] listing the names there are.
fn position_named<T>(
    d: &Domain,
    what: &'static str,
    items: &[T],
    name: impl Fn(&T) -> Symbol,
    wanted: &str,
) -> Result<usize, ScenarioError> {
    items
        .iter()
        .position(|i| d.name(name(i)) == wanted)
        .ok_or_else(|| ScenarioError::Unknown {
            what,
            name: wanted.to_string(),
            known: items.iter().map(|i| d.name(name(i)).to_string()).collect(),
        })
}

/// Every place of `domain`: its `place_centre(P, X, Y)` facts, in order.
pub fn places(domain: &Domain) -> Vec<Place> {
    let Some(pc) = domain.symbols.get("place_centre") else {
        return vec![];
    };
    domain
        .clauses
        .iter()
        .filter_map(|c| match (&c.head, c.is_fact()) {
            (Term::Compound(f, a), true) if *f == pc && a.len() == 3 => {
                match (&a[0], a[1].number(), a[2].number()) {
                    (Term::Atom(p), Some(x), Some(y)) => Some(Place { name: *p, x, y }),
                    _ => None,
                }
            }
            _ => None,
        })
        .collect()
}

/// `domain` with only `tool` on problem `problem`'s table: every other
/// tool's `on_table` atom taken out of its initial state, `tool`'s put in.
pub fn with_only_tool(domain: &mut Domain, problem: usize, tool: Symbol) {
    let tools: Vec<Symbol> = domain.tools.iter().map(|t| t.name).collect();
    let on_table = domain.symbols.intern("on_table");
    let Some(p) = domain.problems.get_mut(problem) else {
        return;
    };
    p.init.retain(|a| match a {
        Term::Compound(f, args) if *f == on_table && args.len() == 1 => {
            !matches!(&args[0], Term::Atom(o) if tools.contains(o) && *o != tool)
        }
        _ => true,
    });
    let mine = Term::Compound(on_table, vec![Term::Atom(tool)]);
    if !p.init.contains(&mine) {
        p.init.push(mine);
    }
}

impl Scenario {
    /// The scenario of a problem: problem `problem` (default the domain's
    /// first; none when the domain has no problem and none is named), in
    /// scene `scene` (which the problem is then set to run in), else the
    /// problem's, else the domain's first. Its target is the scene's first
    /// cube the goal names (else the scene's first cube), its container
    /// the first tube, its places every
    /// `place_centre` fact, its tools the scene's.
    pub fn of_problem(
        mut domain: Domain,
        problem: Option<&str>,
        scene: Option<&str>,
    ) -> Result<Scenario, ScenarioError> {
        let problem = match problem {
            Some(n) => Some(position_named(
                &domain,
                "problem",
                &domain.problems,
                |p| p.name,
                n,
            )?),
            None => (!domain.problems.is_empty()).then_some(0),
        };
        let index = match scene {
            Some(n) => position_named(&domain, "scene", &domain.scenes, |s| s.name, n)?,
            None => problem
                .and_then(|p| domain.problems[p].scene)
                .and_then(|s| domain.scenes.iter().position(|sc| sc.name == s))
                .or((!domain.scenes.is_empty()).then_some(0))
                .ok_or(ScenarioError::None("scene"))?,
        };
        if let Some(p) = problem {
            domain.problems[p].scene = Some(domain.scenes[index].name);
        }
        let sc = &domain.scenes[index];
        let goal = problem.map_or_else(Vec::new, |p| domain.problems[p].goal.clone());
        let cubes = with_role(&domain, sc, Role::Cube);
        let target = goal_objects(&goal)
            .into_iter()
            .find(|o| cubes.contains(o))
            .or(cubes.first().copied());
        let pool = with_role(&domain, sc, Role::Tool);
        let places = places(&domain);
        Ok(Scenario {
            container: Self::container_of(&domain, sc),
            goal,
            offer: pool.len(),
            pool,
            target,
            places,
            task: None,
            scene: index,
            problem,
            domain,
        })
    }

    /// The scenario of learning task number `task`: the domain's first
    /// problem in `scene` (default the task's demonstration's scene, else
    /// the domain's first); its target is the object of the
    /// demonstration's example, its places the task's (else every
    /// `place_centre` fact's), its pool the task's tools that the scene
    /// places (else the scene's tools), `offer` of them a trial.
    pub fn of_task(
        domain: Domain,
        task: usize,
        scene: Option<Symbol>,
    ) -> Result<Scenario, ScenarioError> {
        let t = domain
            .learning
            .get(task)
            .ok_or(ScenarioError::None("learning task"))?;
        let demo = domain
            .demos
            .iter()
            .find(|d| d.name == t.demo)
            .ok_or_else(|| ScenarioError::Demo("the task's demonstration is missing".into()))?;
        let concept = domain
            .predicates
            .get(t.concept.0 as usize)
            .map(|p| p.name)
            .ok_or_else(|| ScenarioError::Demo("the task's concept is not a predicate".into()))?;
        let no_object = || ScenarioError::Demo("the demonstration's atom has no object".into());
        let target =
            match ebl::demo_example(&domain, demo, concept).map_err(ScenarioError::Learn)? {
                Term::Compound(_, args) if args.len() == 2 => match &args[1] {
                    Term::Atom(b) => *b,
                    _ => return Err(no_object()),
                },
                _ => return Err(no_object()),
            };
        let name = scene.or(demo.scene);
        let index = name
            .and_then(|s| domain.scenes.iter().position(|x| x.name == s))
            .or((!domain.scenes.is_empty()).then_some(0))
            .ok_or(ScenarioError::None("scene"))?;
        if domain.problems.is_empty() {
            return Err(ScenarioError::None("problem"));
        }
        let sc = &domain.scenes[index];
        if !sc.placements.iter().any(|p| p.object == target) {
            return Err(ScenarioError::Demo(format!(
                "scene `{}` has no `{}` to get out",
                domain.name(sc.name),
                domain.name(target)
            )));
        }
        let placed = with_role(&domain, sc, Role::Tool);
        let mut pool: Vec<Symbol> = t
            .tools
            .iter()
            .copied()
            .filter(|x| placed.contains(x))
            .collect();
        if pool.is_empty() {
            pool = placed;
        }
        let mut all = places(&domain);
        if !t.places.is_empty() {
            all.retain(|p| t.places.contains(&p.name));
        }
        if all.is_empty() {
            return Err(ScenarioError::NoPlaces);
        }
        let offer = if t.offer == 0 {
            pool.len()
        } else {
            (t.offer as usize).min(pool.len())
        };
        Ok(Scenario {
            container: Self::container_of(&domain, sc),
            goal: domain.problems[0].goal.clone(),
            target: Some(target),
            places: all,
            pool,
            offer,
            task: Some(task),
            scene: index,
            problem: Some(0),
            domain,
        })
    }

    /// The scene's first tube.
    fn container_of(domain: &Domain, scene: &Scene) -> Option<Symbol> {
        with_role(domain, scene, Role::Tube).first().copied()
    }

    /// The domain, with the problem set in the scenario's scene and the
    /// target where [`Scenario::place_target`] put it.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The domain, to change it further (a hypothesis file's symbols
    /// interned into it, say).
    pub fn domain_mut(&mut self) -> &mut Domain {
        &mut self.domain
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.domain.scenes[self.scene]
    }

    /// The problem's index in the domain's problems, when there is one.
    pub fn problem(&self) -> Option<usize> {
        self.problem
    }

    /// The problem's index, or [`ScenarioError::None`] when the domain has
    /// no problem.
    pub fn problem_or_err(&self) -> Result<usize, ScenarioError> {
        self.problem.ok_or(ScenarioError::None("problem"))
    }

    /// The learning task, for a scenario of one.
    pub fn task(&self) -> Option<&LearnTask> {
        self.task.map(|t| &self.domain.learning[t])
    }

    /// The target object (the cube).
    pub fn target(&self) -> Option<Symbol> {
        self.target
    }

    /// The target's container (the tube), when the scene has one.
    pub fn container(&self) -> Option<Symbol> {
        self.container
    }

    /// The places the target is put at.
    pub fn places(&self) -> &[Place] {
        &self.places
    }

    /// The tool pool, in the scene's order.
    pub fn pool(&self) -> &[Symbol] {
        &self.pool
    }

    /// How many tools of the pool a trial offers.
    pub fn offer(&self) -> usize {
        self.offer
    }

    /// The role of each placement of the scene.
    pub fn roles(&self) -> Vec<Role> {
        faber_ir::roles::roles(&self.domain, self.scene())
    }

    /// Only tool `name` on the problem's table (and in the pool); its
    /// symbol.
    pub fn restrict_tools(&mut self, name: &str) -> Result<Symbol, ScenarioError> {
        let d = &self.domain;
        let tool = d.tools[position_named(d, "tool", &d.tools, |t| t.name, name)?].name;
        if let Some(p) = self.problem {
            with_only_tool(&mut self.domain, p, tool);
        }
        self.pool = vec![tool];
        self.offer = 1;
        Ok(tool)
    }

    /// The index of place `name`.
    pub fn place_named(&self, name: &str) -> Result<usize, ScenarioError> {
        if self.places.is_empty() {
            return Err(ScenarioError::NoPlaces);
        }
        position_named(&self.domain, "place", &self.places, |p| p.name, name)
    }

    /// Moves the target to place `name` in the scenario's scene.
    pub fn place_target(&mut self, name: &str) -> Result<(), ScenarioError> {
        let place = self.places[self.place_named(name)?];
        let target = self.target.ok_or_else(|| ScenarioError::NoTarget {
            scene: self.domain.name(self.scene().name).to_string(),
        })?;
        let scene = self.domain.scenes[self.scene].clone();
        self.domain.scenes[self.scene] = Self::moved(&scene, target, place);
        Ok(())
    }

    /// `scene` with `target` at `place`.
    fn moved(scene: &Scene, target: Symbol, place: Place) -> Scene {
        let mut s = scene.clone();
        if let Some(p) = s.placements.iter_mut().find(|p| p.object == target) {
            p.position[0] = place.x;
            p.position[1] = place.y;
        }
        s
    }

    /// A trial's scene: the target at place number `place` and only the
    /// `offered` tools left on the table.
    pub fn trial_scene(&self, place: usize, offered: &[Symbol]) -> Scene {
        let mut s = match self.target {
            Some(t) => Self::moved(self.scene(), t, self.places[place]),
            None => self.scene().clone(),
        };
        s.placements
            .retain(|p| p.shape != Shape::Tool || offered.contains(&p.object));
        s
    }

    /// The domain a trial plans and runs in: `scene` in place of the scene
    /// of that name, and the problem set in it with only `tool` on the
    /// table.
    pub fn trial_domain(&self, scene: Scene, tool: Symbol) -> Domain {
        let mut d = self.domain.clone();
        if let Some(p) = self.problem {
            with_only_tool(&mut d, p, tool);
            d.problems[p].scene = Some(scene.name);
        }
        if let Some(s) = d.scenes.iter_mut().find(|s| s.name == scene.name) {
            *s = scene;
        }
        d
    }

    /// The place nearest the target's centre in `state` (the
    /// demonstration's state: where a learning run starts); the first when
    /// the state does not show the target.
    pub fn nearest_place(&self, state: &State) -> usize {
        let seen = self
            .target
            .and_then(|t| state.extents.iter().find(|(o, _)| *o == t))
            .map(|(_, e)| *e);
        seen.map_or(0, |e| {
            let (cx, cy) = ((e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0);
            let far = |i: usize| (self.places[i].x - cx).hypot(self.places[i].y - cy);
            (0..self.places.len())
                .min_by(|&a, &b| far(a).total_cmp(&far(b)))
                .unwrap_or(0)
        })
    }

    /// The problem's goal (ground: the compiler resolved its variables).
    pub fn goal(&self) -> &[Literal] {
        &self.goal
    }

    /// Whether `state` shows what a trial is judged by (the target and
    /// every object the goal names): an example is learned only from such
    /// a state (perception can miss an object under noise).
    pub fn shows(&self, state: &State) -> bool {
        let seen = self
            .target
            .is_some_and(|t| state.extents.iter().any(|(x, _)| *x == t));
        seen && !matches!(self.judge(state), Err(Unjudgeable::NotSeen { .. }))
    }

    /// The success test of a trial in `state` (perceived, or the true
    /// state for a report): whether the problem's goal holds there, each
    /// literal by its predicate's `spatial` meaning.
    pub fn judge(&self, state: &State) -> Result<Judgement, Unjudgeable> {
        if self.goal.is_empty() {
            return Err(Unjudgeable::NoGoal);
        }
        let d = &self.domain;
        let mut literals = Vec::with_capacity(self.goal.len());
        for l in &self.goal {
            let holds = d
                .spatial_truth(&l.atom, state)
                .map_err(|e| unjudgeable(d, l, e))?;
            literals.push((l.clone(), holds == l.positive));
        }
        Ok(Judgement {
            achieved: literals.iter().all(|(_, h)| *h),
            literals,
        })
    }

    /// Whether the goal can be judged on a state that shows every object
    /// it names: an error naming the first literal that has no numeric
    /// meaning (checked before a run spends trials on a goal no camera
    /// sees).
    pub fn judgeable(&self) -> Result<(), ScenarioError> {
        self.goal_judgeable().map_err(ScenarioError::Goal)
    }

    fn goal_judgeable(&self) -> Result<(), Unjudgeable> {
        if self.goal.is_empty() {
            return Err(Unjudgeable::NoGoal);
        }
        let d = &self.domain;
        for l in &self.goal {
            d.spatial_meaning(&l.atom)
                .map_err(|e| unjudgeable(d, l, e))?;
        }
        Ok(())
    }

    /// [`Scenario::judge`]'s verdict alone: `false` when it cannot judge.
    pub fn success(&self, state: &State) -> bool {
        self.judge(state).is_ok_and(|j| j.achieved)
    }
}

/// The atoms a goal's literals name (objects, and the values of
/// enumerated arguments), in order, once each.
fn goal_objects(goal: &[Literal]) -> Vec<Symbol> {
    let mut out = vec![];
    for l in goal {
        if let Term::Compound(_, args) = &l.atom {
            for a in args {
                if let Term::Atom(o) = a
                    && !out.contains(o)
                {
                    out.push(*o);
                }
            }
        }
    }
    out
}

/// A goal literal as written (`not in_tube(cube, tube)`).
pub fn literal_text(d: &Domain, l: &Literal) -> String {
    let atom = faber_solve::literal_text(d, &l.atom);
    if l.positive {
        atom
    } else {
        format!("not {atom}")
    }
}

/// Why goal literal `l` cannot be judged, in the scenario's words.
fn unjudgeable(d: &Domain, l: &Literal, e: Unjudged) -> Unjudgeable {
    let literal = literal_text(d, l);
    match e {
        Unjudged::NotSeen(o) => Unjudgeable::NotSeen {
            literal,
            object: d.name(o).to_string(),
        },
        Unjudged::NoMeaning { kind, .. } => Unjudgeable::NoMeaning {
            literal,
            kind: kind_name(kind),
        },
        Unjudged::NotAtom => Unjudgeable::NoMeaning {
            literal,
            kind: "not a declared predicate",
        },
    }
}

/// A predicate kind as the language writes it.
fn kind_name(k: faber_ir::ir::PredKind) -> &'static str {
    use faber_ir::ir::PredKind;
    match k {
        PredKind::Structural => "structural",
        PredKind::Spatial => "spatial without a definition",
        PredKind::Fluent => "a fluent",
        PredKind::Derived => "derived",
    }
}
