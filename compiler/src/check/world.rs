//! The world items: scenes, primitive states, demonstrations, learning
//! tasks, hypotheses, example sets and planning problems.

mod geometry;

use super::Checker;
use super::clauses::{Lookup, Mode, VarUses, args_of, callable};
use crate::ast::{
    ExampleDecl, ExampleSetDecl, ExtentEntry, HypothesisDecl, Ident, Item, LearnDecl, ProblemDecl,
    Prop, PropValue, SceneDecl, SceneEntry, Setting, StateRef, Term,
};
use crate::diag::Diagnostic;
use crate::ir::{self, Medium};
use crate::span::Span;
use crate::terms::TermLowerer;

/// The largest count a learning task's `trials`, `consecutive`, `repeats`
/// and `offer` take.
const MAX_COUNT: u32 = 1_000_000;

impl<'p> Checker<'p> {
    pub(super) fn check_world(&mut self) {
        let items: Vec<&'p Item> = self.items().collect();
        for i in &items {
            match i {
                Item::Scene(s) => self.scene(s),
                Item::State(s) => {
                    if self.define("state", &s.name)
                        && let Some(st) = self.extents(&s.entries, Some(&s.name.name))
                    {
                        self.states
                            .insert(s.name.name.clone(), self.domain.states.len());
                        self.domain.states.push(st);
                    }
                }
                _ => {}
            }
        }
        for i in &items {
            if let Item::Demo(d) = i {
                self.demo(d);
            }
        }
        for i in items {
            match i {
                Item::Learn(l) => self.learn(l),
                Item::Hypothesis(h) => self.hypothesis(h),
                Item::Examples(e) => self.example_set(e),
                Item::Problem(p) => self.problem(p),
                _ => {}
            }
        }
    }

    fn scene(&mut self, s: &'p SceneDecl) {
        if !self.define("scene", &s.name) {
            return;
        }
        let before = self.error_count();
        let mut scene = ir::Scene {
            name: self.sym(&s.name.name),
            robot: None,
            camera: None,
            placements: vec![],
            friction: ir::DEFAULT_FRICTION,
            restitution: ir::DEFAULT_RESTITUTION,
            span: Some(s.span),
        };
        let mut placed: Vec<(String, Span)> = vec![];
        // Each placement's own friction and restitution, and its entry's span.
        let mut own: Vec<(Material, Span)> = vec![];
        let mut defaults: Option<Span> = None;
        let mut camera_span: Option<Span> = None;
        let Some(entries) = self.scene_entries(s) else {
            return;
        };
        for e in &entries {
            match e {
                SceneEntry::Robot { path, props, span } => {
                    let robot = self.robot(path, props, *span);
                    if scene.robot.is_some() {
                        self.err("E0517", *span, "a scene has one robot");
                    }
                    scene.robot = robot;
                }
                SceneEntry::Camera { name, props, span } => {
                    camera_span = Some(*span);
                    let cam = self.camera(name, props);
                    if scene.camera.is_some() {
                        self.err("E0517", *span, "a scene has one camera");
                    }
                    scene.camera = cam;
                }
                SceneEntry::Default { props, span } => {
                    if defaults.replace(*span).is_some() {
                        self.err("E0517", *span, "a scene has one `default` entry");
                    }
                    let m = self.material(props, &[]);
                    scene.friction = m.friction.unwrap_or(scene.friction);
                    scene.restitution = m.restitution.unwrap_or(scene.restitution);
                }
                SceneEntry::Place {
                    object,
                    props,
                    span,
                } => {
                    if let Some((_, prev)) = placed.iter().find(|(n, _)| *n == object.name) {
                        let prev = *prev;
                        self.push(
                            Diagnostic::error(
                                "E0516",
                                *span,
                                format!("`{}` is placed twice in this scene", object.name),
                            )
                            .with_label(prev, "first placed here"),
                        );
                        continue;
                    }
                    placed.push((object.name.clone(), *span));
                    // The placement and its material are both checked, so
                    // that every error of the entry is reported.
                    let entry_errors = self.error_count();
                    let p = self.placement(object, props);
                    let m = self.material(props, &["at", "size", "yaw", "mass", "shape"]);
                    if let Some(p) = p
                        && self.error_count() == entry_errors
                    {
                        scene.placements.push(p);
                        own.push((m, *span));
                    }
                }
            }
        }
        for (p, (m, _)) in scene.placements.iter_mut().zip(&own) {
            p.friction = m.friction.unwrap_or(scene.friction);
            p.restitution = m.restitution.unwrap_or(scene.restitution);
        }
        if self.error_count() == before {
            let spans: Vec<Span> = own.iter().map(|(_, s)| *s).collect();
            self.scene_geometry(&scene, &spans);
            if let Some(span) = camera_span {
                self.camera_view(&scene, span);
            }
        }
        if self.error_count() == before {
            self.scenes
                .insert(s.name.name.clone(), self.domain.scenes.len());
            self.domain.scenes.push(scene);
        }
    }

    fn robot(&mut self, path: &str, props: &[Prop], span: Span) -> Option<ir::Robot> {
        let mut robot = ir::Robot {
            path: path.to_string(),
            position: [0.0; 3],
            yaw: 0.0,
            span: Some(span),
        };
        // Every property is checked, so that one run reports each error.
        let before = self.error_count();
        if path.is_empty() {
            self.err("E0512", span, "the robot's URDF file name is empty");
        }
        for p in props {
            match p.key.name.as_str() {
                "at" => {
                    if let Some(v) = self.tuple3(&p.value, "a position (x, y, z)") {
                        robot.position = v;
                    }
                }
                "yaw" => {
                    if let Some(v) = self.num(&p.value, "a yaw in degrees") {
                        robot.yaw = v;
                    }
                }
                _ => self.unknown_key(&p.key, &["at", "yaw"]),
            }
        }
        (self.error_count() == before).then_some(robot)
    }

