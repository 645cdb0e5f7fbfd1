//! Scenes defined from scenes, problems in scenes, and the checks that a
//! concept is learnt and hypothesised once, with each trial numbered once.
//!
//! `scene near = tube_world with { … }` is `tube_world`'s entries with
//! these changed or added: an entry for an object the base places changes
//! only the properties it gives (`cube at (…);` moves the cube and keeps
//! its size and mass), and likewise for the camera and `default`; a `robot`
//! replaces the base's; any other entry is added. A base may itself be a
//! variant; a cycle of bases is an error.

use super::Checker;
use crate::ast::{
    ExampleDecl, ExampleSetDecl, HypothesisDecl, Ident, Item, LearnDecl, ProblemDecl, Prop,
    SceneDecl, SceneEntry,
};
use crate::diag::Diagnostic;
use crate::ir;
use crate::span::Span;
use std::collections::HashMap;

impl<'p> Checker<'p> {
    /// A scene's entries, its base's (if it has one) merged with its own.
    /// `None` when the base is unknown or the bases form a cycle (reported).
    pub(super) fn scene_entries(&mut self, s: &'p SceneDecl) -> Option<Vec<SceneEntry>> {
        let mut chain: Vec<&'p SceneDecl> = vec![s];
        while let Some(base) = &chain[chain.len() - 1].base {
            let Some(found) = self.scene_decl(&base.name) else {
                self.unknown_scene(base, "to vary");
                return None;
            };
            if let Some(at) = chain.iter().position(|c| std::ptr::eq(*c, found)) {
                let names: Vec<String> = chain[at..]
                    .iter()
                    .chain([&found])
                    .map(|c| format!("`{}`", c.name.name))
                    .collect();
                self.err(
                    "E0106",
                    base.span,
                    format!("scene variants form a cycle: {}", names.join(" → ")),
                )
                .help = Some("a scene cannot be defined from itself, even through others".into());
                return None;
            }
            chain.push(found);
        }
        let mut entries: Vec<SceneEntry> = vec![];
        for decl in chain.iter().rev() {
            let inherited = entries.len();
            for e in &decl.entries {
                merge_entry(&mut entries, inherited, e);
            }
        }
        Some(entries)
    }

