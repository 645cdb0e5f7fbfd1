//! Term representations: heap cells of the machine, compiled clause code, and
//! owned answer values.
//!
//! * [`Cell`] is one word of the machine's heap. A compound `f(a1..an)` is a
//!   `Str(p)` pointing at a `Fun(f)` cell followed by its n argument cells; a
//!   list cell `[H|T]` is `Lis(p)` pointing at two cells. An unbound variable is
//!   a `Ref` to itself.
//! * [`T`] is one node of compiled clause code: clause terms flattened into one
//!   array, arguments of a compound contiguous, variables as slots of the
//!   clause's environment.
//! * [`Value`] is an answer term copied out of the heap: a flat arena, so that
//!   a million-element list neither overflows the stack when built nor when
//!   dropped.

use faber_compiler::ir::Symbol;

/// One heap cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Cell {
    /// A variable: unbound when it points at itself.
    Ref(u32),
    /// An atom.
    Atom(Symbol),
    /// An integer.
    Int(i64),
    /// A float.
    Flt(f64),
    /// A string, by index into the database's string table or the machine's.
    Text(u32),
    /// A compound: index of its functor cell.
    Str(u32),
    /// A functor cell (functor id); its arguments follow.
    Fun(u32),
    /// A list cell: index of the head; the tail follows.
    Lis(u32),
    /// An environment slot not yet given a value (never on the heap).
    Unset,
}

/// One node of compiled clause code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum T {
    /// Environment slot of a named variable.
    Var(u32),
    /// The first occurrence of a variable in a flat clause head (see
    /// `CompiledClause::flat` and `CompiledClause::firsts`): its slot is the
    /// next one of the new environment, pushed with its value. Elsewhere it
    /// behaves as [`T::Var`].
    First(u32),
    /// An anonymous variable occurring once.
    Void,
    /// An atom.
    Atom(Symbol),
    /// An integer.
    Int(i64),
    /// A float.
    Flt(f64),
    /// A string in the database's table.
    Text(u32),
    /// A compound: functor id, index of its first argument node.
    Str(u32, u32),
    /// A list cell: index of its head node (the tail node follows).
    Lis(u32),
}

/// One node of a [`Value`].
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// A variable, numbered in order of first appearance in the answer.
    Var(u32),
    /// An atom.
    Atom(Symbol),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// A compound: name, index of the first argument node, arity. Lists are
    /// compounds named `'[|]'` of arity 2.
    Compound {
        /// Functor name.
        name: Symbol,
        /// Index of the first argument in [`Value::nodes`].
        first: u32,
        /// Number of arguments.
        arity: u32,
    },
}

/// An owned term, e.g. one binding of an answer. Node 0 is the root.
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// The nodes; arguments of a compound are contiguous.
    pub nodes: Vec<Node>,
}

impl Value {
    /// The root node.
    pub fn root(&self) -> &Node {
        &self.nodes[0]
    }

    /// The arguments of a compound node (empty for other nodes).
    pub fn args(&self, n: &Node) -> &[Node] {
        match n {
            Node::Compound { first, arity, .. } => {
                let f = *first as usize;
                &self.nodes[f..f + *arity as usize]
            }
            _ => &[],
        }
    }

    /// The index of a node inside the arena: arguments are addressed by index.
    pub fn arg_indices(&self, i: usize) -> std::ops::Range<usize> {
        match &self.nodes[i] {
            Node::Compound { first, arity, .. } => *first as usize..(*first + *arity) as usize,
            _ => 0..0,
        }
    }

    /// Converts to an IR term; `None` when the term nests deeper than
    /// `max_depth` (IR terms are recursive values).
    pub fn to_ir(&self, max_depth: usize) -> Option<faber_compiler::ir::Term> {
        self.to_ir_at(0, max_depth)
    }

    fn to_ir_at(&self, i: usize, depth: usize) -> Option<faber_compiler::ir::Term> {
        use faber_compiler::ir::Term;
        if depth == 0 {
            return None;
        }
        Some(match &self.nodes[i] {
            Node::Var(v) => Term::Var(*v),
            Node::Atom(a) => Term::Atom(*a),
            Node::Int(n) => Term::Int(*n),
            Node::Float(x) => Term::Float(*x),
            Node::Str(s) => Term::Str(s.clone()),
            Node::Compound { name, .. } => {
                let mut args = Vec::new();
                for j in self.arg_indices(i) {
                    args.push(self.to_ir_at(j, depth - 1)?);
                }
                Term::Compound(*name, args)
            }
        })
    }
}