    fn camera(&mut self, name: &Ident, props: &[Prop]) -> Option<ir::Camera> {
        let mut cam = ir::Camera {
            name: self.sym(&name.name),
            position: [0.0, 0.0, 1.0],
            resolution: [320, 240],
            noise: None,
            fov: ir::DEFAULT_FOV,
        };
        // Every property is checked, so that one run reports each error.
        let before = self.error_count();
        for p in props {
            match p.key.name.as_str() {
                "at" => {
                    if let Some(v) = self.tuple3(&p.value, "a position (x, y, z)") {
                        cam.position = v;
                    }
                }
                "resolution" => {
                    let Some(v) = self.tuple(&p.value, 2, "a resolution (width, height)") else {
                        continue;
                    };
                    if v.iter()
                        .any(|x| *x < 1.0 || x.fract() != 0.0 || *x > 8192.0)
                    {
                        self.err(
                            "E0512",
                            p.value.span(),
                            "a resolution is two whole numbers of pixels between 1 and 8192",
                        );
                        continue;
                    }
                    cam.resolution = [v[0] as u32, v[1] as u32];
                }
                "noise" => cam.noise = self.noise(&p.value),
                "fov" => {
                    let Some(f) = self.num(&p.value, "a field of view in degrees") else {
                        continue;
                    };
                    if !(1.0..=170.0).contains(&f) {
                        self.err(
                            "E0512",
                            p.value.span(),
                            "a field of view is between 1 and 170 degrees",
                        );
                        continue;
                    }
                    cam.fov = f;
                }
                _ => self.unknown_key(&p.key, &["at", "resolution", "noise", "fov"]),
            }
        }
        (self.error_count() == before).then_some(cam)
    }

    fn placement(&mut self, object: &Ident, props: &[Prop]) -> Option<ir::Placement> {
        if self.broken.contains(&object.name) {
            self.follow_on();
            return None;
        }
        let Some(&oid) = self.objects.get(&object.name) else {
            self.err(
                "E0511",
                object.span,
                format!("unknown object `{}`", object.name),
            )
            .help = Some("declare it (`object name: sort;`) or define it as a tool".into());
            return None;
        };
        let name = self.domain.objects[oid.0 as usize].name;
        let is_tool = self.domain.tools.iter().any(|t| t.name == name);
        let mut p = ir::Placement {
            object: name,
            position: [0.0; 3],
            size: None,
            yaw: 0.0,
            shape: if is_tool {
                ir::Shape::Tool
            } else {
                ir::Shape::Box
            },
            mass: None,
            friction: ir::DEFAULT_FRICTION,
            restitution: ir::DEFAULT_RESTITUTION,
        };
        // Every property is checked, so that one run reports each error;
        // unknown ones are reported by `material`.
        let before = self.error_count();
        let mut has_at = false;
        let mut has_size = false;
        for prop in props {
            match prop.key.name.as_str() {
                "at" => {
                    has_at = true;
                    if let Some(v) = self.tuple3(&prop.value, "a position (x, y, z)") {
                        p.position = v;
                    }
                }
                "size" => {
                    has_size = true;
                    if is_tool {
                        self.err(
                            "E0514",
                            prop.key.span,
                            format!(
                                "`{}` is a tool: its size comes from its definition",
                                object.name
                            ),
                        );
                        continue;
                    }
                    let Some(s) = self.tuple3(&prop.value, "a size (x, y, z)") else {
                        continue;
                    };
                    if s.iter().any(|v| *v <= 0.0) {
                        self.err("E0509", prop.value.span(), "sizes must be positive");
                        continue;
                    }
                    p.size = Some(s);
                }
                "yaw" => {
                    if let Some(v) = self.num(&prop.value, "an angle in degrees") {
                        p.yaw = v;
                    }
                }
                "mass" => {
                    let Some(m) = self.num(&prop.value, "a mass in kilograms") else {
                        continue;
                    };
                    if m <= 0.0 {
                        self.err("E0512", prop.value.span(), "a mass must be positive");
                        continue;
                    }
                    p.mass = Some(m);
                }
                "shape" => match &prop.value {
                    PropValue::Name(n) if n.name == "box" => p.shape = ir::Shape::Box,
                    PropValue::Call(f, args, _)
                        if f.name == "tube" && args.len() == 1 && args[0].value > 0.0 =>
                    {
                        p.shape = ir::Shape::Tube {
                            wall: args[0].value,
                        }
                    }
                    v => {
                        self.err(
                            "E0512",
                            v.span(),
                            "a shape is `box` or `tube(wall_thickness)`",
                        );
                    }
                },
                // Read with the scene's defaults by `material`, which also
                // reports unknown properties.
                _ => {}
            }
        }
        if !has_at {
            self.err(
                "E0515",
                object.span,
                format!("`{}` needs a position: `at (x, y, z)`", object.name),
            );
        }
        if !is_tool && !has_size {
            self.err(
                "E0515",
                object.span,
                format!("`{}` needs a size: `size (x, y, z)`", object.name),
            );
        }
        if let (ir::Shape::Tube { wall }, Some(size)) = (p.shape, p.size)
            && 2.0 * wall >= size[0]
        {
            self.err(
                "E0512",
                object.span,
                format!(
                    "`{}` is {} wide: its two walls of {wall} leave no channel",
                    object.name, size[0]
                ),
            );
        }
        (self.error_count() == before).then_some(p)
    }

