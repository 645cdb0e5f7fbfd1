//! Lowers pest's tree to the AST: one method per item kind, Prolog
//! operators by a Pratt parser whose precedence levels are derived from the
//! one operator table ([`crate::ops`]; a test here checks the grammar's
//! operator rules against it), and quoted text unescaped (the inverse of
//! [`crate::escape`]). Every function here takes a pair of a known rule; the
//! grammar guarantees the shape of its children, and a shape that does not
//! match (which would be a grammar bug) yields `None` rather than a panic.

use super::grammar::Rule;
use crate::ast::*;
use crate::diag::Diagnostic;
use crate::ops;
use crate::span::{FileId, Span};
use pest::iterators::{Pair, Pairs};
use std::sync::LazyLock;

type P<'i> = Pair<'i, Rule>;

/// Lowering context: where the pairs' text sits in the file.
pub(super) struct Cx<'d> {
    pub file: FileId,
    pub offset: usize,
    pub diags: &'d mut Vec<Diagnostic>,
}

/// The grammar's operator rules, each with one of its operators and
/// whether it is a prefix rule. A rule's priority and type are those of its
/// operator in [`ops::TABLE`]; a test checks that every operator of the
/// rule has the same.
const OP_RULES: [(Rule, &str, bool); 14] = [
    (Rule::op_neck, ":-", false),
    (Rule::op_semi, ";", false),
    (Rule::op_arrow, "->", false),
    (Rule::op_comma, ",", false),
    (Rule::op_not, "\\+", true),
    (Rule::op_700, "=", false),
    (Rule::op_colon, ":", false),
    (Rule::op_500, "+", false),
    (Rule::op_400, "*", false),
    (Rule::op_minus, "-", true),
    (Rule::op_plus, "+", true),
    (Rule::op_bslash, "\\", true),
    (Rule::op_pow, "**", false),
    (Rule::op_caret, "^", false),
];

static TERM_TABLE: LazyLock<Table> = LazyLock::new(term_table);

/// The Pratt table of [`OP_RULES`], loosest first: by priority, and at one
/// priority prefix operators before infix ones (`- a ^ b` is `-(a ^ b)`, as
/// a `fy` argument may have its operator's priority). `xfy` groups to the
/// right, `xfx` and `yfx` to the left.
fn term_table() -> Table {
    let mut rules: Vec<(u16, bool, Rule, bool)> = OP_RULES
        .iter()
        .filter_map(|&(rule, name, pre)| {
            let op = if pre {
                ops::prefix(name)
            } else {
                ops::infix(name)
            }?;
            Some((op.priority, pre, rule, op.groups_right()))
        })
        .collect();
    rules.sort_by_key(|&(priority, pre, ..)| (std::cmp::Reverse(priority), !pre));
    let mut table = Vec::new();
    let mut power = 0;
    for level in rules.chunk_by(|a, b| (a.0, a.1) == (b.0, b.1)) {
        power += 10;
        for &(_, pre, rule, right) in level {
            let affix = match (pre, right) {
                (true, _) => Affix::Prefix,
                (false, true) => Affix::Right,
                (false, false) => Affix::Left,
            };
            table.push((rule, affix, power));
        }
    }
    Table(table)
}

static EXPR_TABLE: LazyLock<Table> = LazyLock::new(|| {
    Table(vec![
        (Rule::expr_add, Affix::Left, 10),
        (Rule::expr_sub, Affix::Left, 10),
        (Rule::expr_mul, Affix::Left, 20),
        (Rule::expr_div, Affix::Left, 20),
        (Rule::expr_neg, Affix::Prefix, 30),
    ])
});

/// The deepest nesting of terms and expressions the reader accepts: a term
/// nested deeper by brackets, compounds and prefix operators is reported as
/// E0009 at the place where it passes the limit, and its item is dropped.
/// Chains of infix operators (`1 + 1 + …`, `a ; b ; …`, a clause body's
/// conjunction) and the elements of a list do not count: they may be of any
/// length. Such a chain is a deep term all the same (`+(+(1, 1), 1)`), so
/// every later walk over terms either iterates along it or grows its stack
/// on the heap (`stacker`), and the IR writes it flat (`ir::Term`'s JSON).
pub const MAX_NESTING: u32 = 500;

/// The code of the "nesting too deep" diagnostic.
pub(super) const TOO_DEEP: &str = "E0009";

/// How an operator rule of a Pratt table combines.
#[derive(Clone, Copy, PartialEq)]
enum Affix {
    Prefix,
    Left,
    Right,
}

/// A Pratt table: each operator rule's affix and binding power (higher
/// binds tighter).
struct Table(Vec<(Rule, Affix, u32)>);

impl Table {
    fn get(&self, r: Rule) -> Option<(Affix, u32)> {
        self.0.iter().find(|e| e.0 == r).map(|e| (e.1, e.2))
    }
}

