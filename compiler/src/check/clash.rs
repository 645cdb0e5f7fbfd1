//! Part objects that two definitions would both produce. A tool's parts
//! become objects named `TOOL_PART`, so `tool a_b { part c … }` and
//! `tool a { part b_c … }` both make `a_b_c`; the error names the two
//! definitions, since neither says `a_b_c` anywhere.

use super::Checker;
use crate::ast::{Ident, Item};
use crate::diag::Diagnostic;

impl<'p> Checker<'p> {
    /// Reports (and returns true) when the object `obj`, made from part
    /// `part` of `tool`, is already defined.
    pub(super) fn part_object_clash(&mut self, obj: &str, tool: &Ident, part: &Ident) -> bool {
        let Some(&first) = self.defined.get(&("object", obj.to_string())) else {
            return false;
        };
        let mine = format!("part `{}` of tool `{}`", part.name, tool.name);
        let (theirs, at) = match self.part_producer(obj, tool, part) {
            Some((t, p)) => (format!("part `{}` of tool `{}`", p.name, t.name), p.span),
            None => (format!("the object `{obj}`"), first),
        };
        self.push(
            Diagnostic::error(
                "E0103",
                part.span,
                format!("the part object `{obj}` is made twice: by {mine} and by {theirs}"),
            )
            .with_primary_label(format!("`{}` + `_` + `{}`", tool.name, part.name))
            .with_label(at, "first made here")
            .with_help("a part's object is named `TOOL_PART`: rename a tool or a part"),
        );
        true
    }

    /// The other tool and part whose object is `obj` (not `tool`'s `part`).
    fn part_producer(
        &self,
        obj: &str,
        tool: &Ident,
        part: &Ident,
    ) -> Option<(&'p Ident, &'p Ident)> {
        let tools: Vec<&'p crate::ast::ToolDecl> = items_of!(self, Item::Tool);
        let instances: Vec<&'p crate::ast::ToolInstance> = items_of!(self, Item::ToolInstance);
        let plain = tools
            .iter()
            .filter(|t| t.params.is_empty())
            .flat_map(|t| t.parts.iter().map(move |p| (&t.name, &p.name)));
        let made = instances.iter().flat_map(|i| {
            tools
                .iter()
                .filter(|t| t.name.name == i.family.name)
                .flat_map(move |t| t.parts.iter().map(move |p| (&i.name, &p.name)))
        });
        plain.chain(made).find(|(t, p)| {
            format!("{}_{}", t.name, p.name) == obj && (t.span, p.span) != (tool.span, part.span)
        })
    }
}
