//! A backend's motion primitives, declared: what each does and the
//! arguments it takes. A domain's `behaviour` declarations bind to them by
//! name, and [`unbound`] says which declared behaviour a backend lacks or
//! takes with other arguments, at its declaration (`faber check` reports
//! these as warnings; running the domain on that backend is then an
//! error, [`crate::check_behaviours`]).

use faber_ir::Span;
use faber_ir::ir::Domain;

/// What a primitive's argument is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// An object of the scene (a tool, a part, a box).
    Object,
    /// A number (metres).
    Number,
    /// A pose solved from a `solve` literal.
    Pose,
}

/// One motion primitive of a backend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    /// Its name, which a domain's behaviour takes to bind to it.
    pub name: &'static str,
    /// Its arguments: a name and what it is.
    pub params: &'static [(&'static str, ParamKind)],
    /// What it does, in a sentence.
    pub meaning: &'static str,
}

impl Primitive {
    /// `pull_back(t: object, distance: number)`.
    pub fn signature(&self) -> String {
        let args: Vec<String> = self
            .params
            .iter()
            .map(|(n, k)| {
                let k = match k {
                    ParamKind::Object => "object",
                    ParamKind::Number => "number",
                    ParamKind::Pose => "pose",
                };
                format!("{n}: {k}")
            })
            .collect();
        format!("{}({})", self.name, args.join(", "))
    }
}

/// A declared behaviour a backend cannot run.
#[derive(Debug, Clone, PartialEq)]
pub struct Unbound {
    /// The behaviour's name.
    pub behaviour: String,
    /// Its declaration.
    pub span: Option<Span>,
    /// Why: the backend has no primitive of that name, or takes other
    /// arguments.
    pub why: String,
}

/// The sort kind of a behaviour parameter: `pose`, `number`, else an
/// object.
fn kind_of(d: &Domain, sort: faber_ir::ir::SortId) -> ParamKind {
    match d.name(d.sort(sort).name) {
        "pose" => ParamKind::Pose,
        "number" | "integer" => ParamKind::Number,
        _ => ParamKind::Object,
    }
}

/// The behaviours `domain` declares that `primitives` cannot run, in
/// declaration order.
pub fn unbound(domain: &Domain, primitives: &[Primitive]) -> Vec<Unbound> {
    let mut out = vec![];
    for b in &domain.behaviours {
        let name = domain.name(b.name);
        let Some(p) = primitives.iter().find(|p| p.name == name) else {
            out.push(Unbound {
                behaviour: name.to_string(),
                span: b.span,
                why: "it has no primitive of that name".into(),
            });
            continue;
        };
        let kinds: Vec<ParamKind> = b.params.iter().map(|s| kind_of(domain, *s)).collect();
        let want: Vec<ParamKind> = p.params.iter().map(|(_, k)| *k).collect();
        if kinds != want {
            out.push(Unbound {
                behaviour: name.to_string(),
                span: b.span,
                why: format!("its primitive takes {}", p.signature()),
            });
        }
    }
    out
}