    /// The `friction` and `restitution` of an entry; other keys are
    /// `others` (read elsewhere) or unknown.
    fn material(&mut self, props: &[Prop], others: &[&str]) -> Material {
        let mut m = Material::default();
        for p in props {
            match p.key.name.as_str() {
                "friction" => {
                    m.friction = self.num(&p.value, "a friction coefficient").and_then(|v| {
                        if v >= 0.0 {
                            Some(v)
                        } else {
                            self.err(
                                "E0512",
                                p.value.span(),
                                "a friction coefficient cannot be negative",
                            );
                            None
                        }
                    })
                }
                "restitution" => {
                    m.restitution = self.num(&p.value, "a restitution").and_then(|v| {
                        if (0.0..=1.0).contains(&v) {
                            Some(v)
                        } else {
                            self.err("E0512", p.value.span(), "a restitution lies in [0, 1]");
                            None
                        }
                    })
                }
                k if others.contains(&k) => {}
                _ => {
                    let valid: Vec<&str> = others
                        .iter()
                        .copied()
                        .chain(["friction", "restitution"])
                        .collect();
                    self.unknown_key(&p.key, &valid);
                }
            }
        }
        m
    }

    fn unknown_key(&mut self, key: &Ident, valid: &[&str]) {
        let list: Vec<String> = valid.iter().map(|v| format!("`{v}`")).collect();
        self.err(
            "E0513",
            key.span,
            format!("unknown property `{}`", key.name),
        )
        .help = Some(format!("the properties here are {}", list.join(", ")));
    }

    fn num(&mut self, v: &PropValue, what: &str) -> Option<f64> {
        match v {
            PropValue::Num(n) => Some(n.value),
            _ => {
                self.err("E0512", v.span(), format!("expected {what}"));
                None
            }
        }
    }

    fn tuple(&mut self, v: &PropValue, n: usize, what: &str) -> Option<Vec<f64>> {
        match v {
            PropValue::Tuple(xs, _) if xs.len() == n => Some(xs.iter().map(|x| x.value).collect()),
            _ => {
                self.err("E0512", v.span(), format!("expected {what}"));
                None
            }
        }
    }

    fn tuple3(&mut self, v: &PropValue, what: &str) -> Option<[f64; 3]> {
        let t = self.tuple(v, 3, what)?;
        Some([t[0], t[1], t[2]])
    }

    fn noise(&mut self, v: &PropValue) -> Option<ir::Noise> {
        match v {
            PropValue::Call(f, args, _) if f.name == "gaussian" && args.len() == 2 => {
                if args[1].value < 0.0 {
                    self.err(
                        "E0512",
                        args[1].span,
                        "a standard deviation cannot be negative",
                    );
                    return None;
                }
                Some(ir::Noise {
                    mean: args[0].value,
                    std_dev: args[1].value,
                })
            }
            _ => {
                self.err(
                    "E0512",
                    v.span(),
                    "noise is `gaussian(mean, standard_deviation)`",
                );
                None
            }
        }
    }

    /// A primitive state from extent entries.
    fn extents(&mut self, entries: &[ExtentEntry], name: Option<&str>) -> Option<ir::State> {
        let before = self.error_count();
        let mut st = ir::State {
            name: self.sym(name.unwrap_or("_")),
            extents: vec![],
        };
        let mut seen: Vec<(&str, Span)> = vec![];
        for e in entries {
            if let Some((_, prev)) = seen.iter().find(|(n, _)| *n == e.object.name) {
                let prev = *prev;
                self.push(
                    Diagnostic::error(
                        "E0523",
                        e.object.span,
                        format!("`{}` has two extents in this state", e.object.name),
                    )
                    .with_label(prev, "first given here"),
                );
                continue;
            }
            seen.push((&e.object.name, e.object.span));
            if !self.objects.contains_key(&e.object.name) && self.broken.contains(&e.object.name) {
                self.follow_on();
                continue;
            }
            if !self.objects.contains_key(&e.object.name) {
                let mut d = Diagnostic::error(
                    "E0511",
                    e.object.span,
                    format!("unknown object `{}`", e.object.name),
                );
                if let Some(n) =
                    super::closest(&e.object.name, self.objects.keys().map(String::as_str))
                {
                    d = d.with_help(format!("an object with a similar name exists: `{n}`"));
                }
                self.push(d);
                continue;
            }
            if e.values.len() != 4 {
                self.err(
                    "E0521",
                    e.span,
                    format!(
                        "an extent is (xmin, ymin, xmax, ymax), found {} numbers",
                        e.values.len()
                    ),
                );
                continue;
            }
            let v: Vec<f64> = e.values.iter().map(|n| n.value).collect();
            if v[0] > v[2] || v[1] > v[3] {
                self.err(
                    "E0522",
                    e.span,
                    "an extent's minimum lies beyond its maximum",
                )
                .help = Some("write (xmin, ymin, xmax, ymax)".into());
                continue;
            }
            let o = self.sym(&e.object.name);
            st.extents.push((
                o,
                ir::Extent {
                    xmin: v[0],
                    ymin: v[1],
                    xmax: v[2],
                    ymax: v[3],
                },
            ));
        }
        let ok = self.error_count() == before;
        if ok {
            let spans: Vec<Span> = entries.iter().map(|e| e.span).collect();
            self.state_geometry(&st, &spans);
        }
        ok.then_some(st)
    }

    fn state_ref(&mut self, r: &StateRef) -> Option<ir::State> {
        match r {
            StateRef::Inline(entries, _) => self.extents(entries, None),
            StateRef::Named(n) => match self.states.get(&n.name) {
                Some(&i) => Some(self.domain.states[i].clone()),
                None if self.defined_but_broken("state", &n.name) => {
                    self.follow_on();
                    None
                }
                None => {
                    self.err("E0703", n.span, format!("unknown state `{}`", n.name));
                    None
                }
            },
        }
    }

