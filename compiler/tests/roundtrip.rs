//! Print and parse are inverses.
//!
//! - Every `.fab` file under `domains/` and `stdlib/` (found by the one
//!   walker, `tests/src/walk.rs`: no hand-written list) is written in the
//!   canonical layout, `print(parse(f)) == f` byte for byte, and
//!   `print ∘ parse ∘ print = print` for it; every comment survives, also
//!   when comments are sprinkled into the files.
//! - For generated trees of every item kind, `parse(print(ast)) == ast`
//!   modulo spans, without diagnostics.

use faber_compiler::FileId;
use faber_compiler::ast::Module;
use faber_compiler::print;
use faber_compiler::syntax::parse;

/// Every shipped file with its text, named relative to the workspace.
fn shipped() -> Vec<(String, String)> {
    crate::walk::shipped_fab_files()
        .into_iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (crate::walk::display(&p), text)
        })
        .collect()
}

fn parse_clean(name: &str, text: &str) -> Module {
    let (m, d) = parse(FileId(0), text);
    assert!(
        d.is_empty(),
        "{name}: diagnostics {d:#?}\n--- text ---\n{text}"
    );
    m
}

fn fmt(name: &str, text: &str) -> String {
    print::module(&parse_clean(name, text), text)
}

#[test]
fn shipped_files_are_fixed_points() {
    let files = shipped();
    for must in ["stdlib/lists.fab", "domains/blocks/blocks.fab"] {
        assert!(
            files.iter().any(|(name, _)| name == must),
            "the walk missed {must}: {:?}",
            files.iter().map(|(n, _)| n).collect::<Vec<_>>()
        );
    }
    for (name, text) in &files {
        let once = fmt(name, text);
        let twice = fmt(name, &once);
        assert_eq!(once, twice, "{name}: print∘parse∘print ≠ print");
        let a = parse_clean(name, text).without_spans();
        let b = parse_clean(name, &once).without_spans();
        assert_eq!(a.items, b.items, "{name}: printing changed the tree");
        assert_eq!(
            comment_texts(&a),
            comment_texts(&b),
            "{name}: printing lost or changed comments"
        );
    }
    for (c, text) in &files {
        let once = fmt(c, text);
        if once != *text {
            let diff: Vec<String> = once
                .lines()
                .zip(text.lines())
                .enumerate()
                .filter(|(_, (a, b))| a != b)
                .take(5)
                .map(|(i, (a, b))| format!("line {}:\n  printed: {a}\n  file:    {b}", i + 1))
                .collect();
            panic!("{c}: not in canonical layout\n{}", diff.join("\n"));
        }
    }
}

/// Comments at the end of every line, on a line of their own before every
/// third line and inside every fifth: all kept, and the result a fixed point.
#[test]
fn sprinkled_comments_are_kept_and_stable() {
    for (name, text) in shipped() {
        let mut src = String::new();
        for (i, line) in text.lines().enumerate() {
            if i % 3 == 0 {
                src.push_str(&format!("% own {i}\n"));
            }
            match line.find(", ") {
                Some(k) if i % 5 == 0 => {
                    src.push_str(&line[..k + 2]);
                    src.push_str(&format!("/* in {i} */ "));
                    src.push_str(&line[k + 2..]);
                }
                _ => src.push_str(line),
            }
            if !line.trim().is_empty() && !line.contains('%') {
                src.push_str(&format!(" % end {i}"));
            }
            src.push('\n');
        }
        let m = parse_clean(&name, &src);
        let once = print::module(&m, &src);
        for c in &m.comments {
            assert!(once.contains(&c.text), "{name}: lost {:?}\n{once}", c.text);
        }
        let back = parse_clean(&name, &once);
        assert_eq!(
            back.without_spans().items,
            m.without_spans().items,
            "{name}"
        );
        assert_eq!(
            comment_texts(&back),
            comment_texts(&m),
            "{name}: comments reordered"
        );
        assert_eq!(
            print::module(&back, &once),
            once,
            "{name}: not a fixed point"
        );
    }
}

fn comment_texts(m: &Module) -> Vec<&str> {
    m.comments.iter().map(|c| c.text.as_str()).collect()
}

// ---------------------------------------------------------------- generated trees

mod arb {
    //! proptest strategies for trees the grammar can express: every span is
    //! the dummy, names avoid keywords, numbers carry the text they read from.