/// What [`pratt_iter`] builds from primaries and operators.
trait Build<'i> {
    /// The value of an expression.
    type T;
    /// A primary.
    fn primary(&mut self, p: P<'i>) -> Self::T;
    /// A prefix operator applied to its operand.
    fn prefix(&mut self, op: P<'i>, t: Self::T) -> Self::T;
    /// An infix operator applied to its operands.
    fn infix(&mut self, l: Self::T, op: P<'i>, r: Self::T) -> Self::T;
}

/// A pending operator of [`pratt_iter`]: the expression parsed before it
/// (for an infix one) and the binding power of the enclosing expression.
enum Pending<'i, T> {
    Prefix(P<'i>, u32),
    Infix(T, P<'i>, u32),
}

/// Pratt parsing without recursion: the pending operators are kept on a
/// heap stack, so a chain of a million operators needs no deeper native
/// stack than one. The grouping is that of a recursive Pratt parser (a
/// prefix operator takes an operand of binding power one below its own; a
/// left-grouping infix one a right operand of its own power, a
/// right-grouping one of one below). `None` for an empty sequence.
fn pratt_iter<'i, B: Build<'i>>(table: &Table, pairs: Pairs<'i, Rule>, b: &mut B) -> Option<B::T> {
    let mut pairs = pairs.peekable();
    let mut stack: Vec<Pending<'i, B::T>> = Vec::new();
    let mut rbp = 0;
    loop {
        // The start of an expression: prefix operators, then a primary.
        let mut lhs = loop {
            let pair = pairs.next()?;
            match table.get(pair.as_rule()) {
                Some((Affix::Prefix, prec)) => {
                    stack.push(Pending::Prefix(pair, rbp));
                    rbp = prec - 1;
                }
                _ => break b.primary(pair),
            }
        };
        // Infix operators while they bind tighter than the expression's
        // context; an expression that ends completes its pending operator.
        loop {
            let next = pairs
                .peek()
                .and_then(|p| table.get(p.as_rule()))
                .filter(|(a, _)| *a != Affix::Prefix);
            if let Some((affix, prec)) = next
                && rbp < prec
                && let Some(op) = pairs.next()
            {
                stack.push(Pending::Infix(lhs, op, rbp));
                rbp = if affix == Affix::Left { prec } else { prec - 1 };
                break;
            }
            match stack.pop() {
                None => return Some(lhs),
                Some(Pending::Prefix(op, r)) => {
                    lhs = b.prefix(op, lhs);
                    rbp = r;
                }
                Some(Pending::Infix(l, op, r)) => {
                    lhs = b.infix(l, op, lhs);
                    rbp = r;
                }
            }
        }
    }
}

impl Cx<'_> {
    fn span(&self, p: &P) -> Span {
        let s = p.as_span();
        Span::new(self.file, self.offset + s.start(), self.offset + s.end())
    }

    fn ident(&self, p: P) -> Ident {
        Ident {
            name: p.as_str().to_string(),
            span: self.span(&p),
        }
    }

    fn error(&mut self, code: &'static str, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(code, span, msg));
    }

    /// One top-level item: a dispatch on its rule to the method for its kind.
    pub fn item(&mut self, p: P) -> Option<Item> {
        let before = self.diags.len();
        let item = self.item_inner(p);
        // An item with a term too deep to keep is left out: its stand-ins
        // would only cause more errors.
        if self.diags[before..].iter().any(|d| d.code == TOO_DEEP) {
            return None;
        }
        item
    }

    fn item_inner(&mut self, p: P) -> Option<Item> {
        let span = self.span(&p);
        let rule = p.as_rule();
        let mut it = p.into_inner();
        Some(match rule {
            Rule::module_item => {
                skip(&mut it);
                Item::Module(self.ident(it.next()?))
            }
            Rule::use_item => Item::Use(self.use_item(span, it)?),
            Rule::sort_item => Item::Sort(self.sort_item(span, it)?),
            Rule::object_item => Item::Object(self.object_decl(span, it)?),
            Rule::pred_item => Item::Pred(self.pred_item(span, it)?),
            Rule::tool_instance => Item::ToolInstance(self.tool_instance(span, it)?),
            Rule::tool_item => Item::Tool(self.tool_item(span, it)?),
            Rule::behaviour_item => {
                skip(&mut it);
                let name = self.ident(it.next()?);
                let params = self.params(it.next()?);
                Item::Behaviour(BehaviourDecl { name, params, span })
            }
            Rule::action_item => Item::Action(self.action(span, it)?),
            Rule::scene_item => {
                skip(&mut it);
                let name = self.ident(it.next()?);
                let mut base = None;
                if it.peek().is_some_and(|p| p.as_rule() == Rule::scene_base) {
                    base = it.next()?.into_inner().next().map(|q| self.ident(q));
                }
                let entries = it.map(|e| self.scene_entry(e)).collect::<Option<_>>()?;
                Item::Scene(SceneDecl {
                    name,
                    base,
                    entries,
                    span,
                })
            }
            Rule::state_item => {
                skip(&mut it);
                let name = self.ident(it.next()?);
                let entries = self.state_block(it.next()?)?;
                Item::State(StateDecl {
                    name,
                    entries,
                    span,
                })
            }
            Rule::demo_item => Item::Demo(self.demo_item(span, it)?),
            Rule::learn_item => Item::Learn(self.learn_item(span, it)?),
            Rule::hypothesis_item => Item::Hypothesis(self.hypothesis_item(span, it)?),
            Rule::examples_item => {
                skip(&mut it);
                let concept = self.ident(it.next()?);
                let examples = it.map(|e| self.example(e)).collect::<Option<_>>()?;
                Item::Examples(ExampleSetDecl {
                    concept,
                    examples,
                    span,
                })
            }
            Rule::problem_item => Item::Problem(self.problem_item(span, it)?),
            Rule::directive => {
                let t = self.term(it.next()?);
                Item::Clause(Clause {
                    head: Term {
                        kind: TermKind::Atom(":-".into()),
                        span,
                    },
                    body: Some(t),
                    span,
                })
            }
            Rule::clause => {
                let t = self.term(it.next()?);
                Item::Clause(split_clause(t, span))
            }
            _ => return None,
        })
    }

    fn use_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<Use> {
        skip(&mut it);
        let t = it.next()?;
        let target = match t.as_rule() {
            Rule::use_path => UseTarget::Std(t.into_inner().map(|i| self.ident(i)).collect()),
            _ => UseTarget::File(self.string(&t)),
        };
        let (mut alias, mut names) = (None, None);
        if let Some(sel) = it.next() {
            let rule = sel.as_rule();
            let mut inner = sel.into_inner();
            if rule == Rule::use_alias {
                skip(&mut inner);
                alias = inner.next().map(|i| self.ident(i));
            } else {
                names = Some(inner.map(|i| self.ident(i)).collect());
            }
        }
        Some(Use {
            target,
            alias,
            names,
            span,
        })
    }

    fn sort_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<SortDecl> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let mut parents = vec![];
        let mut values = None;
        for k in it {
            let ids: Vec<Ident> = k.clone().into_inner().map(|i| self.ident(i)).collect();
            if k.as_rule() == Rule::sort_enum {
                values = Some(ids);
            } else {
                parents = ids;
            }
        }
        Some(SortDecl {
            name,
            parents,
            values,
            span,
        })
    }

    fn pred_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<PredDecl> {
        let kind = match it.next()?.into_inner().next()?.as_rule() {
            Rule::kw_structural => PredKind::Structural,
            Rule::kw_spatial => PredKind::Spatial,
            Rule::kw_fluent => PredKind::Fluent,
            _ => PredKind::Derived,
        };
        let name = self.ident(it.next()?);
        let mut params = vec![];
        let (mut tolerance, mut body) = (None, None);
        for c in it {
            if c.as_rule() == Rule::params {
                params = self.params(c);
            } else {
                (tolerance, body) = self.spatial_def(c)?;
            }
        }
        Some(PredDecl {
            kind,
            name,
            params,
            tolerance,
            body,
            span,
        })
    }

    fn tool_instance(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<ToolInstance> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let family = self.ident(it.next()?);
        let args = it.map(|e| self.expr(e)).collect::<Option<_>>()?;
        Some(ToolInstance {
            name,
            family,
            args,
            span,
        })
    }

    fn tool_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<ToolDecl> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let mut params = vec![];
        let mut parts = vec![];
        for c in it {
            match c.as_rule() {
                Rule::params => params = self.params(c),
                _ => parts.push(self.part(c)?),
            }
        }
        Some(ToolDecl {
            name,
            params,
            parts,
            span,
        })
    }

    /// A demo; a field given twice is an error (the last one counts).
    fn demo_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<DemoDecl> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let mut d = DemoDecl {
            name,
            scene: None,
            action: None,
            state: None,
            span,
        };
        for f in it {
            let fspan = self.span(&f);
            let rule = f.as_rule();
            let mut fi = f.into_inner();
            skip(&mut fi);
            let v = fi.next()?;
            let dup = match rule {
                Rule::demo_scene => d.scene.replace(self.ident(v)).is_some(),
                Rule::demo_action => d.action.replace(self.term(v)).is_some(),
                _ => d.state.replace(self.state_ref(v)?).is_some(),
            };
            if dup {
                self.error("E0002", fspan, "this field is given twice in the demo");
            }
        }
        Some(d)
    }

    /// A learning task: `media` (once) and the other settings in order.
    fn learn_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<LearnDecl> {
        skip(&mut it);
        let concept = self.ident(it.next()?);
        skip(&mut it);
        let demo = self.ident(it.next()?);
        let mut media = vec![];
        let mut settings = vec![];
        let mut media_settings = vec![];
        for f in it {
            if f.as_rule() == Rule::medium_block {
                let span = self.span(&f);
                let mut fi = f.into_inner();
                let medium = self.ident(fi.next()?);
                let settings = fi.map(|s| self.setting(s)).collect::<Option<_>>()?;
                media_settings.push(MediumBlock {
                    medium,
                    settings,
                    span,
                });
                continue;
            }
            if f.as_rule() != Rule::media_field {
                settings.push(self.setting(f)?);
                continue;
            }
            if !media.is_empty() {
                let span = self.span(&f);
                self.error("E0002", span, "`media` is given twice in the learning task");
            }
            media.extend(
                f.into_inner()
                    .filter(|p| p.as_rule() == Rule::ident)
                    .map(|p| self.ident(p)),
            );
        }
        Some(LearnDecl {
            concept,
            demo,
            media,
            settings,
            media_settings,
            span,
        })
    }

    /// `key value;`, `key word value;` or `key v1, v2;`: the words of the
    /// key, then the values (the grammar takes a second name as a word only
    /// when a value follows it).
    fn setting(&mut self, p: P) -> Option<Setting> {
        let mut fi = p.into_inner().peekable();
        let mut key = vec![self.ident(fi.next()?)];
        if let Some(w) = fi.next_if(|w| w.as_rule() == Rule::setting_word) {
            key.push(self.ident(w.into_inner().next()?));
        }
        let values = fi.map(|v| self.prop_value(v)).collect::<Option<Vec<_>>>()?;
        if values.is_empty() {
            return None;
        }
        Some(Setting { key, values })
    }

    fn hypothesis_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<HypothesisDecl> {
        skip(&mut it);
        let concept = self.ident(it.next()?);
        let hg = self.clause(field_inner(it.next()?)?)?;
        let hs = self.clause(field_inner(it.next()?)?)?;
        let examples = it.map(|e| self.example(e)).collect::<Option<_>>()?;
        Some(HypothesisDecl {
            concept,
            hg,
            hs,
            examples,
            span,
        })
    }

    /// A problem: its objects, `init:` facts and `goal:` literals, each
    /// field possibly given several times (the entries add up).
    fn problem_item(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<ProblemDecl> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let mut scene = None;
        if it
            .peek()
            .is_some_and(|p| p.as_rule() == Rule::problem_scene)
        {
            let mut si = it.next()?.into_inner();
            skip(&mut si);
            scene = si.next().map(|q| self.ident(q));
        }
        let mut pr = ProblemDecl {
            name,
            scene,
            objects: vec![],
            init: vec![],
            goal: vec![],
            goal_where: vec![],
            span,
        };
        for f in it {
            let fspan = self.span(&f);
            let rule = f.as_rule();
            let mut fi = f.into_inner();
            if rule == Rule::object_item {
                pr.objects.push(self.object_decl(fspan, fi)?);
                continue;
            }
            skip(&mut fi);
            let Some(l) = fi.next() else { continue };
            if rule == Rule::init_field {
                pr.init.extend(self.args(l));
                continue;
            }
            for part in std::iter::once(l).chain(fi) {
                if part.as_rule() == Rule::goal_where {
                    let mut wi = part.into_inner();
                    skip(&mut wi);
                    pr.goal_where.extend(self.literals(wi.next()?)?);
                } else {
                    pr.goal.extend(self.literals(part)?);
                }
            }
        }
        Some(pr)
    }

    fn object_decl(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<ObjectDecl> {
        skip(&mut it);
        let mut names: Vec<Ident> = it.map(|i| self.ident(i)).collect();
        let sort = names.pop()?;
        Some(ObjectDecl { names, sort, span })
    }

    fn params(&mut self, p: P) -> Vec<Param> {
        p.into_inner()
            .map(|param| {
                let mut ids: Vec<Ident> = param.into_inner().map(|i| self.ident(i)).collect();
                let sort = ids.pop().unwrap_or_else(|| Ident {
                    name: String::new(),
                    span: Span::new(self.file, self.offset, self.offset),
                });
                Param {
                    name: ids.pop(),
                    sort,
                }
            })
            .collect()
    }

    fn spatial_def(&mut self, p: P) -> Option<(Option<Number>, Option<SpatialBody>)> {
        let mut tolerance = None;
        let mut body = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::tolerance => {
                    let mut ti = c.into_inner();
                    skip(&mut ti);
                    tolerance = Some(self.number(ti.next()?));
                }
                Rule::match_body => {
                    let mut mi = c.into_inner();
                    skip(&mut mi);
                    let param = self.ident(mi.next()?);
                    let mut cases = vec![];
                    for case in mi {
                        let span = self.span(&case);
                        let mut ci = case.into_inner();
                        let value = self.ident(ci.next()?);
                        let constraints = self.constraints(ci.next()?)?;
                        cases.push(Case {
                            value,
                            constraints,
                            span,
                        });
                    }
                    body = Some(SpatialBody::Match { param, cases });
                }
                _ => body = Some(SpatialBody::All(self.constraints(c)?)),
            }
        }
        Some((tolerance, body))
    }

    fn constraints(&mut self, p: P) -> Option<Vec<Constraint>> {
        p.into_inner()
            .map(|c| {
                let span = self.span(&c);
                let mut ci = c.into_inner();
                let lhs = self.expr(ci.next()?)?;
                let op = match ci.next()?.as_str() {
                    "<=" => CmpOp::Le,
                    ">=" => CmpOp::Ge,
                    "<" => CmpOp::Lt,
                    ">" => CmpOp::Gt,
                    "~=" => CmpOp::Approx,
                    _ => CmpOp::Eq,
                };
                let rhs = self.expr(ci.next()?)?;
                Some(Constraint { lhs, op, rhs, span })
            })
            .collect()
    }

    fn expr(&mut self, p: P) -> Option<Expr> {
        self.expr_d(p).map(|(e, _)| e)
    }

    /// An expression and its nesting depth.
    fn expr_d(&mut self, p: P) -> Option<(Expr, u32)> {
        pratt_iter(&EXPR_TABLE, p.into_inner(), &mut ExprB(self))?.map(|(e, d, _)| (e, d))
    }

    /// Whether `depth` passes [`MAX_NESTING`]; if so, reports E0009 at
    /// `at` (once for the nodes around one place: a node that contains the
    /// last reported place is not reported again).
    fn too_deep(&mut self, depth: u32, at: Span, node: Span) -> bool {
        if depth <= MAX_NESTING {
            return false;
        }
        let seen = self.diags.iter().rev().find(|d| d.code == TOO_DEEP);
        if !seen.is_some_and(|d| {
            d.primary.file == node.file
                && d.primary.start >= node.start
                && d.primary.start < node.end.max(node.start + 1)
        }) {
            self.diags.push(
                Diagnostic::error(
                    TOO_DEEP,
                    at,
                    format!("nesting too deep: terms and expressions may nest at most {MAX_NESTING} levels"),
                )
                .with_primary_label(format!("more than {MAX_NESTING} levels deep here"))
                .with_note("brackets, compound terms and prefix operators each nest a level; chains of infix operators such as `1 + 1 + …` and the elements of a list do not")
                .with_help("build so deep a term at run time, or split it"),
            );
        }
        true
    }

    fn number(&mut self, p: P) -> Number {
        let span = self.span(&p);
        let text = p.as_str().to_string();
        let value = text.parse::<f64>().unwrap_or_else(|_| {
            self.error("E0003", span, format!("`{text}` is not a valid number"));
            0.0
        });
        Number { value, text, span }
    }

    fn part(&mut self, p: P) -> Option<PartDecl> {
        let span = self.span(&p);
        let mut it = p.into_inner();
        skip(&mut it);
        let name = self.ident(it.next()?);
        let shape = self.ident(it.next()?);
        let mut dims = vec![];
        let mut attach = None;
        for c in it {
            match c.as_rule() {
                Rule::expr => dims.push(self.expr(c)?),
                _ => attach = Some(self.attach(c)?),
            }
        }
        Some(PartDecl {
            name,
            shape,
            dims,
            attach,
            span,
        })
    }

    /// `attached to X at POS, side S | across, angle A`.
    fn attach(&mut self, p: P) -> Option<AttachDecl> {
        let mut to = None;
        let mut at = None;
        let mut side = None;
        let mut angle = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => to = Some(self.ident(c)),
                Rule::attach_pos => at = Some(self.attach_pos(c)?),
                Rule::attach_side => {
                    let s = c.into_inner().find(|x| x.as_rule() == Rule::ident)?;
                    side = Some(AttachSide::Side(self.ident(s)));
                }
                Rule::kw_across => side = Some(AttachSide::Across(self.span(&c))),
                Rule::angle => {
                    let a = c.into_inner().next()?;
                    angle = Some(match a.as_rule() {
                        Rule::ident => AngleSpec::Class(self.ident(a)),
                        _ => AngleSpec::Degrees(self.expr(a)?),
                    });
                }
                _ => {}
            }
        }
        Some(AttachDecl {
            to: to?,
            at: at?,
            side: side?,
            angle: angle?,
        })
    }

    /// `back`, `0.1 from back` or `25 percent from back`.
    fn attach_pos(&mut self, p: P) -> Option<AttachPos> {
        let c = p.into_inner().next()?;
        if c.as_rule() == Rule::ident {
            return Some(AttachPos::End(self.ident(c)));
        }
        let mut amount = None;
        let mut percent = false;
        let mut from = None;
        for x in c.into_inner() {
            match x.as_rule() {
                Rule::expr => amount = Some(self.expr(x)?),
                Rule::kw_percent => percent = true,
                Rule::ident => from = Some(self.ident(x)),
                _ => {}
            }
        }
        Some(AttachPos::Offset {
            amount: amount?,
            percent,
            from: from?,
        })
    }

    fn action(&mut self, span: Span, mut it: Pairs<Rule>) -> Option<ActionDecl> {
        skip(&mut it);
        let name = self.ident(it.next()?);
        let params = self.params(it.next()?);
        let mut a = ActionDecl {
            name,
            params,
            pre: vec![],
            add: vec![],
            del: vec![],
            does: vec![],
            span,
        };
        let mut seen: Vec<Rule> = vec![];
        for f in it {
            let rule = f.as_rule();
            let fspan = self.span(&f);
            if seen.contains(&rule) {
                self.error("E0002", fspan, "this field is given twice in the action");
            }
            seen.push(rule);
            let mut fi = f.into_inner();
            skip(&mut fi);
            match rule {
                Rule::pre_field => {
                    if let Some(l) = fi.next() {
                        a.pre.extend(self.literals(l)?);
                    }
                }
                Rule::add_field => {
                    if let Some(l) = fi.next() {
                        a.add.extend(self.args(l));
                    }
                }
                Rule::del_field => {
                    if let Some(l) = fi.next() {
                        a.del.extend(self.args(l));
                    }
                }
                _ => {
                    for c in fi {
                        let cspan = self.span(&c);
                        let mut ci = c.into_inner();
                        let name = self.ident(ci.next()?);
                        let mut args = vec![];
                        for arg in ci {
                            let inner = arg.into_inner().next()?;
                            args.push(match inner.as_rule() {
                                Rule::solve_arg => {
                                    let sspan = self.span(&inner);
                                    let mut si = inner.into_inner();
                                    skip(&mut si);
                                    CallArg::Solve(self.term(si.next()?), sspan)
                                }
                                _ => CallArg::Term(self.term(inner)),
                            });
                        }
                        a.does.push(Call {
                            name,
                            args,
                            span: cspan,
                        });
                    }
                }
            }
        }
        Some(a)
    }

    fn literals(&mut self, p: P) -> Option<Vec<Literal>> {
        p.into_inner()
            .map(|l| {
                let span = self.span(&l);
                let mut li = l.into_inner();
                let first = li.next()?;
                let (negated, t) = if first.as_rule() == Rule::kw_not {
                    (true, li.next()?)
                } else {
                    (false, first)
                };
                Some(Literal {
                    negated,
                    term: self.term(t),
                    span,
                })
            })
            .collect()
    }

    fn args(&mut self, p: P) -> Vec<Term> {
        p.into_inner().map(|a| self.term(a)).collect()
    }

    fn scene_entry(&mut self, p: P) -> Option<SceneEntry> {
        let span = self.span(&p);
        let rule = p.as_rule();
        let mut it = p.into_inner();
        Some(match rule {
            Rule::robot_entry => {
                skip(&mut it);
                let path = self.string(&it.next()?);
                let props = it.map(|p| self.prop(p)).collect::<Option<_>>()?;
                SceneEntry::Robot { path, props, span }
            }
            Rule::camera_entry => {
                skip(&mut it);
                let name = self.ident(it.next()?);
                let props = it.map(|p| self.prop(p)).collect::<Option<_>>()?;
                SceneEntry::Camera { name, props, span }
            }
            Rule::default_entry => {
                skip(&mut it);
                let props = it.map(|p| self.prop(p)).collect::<Option<_>>()?;
                SceneEntry::Default { props, span }
            }
            _ => {
                let object = self.ident(it.next()?);
                let props = it.map(|p| self.prop(p)).collect::<Option<_>>()?;
                SceneEntry::Place {
                    object,
                    props,
                    span,
                }
            }
        })
    }

    fn prop(&mut self, p: P) -> Option<Prop> {
        let mut it = p.into_inner();
        let key = self.ident(it.next()?);
        let value = self.prop_value(it.next()?)?;
        Some(Prop { key, value })
    }

    fn prop_value(&mut self, p: P) -> Option<PropValue> {
        let span = self.span(&p);
        Some(match p.as_rule() {
            Rule::number => PropValue::Num(self.number(p)),
            Rule::string => PropValue::Str(self.string(&p), span),
            Rule::ident => PropValue::Name(self.ident(p)),
            Rule::tuple => PropValue::Tuple(p.into_inner().map(|n| self.number(n)).collect(), span),
            _ => {
                let mut it = p.into_inner();
                let f = self.ident(it.next()?);
                PropValue::Call(f, it.map(|n| self.number(n)).collect(), span)
            }
        })
    }

    fn state_block(&mut self, p: P) -> Option<Vec<ExtentEntry>> {
        p.into_inner()
            .map(|e| {
                let span = self.span(&e);
                let mut it = e.into_inner();
                let object = self.ident(it.next()?);
                let values = it.next()?.into_inner().map(|n| self.number(n)).collect();
                Some(ExtentEntry {
                    object,
                    values,
                    span,
                })
            })
            .collect()
    }

    fn state_ref(&mut self, p: P) -> Option<StateRef> {
        let inner = p.into_inner().next()?;
        Some(match inner.as_rule() {
            Rule::state_block => {
                let span = self.span(&inner);
                StateRef::Inline(self.state_block(inner)?, span)
            }
            _ => StateRef::Named(self.ident(inner)),
        })
    }

    fn example(&mut self, p: P) -> Option<ExampleDecl> {
        let span = self.span(&p);
        let mut it = p.into_inner();
        skip(&mut it);
        let trial = self.number(it.next()?);
        let label = self.ident(it.next()?);
        let medium = self.ident(it.next()?);
        let atom = self.term(it.next()?);
        skip(&mut it);
        let st = it.next()?;
        let state = match st.as_rule() {
            Rule::state_block => {
                let span = self.span(&st);
                StateRef::Inline(self.state_block(st)?, span)
            }
            _ => StateRef::Named(self.ident(st)),
        };
        let (mut place, mut tools, mut success, mut unexplained) = (None, vec![], None, None);
        for note in it.next()?.into_inner() {
            let rule = note.as_rule();
            let mut ni = note.into_inner();
            skip(&mut ni);
            match rule {
                Rule::note_place => place = Some(self.ident(ni.next()?)),
                Rule::note_tools => tools = ni.map(|t| self.ident(t)).collect(),
                Rule::note_unexplained => {
                    let s = ni.next()?;
                    let span = self.span(&s);
                    let value = self.string(&s);
                    unexplained = Some(StrLit { value, span });
                }
                _ => success = Some(self.number(ni.next()?)),
            }
        }
        Some(ExampleDecl {
            trial,
            label,
            medium,
            atom,
            state,
            place,
            tools,
            success,
            unexplained,
            span,
        })
    }

    fn clause(&mut self, p: P) -> Option<Clause> {
        let span = self.span(&p);
        let t = self.term(p.into_inner().next()?);
        Some(split_clause(t, span))
    }

    fn string(&mut self, p: &P) -> String {
        let s = p.as_str();
        let inner = s.get(1..s.len().saturating_sub(1)).unwrap_or("");
        let span = self.span(p);
        unescape(inner, '"').unwrap_or_else(|bad| {
            self.error("E0004", span, format!("unknown escape sequence `\\{bad}`"));
            inner.to_string()
        })
    }

    /// A term (rule `term` or `arg`, or any primary), at the top of an
    /// item: a conjunction there may be of any length.
    pub fn term(&mut self, p: P) -> Term {
        let (t, _, flat) = self.term_d(p);
        if self.too_deep(flat, first_char(t.span), t.span) {
            return placeholder(t.span);
        }
        t
    }

    /// A term that is an argument of another: its depth is checked, so a
    /// conjunction counts as nested `,`/2 here.
    fn arg_d(&mut self, p: P) -> (Term, u32) {
        let (t, depth, _) = self.term_d(p);
        if self.too_deep(depth, first_char(t.span), t.span) {
            return (placeholder(t.span), 1);
        }
        (t, depth)
    }

    /// A term with its depth as an argument (a conjunction as nested
    /// `,`/2) and as an item's top (a conjunction as one level).
    fn term_d(&mut self, p: P) -> (Term, u32, u32) {
        match p.as_rule() {
            Rule::term | Rule::arg => {
                let span = self.span(&p);
                // A lone primary (most arguments) needs no operator parsing.
                let mut inner = p.clone().into_inner();
                if let (Some(only), None) = (inner.next(), inner.next())
                    && TERM_TABLE.get(only.as_rule()).is_none()
                {
                    return self.primary(only);
                }
                match pratt_iter(&TERM_TABLE, p.into_inner(), &mut TermB(self)) {
                    Some(n) => n.finish(),
                    None => (placeholder(span), 1, 1),
                }
            }
            _ => self.primary(p),
        }
    }

    /// A primary with its depths (see [`Cx::term_d`]).
    fn primary(&mut self, p: P) -> (Term, u32, u32) {
        let span = self.span(&p);
        let text = p.as_str();
        let mut depth = 1;
        let kind = match p.as_rule() {
            Rule::paren => {
                return match p.into_inner().next() {
                    Some(t) => {
                        let (mut t, d, f) = self.term_d(t);
                        t.span = span;
                        (t, d, f)
                    }
                    None => (placeholder(span), 1, 1),
                };
            }
            Rule::curly => {
                let mut inner = Vec::new();
                for t in p.into_inner() {
                    let (t, d) = self.arg_d(t);
                    depth = depth.max(d + 1);
                    inner.push(t);
                }
                TermKind::Compound {
                    functor: "{}".into(),
                    args: inner,
                }
            }
            Rule::list => {
                // A list is a chain of cells, `[a, b]` is `'[|]'(a,
                // '[|]'(b, []))`, but like an operator chain its length
                // does not count: its elements and tail are a level down.
                let mut items = vec![];
                let mut tail = None;
                let mut tail_depth = 1;
                for c in p.into_inner() {
                    if c.as_rule() == Rule::list_tail {
                        if let Some(t) = c.into_inner().next() {
                            let (t, d) = self.arg_d(t);
                            tail_depth = d;
                            tail = Some(Box::new(t));
                        }
                    } else {
                        let (t, d) = self.arg_d(c);
                        items.push(t);
                        depth = depth.max(d + 1);
                    }
                }
                depth = depth.max(tail_depth + 1);
                if items.is_empty() && tail.is_none() {
                    TermKind::Atom("[]".into())
                } else {
                    TermKind::List { items, tail }
                }
            }
            Rule::string => TermKind::Str(self.string(&p)),
            Rule::float | Rule::neg_float => match text.parse::<f64>() {
                Ok(v) => TermKind::Float(v),
                Err(_) => {
                    self.error("E0003", span, format!("`{text}` is not a valid number"));
                    TermKind::Float(0.0)
                }
            },
            Rule::integer | Rule::neg_integer => match parse_int(text) {
                Some(v) => TermKind::Int(v),
                None => {
                    self.error(
                        "E0003",
                        span,
                        format!("integer `{text}` does not fit in 64 bits"),
                    );
                    TermKind::Int(0)
                }
            },
            Rule::var => {
                if text == "_" {
                    TermKind::Anon
                } else {
                    TermKind::Var(text.to_string())
                }
            }
            Rule::compound => {
                let mut it = p.into_inner();
                let functor = it.next().map(|f| self.atom_name(&f)).unwrap_or_default();
                let mut args = Vec::new();
                for a in it {
                    let (t, d) = self.arg_d(a);
                    depth = depth.max(d + 1);
                    args.push(t);
                }
                TermKind::Compound { functor, args }
            }
            Rule::atom => TermKind::Atom(self.atom_name(&p)),
            _ => TermKind::Atom(text.to_string()),
        };
        (Term { kind, span }, depth, depth)
    }

    fn atom_name(&mut self, p: &P) -> String {
        let s = p.as_str();
        if s.starts_with('\'') && s.len() >= 2 {
            let inner = &s[1..s.len() - 1];
            let span = self.span(p);
            unescape(inner, '\'').unwrap_or_else(|bad| {
                self.error("E0004", span, format!("unknown escape sequence `\\{bad}`"));
                inner.to_string()
            })
        } else {
            s.to_string()
        }
    }
}