    /// A ground atom of a declared predicate (or a ground action call when `action`).
    fn ground_atom(&mut self, t: &Term) -> Option<ir::Term> {
        let before = self.error_count();
        let mut uses = VarUses::default();
        let Some((name, arity)) = callable(t) else {
            self.err("E0305", t.span, "expected an atom such as `p(a)`");
            return None;
        };
        match self.lookup(name, arity, t.span, false) {
            Lookup::Declared(p) => self.atom_args(p, args_of(t), Mode::Ground, &mut uses),
            Lookup::Builtin => {
                self.err(
                    "E0608",
                    t.span,
                    format!("the built-in `{name}/{arity}` is not a fact"),
                );
            }
            Lookup::Implicit | Lookup::Missing => {}
        }
        (self.error_count() == before).then(|| TermLowerer::new(&mut self.domain.symbols).lower(t))
    }

    fn demo(&mut self, d: &crate::ast::DemoDecl) {
        if !self.define("demo", &d.name) {
            return;
        }
        let before = self.error_count();
        let scene = match &d.scene {
            Some(s) if self.scenes.contains_key(&s.name) => Some(self.sym(&s.name)),
            Some(s) if self.defined_but_broken("scene", &s.name) => {
                self.follow_on();
                None
            }
            Some(s) => {
                self.err("E0701", s.span, format!("unknown scene `{}`", s.name));
                None
            }
            None => None,
        };
        let Some(action) = &d.action else {
            self.err(
                "E0704",
                d.name.span,
                "a demo needs `action name(args);`: the action the teacher showed",
            );
            return;
        };
        let Some(state) = &d.state else {
            self.err(
                "E0704",
                d.name.span,
                "a demo needs `state …`: what was observed when the action's effect held",
            );
            return;
        };
        let action_term = self.action_call(action);
        let state = self.state_ref(state);
        if self.error_count() > before {
            return;
        }
        if let (Some(action), Some(state)) = (action_term, state) {
            self.demos
                .insert(d.name.name.clone(), self.domain.demos.len());
            let name = self.sym(&d.name.name);
            self.domain.demos.push(ir::Demo {
                name,
                scene,
                action,
                state,
                span: Some(d.span),
            });
        }
    }

    /// A ground call of a declared action.
    fn action_call(&mut self, t: &Term) -> Option<ir::Term> {
        let Some((name, arity)) = callable(t) else {
            self.err(
                "E0702",
                t.span,
                "expected an action call such as `position_tool(hook_a, cube)`",
            );
            return None;
        };
        let Some(&ai) = self.actions.get(name) else {
            self.err("E0702", t.span, format!("unknown action `{name}`"));
            return None;
        };
        let params = self.domain.actions[ai].params.clone();
        if params.len() != arity {
            self.err(
                "E0702",
                t.span,
                format!(
                    "the action `{name}` takes {} argument{}, found {arity}",
                    params.len(),
                    if params.len() == 1 { "" } else { "s" }
                ),
            );
            return None;
        }
        let mut uses = VarUses::default();
        for (i, (a, p)) in args_of(t).iter().zip(params).enumerate() {
            self.arg(a, p.sort, Mode::Ground, &mut uses, name, i);
        }
        Some(TermLowerer::new(&mut self.domain.symbols).lower(t))
    }

    fn medium(&mut self, m: &Ident) -> Option<Medium> {
        match m.name.as_str() {
            "sim" => Some(Medium::Sim),
            "real" => Some(Medium::Real),
            _ => {
                self.err("E0713", m.span, format!("`{}` is not a medium", m.name)).help =
                    Some("the media are `sim` (the simulator) and `real` (the robot, or a second simulated world)".into());
                None
            }
        }
    }

    /// The concept a learning task or hypothesis is about: a derived predicate.
    fn concept(&mut self, c: &Ident) -> Option<ir::PredId> {
        let found: Vec<ir::PredId> = self
            .preds
            .iter()
            .filter(|((n, _), _)| self.domain.name(*n) == c.name)
            .map(|(_, p)| *p)
            .collect();
        match found.as_slice() {
            [p] if matches!(
                self.domain.pred(*p).kind,
                ir::PredKind::Derived | ir::PredKind::Fluent
            ) =>
            {
                Some(*p)
            }
            [p] => {
                let kind = format!("{:?}", self.domain.pred(*p).kind).to_lowercase();
                self.err(
                    "E0711",
                    c.span,
                    format!(
                        "`{}` is {kind}; a concept to learn must be a fluent or derived predicate",
                        c.name
                    ),
                );
                None
            }
            [] => {
                self.err("E0711", c.span, format!("unknown concept `{}`", c.name))
                    .help = Some(format!("declare it: `fluent {}(…);`", c.name));
                None
            }
            _ => {
                self.err(
                    "E0711",
                    c.span,
                    format!("`{}` is declared with several arities", c.name),
                );
                None
            }
        }
    }

