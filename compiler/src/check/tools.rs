//! Tools: families, instances, geometry checks, and the structural facts
//! derived from each concrete tool (`attached`, `attached_side`,
//! `attached_end`, `attached_angle`, `num_attachment`, `narrower`,
//! `part_of`, `handle_of`).

use super::Checker;
use crate::ast::{AngleSpec, BinOp, Expr, Ident, Item, PartDecl, ToolDecl};
use crate::diag::Diagnostic;
use crate::ir::{self, Term};
use crate::span::Span;

/// Evaluates a numeric expression of a tool definition.
pub(super) fn eval(e: &Expr, env: &[(String, f64)]) -> Result<f64, (Span, String)> {
    Ok(match e {
        Expr::Num(n) => n.value,
        Expr::Name(i) => match env.iter().find(|(n, _)| *n == i.name) {
            Some((_, v)) => *v,
            None => return Err((i.span, format!("unknown name `{}`", i.name))),
        },
        Expr::Attr { object, .. } => {
            return Err((
                e.span(),
                format!(
                    "`{}.…` refers to an object's extent, which a tool's size cannot use",
                    object.name
                ),
            ));
        }
        Expr::Neg(x, _) => -eval(x, env)?,
        Expr::Bin(op, a, b) => {
            let (a, b) = (eval(a, env)?, eval(b, env)?);
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => {
                    if b == 0.0 {
                        return Err((e.span(), "division by zero".into()));
                    }
                    a / b
                }
            }
        }
    })
}