/// The offset of the first bracket (`(`, `[`, `{`) opened more than
/// [`MAX_NESTING`] deep in `text`, outside comments, quotes and character
/// codes (`0'(`): the parser would need a native stack frame per level.
fn deep_bracket(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    let mut depth = 0u32;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                    i += 1;
                }
                i += 1;
            }
            q @ (b'\'' | b'"') => {
                // A quote after `0` is a character code; otherwise skip to
                // the closing quote (`\` escapes, a doubled quote is one).
                if q == b'\''
                    && i > 0
                    && b[i - 1] == b'0'
                    && !b
                        .get(i.wrapping_sub(2))
                        .is_some_and(u8::is_ascii_alphanumeric)
                {
                    i += if b.get(i + 1) == Some(&b'\\') { 2 } else { 1 };
                } else {
                    i += 1;
                    while i < b.len() {
                        if b[i] == b'\\' {
                            i += 1;
                        } else if b[i] == q {
                            if b.get(i + 1) == Some(&q) {
                                i += 1;
                            } else {
                                break;
                            }
                        }
                        i += 1;
                    }
                }
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(i);
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    None
}

/// For a text with brackets nested deeper than [`MAX_NESTING`]: the text
/// with each such item blanked out (spaces for its bytes, line breaks
/// kept, so every offset stays), and an E0009 error at each place. An item
/// runs from the line, at or before the place, that starts with a
/// lowercase letter or `:-` to the next such line. `None` when nothing is
/// that deep.
pub(super) fn mask_deep(file: FileId, text: &str) -> Option<(String, Vec<Diagnostic>)> {
    let mut at = deep_bracket(text)?;
    let mut bytes = text.as_bytes().to_vec();
    let mut diags = Vec::new();
    loop {
        let starts_item = |b: &[u8], j: usize| {
            (j == 0 || b[j - 1] == b'\n')
                && (b.get(j).is_some_and(u8::is_ascii_lowercase) || b[j..].starts_with(b":-"))
        };
        let mut start = at;
        while start > 0 && !starts_item(&bytes, start) {
            start -= 1;
        }
        let mut end = at + 1;
        while end < bytes.len() && !starts_item(&bytes, end) {
            end += 1;
        }
        diags.push(
            Diagnostic::error(
                TOO_DEEP,
                Span::new(file, at, at + 1),
                format!("nesting too deep: brackets may nest at most {MAX_NESTING} levels"),
            )
            .with_primary_label(format!("opened more than {MAX_NESTING} levels deep"))
            .with_help("build so deep a term at run time, or split it"),
        );
        for b in &mut bytes[start..end] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
        // Only ASCII spaces replaced whole items' bytes: still UTF-8.
        let masked = String::from_utf8(bytes).ok()?;
        match deep_bracket(&masked) {
            Some(next) => {
                at = next;
                bytes = masked.into_bytes();
            }
            None => return Some((masked, diags)),
        }
    }
}