    fn learn(&mut self, l: &LearnDecl) {
        let before = self.error_count();
        let concept = self.concept(&l.concept);
        if !self.demos.contains_key(&l.demo.name) && self.defined_but_broken("demo", &l.demo.name) {
            self.follow_on();
        } else if !self.demos.contains_key(&l.demo.name) {
            self.err(
                "E0712",
                l.demo.span,
                format!("unknown demo `{}`", l.demo.name),
            );
        }
        let mut media = vec![];
        for m in &l.media {
            if let Some(m) = self.medium(m) {
                media.push(m);
            }
        }
        if l.media.is_empty() {
            media = vec![Medium::Sim, Medium::Real];
        }
        let mut task = ir::LearnTask {
            concept: concept.unwrap_or(ir::PredId(0)),
            demo: self.sym(&l.demo.name),
            media,
            trials: 30,
            consecutive: 4,
            repeats: 5,
            camera_noise: None,
            actuator_noise: None,
            seed: None,
            places: vec![],
            tools: vec![],
            offer: 0,
            gap: ir::Gap::default(),
            span: Some(l.span),
        };
        let mut seen: Vec<String> = vec![];
        let mut places: Option<&Setting> = None;
        let mut pool: Option<&Setting> = None;
        let mut offer: Option<(u32, Span)> = None;
        for s in &l.settings {
            let (key, key_span) = setting_name(s, l.span);
            if seen.contains(&key) {
                self.err(
                    "E0714",
                    key_span,
                    format!("`{}` is set twice", key.replace('_', " ")),
                );
                continue;
            }
            seen.push(key.clone());
            if let [_, extra, ..] = s.values.as_slice()
                && key != "places"
                && key != "tools"
            {
                self.err(
                    "E0714",
                    extra.span(),
                    format!("`{}` takes one value", key.replace('_', " ")),
                );
                continue;
            }
            let Some(value) = s.values.first() else {
                continue;
            };
            let count = |cx: &mut Self, v: &PropValue| -> Option<u32> {
                match v {
                    PropValue::Num(n)
                        if n.value >= 1.0
                            && n.value.fract() == 0.0
                            && n.value <= f64::from(MAX_COUNT) =>
                    {
                        Some(n.value as u32)
                    }
                    PropValue::Num(n) if n.value.fract() == 0.0 && n.value > 1.0 => {
                        cx.err(
                            "E0714",
                            v.span(),
                            format!(
                                "`{}` is at most {MAX_COUNT}, not {}",
                                key.replace('_', " "),
                                n.text
                            ),
                        );
                        None
                    }
                    _ => {
                        cx.err(
                            "E0714",
                            v.span(),
                            format!("expected a whole number from 1 to {MAX_COUNT}"),
                        );
                        None
                    }
                }
            };
            match key.as_str() {
                "trials" => task.trials = count(self, value).unwrap_or(0),
                "consecutive" => task.consecutive = count(self, value).unwrap_or(0),
                "repeats" => task.repeats = count(self, value).unwrap_or(0),
                "places" => places = Some(s),
                "tools" => pool = Some(s),
                "offer" => {
                    offer = Some((count(self, value).unwrap_or(0), value.span()));
                }
                "seed" => match value {
                    PropValue::Num(n) if n.value >= 0.0 && n.value.fract() == 0.0 => {
                        task.seed = Some(n.value as u64)
                    }
                    v => {
                        self.err("E0714", v.span(), "a seed is a whole number");
                    }
                },
                "camera_noise" => task.camera_noise = self.noise(value),
                "actuator_noise" => task.actuator_noise = self.noise(value),
                _ => {
                    self.err("E0714", key_span, format!("unknown setting `{}`", key.replace('_', " ")))
                        .help = Some("the settings are `media`, `trials`, `consecutive`, `repeats`, `camera noise`, `actuator noise`, `seed`, `places`, `tools`, `offer` and a `real { … }` block".into());
                }
            }
        }
        task.gap = self.gap(l);
        if let Some(s) = places {
            task.places = self.places(s);
        }
        let demo = self
            .demos
            .get(&l.demo.name)
            .map(|&i| self.domain.demos[i].clone());
        if let (Some(demo), Some(concept)) = (&demo, concept) {
            self.concept_is_effect(l, demo, concept);
        }
        task.tools = self.tool_pool(pool, demo.as_ref());
        task.offer = match offer {
            Some((n, span)) => {
                if n as usize > task.tools.len() && n > 0 {
                    let pool_size = task.tools.len();
                    self.err(
                        "E0719",
                        span,
                        format!(
                            "`offer {n}` is more than the pool's {pool_size} tool{}",
                            if pool_size == 1 { "" } else { "s" }
                        ),
                    )
                    .help = Some("offer at most as many tools as the pool holds".into());
                }
                n
            }
            None => task.tools.len() as u32,
        };
        if task.consecutive > task.trials && task.trials > 0 {
            self.err(
                "E0715",
                l.span,
                format!(
                    "{} consecutive successes can never happen in {} trials",
                    task.consecutive, task.trials
                ),
            );
        }
        if self.error_count() == before {
            self.domain.learning.push(task);
        }
    }

