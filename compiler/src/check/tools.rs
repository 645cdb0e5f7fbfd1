//! Tools: families, instances, geometry checks, and the structural facts
//! derived from each concrete tool (`attached`, `attached_side`,
//! `attached_end`, `attached_angle`, `num_attachment`, `narrower`,
//! `part_of`, `handle_of`).

use super::Checker;
use crate::ast::{
    AngleSpec, AttachDecl, AttachPos, AttachSide, BinOp, Expr, Ident, Item, PartDecl, ToolDecl,
};
use crate::diag::Diagnostic;
use crate::ir::{self, Term};
use crate::span::Span;

/// `x` rounded to nine decimals, so that `0.4 - 0.012` is written `0.388`.
fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// Evaluates a numeric expression of a tool definition.
pub(super) fn eval(e: &Expr, env: &[(String, f64)]) -> Result<f64, (Span, String)> {
    crate::terms::with_stack(|| {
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
                        self.broken.insert(inst.name.name.clone());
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
                        self.mark_broken(fam, &inst.name);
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
                    if args.len() != inst.args.len() {
                        self.mark_broken(fam, &inst.name);
                    } else {
                        let family = Some((self.sym(&fam.name.name), args.clone()));
                        // The family's shape was checked once where it is
                        // defined; here only what depends on the values.
                        let mark = self.diags.len();
                        self.instantiate(
                            fam, &args, &inst.name, inst.span, family, tool_sort, part_sort,
                        );
                        let new = self.diags.split_off(mark);
                        for d in new {
                            if matches!(d.code, "E0509" | "E0510" | "E0103") {
                                self.push(d.with_label(inst.span, "in this instance"));
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// Records that the tool `name` (of definition `decl`) was not built,
    /// its errors reported: uses of it and of its parts' objects are
    /// follow-on errors.
    fn mark_broken(&mut self, decl: &ToolDecl, name: &Ident) {
        self.broken.insert(name.name.clone());
        for p in &decl.parts {
            self.broken.insert(format!("{}_{}", name.name, p.name.name));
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
        let mark = self.diags.len();
        for (i, p) in t.parts.iter().enumerate() {
            match self.part(p, i, &parts, &env, &t.name.name) {
                Some(part) => parts.push(part),
                None => break,
            }
        }
        // Where a part may sit depends on the sizes: each instance checks it.
        let tail = self.diags.split_off(mark);
        self.diags
            .extend(tail.into_iter().filter(|d| d.code != "E0510"));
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
            self.mark_broken(decl, name);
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
                    if self.part_object_clash(&obj.name, name, &p.name)
                        || self.add_object(&obj, part_sort).is_none()
                    {
                        ok = false;
                    }
                    parts.push(part);
                }
                None => ok = false,
            }
        }
        if !ok {
            self.mark_broken(decl, name);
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
                let base = earlier[to].bar;
                Some(self.attachment(a, to, base, bar, env)?)
            }
        };
        Some(ir::Part {
            name: self.sym(&p.name.name),
            object: self.sym(&format!("{tool}_{}", p.name.name)),
            bar,
            attachment,
        })
    }

    /// Checks an attachment's end, position, side and angle, and works out
    /// its offset and lean.
    fn attachment(
        &mut self,
        a: &AttachDecl,
        to: usize,
        base: ir::Bar,
        bar: ir::Bar,
        env: &[(String, f64)],
    ) -> Option<ir::Attachment> {
        // The end, side and angle are each checked, so that one run reports
        // every error of the attachment.
        let end = a.at.end();
        let end_ok = matches!(end.name.as_str(), "front" | "back");
        if !end_ok {
            self.err("E0507", end.span, format!("`{}` is not an end", end.name))
                .help = Some("an end is `front` or `back`".into());
        }
        let side = match &a.side {
            AttachSide::Side(s) if matches!(s.name.as_str(), "left" | "right") => {
                Some(Some(s.name.as_str()))
            }
            AttachSide::Side(s) => {
                self.err("E0507", s.span, format!("`{}` is not a side", s.name))
                    .help = Some("a side is `left` or `right`, or the part lies `across`".into());
                None
            }
            AttachSide::Across(_) => Some(None),
        };
        let angle = self.attach_angle(&a.angle, env);
        let (true, Some(side), Some((class, degrees))) = (end_ok, side, angle) else {
            return None;
        };
        let offset = self.attach_offset(&a.at, base, bar, env)?;
        let other = if end.name == "back" { "front" } else { "back" };
        let lean = match class {
            "right_angle" => None,
            _ if degrees < 90.0 => Some(self.sym(other)),
            _ => Some(self.sym(&end.name)),
        };
        Some(ir::Attachment {
            to: to as u32,
            end: self.sym(&end.name),
            offset,
            side: side.map(|s| self.sym(s)),
            angle: self.sym(class),
            degrees,
            lean,
        })
    }

    /// The class and degrees of an attachment's angle.
    fn attach_angle(
        &mut self,
        angle: &AngleSpec,
        env: &[(String, f64)],
    ) -> Option<(&'static str, f64)> {
        match angle {
            AngleSpec::Class(c) => match c.name.as_str() {
                "right_angle" => Some(("right_angle", 90.0)),
                "acute" => Some(("acute", 45.0)),
                "obtuse" => Some(("obtuse", 135.0)),
                _ => {
                    self.err("E0507", c.span, format!("`{}` is not an angle", c.name))
                        .help = Some(
                        "an angle is `right_angle`, `acute`, `obtuse` or degrees in (0, 180)"
                            .into(),
                    );
                    None
                }
            },
            AngleSpec::Degrees(e) => match eval(e, env) {
                Ok(v) if v > 0.0 && v < 180.0 => Some((ir::angle_class(v), v)),
                Ok(v) => {
                    self.err(
                        "E0507",
                        e.span(),
                        format!("an angle must lie in (0, 180) degrees, this one is {v}"),
                    );
                    None
                }
                Err((s, m)) => {
                    self.err("E0502", s, m);
                    None
                }
            },
        }
    }

    /// The gap (metres) between the named end of the base and the attached
    /// part's near face; the part must lie within the base's length.
    fn attach_offset(
        &mut self,
        at: &AttachPos,
        base: ir::Bar,
        bar: ir::Bar,
        env: &[(String, f64)],
    ) -> Option<f64> {
        let travel = base.length - bar.width;
        let (offset, span) = match at {
            AttachPos::End(e) => (0.0, e.span),
            AttachPos::Offset {
                amount, percent, ..
            } => {
                let v = match eval(amount, env) {
                    Ok(v) => v,
                    Err((s, m)) => {
                        self.err("E0502", s, m);
                        return None;
                    }
                };
                if *percent && !(0.0..=100.0).contains(&v) {
                    self.err(
                        "E0510",
                        amount.span(),
                        format!("a position in percent lies in [0, 100], this one is {v}"),
                    );
                    return None;
                }
                let offset = if *percent { v / 100.0 * travel } else { v };
                (round9(offset), amount.span())
            }
        };
        if travel < -1e-9 || offset < 0.0 || offset > travel + 1e-9 {
            self.err(
                "E0510",
                span,
                format!(
                    "the part would hang off its base: it is {} wide and its near face {offset} from the end of a base {} long",
                    bar.width, base.length
                ),
            )
            .help = Some(format!(
                "the near face may lie from 0 to {} from the end",
                round9(travel.max(0.0))
            ));
            return None;
        }
        Some(offset)
    }

    fn fact(&mut self, pred: &str, args: Vec<Term>) -> Option<Term> {
        self.pred_id(pred, args.len())?;
        Some(Term::Compound(self.sym(pred), args))
    }

    /// `attached`, `attached_side` (both sides for a part across its base),
    /// `attached_end` (each end the part lies within
    /// [`ir::ATTACHED_END_TOLERANCE`] of), `attached_angle`, `attached_at`
    /// (the gap from each end), `attached_across` and `attached_lean`.
    fn attachment_facts(&mut self, base: &ir::Part, p: &ir::Part, a: &ir::Attachment) -> Vec<Term> {
        let atom = |s: ir::Symbol| Term::Atom(s);
        let (h, k) = (atom(base.object), atom(p.object));
        let named = self.domain.name(a.end).to_string();
        let other = if named == "back" { "front" } else { "back" };
        let far = round9(base.bar.length - p.bar.width - a.offset);
        let gaps = [(self.sym(&named), a.offset), (self.sym(other), far)];
        let sides = match a.side {
            Some(s) => vec![s],
            None => vec![self.sym("left"), self.sym("right")],
        };
        let mut wanted: Vec<(&str, Vec<Term>)> = vec![("attached", vec![])];
        for s in sides {
            wanted.push(("attached_side", vec![atom(s)]));
        }
        for (e, gap) in gaps {
            if gap <= ir::ATTACHED_END_TOLERANCE + 1e-9 {
                wanted.push(("attached_end", vec![atom(e)]));
            }
        }
        wanted.push(("attached_angle", vec![atom(a.angle)]));
        for (e, gap) in gaps {
            wanted.push(("attached_at", vec![atom(e), Term::Float(gap)]));
        }
        if a.side.is_none() {
            wanted.push(("attached_across", vec![]));
        }
        if let Some(l) = a.lean {
            wanted.push(("attached_lean", vec![atom(l)]));
        }
        let mut facts = vec![];
        for (pred, extra) in wanted {
            let mut args = vec![h.clone(), k.clone()];
            args.extend(extra);
            if let Some(f) = self.fact(pred, args) {
                facts.push(f);
            }
        }
        facts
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
            let base = &parts[a.to as usize];
            facts.extend(self.attachment_facts(base, p, a));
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

#[cfg(test)]
mod tests {
    use crate::ir::{self, Term};
    use crate::resolve::NoFiles;
    use crate::{Diagnostic, SourceMap};

    fn compile(src: &str) -> (Option<ir::Domain>, Vec<Diagnostic>) {
        let mut sources = SourceMap::new();
        let id = sources.add("t.fab", format!("use std::tools;\n{src}"));
        let r = crate::compile(&mut sources, id, &mut NoFiles);
        (r.value, r.diagnostics)
    }

    /// The structural facts of `pred` as text, e.g. `attached_end(t_handle,t_bar,back)`.
    fn facts(d: &ir::Domain, pred: &str) -> Vec<String> {
        let show = |t: &Term| match t {
            Term::Atom(s) => d.name(*s).to_string(),
            Term::Int(i) => i.to_string(),
            Term::Float(f) => f.to_string(),
            _ => "?".into(),
        };
        d.tools
            .iter()
            .flat_map(|t| &t.facts)
            .filter_map(|f| match f {
                Term::Compound(p, args) if d.name(*p) == pred => Some(format!(
                    "{pred}({})",
                    args.iter().map(show).collect::<Vec<_>>().join(",")
                )),
                _ => None,
            })
            .collect()
    }

    fn domain(src: &str) -> ir::Domain {
        let (d, diags) = compile(src);
        assert!(diags.is_empty(), "{diags:?}");
        d.unwrap_or_default()
    }

    #[test]
    fn a_t_is_one_crossbar_reaching_both_sides() {
        let d = domain(
            "tool t {\n  part handle: bar(0.4, 0.02, 0.02);\n  part bar: bar(0.1, 0.02, 0.02) attached to handle at back, across, angle right_angle;\n}",
        );
        assert_eq!(facts(&d, "num_attachment")[0], "num_attachment(t_handle,1)");
        assert_eq!(
            facts(&d, "attached_side"),
            [
                "attached_side(t_handle,t_bar,left)",
                "attached_side(t_handle,t_bar,right)"
            ]
        );
        assert_eq!(
            facts(&d, "attached_across"),
            ["attached_across(t_handle,t_bar)"]
        );
    }

    #[test]
    fn attached_end_holds_only_near_an_end() {
        let d = domain(
            "tool mid {\n  part handle: bar(0.4, 0.02, 0.02);\n  part hook: bar(0.1, 0.02, 0.02) attached to handle at 50 percent from front, side left, angle 90;\n}\ntool near {\n  part handle: bar(0.4, 0.02, 0.02);\n  part hook: bar(0.1, 0.02, 0.02) attached to handle at 0.005 from back, side left, angle 90;\n}",
        );
        assert_eq!(
            facts(&d, "attached_end"),
            ["attached_end(near_handle,near_hook,back)"]
        );
        assert_eq!(
            facts(&d, "attached_at"),
            [
                "attached_at(mid_handle,mid_hook,front,0.19)",
                "attached_at(mid_handle,mid_hook,back,0.19)",
                "attached_at(near_handle,near_hook,back,0.005)",
                "attached_at(near_handle,near_hook,front,0.375)",
            ]
        );
    }

    #[test]
    fn an_angled_hook_leans_and_a_nearly_right_one_does_not() {
        let d = domain(
            "tool barb {\n  part handle: bar(0.4, 0.02, 0.02);\n  part hook: bar(0.1, 0.02, 0.02) attached to handle at back, side right, angle 60;\n}\ntool square {\n  part handle: bar(0.4, 0.02, 0.02);\n  part hook: bar(0.1, 0.02, 0.02) attached to handle at back, side right, angle 89.9;\n}",
        );
        assert_eq!(
            facts(&d, "attached_lean"),
            ["attached_lean(barb_handle,barb_hook,front)"]
        );
        assert_eq!(
            facts(&d, "attached_angle"),
            [
                "attached_angle(barb_handle,barb_hook,acute)",
                "attached_angle(square_handle,square_hook,right_angle)",
            ]
        );
    }

    #[test]
    fn a_family_position_is_checked_in_each_instance() {
        let (_, diags) = compile(
            "tool slider(o: number) {\n  part handle: bar(0.4, 0.02, 0.02);\n  part hook: bar(0.1, 0.02, 0.02) attached to handle at o from back, side right, angle 90;\n}\ntool fine = slider(0.3);\ntool off = slider(0.5);",
        );
        let codes: Vec<&str> = diags.iter().map(|d| d.code).collect();
        assert_eq!(codes, ["E0510"]);
    }
}