    use faber_compiler::ast::*;
    use faber_compiler::ast_eq::DUMMY;
    use proptest::collection::vec;
    use proptest::option;
    use proptest::prelude::*;

    const KEYWORDS: &[&str] = &[
        "module",
        "use",
        "sort",
        "object",
        "structural",
        "spatial",
        "derived",
        "tolerance",
        "match",
        "tool",
        "part",
        "attached",
        "to",
        "at",
        "side",
        "angle",
        "across",
        "percent",
        "default",
        "behaviour",
        "action",
        "pre",
        "add",
        "del",
        "does",
        "solve",
        "not",
        "scene",
        "robot",
        "camera",
        "state",
        "demo",
        "learn",
        "from",
        "media",
        "then",
        "hypothesis",
        "hg",
        "hs",
        "example",
        "examples",
        "in",
        "problem",
        "init",
        "goal",
        "as",
        "with",
        "where",
        "is",
        "mod",
        "rem",
        "div",
        "xor",
        "true",
        "std",
        "e",
        "positive",
        "negative",
        "sim",
    ];

    pub fn name() -> impl Strategy<Value = String> {
        "[a-z][a-z0-9_]{0,6}".prop_filter("keyword", |s| !KEYWORDS.contains(&s.as_str()))
    }

    pub fn ident() -> impl Strategy<Value = Ident> {
        name().prop_map(|name| Ident { name, span: DUMMY })
    }

    fn idents(lo: usize, hi: usize) -> impl Strategy<Value = Vec<Ident>> {
        vec(ident(), lo..=hi)
    }

    /// A world item's name as another module names it: `a` or `m::a`.
    fn qname() -> impl Strategy<Value = Ident> {
        vec(name(), 1..=2).prop_map(|ns| Ident {
            name: ns.join("::"),
            span: DUMMY,
        })
    }

    fn number_text(signed: bool) -> impl Strategy<Value = String> {
        let body = prop_oneof![
            "[0-9]{1,4}",
            "[0-9]{1,3}\\.[0-9]{1,3}",
            "[0-9]\\.[0-9]{1,2}[eE][+-]?[0-9]{1,2}",
        ];
        (body, any::<bool>())
            .prop_map(move |(b, neg)| if signed && neg { format!("-{b}") } else { b })
    }

    fn number(signed: bool) -> impl Strategy<Value = Number> {
        number_text(signed).prop_map(|text| Number {
            value: text.parse().unwrap_or(0.0),
            text,
            span: DUMMY,
        })
    }

    fn text() -> impl Strategy<Value = String> {
        "[ -~\n\té%\\\\\"'λ]{0,8}"
    }

    fn param(named: bool) -> impl Strategy<Value = Param> {
        (option::of(ident()), ident()).prop_map(move |(n, sort)| Param {
            name: if named { n } else { None },
            sort,
        })
    }

    fn params(lo: usize) -> impl Strategy<Value = Vec<Param>> {
        vec(prop_oneof![param(true), param(false)], lo..=3)
    }

    // ------------------------------------------------------------ terms

    fn atom_name() -> impl Strategy<Value = String> {
        prop_oneof![
            4 => name(),
            1 => prop::sample::select(vec![
                "[]", "{}", "!", ";", ",", "|", "+", "-", "*", "=", "\\+", ":-", "<", "hello world",
                "Abc", "_x", "", "it's", "back\\slash", "new\nline", "%", "/*", "é", "is", "mod",
                "not", "solve", "true", "0", "[|]", "a.b", "f(x)",
            ])
            .prop_map(str::to_string),
        ]
    }

    fn var_name() -> impl Strategy<Value = String> {
        "[A-Z_][A-Za-z0-9_]{0,4}".prop_filter("anonymous", |s| s != "_")
    }

    fn float() -> impl Strategy<Value = f64> {
        prop_oneof![
            prop::sample::select(vec![
                0.0,
                -0.0,
                1.0,
                -2.5,
                0.1,
                1e100,
                1.5e-7,
                123456789.125
            ]),
            prop::num::f64::NORMAL | prop::num::f64::ZERO | prop::num::f64::SUBNORMAL,
        ]
    }

    fn leaf() -> impl Strategy<Value = TermKind> {
        prop_oneof![
            var_name().prop_map(TermKind::Var),
            Just(TermKind::Anon),
            atom_name().prop_map(TermKind::Atom),
            prop_oneof![
                any::<i64>().prop_filter("min", |i| *i != i64::MIN),
                -20i64..20
            ]
            .prop_map(TermKind::Int),
            float().prop_map(TermKind::Float),
            text().prop_map(TermKind::Str),
        ]
    }

