//! Comparing syntax trees modulo positions.
//!
//! [`Module::without_spans`] (and the same on [`Item`], [`Clause`] and
//! [`Term`]) returns a copy of a tree with every [`Span`] replaced by one
//! fixed dummy, so that `==` compares what was written and not where. The
//! text of comments is kept; their spans go like every other.

use crate::ast::*;
use crate::span::{FileId, Span};

/// The span every span becomes.
pub const DUMMY: Span = Span {
    file: FileId(0),
    start: 0,
    end: 0,
};

impl Module {
    /// A copy with every span set to [`DUMMY`].
    pub fn without_spans(&self) -> Module {
        let mut m = self.clone();
        m.unspan();
        m
    }
}

impl Item {
    /// A copy with every span set to [`DUMMY`].
    pub fn without_spans(&self) -> Item {
        let mut i = self.clone();
        i.unspan();
        i
    }
}

impl Clause {
    /// A copy with every span set to [`DUMMY`].
    pub fn without_spans(&self) -> Clause {
        let mut c = self.clone();
        c.unspan();
        c
    }
}

impl Term {
    /// A copy with every span set to [`DUMMY`].
    pub fn without_spans(&self) -> Term {
        let mut t = self.clone();
        t.unspan();
        t
    }
}

/// Sets every span inside a value to [`DUMMY`].
trait Unspan {
    fn unspan(&mut self);
}

impl Unspan for Span {
    fn unspan(&mut self) {
        *self = DUMMY;
    }
}

impl<T: Unspan> Unspan for Vec<T> {
    fn unspan(&mut self) {
        self.iter_mut().for_each(Unspan::unspan);
    }
}

impl<T: Unspan> Unspan for Option<T> {
    fn unspan(&mut self) {
        if let Some(x) = self {
            x.unspan();
        }
    }
}

impl<T: Unspan> Unspan for Box<T> {
    fn unspan(&mut self) {
        (**self).unspan();
    }
}

/// Implements [`Unspan`] for a struct by visiting the named fields.
macro_rules! unspan_fields {
    ($($t:ty { $($f:ident),* })*) => {$(
        impl Unspan for $t {
            fn unspan(&mut self) {
                $(self.$f.unspan();)*
            }
        }
    )*};
}

unspan_fields! {
    Ident { span }
    Comment { span }
    Module { items, comments }
    Use { alias, names, span }
    SortDecl { name, parents, values, span }
    ObjectDecl { names, sort, span }
    Param { name, sort }
    PredDecl { name, params, tolerance, body, span }
    Number { span }
    Case { value, constraints, span }
    Constraint { lhs, rhs, span }
    Term { kind, span }
    Clause { head, body, span }
    PartDecl { name, shape, dims, attach, span }
    AttachDecl { to, at, side, angle }
    ToolDecl { name, params, parts, span }
    ToolInstance { name, family, args, span }
    BehaviourDecl { name, params, span }
    Literal { term, span }
    Call { name, args, span }
    ActionDecl { name, params, pre, add, del, does, span }
    Prop { key, value }
    Setting { key, values }
    MediumBlock { medium, settings, span }
    SceneDecl { name, base, entries, span }
    ExtentEntry { object, values, span }
    StateDecl { name, entries, span }
    DemoDecl { name, scene, action, state, span }
    LearnDecl { concept, demo, media, settings, media_settings, span }
    ExampleDecl { trial, label, medium, atom, state, place, tools, success, unexplained, span }
    StrLit { span }
    HypothesisDecl { concept, hg, hs, examples, span }
    ExampleSetDecl { concept, examples, span }
    ProblemDecl { name, scene, objects, init, goal, goal_where, span }
}

impl Unspan for Item {
    fn unspan(&mut self) {
        match self {
            Item::Module(i) => i.unspan(),
            Item::Use(u) => {
                u.span.unspan();
                u.alias.unspan();
                u.names.unspan();
                if let UseTarget::Std(p) = &mut u.target {
                    p.unspan();
                }
            }
            Item::Sort(x) => x.unspan(),
            Item::Object(x) => x.unspan(),
            Item::Pred(x) => x.unspan(),
            Item::Clause(x) => x.unspan(),
            Item::Tool(x) => x.unspan(),
            Item::ToolInstance(x) => x.unspan(),
            Item::Behaviour(x) => x.unspan(),
            Item::Action(x) => x.unspan(),
            Item::Scene(x) => x.unspan(),
            Item::State(x) => x.unspan(),
            Item::Demo(x) => x.unspan(),
            Item::Learn(x) => x.unspan(),
            Item::Hypothesis(x) => x.unspan(),
            Item::Examples(x) => x.unspan(),
            Item::Problem(x) => x.unspan(),
        }
    }
}