    /// The `real { … }` block of a learning task: the simulated world that
    /// stands in for the robot (each setting once; `sim` takes no block).
    fn gap(&mut self, l: &LearnDecl) -> ir::Gap {
        let mut gap = ir::Gap::default();
        let mut seen_block = false;
        for b in &l.media_settings {
            match self.medium(&b.medium) {
                Some(Medium::Real) => {}
                Some(Medium::Sim) => {
                    self.err(
                        "E0714",
                        b.medium.span,
                        "the simulator's settings are the task's own: `sim` takes no block",
                    )
                    .help = Some(
                        "write them as settings of the task; a `real { … }` block sets the world that stands in for the robot".into(),
                    );
                    continue;
                }
                None => continue,
            }
            if seen_block {
                self.err("E0714", b.medium.span, "`real` is given twice");
                continue;
            }
            seen_block = true;
            let mut seen: Vec<String> = vec![];
            for s in &b.settings {
                let (key, key_span) = setting_name(s, b.span);
                let Some(first) = s.values.first() else {
                    continue;
                };
                // `camera offset (dx, dy, yaw)` reads as the key `camera`
                // and a call `offset(…)`: the call's name is the key's last
                // word and its arguments a tuple (a noise is a call).
                let owned;
                let (key, value) = match first {
                    PropValue::Call(f, args, span) if f.name != "gaussian" => {
                        owned = PropValue::Tuple(args.clone(), *span);
                        (format!("{key}_{}", f.name), &owned)
                    }
                    v => (key, v),
                };
                if seen.contains(&key) {
                    self.err(
                        "E0714",
                        key_span,
                        format!("`{}` is set twice", key.replace('_', " ")),
                    );
                    continue;
                }
                seen.push(key.clone());
                if let Some(extra) = s.values.get(1) {
                    self.err(
                        "E0714",
                        extra.span(),
                        format!("`{}` takes one value", key.replace('_', " ")),
                    );
                    continue;
                }
                match key.as_str() {
                    "friction" => match value {
                        PropValue::Num(n) if n.value >= 0.0 => gap.friction = Some(n.value),
                        v => {
                            self.err("E0714", v.span(), "a friction is a number of at least 0");
                        }
                    },
                    "camera_noise" => gap.camera_noise = self.noise(value),
                    "actuator_noise" => gap.actuator_noise = self.noise(value),
                    "camera_offset" => match value {
                        PropValue::Tuple(v, _) if v.len() == 3 => {
                            gap.camera_offset = Some([v[0].value, v[1].value, v[2].value]);
                        }
                        v => {
                            self.err(
                                "E0714",
                                v.span(),
                                "a camera offset is `(dx, dy, yaw)`: metres, metres, degrees",
                            );
                        }
                    },
                    "joint_offset" | "backlash" | "latency" | "tool_tolerance"
                    | "placement_jitter" => match value {
                        PropValue::Num(n) if n.value >= 0.0 => {
                            let slot = match key.as_str() {
                                "joint_offset" => &mut gap.joint_offset,
                                "backlash" => &mut gap.backlash,
                                "latency" => &mut gap.latency,
                                "tool_tolerance" => &mut gap.tool_tolerance,
                                _ => &mut gap.placement_jitter,
                            };
                            *slot = Some(n.value);
                        }
                        v => {
                            self.err(
                                "E0714",
                                v.span(),
                                format!("`{}` is a number of at least 0", key.replace('_', " ")),
                            );
                        }
                    },
                    "mass" | "camera_focal" => match value {
                        PropValue::Num(n) if n.value > 0.0 => {
                            let slot = if key == "mass" {
                                &mut gap.mass
                            } else {
                                &mut gap.camera_focal
                            };
                            *slot = Some(n.value);
                        }
                        v => {
                            self.err(
                                "E0714",
                                v.span(),
                                format!("`{}` is a factor above 0", key.replace('_', " ")),
                            );
                        }
                    },
                    _ => {
                        self.err(
                            "E0714",
                            key_span,
                            format!("unknown setting `{}` of `real`", key.replace('_', " ")),
                        )
                        .help = Some(
                            "the settings of `real` are `friction`, `camera noise`, `actuator noise`, `camera offset`, `camera focal`, `joint offset`, `backlash`, `latency`, `mass`, `tool tolerance` and `placement jitter`".into(),
                        );
                    }
                }
            }
        }
        gap
    }

    /// `places …;`: an enumerated sort (its values) or a list of values,
    /// each with a `place_centre(P, X, Y)` fact.
    fn places(&mut self, s: &Setting) -> Vec<ir::Symbol> {
        let mut names: Vec<(String, Span)> = vec![];
        for v in &s.values {
            let PropValue::Name(n) = v else {
                self.err(
                    "E0714",
                    v.span(),
                    "expected the name of a place or of a sort of places",
                );
                continue;
            };
            let values = self
                .sort_ids
                .get(&n.name)
                .map(|id| self.domain.sort(*id).values.clone());
            match values {
                Some(Some(vals)) if s.values.len() == 1 => {
                    for v in vals {
                        names.push((self.domain.name(v).to_string(), n.span));
                    }
                }
                Some(_) => {
                    self.err(
                        "E0718",
                        n.span,
                        format!(
                            "`{}` is a sort: name an enumerated sort alone, or list its values",
                            n.name
                        ),
                    );
                }
                None => names.push((n.name.clone(), n.span)),
            }
        }
        let mut out: Vec<ir::Symbol> = vec![];
        let mut listed: Vec<&str> = vec![];
        for (name, span) in &names {
            if listed.contains(&name.as_str()) {
                self.err(
                    "E0718",
                    *span,
                    format!("the place `{name}` is listed twice"),
                );
                continue;
            }
            listed.push(name);
            if !self.has_place_centre(name) {
                let known = self.enum_values.contains_key(name) || self.objects.contains_key(name);
                let msg = if known {
                    format!("the place `{name}` has no `place_centre({name}, X, Y)` fact")
                } else {
                    format!("unknown place `{name}`")
                };
                self.err("E0718", *span, msg).help = Some(format!(
                    "a place is a value with a centre: `place_centre({name}, 0.0, 0.5).`"
                ));
                continue;
            }
            out.push(self.sym(name));
        }
        out
    }

    /// Whether a `place_centre(name, X, Y)` clause exists.
    fn has_place_centre(&self, name: &str) -> bool {
        let d = &self.domain;
        let (Some(pc), Some(p)) = (d.symbols.get("place_centre"), d.symbols.get(name)) else {
            return false;
        };
        d.clauses.iter().any(|c| match &c.head {
            ir::Term::Compound(f, args) => {
                *f == pc && args.len() == 3 && args[0] == ir::Term::Atom(p)
            }
            _ => false,
        })
    }