    fn functor() -> impl Strategy<Value = String> {
        prop_oneof![
            3 => name(),
            4 => prop::sample::select(vec![
                ":-", "-->", ";", "->", "*->", ",", "=", "\\=", "==", "=..", "is", "<", ">=", "=<",
                "@<", ":", "+", "-", "/\\", "xor", "*", "/", "//", "mod", "<<", "**", "^", "\\+",
                "\\", "{}", "[]", "|", "hello world", "!", "not", "solve",
            ])
            .prop_map(str::to_string),
        ]
    }

    fn term_kind() -> impl Strategy<Value = TermKind> {
        leaf().prop_recursive(4, 24, 3, |inner| {
            let t = inner.prop_map(|kind| Term { kind, span: DUMMY });
            prop_oneof![
                (functor(), vec(t.clone(), 1..=3)).prop_map(|(functor, args)| conj(functor, args)),
                (vec(t.clone(), 1..=3), option::of(t.prop_map(Box::new)))
                    .prop_map(|(items, tail)| TermKind::List { items, tail }),
            ]
        })
    }

    /// A compound, with a conjunction on the right of another merged into
    /// it as the reader makes one `,` of a chain (`a, (b, c)` is `a, b, c`).
    fn conj(functor: String, mut args: Vec<Term>) -> TermKind {
        if functor == "," && args.len() >= 2 {
            let last_is_conj = matches!(args.last().map(|t| &t.kind),
                Some(TermKind::Compound { functor, args }) if functor == "," && args.len() >= 2);
            if last_is_conj
                && let Some(Term {
                    kind: TermKind::Compound { args: rest, .. },
                    ..
                }) = args.pop()
            {
                args.extend(rest);
            }
        }
        TermKind::Compound { functor, args }
    }

    pub fn term() -> impl Strategy<Value = Term> {
        term_kind().prop_map(|kind| Term { kind, span: DUMMY })
    }

    /// A clause head: anything but `:-`/2, which the parser splits.
    fn head() -> impl Strategy<Value = Term> {
        term().prop_filter("neck", |t| {
            !matches!(&t.kind, TermKind::Compound { functor, args } if functor == ":-" && args.len() == 2)
        })
    }

    pub fn clause() -> impl Strategy<Value = Clause> {
        (head(), option::of(term())).prop_map(|(head, body)| Clause {
            head,
            body,
            span: DUMMY,
        })
    }

    /// A clause with a long body, so that it is printed broken.
    fn long_clause() -> impl Strategy<Value = Clause> {
        (head(), vec(term(), 2..=12)).prop_map(|(head, goals)| {
            // The reader's conjunction: one `,` with a goal per argument.
            let mut it = goals.into_iter().rev();
            let mut body = it.next().unwrap_or(Term {
                kind: TermKind::Atom("true".into()),
                span: DUMMY,
            });
            for g in it {
                body = Term {
                    kind: conj(",".into(), vec![g, body]),
                    span: DUMMY,
                };
            }
            Clause {
                head,
                body: Some(body),
                span: DUMMY,
            }
        })
    }

    fn any_clause() -> impl Strategy<Value = Clause> {
        prop_oneof![3 => clause(), 1 => long_clause()]
    }

    fn literal() -> impl Strategy<Value = Literal> {
        (any::<bool>(), term()).prop_map(|(negated, term)| Literal {
            negated,
            term,
            span: DUMMY,
        })
    }

    // ------------------------------------------------------------ expressions