/// The first byte of a span (every term starts with an ASCII character).
fn first_char(s: Span) -> Span {
    Span::new(
        s.file,
        s.start as usize,
        (s.start as usize + 1).min(s.end as usize),
    )
}

/// The stand-in for a term too deep to keep (its item is dropped).
fn placeholder(span: Span) -> Term {
    Term {
        kind: TermKind::Atom("true".into()),
        span,
    }
}

/// Builds expressions with their depths for [`pratt_iter`].
struct ExprB<'c, 'd>(&'c mut Cx<'d>);

/// An expression with its depth and span (kept here: [`Expr::span`] walks
/// down the tree).
type ExprD = Option<(Expr, u32, Span)>;

impl<'i> Build<'i> for ExprB<'_, '_> {
    type T = ExprD;

    fn primary(&mut self, prim: P<'i>) -> Self::T {
        let span = self.0.span(&prim);
        match prim.as_rule() {
            Rule::unsigned => Some((Expr::Num(self.0.number(prim)), 1, span)),
            Rule::attr_ref => {
                let mut ai = prim.into_inner();
                let object = self.0.ident(ai.next()?);
                let attr = self.0.ident(ai.next()?);
                Some((Expr::Attr { object, attr }, 1, span))
            }
            Rule::ident => Some((Expr::Name(self.0.ident(prim)), 1, span)),
            _ => {
                let (e, d) = self.0.expr_d(prim)?;
                let span = e.span();
                Some((e, d, span))
            }
        }
    }