    /// The concept must be an add effect of the demo's action (`E0717`):
    /// the learner explains the demo's outcome as that effect.
    fn concept_is_effect(&mut self, l: &LearnDecl, demo: &ir::Demo, concept: ir::PredId) {
        let Some((name, _)) = demo.action.key() else {
            return;
        };
        let Some(action) = self.domain.actions.iter().find(|a| a.name == name) else {
            return;
        };
        let want = self.domain.pred(concept).name;
        let arity = self.domain.pred(concept).args.len();
        if action.add.iter().any(|t| t.key() == Some((want, arity))) {
            return;
        }
        let action_name = self.domain.name(name).to_string();
        let mut d = Diagnostic::error(
            "E0717",
            l.concept.span,
            format!(
                "`{}` is not an effect of the demo's action `{action_name}`",
                l.concept.name
            ),
        )
        .with_help(format!(
            "learn a concept that `{action_name}` adds, or show an action that adds `{}`",
            l.concept.name
        ));
        // The demo's action as written (its item, else the whole demo).
        let written = self.items().find_map(|i| match i {
            Item::Demo(x) if x.name.name == l.demo.name => x.action.as_ref().map(|a| a.span),
            _ => None,
        });
        if let Some(span) = written.or(demo.span) {
            d = d.with_label(span, "the demo shows this action");
        }
        self.push(d);
    }

    /// `tools …;`: each a tool, placed in the demo's scene (when it has
    /// one), once; without the setting, every tool placed in that scene.
    fn tool_pool(&mut self, s: Option<&Setting>, demo: Option<&ir::Demo>) -> Vec<ir::Symbol> {
        let scene = demo
            .and_then(|d| d.scene)
            .and_then(|sc| self.domain.scenes.iter().find(|x| x.name == sc))
            .cloned();
        let is_tool = |d: &ir::Domain, n: ir::Symbol| d.tools.iter().any(|t| t.name == n);
        let Some(s) = s else {
            let Some(scene) = scene else {
                return vec![];
            };
            return scene
                .placements
                .iter()
                .map(|p| p.object)
                .filter(|o| is_tool(&self.domain, *o))
                .collect();
        };
        let mut out: Vec<ir::Symbol> = vec![];
        for v in &s.values {
            let PropValue::Name(n) = v else {
                self.err("E0714", v.span(), "expected the name of a tool");
                continue;
            };
            let sym = self.domain.symbols.get(&n.name);
            if self.broken.contains(&n.name) {
                self.follow_on();
                continue;
            }
            if sym.is_none_or(|t| !is_tool(&self.domain, t)) {
                let what = if self.objects.contains_key(&n.name) {
                    format!("`{}` is not a tool", n.name)
                } else {
                    format!("unknown tool `{}`", n.name)
                };
                self.err("E0719", n.span, what).help =
                    Some("the pool lists tools (`tool name = family(…);`)".into());
                continue;
            }
            let Some(sym) = sym else {
                continue;
            };
            if out.contains(&sym) {
                self.err(
                    "E0719",
                    n.span,
                    format!("the tool `{}` is listed twice", n.name),
                );
                continue;
            }
            if let Some(scene) = &scene
                && !scene.placements.iter().any(|p| p.object == sym)
            {
                let scene_name = self.domain.name(scene.name).to_string();
                self.err(
                    "E0719",
                    n.span,
                    format!(
                        "the tool `{}` is not placed in the demo's scene `{scene_name}`",
                        n.name
                    ),
                )
                .help = Some(format!(
                    "place it in `{scene_name}`, or leave it out of the pool"
                ));
                continue;
            }
            out.push(sym);
        }
        out
    }

    fn hypothesis(&mut self, h: &HypothesisDecl) {
        let before = self.error_count();
        let Some(concept) = self.concept(&h.concept) else {
            return;
        };
        let cname = h.concept.name.clone();
        let hg = self.clause(&h.hg, false, Some(&cname));
        let hs = self.clause(&h.hs, false, Some(&cname));
        let mut examples = vec![];
        for e in &h.examples {
            if let Some(ex) = self.example(e, concept) {
                examples.push(ex);
            }
        }
        if let (Some(hg), Some(hs)) = (hg, hs)
            && self.error_count() == before
        {
            let concept = self.sym(&cname);
            self.domain.hypotheses.push(ir::Hypothesis {
                concept,
                hg,
                hs,
                examples,
                span: Some(h.span),
            });
        }
    }

    /// `examples concept { … }`: each example checked as in a hypothesis.
    fn example_set(&mut self, set: &ExampleSetDecl) {
        let before = self.error_count();
        let Some(concept) = self.concept(&set.concept) else {
            return;
        };
        let examples: Vec<ir::Example> = set
            .examples
            .iter()
            .filter_map(|e| self.example(e, concept))
            .collect();
        if self.error_count() == before {
            let concept = self.sym(&set.concept.name);
            self.domain.example_sets.push(ir::ExampleSet {
                concept,
                examples,
                span: Some(set.span),
            });
        }
    }

