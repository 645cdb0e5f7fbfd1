//! Tools: parts with sizes and attachments.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// A box part of a tool: length along its own axis, width, height (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bar {
    /// Along the part's axis.
    pub length: f64,
    /// Across it, in the table plane.
    pub width: f64,
    /// Vertical.
    pub height: f64,
}

/// How a part hangs on another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attachment {
    /// Index of the part it is attached to.
    pub to: u32,
    /// Which end of that part (`front` or `back`).
    pub end: Symbol,
    /// Which side it points to (`left` or `right`).
    pub side: Symbol,
    /// The angle's class (`right_angle`, `acute`, `obtuse`).
    pub angle: Symbol,
    /// The angle in degrees, between the two parts' axes.
    pub degrees: f64,
}

/// One part of a tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Its name inside the tool (`handle`, `hook`).
    pub name: Symbol,
    /// The object atom that names it in facts and states (`hook_a_handle`).
    pub object: Symbol,
    /// Its geometry.
    pub bar: Bar,
    /// None for the root part (the handle).
    pub attachment: Option<Attachment>,
}

/// A concrete tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolDef {
    /// The tool's object atom.
    pub name: Symbol,
    /// The family it was instantiated from, with its arguments.
    pub family: Option<(Symbol, Vec<f64>)>,
    /// Its parts; the first is the root.
    pub parts: Vec<Part>,
    /// The structural facts derived from it (also present in [`Domain::clauses`]).
    pub facts: Vec<Term>,
    /// Definition site.
    pub span: Option<Span>,
}