    fn prefix(&mut self, op: P<'i>, e: Self::T) -> Self::T {
        let (e, d, es) = e?;
        let at = self.0.span(&op);
        let span = at.to(es);
        if self.0.too_deep(d + 1, at, span) {
            return Some((zero(span), 1, span));
        }
        Some((Expr::Neg(Box::new(e), span), d + 1, span))
    }

    fn infix(&mut self, l: Self::T, op: P<'i>, r: Self::T) -> Self::T {
        let ((l, dl, ls), (r, dr, rs)) = (l?, r?);
        let o = match op.as_rule() {
            Rule::expr_add => BinOp::Add,
            Rule::expr_sub => BinOp::Sub,
            Rule::expr_mul => BinOp::Mul,
            _ => BinOp::Div,
        };
        // An operator chain is as deep as its deepest operand.
        let depth = dl.max(dr);
        let span = ls.to(rs);
        if self.0.too_deep(depth, self.0.span(&op), span) {
            return Some((zero(span), 1, span));
        }
        Some((Expr::Bin(o, Box::new(l), Box::new(r)), depth, span))
    }
}

/// The stand-in for an expression too deep to keep.
fn zero(span: Span) -> Expr {
    Expr::Num(Number {
        value: 0.0,
        text: "0".into(),
        span,
    })
}