    fn expr() -> impl Strategy<Value = Expr> {
        let leaf = prop_oneof![
            number(false).prop_map(Expr::Num),
            ident().prop_map(Expr::Name),
            (ident(), ident()).prop_map(|(object, attr)| Expr::Attr { object, attr }),
        ];
        leaf.prop_recursive(3, 12, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(|e| Expr::Neg(Box::new(e), DUMMY)),
                (
                    prop::sample::select(vec![BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div]),
                    inner.clone(),
                    inner
                )
                    .prop_map(|(op, a, b)| Expr::Bin(op, Box::new(a), Box::new(b))),
            ]
        })
    }

    fn constraint() -> impl Strategy<Value = Constraint> {
        let op = prop::sample::select(vec![
            CmpOp::Le,
            CmpOp::Lt,
            CmpOp::Ge,
            CmpOp::Gt,
            CmpOp::Eq,
            CmpOp::Approx,
        ]);
        (expr(), op, expr()).prop_map(|(lhs, op, rhs)| Constraint {
            lhs,
            op,
            rhs,
            span: DUMMY,
        })
    }

    fn body() -> impl Strategy<Value = SpatialBody> {
        let case = (ident(), vec(constraint(), 1..=4)).prop_map(|(value, constraints)| Case {
            value,
            constraints,
            span: DUMMY,
        });
        prop_oneof![
            vec(constraint(), 1..=4).prop_map(SpatialBody::All),
            (ident(), vec(case, 0..=3))
                .prop_map(|(param, cases)| SpatialBody::Match { param, cases }),
        ]
    }

    // ------------------------------------------------------------ items

    fn prop_value() -> impl Strategy<Value = PropValue> {
        prop_oneof![
            number(true).prop_map(PropValue::Num),
            vec(number(true), 1..=3).prop_map(|v| PropValue::Tuple(v, DUMMY)),
            ident().prop_map(PropValue::Name),
            (ident(), vec(number(true), 0..=3)).prop_map(|(f, v)| PropValue::Call(f, v, DUMMY)),
            text().prop_map(|s| PropValue::Str(s, DUMMY)),
        ]
    }

    fn prop_(key: BoxedStrategy<Ident>) -> impl Strategy<Value = Prop> {
        (key, prop_value()).prop_map(|(key, value)| Prop { key, value })
    }

    fn scene_key() -> BoxedStrategy<Ident> {
        prop_oneof![
            ident(),
            prop::sample::select(vec![
                "at",
                "size",
                "shape",
                "mass",
                "noise",
                "resolution",
                "friction",
                "restitution",
            ])
            .prop_map(|s| Ident {
                name: s.into(),
                span: DUMMY
            }),
        ]
        .boxed()
    }

    fn setting_key() -> BoxedStrategy<Ident> {
        prop_oneof![
            ident(),
            prop::sample::select(vec!["camera_noise", "trials", "max_trials", "camera"]).prop_map(
                |s| Ident {
                    name: s.into(),
                    span: DUMMY
                }
            ),
        ]
        .boxed()
    }

    /// A learning setting: a one-word key, or a two-word one (`camera
    /// noise`) before any value but a tuple, which would read as a call.
    fn setting() -> impl Strategy<Value = Setting> {
        let noise = Ident {
            name: "noise".into(),
            span: DUMMY,
        };
        prop_oneof![
            (setting_key(), vec(prop_value(), 1..=3)).prop_map(|(key, values)| Setting {
                key: vec![key],
                values,
            }),
            (setting_key(), vec(prop_value(), 1..=3))
                .prop_filter("a tuple after two words", |(_, v)| {
                    !matches!(v.first(), Some(PropValue::Tuple(..)))
                })
                .prop_map(move |(first, values)| Setting {
                    key: vec![first, noise.clone()],
                    values,
                }),
        ]
    }

    /// `real { settings }` in a learning task.
    fn medium_block() -> impl Strategy<Value = MediumBlock> {
        (ident(), vec(setting(), 0..=2)).prop_map(|(medium, settings)| MediumBlock {
            medium,
            settings,
            span: DUMMY,
        })
    }

    fn extents() -> impl Strategy<Value = Vec<ExtentEntry>> {
        vec(
            (ident(), vec(number(true), 1..=4)).prop_map(|(object, values)| ExtentEntry {
                object,
                values,
                span: DUMMY,
            }),
            0..=3,
        )
    }

    fn state_ref() -> impl Strategy<Value = StateRef> {
        prop_oneof![
            qname().prop_map(StateRef::Named),
            extents().prop_map(|e| StateRef::Inline(e, DUMMY)),
        ]
    }

    fn object_decl() -> impl Strategy<Value = ObjectDecl> {
        (idents(1, 3), ident()).prop_map(|(names, sort)| ObjectDecl {
            names,
            sort,
            span: DUMMY,
        })
    }

    fn pred() -> impl Strategy<Value = PredDecl> {
        let kind = prop::sample::select(vec![
            PredKind::Structural,
            PredKind::Spatial,
            PredKind::Fluent,
            PredKind::Derived,
        ]);
        let def = option::of((option::of(number(true)), body()));
        (kind, ident(), params(0), def).prop_map(|(kind, name, params, def)| {
            let (tolerance, body) = match def {
                Some((t, b)) => (t, Some(b)),
                None => (None, None),
            };
            PredDecl {
                kind,
                name,
                params,
                tolerance,
                body,
                span: DUMMY,
            }
        })
    }

    fn tool() -> impl Strategy<Value = ToolDecl> {
        let angle = prop_oneof![
            ident().prop_map(AngleSpec::Class),
            expr().prop_map(AngleSpec::Degrees)
        ];
        let at = prop_oneof![
            ident().prop_map(AttachPos::End),
            (expr(), any::<bool>(), ident()).prop_map(|(amount, percent, from)| {
                AttachPos::Offset {
                    amount,
                    percent,
                    from,
                }
            }),
        ];
        let side = prop_oneof![
            ident().prop_map(AttachSide::Side),
            Just(AttachSide::Across(DUMMY)),
        ];
        let attach = (ident(), at, side, angle).prop_map(|(to, at, side, angle)| AttachDecl {
            to,
            at,
            side,
            angle,
        });
        let part = (ident(), ident(), vec(expr(), 1..=3), option::of(attach)).prop_map(
            |(name, shape, dims, attach)| PartDecl {
                name,
                shape,
                dims,
                attach,
                span: DUMMY,
            },
        );
        (ident(), params(0), vec(part, 0..=3)).prop_map(|(name, params, parts)| ToolDecl {
            name,
            params,
            parts,
            span: DUMMY,
        })
    }

    fn call() -> impl Strategy<Value = Call> {
        let arg = prop_oneof![
            3 => term().prop_map(CallArg::Term),
            1 => term().prop_map(|t| CallArg::Solve(t, DUMMY)),
        ];
        (ident(), vec(arg, 0..=3)).prop_map(|(name, args)| Call {
            name,
            args,
            span: DUMMY,
        })
    }

    fn action() -> impl Strategy<Value = ActionDecl> {
        (
            ident(),
            params(0),
            vec(literal(), 0..=4),
            vec(term(), 0..=3),
            vec(term(), 0..=3),
            vec(call(), 0..=2),
        )
            .prop_map(|(name, params, pre, add, del, does)| ActionDecl {
                name,
                params,
                pre,
                add,
                del,
                does,
                span: DUMMY,
            })
    }

    fn scene() -> impl Strategy<Value = SceneDecl> {
        let entry = prop_oneof![
            (text(), vec(prop_(scene_key()), 0..=2)).prop_map(|(path, props)| {
                SceneEntry::Robot {
                    path,
                    props,
                    span: DUMMY,
                }
            }),
            (ident(), vec(prop_(scene_key()), 0..=3)).prop_map(|(name, props)| {
                SceneEntry::Camera {
                    name,
                    props,
                    span: DUMMY,
                }
            }),
            vec(prop_(scene_key()), 0..=3)
                .prop_map(|props| SceneEntry::Default { props, span: DUMMY }),
            (ident(), vec(prop_(scene_key()), 0..=3)).prop_map(|(object, props)| {
                SceneEntry::Place {
                    object,
                    props,
                    span: DUMMY,
                }
            }),
        ];
        (ident(), option::of(qname()), vec(entry, 0..=4)).prop_map(|(name, base, entries)| {
            SceneDecl {
                name,
                base,
                entries,
                span: DUMMY,
            }
        })
    }

    fn example() -> impl Strategy<Value = ExampleDecl> {
        let why = option::of(text().prop_map(|value| StrLit { value, span: DUMMY }));
        let notes = (
            option::of(ident()),
            idents(0, 3),
            option::of(number(true)),
            why,
        );
        (number(false), ident(), ident(), term(), state_ref(), notes).prop_map(
            |(trial, label, medium, atom, state, (place, tools, success, unexplained))| {
                ExampleDecl {
                    trial,
                    label,
                    medium,
                    atom,
                    state,
                    place,
                    tools,
                    success,
                    unexplained,
                    span: DUMMY,
                }
            },
        )
    }

    fn hypothesis() -> impl Strategy<Value = HypothesisDecl> {
        // `hg: :- b.` does not parse: hypothesis clauses have real heads.
        let c = || {
            any_clause().prop_filter(
                "directive",
                |c| !matches!(&c.head.kind, TermKind::Atom(a) if a == ":-"),
            )
        };
        (ident(), c(), c(), vec(example(), 0..=2)).prop_map(|(concept, hg, hs, examples)| {
            HypothesisDecl {
                concept,
                hg,
                hs,
                examples,
                span: DUMMY,
            }
        })
    }

    pub fn item() -> impl Strategy<Value = Item> {
        prop_oneof![
            ident().prop_map(Item::Module),
            idents(2, 3).prop_map(|path| Item::Use(Use {
                target: UseTarget::Std(path),
                alias: None,
                names: None,
                span: DUMMY
            })),
            (text(), option::of(ident()), option::of(idents(0, 2))).prop_map(
                |(file, alias, names)| Item::Use(Use {
                    target: UseTarget::File(file),
                    names: if alias.is_some() { None } else { names },
                    alias,
                    span: DUMMY
                })
            ),
            (ident(), idents(0, 2), option::of(idents(1, 3))).prop_map(
                |(name, parents, values)| {
                    Item::Sort(SortDecl {
                        name,
                        parents,
                        values,
                        span: DUMMY,
                    })
                }
            ),
            object_decl().prop_map(Item::Object),
            pred().prop_map(Item::Pred),
            any_clause().prop_map(Item::Clause),
            any_clause().prop_map(Item::Clause),
            tool().prop_map(Item::Tool),
            (ident(), ident(), vec(expr(), 0..=3)).prop_map(|(name, family, args)| {
                Item::ToolInstance(ToolInstance {
                    name,
                    family,
                    args,
                    span: DUMMY,
                })
            }),
            (ident(), params(0)).prop_map(|(name, params)| Item::Behaviour(BehaviourDecl {
                name,
                params,
                span: DUMMY
            })),
            action().prop_map(Item::Action),
            scene().prop_map(Item::Scene),
            (ident(), extents()).prop_map(|(name, entries)| Item::State(StateDecl {
                name,
                entries,
                span: DUMMY
            })),
            (
                ident(),
                option::of(qname()),
                option::of(term()),
                option::of(state_ref())
            )
                .prop_map(|(name, scene, action, state)| Item::Demo(DemoDecl {
                    name,
                    scene,
                    action,
                    state,
                    span: DUMMY,
                })),
            (
                ident(),
                qname(),
                idents(0, 3),
                vec(setting(), 0..=3),
                vec(medium_block(), 0..=2)
            )
                .prop_map(|(concept, demo, media, settings, media_settings)| {
                    Item::Learn(LearnDecl {
                        concept,
                        demo,
                        media,
                        settings,
                        media_settings,
                        span: DUMMY,
                    })
                }),
            hypothesis().prop_map(Item::Hypothesis),
            (ident(), vec(example(), 0..=3)).prop_map(|(concept, examples)| {
                Item::Examples(ExampleSetDecl {
                    concept,
                    examples,
                    span: DUMMY,
                })
            }),
            (
                ident(),
                option::of(qname()),
                vec(object_decl(), 0..=2),
                vec(term(), 0..=3),
                vec(literal(), 0..=3),
                vec(literal(), 0..=2)
            )
                .prop_map(|(name, scene, objects, init, goal, conds)| Item::Problem(
                    ProblemDecl {
                        name,
                        scene,
                        objects,
                        init,
                        // `where` follows a goal literal.
                        goal_where: if goal.is_empty() { vec![] } else { conds },
                        goal,
                        span: DUMMY,
                    }
                )),
        ]
    }

    pub fn module() -> impl Strategy<Value = Module> {
        vec(item(), 0..=6).prop_map(|items| Module {
            file: faber_compiler::FileId(0),
            items,
            comments: vec![],
        })
    }
}

use proptest::prelude::*;

/// 1000 cases, or `PROPTEST_CASES`.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn generated_modules_round_trip(m in arb::module()) {
        let text = print::module(&m, "");
        let (back, diags) = parse(FileId(0), &text);
        prop_assert!(diags.is_empty(), "diagnostics {:#?}\n--- printed ---\n{}", diags, text);
        prop_assert_eq!(back.without_spans(), m.without_spans(), "--- printed ---\n{}", text);
        // Printing what was read back gives the same text.
        prop_assert_eq!(print::module(&back, &text), text);
    }

    #[test]
    fn generated_terms_round_trip(t in arb::term()) {
        let text = print::term(&t);
        let back = faber_compiler::syntax::parse_term(FileId(0), &text);
        prop_assert!(back.value.is_some(), "{:?}\n--- printed ---\n{}", back, text);
        if let Some(back) = back.value {
            prop_assert_eq!(back.without_spans(), t.without_spans(), "--- printed ---\n{}", text);
        }
    }
}