    /// The scene item named `name`, among all modules.
    fn scene_decl(&self, name: &str) -> Option<&'p SceneDecl> {
        self.items().find_map(|i| match i {
            Item::Scene(s) if s.name.name == name => Some(s),
            _ => None,
        })
    }

    fn unknown_scene(&mut self, name: &Ident, what: &str) {
        let near = super::closest(
            &name.name,
            self.items().filter_map(|i| match i {
                Item::Scene(s) => Some(s.name.name.as_str()),
                _ => None,
            }),
        )
        .map(str::to_string);
        let d = self.err(
            "E0105",
            name.span,
            format!("unknown scene `{}` {what}", name.name),
        );
        d.help = Some(match near {
            Some(n) => format!("a scene with a similar name exists: `{n}`"),
            None if name.name.contains("::") => {
                "a qualified name is `module::scene`, with the module's name or its `as` alias".into()
            }
            None => "a scene of a used file is reached as `module::scene` or imported with `use \"file.fab\"::{scene};`".into(),
        });
    }

    /// The scene a problem names with `in`, checked.
    pub(super) fn problem_scene(&mut self, p: &ProblemDecl) -> Option<ir::Symbol> {
        let s = p.scene.as_ref()?;
        if self.scene_decl(&s.name).is_none() {
            self.unknown_scene(s, "for the problem to run in");
            return None;
        }
        Some(self.sym(&s.name))
    }

    /// Two learning tasks or hypotheses for one concept are an error: the
    /// learner would not know which to run, and a second is usually a copy.
    pub(super) fn check_one_per_concept(&mut self) {
        let learn: Vec<&'p LearnDecl> = items_of!(self, Item::Learn);
        let mut first: HashMap<&str, Span> = HashMap::new();
        for l in learn {
            if let Some(prev) = first.insert(&l.concept.name, l.concept.span) {
                self.twice("E0716", "learning task", &l.concept, prev);
            }
        }
        let hyps: Vec<&'p HypothesisDecl> = items_of!(self, Item::Hypothesis);
        let mut first: HashMap<&str, Span> = HashMap::new();
        for h in hyps {
            if let Some(prev) = first.insert(&h.concept.name, h.concept.span) {
                self.twice("E0724", "hypothesis", &h.concept, prev);
            }
            self.trials_once(&h.examples);
        }
        let sets: Vec<&'p ExampleSetDecl> = items_of!(self, Item::Examples);
        for set in sets {
            self.trials_once(&set.examples);
        }
    }

    fn twice(&mut self, code: &'static str, what: &str, concept: &Ident, prev: Span) {
        self.push(
            Diagnostic::error(
                code,
                concept.span,
                format!("a second {what} for the concept `{}`", concept.name),
            )
            .with_primary_label("given again here")
            .with_label(prev, "first given here")
            .with_help(format!("a concept has one {what}: merge the two")),
        );
    }

    /// Each trial of a medium gives one example: a trial number given twice
    /// (for the same medium) is a slip, and with opposite labels a contradiction.
    /// (Checked per block: a hypothesis' examples, or one example set's.)
    fn trials_once(&mut self, examples: &[ExampleDecl]) {
        let mut seen: HashMap<(String, u64), (Span, &str)> = HashMap::new();
        for e in examples {
            let key = (e.medium.name.clone(), e.trial.value.to_bits());
            let label = e.label.name.as_str();
            let Some((prev, prev_label)) = seen.get(&key).copied() else {
                seen.insert(key, (e.trial.span, label));
                continue;
            };
            let msg = if prev_label == label {
                format!("{} trial {} is given twice", e.medium.name, e.trial.text)
            } else {
                format!(
                    "{} trial {} is both {prev_label} and {label}",
                    e.medium.name, e.trial.text
                )
            };
            self.push(
                Diagnostic::error("E0725", e.trial.span, msg)
                    .with_primary_label("given again here")
                    .with_label(prev, "first given here")
                    .with_help("each trial gives one example: number the trials apart"),
            );
        }
    }
}

/// Adds an entry to a scene's entries: merged into the inherited entry
/// (among the first `inherited`) for the same object, camera or `default`,
/// else appended.
fn merge_entry(entries: &mut Vec<SceneEntry>, inherited: usize, e: &SceneEntry) {
    let same = entries[..inherited].iter().position(|b| match (b, e) {
        (SceneEntry::Place { object: a, .. }, SceneEntry::Place { object: b, .. }) => {
            a.name == b.name
        }
        (SceneEntry::Camera { .. }, SceneEntry::Camera { .. })
        | (SceneEntry::Default { .. }, SceneEntry::Default { .. })
        | (SceneEntry::Robot { .. }, SceneEntry::Robot { .. }) => true,
        _ => false,
    });
    let Some(i) = same else {
        entries.push(e.clone());
        return;
    };
    match (&mut entries[i], e) {
        (
            SceneEntry::Place { props, span, .. },
            SceneEntry::Place {
                props: new,
                span: s,
                ..
            },
        )
        | (
            SceneEntry::Default { props, span },
            SceneEntry::Default {
                props: new,
                span: s,
            },
        ) => {
            merge_props(props, new);
            *span = *s;
        }
        (
            SceneEntry::Robot { path, props, span },
            SceneEntry::Robot {
                path: p,
                props: new,
                span: s,
            },
        ) => {
            *path = p.clone();
            merge_props(props, new);
            *span = *s;
        }
        (
            SceneEntry::Camera { name, props, span },
            SceneEntry::Camera {
                name: n,
                props: new,
                span: s,
            },
        ) => {
            *name = n.clone();
            merge_props(props, new);
            *span = *s;
        }
        (old, new) => *old = new.clone(),
    }
}

/// The base's properties with those of `new` replacing the ones of the same key.
fn merge_props(props: &mut Vec<Prop>, new: &[Prop]) {
    for p in new {
        match props.iter_mut().find(|q| q.key.name == p.key.name) {
            Some(q) => *q = p.clone(),
            None => props.push(p.clone()),
        }
    }
}