/// A term being built by [`pratt_iter`], with its depth as an argument
/// (`depth`) and as the top of an item (`flat`, which differs for a
/// conjunction: its goals are one level down).
struct Node {
    kind: NodeKind,
    span: Span,
    depth: u32,
    flat: u32,
}

enum NodeKind {
    Term(TermKind),
    /// A conjunction's goals, the last first (the chain is built from the
    /// right).
    Conj(Vec<Term>),
}

impl Node {
    fn finish(self) -> (Term, u32, u32) {
        let kind = match self.kind {
            NodeKind::Term(k) => k,
            NodeKind::Conj(mut goals) => {
                goals.reverse();
                TermKind::Compound {
                    functor: ",".into(),
                    args: goals,
                }
            }
        };
        (
            Term {
                kind,
                span: self.span,
            },
            self.depth,
            self.flat,
        )
    }
}

/// Builds terms for [`pratt_iter`]: operators become compounds, except
/// that a chain of `,` becomes one `,` with a goal per argument.
struct TermB<'c, 'd>(&'c mut Cx<'d>);

impl TermB<'_, '_> {
    /// A node as an operand: its term and depth (`flat` for the body of
    /// `:-`), or a stand-in where that is too deep.
    fn operand(&mut self, n: Node, flat: bool) -> (Term, u32) {
        let (t, depth, top) = n.finish();
        let d = if flat { top } else { depth };
        if self.0.too_deep(d, first_char(t.span), t.span) {
            return (placeholder(t.span), 1);
        }
        (t, d)
    }

