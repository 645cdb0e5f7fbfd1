//! Spatial definitions: constraints must be linear in the parameters'
//! extents, `match` must be on an enumerated parameter and cover its values.
//! Constraints are normalised to `expr REL 0`.

use super::Checker;
use crate::ast::{BinOp, CmpOp, Constraint, Expr, Item, PredKind, SpatialBody};
use crate::diag::Diagnostic;
use crate::ir::{self, Attr, LinExpr, Rel, SortId};

/// The tolerance of `~=` where a definition gives none (metres).
pub const DEFAULT_TOLERANCE: f64 = 0.001;

fn attr(name: &str) -> Option<Attr> {
    Some(match name {
        "xmin" => Attr::Xmin,
        "xmax" => Attr::Xmax,
        "ymin" => Attr::Ymin,
        "ymax" => Attr::Ymax,
        "xmid" => Attr::Xmid,
        "ymid" => Attr::Ymid,
        "xsize" => Attr::Xsize,
        "ysize" => Attr::Ysize,
        _ => return None,
    })
}

impl Checker<'_> {
    pub(super) fn check_spatial(&mut self) {
        let decls = items_of!(self, Item::Pred);
        for p in decls {
            let Some(pid) = self.pred_id(&p.name.name, p.params.len()) else {
                continue;
            };
            if self.domain.pred(pid).span != Some(p.name.span) {
                continue;
            }
            if p.kind != PredKind::Spatial {
                if p.body.is_some() || p.tolerance.is_some() {
                    self.err(
                        "E0402",
                        p.name.span,
                        "only spatial predicates have constraint definitions",
                    )
                    .help = Some(format!(
                        "declare it as `spatial {}(…) {{ … }}`",
                        p.name.name
                    ));
                }
                continue;
            }
            let Some(body) = &p.body else {
                self.err(
                    "E0401",
                    p.span,
                    format!("the spatial predicate `{}` has no definition", p.name.name),
                )
                .help = Some(
                    "add constraints over the parameters' extents, e.g. `{ a.xmax <= b.xmin; }`"
                        .into(),
                );
                continue;
            };
            let mut params: Vec<(String, SortId)> = vec![];
            let sorts = self.domain.pred(pid).args.clone();
            for (param, s) in p.params.iter().zip(sorts.iter()) {
                match &param.name {
                    Some(n) => params.push((n.name.clone(), *s)),
                    None => {
                        self.err(
                            "E0403",
                            param.sort.span,
                            "parameters of a spatial predicate need names",
                        )
                        .help = Some(format!("write `x: {}`", param.sort.name));
                    }
                }
            }
            if params.len() != p.params.len() {
                continue;
            }
            let tolerance = match &p.tolerance {
                Some(t) if t.value < 0.0 => {
                    self.err("E0411", t.span, "a tolerance cannot be negative");
                    continue;
                }
                Some(t) => t.value,
                None => DEFAULT_TOLERANCE,
            };
            let body = match body {
                SpatialBody::All(cs) => match self.constraints(cs, &params, tolerance) {
                    Some(cs) => ir::SpatialBody::All(cs),
                    None => continue,
                },
                SpatialBody::Match { param, cases } => {
                    let Some(pi) = params.iter().position(|(n, _)| *n == param.name) else {
                        self.err(
                            "E0404",
                            param.span,
                            format!("`{}` is not a parameter of `{}`", param.name, p.name.name),
                        );
                        continue;
                    };
                    let s = params[pi].1;
                    let Some(values) = self.domain.sort(s).values.clone() else {
                        let sn_a = super::a(&self.sort_name(s));
                        self.err(
                            "E0407",
                            param.span,
                            format!(
                                "`match` needs an enumerated parameter, but `{}` is {sn_a}",
                                param.name
                            ),
                        )
                        .help = Some(
                            "declare the parameter with a sort like `sort side = left | right;`"
                                .into(),
                        );
                        continue;
                    };
                    let mut out: Vec<(ir::Symbol, Vec<ir::Constraint>)> = vec![];
                    let mut failed = false;
                    for c in cases {
                        let v = self.sym(&c.value.name);
                        if !values.contains(&v) {
                            let sn = self.sort_name(s);
                            self.err(
                                "E0408",
                                c.value.span,
                                format!("`{}` is not a value of `{sn}`", c.value.name),
                            );
                            failed = true;
                            continue;
                        }
                        if out.iter().any(|(x, _)| *x == v) {
                            self.err(
                                "E0409",
                                c.value.span,
                                format!("the case `{}` is given twice", c.value.name),
                            );
                            failed = true;
                            continue;
                        }
                        match self.constraints(&c.constraints, &params, tolerance) {
                            Some(cs) => out.push((v, cs)),
                            None => failed = true,
                        }
                    }
                    let missing: Vec<String> = values
                        .iter()
                        .filter(|v| !out.iter().any(|(x, _)| x == *v))
                        .filter(|v| !cases.iter().any(|c| c.value.name == self.domain.name(**v)))
                        .map(|v| format!("`{}`", self.domain.name(*v)))
                        .collect();
                    if !missing.is_empty() {
                        let sn = self.sort_name(s);
                        self.push(
                            Diagnostic::error(
                                "E0410",
                                param.span,
                                format!("the cases do not cover {} of `{sn}`", missing.join(", ")),
                            )
                            .with_primary_label("matched here")
                            .with_help("add a case for every value of the sort"),
                        );
                        failed = true;
                    }
                    if failed {
                        continue;
                    }
                    // In the sort's order.
                    out.sort_by_key(|(v, _)| values.iter().position(|x| x == v));
                    ir::SpatialBody::Cases {
                        param: pi as u32,
                        cases: out,
                    }
                }
            };
            self.domain.spatial.push(ir::SpatialDef {
                pred: pid,
                params: sorts,
                tolerance,
                body,
            });
        }
    }

    fn constraints(
        &mut self,
        cs: &[Constraint],
        params: &[(String, SortId)],
        tol: f64,
    ) -> Option<Vec<ir::Constraint>> {
        let mut out = vec![];
        let mut ok = true;
        for c in cs {
            let (l, r) = (self.linear(&c.lhs, params), self.linear(&c.rhs, params));
            let (Some(l), Some(r)) = (l, r) else {
                ok = false;
                continue;
            };
            if matches!(c.op, CmpOp::Lt | CmpOp::Gt) {
                self.strict(c);
                ok = false;
                continue;
            }
            // Normalise to `e REL 0`.
            let (e, rel, tolerance) = match c.op {
                CmpOp::Le => (sub(l, r), Rel::Le, 0.0),
                CmpOp::Lt => (sub(l, r), Rel::Lt, 0.0),
                CmpOp::Ge => (sub(r, l), Rel::Le, 0.0),
                CmpOp::Gt => (sub(r, l), Rel::Lt, 0.0),
                CmpOp::Eq => (sub(l, r), Rel::Eq, 0.0),
                CmpOp::Approx => (sub(l, r), Rel::Eq, tol),
            };
            if e.terms.is_empty() {
                self.push(
                    Diagnostic::warning(
                        "W0004",
                        c.span,
                        "this constraint mentions no object's extent",
                    )
                    .with_note("it is always true or always false"),
                );
            }
            out.push(ir::Constraint {
                expr: e,
                rel,
                tolerance,
                span: Some(c.span),
            });
        }
        ok.then_some(out)
    }

    /// A strict `<` or `>` is an error: the pose solver (`solve p(…)`) works
    /// on closed sets, as linear programming does, so its best target lies on
    /// the boundary that a strict comparison excludes; and on measured extents
    /// the boundary has no width, so `<=` means the same.
    fn strict(&mut self, c: &Constraint) {
        let op = c.op.as_str();
        let (fix, clear) = if c.op == CmpOp::Lt {
            ("<=", "a.xmax <= b.xmin - 0.01")
        } else {
            (">=", "a.xmin >= b.xmax + 0.01")
        };
        self.push(
            Diagnostic::error(
                "E0412",
                c.span,
                format!("a strict `{op}` cannot be met exactly by the pose solver"),
            )
            .with_primary_label(format!("`{op}` here"))
            .with_note("the solver finds targets on the boundary of the region, which `<` and `>` exclude; on measured extents the boundary has no width")
            .with_help(format!("write `{fix}`, or keep a clearance: `{clear}`")),
        );
    }

    fn linear(&mut self, e: &Expr, params: &[(String, SortId)]) -> Option<LinExpr> {
        crate::terms::with_stack(|| {
            Some(match e {
                Expr::Num(n) => LinExpr {
                    terms: vec![],
                    constant: n.value,
                },
                Expr::Name(i) => {
                    self.err(
                        "E0404",
                        i.span,
                        format!("`{}` alone is not a number", i.name),
                    )
                    .help = Some(format!(
                        "constraints use the parameters' extents, e.g. `{}.xmin`",
                        i.name
                    ));
                    return None;
                }
                Expr::Attr { object, attr: a } => {
                    let Some(pi) = params.iter().position(|(n, _)| *n == object.name) else {
                        let names: Vec<String> =
                            params.iter().map(|(n, _)| format!("`{n}`")).collect();
                        self.err(
                            "E0404",
                            object.span,
                            format!("`{}` is not a parameter", object.name),
                        )
                        .help = Some(format!("the parameters are {}", names.join(", ")));
                        return None;
                    };
                    let Some(at) = attr(&a.name) else {
                        self.err("E0405", a.span, format!("unknown attribute `{}`", a.name))
                            .help = Some(
                            "an extent has xmin, xmax, ymin, ymax, xmid, ymid, xsize and ysize"
                                .into(),
                        );
                        return None;
                    };
                    LinExpr {
                        terms: vec![(1.0, pi as u32, at)],
                        constant: 0.0,
                    }
                }
                Expr::Neg(x, _) => scale(self.linear(x, params)?, -1.0),
                Expr::Bin(op, a, b) => {
                    let (l, r) = (self.linear(a, params)?, self.linear(b, params)?);
                    match op {
                        BinOp::Add => add(l, r),
                        BinOp::Sub => sub(l, r),
                        BinOp::Mul => {
                            if l.terms.is_empty() {
                                scale(r, l.constant)
                            } else if r.terms.is_empty() {
                                scale(l, r.constant)
                            } else {
                                self.err("E0406", e.span(), "this product of two extents is not linear")
                                    .help = Some("spatial constraints must be linear: multiply extents only by numbers".into());
                                return None;
                            }
                        }
                        BinOp::Div => {
                            if !r.terms.is_empty() {
                                self.err("E0406", e.span(), "dividing by an extent is not linear");
                                return None;
                            }
                            if r.constant == 0.0 {
                                self.err("E0406", b.span(), "division by zero");
                                return None;
                            }
                            scale(l, 1.0 / r.constant)
                        }
                    }
                }
            })
        })
    }
}

fn scale(mut e: LinExpr, k: f64) -> LinExpr {
    for t in &mut e.terms {
        t.0 *= k;
    }
    e.constant *= k;
    e
}

fn add(mut a: LinExpr, b: LinExpr) -> LinExpr {
    for (c, p, at) in b.terms {
        match a.terms.iter_mut().find(|(_, q, bt)| *q == p && *bt == at) {
            Some(t) => t.0 += c,
            None => a.terms.push((c, p, at)),
        }
    }
    a.terms.retain(|t| t.0 != 0.0);
    a.constant += b.constant;
    a
}

fn sub(a: LinExpr, b: LinExpr) -> LinExpr {
    add(a, scale(b, -1.0))
}