impl<'p> Checker<'p> {
    pub(super) fn collect_tools(&mut self) {
        let items: Vec<&'p Item> = self.items().collect();
        let has_tools = items
            .iter()
            .any(|i| matches!(i, Item::Tool(_) | Item::ToolInstance(_)));
        if !has_tools {
            return;
        }
        let (Some(&tool_sort), Some(&part_sort)) =
            (self.sort_ids.get("tool"), self.sort_ids.get("part"))
        else {
            if let Some(first) = items
                .iter()
                .find(|i| matches!(i, Item::Tool(_) | Item::ToolInstance(_)))
            {
                self.push(
                    Diagnostic::error(
                        "E0501",
                        first.span(),
                        "tools need the sorts `tool` and `part`",
                    )
                    .with_help("add `use std::tools;` at the top of the file"),
                );
            }
            return;
        };
        for item in &items {
            if let Item::Tool(t) = item
                && !t.params.is_empty()
            {
                if self.define("tool", &t.name) {
                    self.families.insert(t.name.name.clone(), t);
                    self.check_family(t);
                }
                for p in &t.params {
                    if p.sort.name != "number" {
                        self.err(
                            "E0508",
                            p.sort.span,
                            "parameters of a tool family must be numbers",
                        )
                        .primary_label = format!("`{}` is not `number`", p.sort.name);
                    }
                    if p.name.is_none() {
                        self.err(
                            "E0508",
                            p.sort.span,
                            "parameters of a tool family need names",
                        );
                    }
                }
            }
        }
        for item in items {
            match item {
                Item::Tool(t) if t.params.is_empty() => {
                    self.instantiate(t, &[], &t.name, t.span, None, tool_sort, part_sort);
                }
                Item::ToolInstance(inst) => {
                    let Some(fam) = self.families.get(&inst.family.name).copied() else {
                        let mut d = Diagnostic::error(
                            "E0504",
                            inst.family.span,
                            format!("unknown tool family `{}`", inst.family.name),
                        );
                        if let Some(n) = super::closest(
                            &inst.family.name,
                            self.families.keys().map(String::as_str),
                        ) {
                            d = d.with_help(format!("a family with a similar name exists: `{n}`"));
                        }
                        self.push(d);
                        continue;
                    };
                    if fam.params.len() != inst.args.len() {
                        self.push(
                            Diagnostic::error(
                                "E0503",
                                inst.span,
                                format!(
                                    "the family `{}` takes {} argument{}, found {}",
                                    fam.name.name,
                                    fam.params.len(),
                                    if fam.params.len() == 1 { "" } else { "s" },
                                    inst.args.len()
                                ),
                            )
                            .with_label(fam.name.span, "family defined here"),
                        );
                        continue;
                    }
                    let mut args = vec![];
                    for a in &inst.args {
                        match eval(a, &[]) {
                            Ok(v) => args.push(v),
                            Err((s, m)) => {
                                self.err("E0502", s, m);
                            }
                        }
                    }
                    if args.len() == inst.args.len() {
                        let family = Some((self.sym(&fam.name.name), args.clone()));
                        // The family's shape was checked once where it is
                        // defined; here only what depends on the values.
                        let mark = self.diags.len();
                        self.instantiate(
                            fam, &args, &inst.name, inst.span, family, tool_sort, part_sort,
                        );
                        let new = self.diags.split_off(mark);
                        for d in new {
                            if d.code == "E0509" || d.code == "E0103" {
                                self.push(d.with_label(inst.span, "in this instance"));
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// Checks a family's parts once, with every parameter set to 1.
    fn check_family(&mut self, t: &ToolDecl) {
        let env: Vec<(String, f64)> = t
            .params
            .iter()
            .filter_map(|p| p.name.as_ref().map(|n| (n.name.clone(), 1.0)))
            .collect();
        if t.parts.is_empty() {
            self.err(
                "E0506",
                t.name.span,
                "a tool needs at least one part (its handle)",
            );
            return;
        }
        let mut parts: Vec<ir::Part> = vec![];
        for (i, p) in t.parts.iter().enumerate() {
            match self.part(p, i, &parts, &env, &t.name.name) {
                Some(part) => parts.push(part),
                None => return,
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn instantiate(
        &mut self,
        decl: &ToolDecl,
        args: &[f64],
        name: &Ident,
        span: Span,
        family: Option<(ir::Symbol, Vec<f64>)>,
        tool_sort: ir::SortId,
        part_sort: ir::SortId,
    ) {
        let env: Vec<(String, f64)> = decl
            .params
            .iter()
            .zip(args)
            .filter_map(|(p, v)| p.name.as_ref().map(|n| (n.name.clone(), *v)))
            .collect();
        if decl.parts.is_empty() {
            self.err(
                "E0506",
                decl.name.span,
                "a tool needs at least one part (its handle)",
            );
            return;
        }
        if self.add_object(name, tool_sort).is_none() {
            return;
        }
        let mut parts: Vec<ir::Part> = vec![];
        let mut ok = true;
        for (i, p) in decl.parts.iter().enumerate() {
            match self.part(p, i, &parts, &env, &name.name) {
                Some(part) => {
                    if parts.iter().any(|q| q.name == part.name) {
                        self.err(
                            "E0103",
                            p.name.span,
                            format!("the part `{}` is defined twice", p.name.name),
                        );
                        ok = false;
                        continue;
                    }
                    let obj = Ident {
                        name: format!("{}_{}", name.name, p.name.name),
                        span: name.span,
                    };
                    if self.add_object(&obj, part_sort).is_none() {
                        ok = false;
                    }
                    parts.push(part);
                }
                None => ok = false,
            }
        }
        if !ok {
            return;
        }
        let facts = self.derive_facts(&name.name, &parts);
        let tool = ir::ToolDef {
            name: self.sym(&name.name),
            family,
            parts,
            facts,
            span: Some(span),
        };
        self.domain.tools.push(tool);
    }

    fn part(
        &mut self,
        p: &PartDecl,
        index: usize,
        earlier: &[ir::Part],
        env: &[(String, f64)],
        tool: &str,
    ) -> Option<ir::Part> {
        if p.shape.name != "bar" {
            self.err(
                "E0508",
                p.shape.span,
                format!("unknown part shape `{}`", p.shape.name),
            )
            .help = Some("parts are bars: `bar(length, width, height)` in metres".into());
            return None;
        }
        if p.dims.len() != 3 {
            self.err(
                "E0508",
                p.span,
                format!(
                    "`bar` takes 3 sizes (length, width, height), found {}",
                    p.dims.len()
                ),
            );
            return None;
        }
        let mut dims = [0.0; 3];
        for (k, e) in p.dims.iter().enumerate() {
            match eval(e, env) {
                Ok(v) if v > 0.0 && v.is_finite() => dims[k] = v,
                Ok(v) => {
                    self.err(
                        "E0509",
                        e.span(),
                        format!("sizes must be positive, this one is {v}"),
                    )
                    .notes
                    .push(format!("in tool `{tool}`"));
                    return None;
                }
                Err((s, m)) => {
                    self.err("E0502", s, m);
                    return None;
                }
            }
        }
        let bar = ir::Bar {
            length: dims[0],
            width: dims[1],
            height: dims[2],
        };
        let attachment = match (&p.attach, index) {
            (None, 0) => None,
            (Some(a), 0) => {
                self.err(
                    "E0506",
                    a.to.span,
                    "the first part of a tool is its handle and hangs on nothing",
                )
                .help = Some("list the handle first, then the parts attached to it".into());
                return None;
            }
            (None, _) => {
                self.err(
                    "E0506",
                    p.name.span,
                    format!("the part `{}` is not attached to anything", p.name.name),
                )
                .help =
                    Some("add `attached to handle at back, side right, angle right_angle`".into());
                return None;
            }
            (Some(a), _) => {
                let Some(to) = earlier
                    .iter()
                    .position(|q| self.domain.name(q.name) == a.to.name)
                else {
                    self.err(
                        "E0505",
                        a.to.span,
                        format!("no earlier part is called `{}`", a.to.name),
                    )
                    .help = Some("a part can be attached only to a part listed before it".into());
                    return None;
                };
                if !matches!(a.end.name.as_str(), "front" | "back") {
                    self.err(
                        "E0507",
                        a.end.span,
                        format!("`{}` is not an end", a.end.name),
                    )
                    .help = Some("an end is `front` or `back`".into());
                    return None;
                }
                if !matches!(a.side.name.as_str(), "left" | "right") {
                    self.err(
                        "E0507",
                        a.side.span,
                        format!("`{}` is not a side", a.side.name),
                    )
                    .help = Some("a side is `left` or `right`".into());
                    return None;
                }
                let (class, degrees) = match &a.angle {
                    AngleSpec::Class(c) => match c.name.as_str() {
                        "right_angle" => ("right_angle", 90.0),
                        "acute" => ("acute", 45.0),
                        "obtuse" => ("obtuse", 135.0),
                        _ => {
                            self.err("E0507", c.span, format!("`{}` is not an angle", c.name)).help =
                                Some("an angle is `right_angle`, `acute`, `obtuse` or degrees in (0, 180)".into());
                            return None;
                        }
                    },
                    AngleSpec::Degrees(e) => match eval(e, env) {
                        Ok(v) if v > 0.0 && v < 180.0 => {
                            let class = if (v - 90.0).abs() < 1e-9 {
                                "right_angle"
                            } else if v < 90.0 {
                                "acute"
                            } else {
                                "obtuse"
                            };
                            (class, v)
                        }
                        Ok(v) => {
                            self.err(
                                "E0507",
                                e.span(),
                                format!("an angle must lie in (0, 180) degrees, this one is {v}"),
                            );
                            return None;
                        }
                        Err((s, m)) => {
                            self.err("E0502", s, m);
                            return None;
                        }
                    },
                };
                Some(ir::Attachment {
                    to: to as u32,
                    end: self.sym(&a.end.name),
                    side: self.sym(&a.side.name),
                    angle: self.sym(class),
                    degrees,
                })
            }
        };
        Some(ir::Part {
            name: self.sym(&p.name.name),
            object: self.sym(&format!("{tool}_{}", p.name.name)),
            bar,
            attachment,
        })
    }

    fn fact(&mut self, pred: &str, args: Vec<Term>) -> Option<Term> {
        self.pred_id(pred, args.len())?;
        Some(Term::Compound(self.sym(pred), args))
    }

    fn derive_facts(&mut self, tool: &str, parts: &[ir::Part]) -> Vec<Term> {
        let mut facts = vec![];
        let atom = |s: ir::Symbol| Term::Atom(s);
        let tool_sym = self.sym(tool);
        for (i, p) in parts.iter().enumerate() {
            if let Some(f) = self.fact("part_of", vec![atom(p.object), atom(tool_sym)]) {
                facts.push(f);
            }
            if i == 0
                && let Some(f) = self.fact("handle_of", vec![atom(p.object), atom(tool_sym)])
            {
                facts.push(f);
            }
        }
        for p in parts {
            let Some(a) = &p.attachment else { continue };
            let base = parts[a.to as usize].object;
            let (h, k) = (atom(base), atom(p.object));
            for (pred, extra) in [
                ("attached", None),
                ("attached_side", Some(a.side)),
                ("attached_end", Some(a.end)),
                ("attached_angle", Some(a.angle)),
            ] {
                let mut args = vec![h.clone(), k.clone()];
                args.extend(extra.map(atom));
                if let Some(f) = self.fact(pred, args) {
                    facts.push(f);
                }
            }
        }
        for (i, p) in parts.iter().enumerate() {
            let n = parts
                .iter()
                .filter(|q| q.attachment.as_ref().is_some_and(|a| a.to as usize == i))
                .count();
            if let Some(f) = self.fact("num_attachment", vec![atom(p.object), Term::Int(n as i64)])
            {
                facts.push(f);
            }
        }
        for a in parts {
            for b in parts {
                if a.bar.width < b.bar.width
                    && let Some(f) = self.fact("narrower", vec![atom(a.object), atom(b.object)])
                {
                    facts.push(f);
                }
            }
        }
        facts
    }
}