    fn leaf(t: Term, depth: u32) -> Node {
        Node {
            span: t.span,
            kind: NodeKind::Term(t.kind),
            depth,
            flat: depth,
        }
    }
}

impl<'i> Build<'i> for TermB<'_, '_> {
    type T = Node;

    fn primary(&mut self, p: P<'i>) -> Node {
        let (t, depth, flat) = self.0.primary(p);
        let mut n = Self::leaf(t, depth);
        n.flat = flat;
        n
    }

    fn prefix(&mut self, op: P<'i>, t: Node) -> Node {
        let (t, d) = self.operand(t, false);
        let at = self.0.span(&op);
        let span = at.to(t.span);
        if self.0.too_deep(d + 1, at, span) {
            return Self::leaf(placeholder(span), 1);
        }
        let kind = TermKind::Compound {
            functor: op.as_str().to_string(),
            args: vec![t],
        };
        Self::leaf(Term { kind, span }, d + 1)
    }

    fn infix(&mut self, l: Node, op: P<'i>, r: Node) -> Node {
        let functor = match op.as_str() {
            "|" => ";".to_string(),
            s => s.to_string(),
        };
        let span = l.span.to(r.span);
        if functor == "," {
            let (l, dl) = self.operand(l, false);
            let (mut goals, dr, flat) = match r.kind {
                NodeKind::Conj(goals) => (goals, r.depth, r.flat),
                NodeKind::Term(TermKind::Compound { functor, args })
                    if functor == "," && args.len() >= 2 =>
                {
                    // `a, (b, c)` is the term `a, b, c`.
                    let mut goals = args;
                    goals.reverse();
                    (goals, r.depth, r.flat)
                }
                kind => {
                    let (r, dr) = self.operand(
                        Node {
                            kind,
                            span: r.span,
                            depth: r.depth,
                            flat: r.flat,
                        },
                        false,
                    );
                    (vec![r], dr, dr)
                }
            };
            goals.push(l);
            return Node {
                kind: NodeKind::Conj(goals),
                span,
                depth: dl.max(dr),
                flat: flat.max(dl),
            };
        }
        let neck = functor == ":-" || functor == "-->";
        let (l, dl) = self.operand(l, false);
        let (r, dr) = self.operand(r, neck);
        // An operator chain is as deep as its deepest operand.
        let depth = dl.max(dr);
        let kind = TermKind::Compound {
            functor,
            args: vec![l, r],
        };
        Self::leaf(Term { kind, span }, depth)
    }
}

/// Skips the leading keyword pair of an item.
fn skip(it: &mut Pairs<Rule>) {
    if it.peek().is_some_and(|p| is_keyword(p.as_rule())) {
        it.next();
    }
}

/// The keyword rules (`kw_not` excepted: it carries meaning).
fn is_keyword(r: Rule) -> bool {
    matches!(
        r,
        Rule::kw_across
            | Rule::kw_action
            | Rule::kw_add
            | Rule::kw_angle
            | Rule::kw_as
            | Rule::kw_at
            | Rule::kw_attached
            | Rule::kw_behaviour
            | Rule::kw_camera
            | Rule::kw_del
            | Rule::kw_default
            | Rule::kw_demo
            | Rule::kw_derived
            | Rule::kw_does
            | Rule::kw_fluent
            | Rule::kw_example
            | Rule::kw_examples
            | Rule::kw_from
            | Rule::kw_goal
            | Rule::kw_with
            | Rule::kw_where
            | Rule::kw_hg
            | Rule::kw_hs
            | Rule::kw_hypothesis
            | Rule::kw_place
            | Rule::kw_tools
            | Rule::kw_success
            | Rule::kw_unexplained
            | Rule::kw_in
            | Rule::kw_init
            | Rule::kw_learn
            | Rule::kw_match
            | Rule::kw_media
            | Rule::kw_module
            | Rule::kw_object
            | Rule::kw_part
            | Rule::kw_percent
            | Rule::kw_pre
            | Rule::kw_problem
            | Rule::kw_robot
            | Rule::kw_scene
            | Rule::kw_side
            | Rule::kw_solve
            | Rule::kw_sort
            | Rule::kw_spatial
            | Rule::kw_state
            | Rule::kw_structural
            | Rule::kw_then
            | Rule::kw_to
            | Rule::kw_tolerance
            | Rule::kw_tool
            | Rule::kw_use
    )
}

fn field_inner(p: P) -> Option<P> {
    p.into_inner().find(|c| c.as_rule() == Rule::clause)
}

/// `H :- B` becomes a clause with a body; anything else is a fact.
fn split_clause(t: Term, span: Span) -> Clause {
    match t.kind {
        TermKind::Compound { functor, mut args } if functor == ":-" && args.len() == 2 => {
            let body = args.pop();
            let head = args.pop();
            match (head, body) {
                (Some(head), Some(body)) => Clause {
                    head,
                    body: Some(body),
                    span,
                },
                _ => unreachable_fact(span),
            }
        }
        kind => Clause {
            head: Term { kind, span: t.span },
            body: None,
            span,
        },
    }
}

fn unreachable_fact(span: Span) -> Clause {
    Clause {
        head: Term {
            kind: TermKind::Atom("true".into()),
            span,
        },
        body: None,
        span,
    }
}

/// An integer literal's value; `None` when it does not fit in 64 bits.
/// The magnitude is read wider than 64 bits, so that `-9223372036854775808`
/// (whose magnitude alone does not fit) is read.
fn parse_int(text: &str) -> Option<i64> {
    let (neg, t) = match text.strip_prefix('-') {
        Some(t) => (true, t),
        None => (false, text),
    };
    let v: i128 = if let Some(c) = t.strip_prefix("0'") {
        let mut chars = c.chars();
        match (chars.next(), chars.next()) {
            (Some('\\'), Some(e)) => i128::from(u32::from(escape_char(e)?)),
            (Some(ch), _) => i128::from(u32::from(ch)),
            _ => return None,
        }
    } else if let Some(h) = t.strip_prefix("0x") {
        i128::from_str_radix(h, 16).ok()?
    } else if let Some(o) = t.strip_prefix("0o") {
        i128::from_str_radix(o, 8).ok()?
    } else if let Some(b) = t.strip_prefix("0b") {
        i128::from_str_radix(b, 2).ok()?
    } else {
        t.parse().ok()?
    };
    i64::try_from(if neg { -v } else { v }).ok()
}