impl Unspan for SpatialBody {
    fn unspan(&mut self) {
        match self {
            SpatialBody::All(cs) => cs.unspan(),
            SpatialBody::Match { param, cases } => {
                param.unspan();
                cases.unspan();
            }
        }
    }
}

impl Unspan for Expr {
    fn unspan(&mut self) {
        // on the heap's stack where a long chain runs the thread's low
        crate::terms::with_stack(|| self.unspan_here())
    }
}

impl Expr {
    fn unspan_here(&mut self) {
        match self {
            Expr::Num(n) => n.unspan(),
            Expr::Name(i) => i.unspan(),
            Expr::Attr { object, attr } => {
                object.unspan();
                attr.unspan();
            }
            Expr::Neg(e, s) => {
                e.unspan();
                s.unspan();
            }
            Expr::Bin(_, a, b) => {
                a.unspan();
                b.unspan();
            }
        }
    }
}

impl Unspan for TermKind {
    fn unspan(&mut self) {
        // on the heap's stack where a long chain runs the thread's low
        crate::terms::with_stack(|| self.unspan_here())
    }
}

impl TermKind {
    fn unspan_here(&mut self) {
        match self {
            TermKind::Compound { args, .. } => args.unspan(),
            TermKind::List { items, tail } => {
                items.unspan();
                tail.unspan();
            }
            _ => {}
        }
    }
}

impl Unspan for AttachPos {
    fn unspan(&mut self) {
        match self {
            AttachPos::End(e) => e.unspan(),
            AttachPos::Offset { amount, from, .. } => {
                amount.unspan();
                from.unspan();
            }
        }
    }
}

impl Unspan for AttachSide {
    fn unspan(&mut self) {
        match self {
            AttachSide::Side(i) => i.unspan(),
            AttachSide::Across(s) => s.unspan(),
        }
    }
}

impl Unspan for AngleSpec {
    fn unspan(&mut self) {
        match self {
            AngleSpec::Class(i) => i.unspan(),
            AngleSpec::Degrees(e) => e.unspan(),
        }
    }
}

impl Unspan for CallArg {
    fn unspan(&mut self) {
        match self {
            CallArg::Term(t) => t.unspan(),
            CallArg::Solve(t, s) => {
                t.unspan();
                s.unspan();
            }
        }
    }
}

impl Unspan for PropValue {
    fn unspan(&mut self) {
        match self {
            PropValue::Num(n) => n.unspan(),
            PropValue::Tuple(ns, s) => {
                ns.unspan();
                s.unspan();
            }
            PropValue::Name(i) => i.unspan(),
            PropValue::Call(f, ns, s) => {
                f.unspan();
                ns.unspan();
                s.unspan();
            }
            PropValue::Str(_, s) => s.unspan(),
        }
    }
}

impl Unspan for SceneEntry {
    fn unspan(&mut self) {
        match self {
            SceneEntry::Robot { props, span, .. } => {
                props.unspan();
                span.unspan();
            }
            SceneEntry::Camera { name, props, span } => {
                name.unspan();
                props.unspan();
                span.unspan();
            }
            SceneEntry::Default { props, span } => {
                props.unspan();
                span.unspan();
            }
            SceneEntry::Place {
                object,
                props,
                span,
            } => {
                object.unspan();
                props.unspan();
                span.unspan();
            }
        }
    }
}

impl Unspan for StateRef {
    fn unspan(&mut self) {
        match self {
            StateRef::Inline(es, s) => {
                es.unspan();
                s.unspan();
            }
            StateRef::Named(i) => i.unspan(),
        }
    }
}

#[cfg(test)]
mod tests {
    //! The same text at two offsets compares equal once spans are gone.

    use crate::span::FileId;
    use crate::syntax::parse;

    #[test]
    fn positions_do_not_matter_but_text_does() {
        let a = "% c\nfoo(X) :- bar(X, [1|T]).\nscene s { a at (1, 2); }\n";
        let b = "\n\n% c\nfoo( X ):-bar(X,[1|T]).\n\nscene s {\n  a at (1,2);\n}\n";
        let (ma, _) = parse(FileId(0), a);
        let (mb, _) = parse(FileId(0), b);
        assert_ne!(ma, mb);
        assert_eq!(ma.without_spans(), mb.without_spans());
        let (mc, _) = parse(
            FileId(0),
            "% d\nfoo(X) :- bar(X, [1|T]).\nscene s { a at (1, 2); }\n",
        );
        assert_ne!(ma.without_spans(), mc.without_spans());
    }
}