    fn example(&mut self, e: &ExampleDecl, concept: ir::PredId) -> Option<ir::Example> {
        let label = match e.label.name.as_str() {
            "positive" => ir::Label::Positive,
            "negative" => ir::Label::Negative,
            _ => {
                self.err(
                    "E0722",
                    e.label.span,
                    format!("`{}` is not a label", e.label.name),
                )
                .help = Some("an example is `positive` or `negative`".into());
                return None;
            }
        };
        let medium = self.medium(&e.medium)?;
        if e.trial.value < 1.0 || e.trial.value.fract() != 0.0 {
            self.err(
                "E0722",
                e.trial.span,
                "a trial number is a whole number from 1",
            );
            return None;
        }
        let cname = self.domain.name(self.domain.pred(concept).name).to_string();
        if callable(&e.atom)
            .is_none_or(|(n, a)| n != cname || a != self.domain.pred(concept).args.len())
        {
            self.err(
                "E0723",
                e.atom.span,
                format!("an example of `{cname}` must be a `{cname}(…)` atom"),
            );
            return None;
        }
        let before = self.error_count();
        let place = e.place.as_ref().and_then(|p| {
            if self.has_place_centre(&p.name) {
                Some(self.sym(&p.name))
            } else {
                self.err(
                    "E0727",
                    p.span,
                    format!("`{}` is not a place: it has no `place_centre` fact", p.name),
                )
                .help = Some(format!(
                    "a place is a value with a centre: `place_centre({}, 0.0, 0.5).`",
                    p.name
                ));
                None
            }
        });
        let mut tools = vec![];
        for t in &e.tools {
            match self.domain.symbols.get(&t.name) {
                Some(sym) if self.domain.tools.iter().any(|x| x.name == sym) => tools.push(sym),
                _ => {
                    self.err("E0727", t.span, format!("`{}` is not a tool", t.name));
                }
            }
        }
        let success = match &e.success {
            Some(n) if (0.0..=1.0).contains(&n.value) => Some(n.value),
            Some(n) => {
                self.err(
                    "E0726",
                    n.span,
                    format!("a success rate lies in 0..1, found {}", n.text),
                )
                .help = Some(
                    "write the share of repeats that succeeded: `success 0.8` for 4 of 5".into(),
                );
                None
            }
            None => None,
        };
        let atom = self.ground_atom(&e.atom)?;
        let state = self.state_ref(&e.state)?;
        if self.error_count() > before {
            return None;
        }
        Some(ir::Example {
            label,
            trial: e.trial.value as u32,
            medium,
            atom,
            state,
            place,
            tools,
            success,
            unexplained: e.unexplained.as_ref().map(|s| s.value.clone()),
        })
    }

    fn problem(&mut self, p: &ProblemDecl) {
        if !self.define("problem", &p.name) {
            return;
        }
        let before = self.error_count();
        let scene = self.problem_scene(p);
        for o in &p.objects {
            let Some(s) = self.sort(&o.sort) else {
                continue;
            };
            for n in &o.names {
                if let Some(id) = self.add_object(n, s) {
                    self.problem_locals.push((self.domain.problems.len(), id));
                }
            }
        }
        let mut init = vec![];
        for t in &p.init {
            if let Some(a) = self.ground_atom(t) {
                self.init_not_ruled(t, &a);
                init.push(a);
            }
        }
        let resolved = self.resolve_goal(p, &init, scene).unwrap_or_default();
        let mut goal = vec![];
        for l in &resolved {
            if let Some(a) = self.ground_atom(&l.term) {
                goal.push(ir::Literal {
                    positive: !l.negated,
                    atom: a,
                });
            }
        }
        if self.error_count() == before {
            let name = self.sym(&p.name.name);
            // The domain's objects and this problem's own, not other problems'.
            let this = self.domain.problems.len();
            let objects = (0..self.domain.objects.len() as u32)
                .map(ir::ObjectId)
                .filter(|o| self.problem_may_use(*o, this))
                .collect();
            self.domain.problems.push(ir::Problem {
                name,
                objects,
                init,
                goal,
                scene,
                span: Some(p.span),
            });
        }
    }
}

impl Checker<'_> {
    /// An initial atom of a predicate defined by rules is an error
    /// (`E0618`): its rules decide it in every state, so the planner would
    /// refuse the problem at grounding.
    fn init_not_ruled(&mut self, t: &Term, atom: &ir::Term) {
        let Some((f, n)) = atom.key() else {
            return;
        };
        let d = &self.domain;
        let derived = d
            .predicates
            .iter()
            .any(|p| p.name == f && p.args.len() == n && p.kind == ir::PredKind::Derived);
        let ruled = d.clauses.iter().any(|c| c.head.key() == Some((f, n)));
        if derived && ruled {
            let name = d.name(f).to_string();
            self.err(
                "E0618",
                t.span,
                format!("`{name}` is defined by rules: an initial atom cannot set it"),
            )
            .help = Some(format!(
                "its rules decide `{name}` in every state: give the facts they derive it from"
            ));
        }
    }
}

/// The surface properties an entry sets.
#[derive(Debug, Default, Clone, Copy)]
struct Material {
    friction: Option<f64>,
    restitution: Option<f64>,
}

/// A learning setting's name, its words joined by `_` (`camera noise` is
/// `camera_noise`, as is a one-word `camera_noise`), and the span of its key
/// (`fallback` if it has no words, which the parser never produces).
fn setting_name(s: &Setting, fallback: Span) -> (String, Span) {
    let words: Vec<&str> = s.key.iter().map(|w| w.name.as_str()).collect();
    (words.join("_"), s.key_span().unwrap_or(fallback))
}

#[cfg(test)]
mod tests {
    use crate::SourceMap;
    use crate::ir;
    use crate::resolve::NoFiles;

    #[test]
    fn an_object_takes_its_own_friction_else_the_scenes_default() {
        let mut sources = SourceMap::new();
        let src = "object a, b: object;\nscene s {\n  a at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1) friction 0.9;\n  b at (0.5, 0.0, 0.05) size (0.1, 0.1, 0.1);\n  default friction 0.3 restitution 0.2;\n}\nscene plain {\n  a at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1);\n}";
        let id = sources.add("t.fab", src);
        let crate::Reported {
            value: d,
            diagnostics: diags,
        } = crate::compile(&mut sources, id, &mut NoFiles);
        assert!(diags.is_empty(), "{diags:?}");
        let d = d.unwrap_or_default();
        let got: Vec<(f64, f64)> = d
            .scenes
            .iter()
            .flat_map(|s| &s.placements)
            .map(|p| (p.friction, p.restitution))
            .collect();
        assert_eq!(
            got,
            [
                (0.9, 0.2),
                (0.3, 0.2),
                (ir::DEFAULT_FRICTION, ir::DEFAULT_RESTITUTION)
            ]
        );
    }
}