fn escape_char(c: char) -> Option<char> {
    Some(match c {
        'n' => '\n',
        't' => '\t',
        'r' => '\r',
        'a' => '\u{7}',
        'b' => '\u{8}',
        'f' => '\u{c}',
        'v' => '\u{b}',
        '0' => '\0',
        'e' => '\u{1b}',
        's' => ' ',
        '\\' | '\'' | '"' | '`' => c,
        _ => return None,
    })
}

/// Resolves escapes in a quoted text; `Err` holds the bad escape character.
/// Besides the one-letter escapes, `\xHEX\` and `\OCTAL\` give a character
/// by its code (as `escape.rs` writes them); a `\0` not closed by a
/// backslash is the NUL character, as before codes were read.
pub(crate) fn unescape(s: &str, quote: char) -> Result<String, char> {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        rest = &rest[c.len_utf8()..];
        if c == '\\' {
            if let Some((ch, used)) = code_escape(rest) {
                out.push(ch);
                rest = &rest[used..];
                continue;
            }
            let e = rest.chars().next().ok_or('\\')?;
            rest = &rest[e.len_utf8()..];
            if e != '\n' {
                out.push(escape_char(e).ok_or(e)?);
            }
        } else if c == quote && rest.starts_with(quote) {
            rest = &rest[quote.len_utf8()..];
            out.push(quote);
        } else {
            out.push(c);
        }
    }
    Ok(out)
}

/// A character code escape after a backslash (`x41\` or `101\`): the
/// character and how many bytes of `rest` it takes.
fn code_escape(rest: &str) -> Option<(char, usize)> {
    let (radix, digits) = match rest.strip_prefix('x') {
        Some(hex) => (16, hex),
        None => (8, rest),
    };
    let n = digits.chars().take_while(|c| c.is_digit(radix)).count();
    if n == 0 || !digits[n..].starts_with('\\') {
        return None;
    }
    let code = u32::from_str_radix(&digits[..n], radix).ok()?;
    let prefix = usize::from(radix == 16);
    Some((char::from_u32(code)?, prefix + n + 1))
}

#[cfg(test)]
mod tests {
    //! The grammar's operators against the one table ([`ops::TABLE`]), and
    //! the reading of character code escapes.

    use super::*;

    const GRAMMAR: &str = include_str!("faber.pest");

    /// The body of the rule `name` in the grammar (one line).
    fn rule_body(name: &str) -> &'static str {
        GRAMMAR
            .lines()
            .find_map(|l| {
                let (lhs, rhs) = l.split_once('=')?;
                (lhs.trim() == name).then_some(rhs)
            })
            .unwrap_or_else(|| panic!("no rule {name} in faber.pest"))
    }

    /// The names of the `op_*` rules of the grammar.
    fn op_rule_names() -> Vec<&'static str> {
        GRAMMAR
            .lines()
            .filter_map(|l| l.split_once('=').map(|(lhs, _)| lhs.trim()))
            .filter(|n| n.starts_with("op_"))
            .collect()
    }

    /// The operators a rule's body matches: its string literals, without
    /// the lookaheads (`&(…)`, `!"…"`, `!rule`) that only guard them.
    fn operators(body: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = body;
        while let Some(c) = rest.chars().next() {
            let after = &rest[c.len_utf8()..];
            rest = match c {
                '&' | '!' if after.starts_with('(') => {
                    let close = after.find(')').expect("a closed lookahead");
                    &after[close + 1..]
                }
                '!' if after.starts_with('"') => {
                    let close = after[1..].find('"').expect("a closed literal");
                    &after[close + 2..]
                }
                '!' => after.trim_start_matches(|c: char| c.is_alphanumeric() || c == '_'),
                '"' => {
                    let close = after.find('"').expect("a closed literal");
                    out.push(after[..close].replace("\\\\", "\\"));
                    &after[close + 1..]
                }
                _ => after,
            };
        }
        out
    }

    fn table_op(name: &str, prefix: bool) -> Option<ops::Op> {
        if prefix {
            ops::prefix(name)
        } else {
            ops::infix(name)
        }
    }

    #[test]
    fn every_grammar_operator_rule_is_in_the_pratt_table() {
        let known: Vec<String> = OP_RULES.iter().map(|(r, ..)| format!("{r:?}")).collect();
        for name in op_rule_names() {
            assert!(known.iter().any(|k| k == name), "{name} is not in OP_RULES");
        }
        assert_eq!(known.len(), op_rule_names().len());
    }

    #[test]
    fn each_operator_rule_holds_table_operators_of_one_priority_and_type() {
        for (rule, repr, prefix) in OP_RULES {
            let name = format!("{rule:?}");
            let want = table_op(repr, prefix).unwrap_or_else(|| panic!("{repr} not in the table"));
            let found = operators(rule_body(&name));
            assert!(
                found.iter().any(|o| o == repr),
                "{name} lacks {repr}: {found:?}"
            );
            for o in found {
                // The bar is read as `;` (see `pratt`), so it takes `;`'s place.
                let o = if o == "|" { ";".to_string() } else { o };
                let got =
                    table_op(&o, prefix).unwrap_or_else(|| panic!("{o} ({name}) not in the table"));
                assert!(
                    got.faber,
                    "{o} is read by faber but not marked so in the table"
                );
                assert_eq!(
                    (got.priority, got.fix),
                    (want.priority, want.fix),
                    "{o} in {name}"
                );
            }
        }
    }

    #[test]
    fn every_operator_faber_reads_is_in_the_grammar() {
        let mut read: Vec<(String, bool)> = Vec::new();
        for (rule, _, prefix) in OP_RULES {
            for o in operators(rule_body(&format!("{rule:?}"))) {
                read.push((o, prefix));
            }
        }
        for op in ops::TABLE.iter().filter(|o| o.faber) {
            let entry = (op.name.to_string(), op.fix.is_prefix());
            assert!(
                read.contains(&entry),
                "{} is marked as read by faber but is not in the grammar",
                op.name
            );
        }
    }

    #[test]
    fn argument_operators_are_those_below_the_comma() {
        let arg_rules = rule_body("arg_infix_op");
        for (rule, repr, prefix) in OP_RULES.iter().filter(|(.., p)| !p) {
            let name = format!("{rule:?}");
            let in_args = arg_rules
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .any(|w| w == name);
            let p = table_op(repr, *prefix).map_or(0, |o| o.priority);
            assert_eq!(in_args, p < 1000, "{name} (priority {p})");
        }
    }

    #[test]
    fn code_escapes_read_back() {
        for (text, want) in [
            ("a\\x1B\\b", "a\u{1b}b"),
            ("\\x0\\", "\0"),
            ("\\101\\", "A"),
            ("\\0", "\0"),
            ("\\0x", "\0x"),
            ("\\x200B\\", "\u{200b}"),
            ("it\\'s", "it's"),
        ] {
            assert_eq!(unescape(text, '\''), Ok(want.to_string()), "{text}");
        }
        assert_eq!(unescape("\\x41", '\''), Err('x'));
    }
}
