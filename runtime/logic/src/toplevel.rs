//! The Prolog top level: a [`Session`] runs one goal and replies as a top
//! level does, and [`format_answer`] writes an answer as one prints it:
//! `X = a, Y = [1,2]`, `true`, `false`, variables shared between bindings
//! named after the first query variable bound to them, other fresh variables
//! `_A`, `_B` (or `_` when they occur once).
//!
//! The session is the protocol only: which reply comes next, and whether an
//! answer is the last (a top level ends it with `.`, otherwise with ` ;`),
//! which takes one answer of look-ahead. Printing the replies (a terminal,
//! JSON) is the caller's.

use crate::error::EngineError;
use crate::term::{Node, Value};
use crate::{Answer, Database, Options, Query, Solutions, StateIndex};
use std::collections::{HashMap, VecDeque};

/// One reply of a [`Session`], in the order a top level shows them.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// Text the goal wrote (`write/1`, `format/2`, …) before the next reply.
    Output(String),
    /// An answer: its bindings ([`format_answer`] writes `true` when it
    /// has none to show). `last` is false when another answer follows.
    Answer {
        /// The bindings.
        answer: Answer,
        /// No answer follows (none left, the limit, or an error next).
        last: bool,
    },
    /// The goal has no answer at all (`false.`).
    False,
    /// An error ended the query; the answers before it were replied.
    Error(EngineError),
}

/// One goal run as a top level runs it: an iterator of [`Reply`]s, with at
/// most `limit` answers. Each answer is replied once the next result is
/// known, so that it can say whether it is the last; text written while
/// looking for the next answer comes after an answer that has a successor
/// and before one that is the last, as the one-shot top level has always
/// printed it.
pub struct Session<'d> {
    sols: Solutions<'d>,
    limit: usize,
    /// An answer found and not yet replied.
    pending: Option<Answer>,
    /// Replies decided and not yet taken.
    queue: VecDeque<Reply>,
    answers: usize,
    at_limit: bool,
    finished: bool,
}

impl<'d> Session<'d> {
    /// Starts a session for a prepared query (see [`Database::query_source`]).
    pub fn new(
        db: &'d Database,
        query: &Query,
        opts: Options,
        state: Option<StateIndex>,
    ) -> Session<'d> {
        Session {
            sols: db.solve(query, opts, state),
            limit: usize::MAX,
            pending: None,
            queue: VecDeque::new(),
            answers: 0,
            at_limit: false,
            finished: false,
        }
    }

    /// Stops after this many answers.
    pub fn with_limit(mut self, limit: usize) -> Session<'d> {
        self.limit = limit;
        self
    }

    /// The answers replied or decided so far.
    pub fn answers(&self) -> usize {
        self.answers
    }

    /// True when the session stopped at its limit (more answers may exist).
    pub fn stopped_at_limit(&self) -> bool {
        self.at_limit
    }

    fn output(&mut self) -> Option<Reply> {
        let out = self.sols.take_output();
        (!out.is_empty()).then_some(Reply::Output(out))
    }

    /// Looks for the next result and queues the replies it decides.
    fn advance(&mut self) {
        if self.answers >= self.limit {
            self.at_limit = true;
            self.finish(None);
            return;
        }
        let next = self.sols.next();
        let out = self.output();
        match next {
            Some(Ok(a)) => {
                self.answers += 1;
                if let Some(p) = self.pending.replace(a) {
                    self.queue.push_back(Reply::Answer {
                        answer: p,
                        last: false,
                    });
                }
                self.queue.extend(out);
            }
            Some(Err(e)) => {
                self.queue.extend(out);
                self.finish(Some(e));
            }
            None => {
                self.queue.extend(out);
                self.finish(None);
            }
        }
    }

    /// Queues the last answer (or `false`) and the error that ended the query.
    fn finish(&mut self, error: Option<EngineError>) {
        self.finished = true;
        match self.pending.take() {
            Some(answer) => self.queue.push_back(Reply::Answer { answer, last: true }),
            None if error.is_none() => self.queue.push_back(Reply::False),
            None => {}
        }
        self.queue.extend(error.map(Reply::Error));
    }
}

impl Iterator for Session<'_> {
    type Item = Reply;

    fn next(&mut self) -> Option<Reply> {
        while self.queue.is_empty() && !self.finished {
            self.advance();
        }
        self.queue.pop_front()
    }
}

/// Formats one answer's bindings (`true` when there are none to show).
pub fn format_answer(db: &Database, a: &Answer) -> String {
    // an unbound query variable is named by the first query variable bound to it
    let mut alias: HashMap<u32, String> = HashMap::new();
    let mut counts: HashMap<u32, usize> = HashMap::new();
    for b in &a.bindings {
        for n in &b.value.nodes {
            if let Node::Var(v) = n {
                *counts.entry(*v).or_insert(0) += 1;
            }
        }
        if let Node::Var(v) = b.value.root() {
            alias.entry(*v).or_insert_with(|| b.name.clone());
        }
    }
    let mut fresh: HashMap<u32, String> = HashMap::new();
    let mut last: HashMap<u32, String> = HashMap::new();
    let mut out = Vec::new();
    for b in &a.bindings {
        if let Node::Var(v) = b.value.root() {
            // `X = Y, Y = Z` for three aliased query variables, as SWI prints
            match last.get(v) {
                Some(prev) => {
                    out.push(format!("{prev} = {}", b.name));
                    last.insert(*v, b.name.clone());
                }
                None => {
                    last.insert(*v, b.name.clone());
                }
            }
            continue;
        }
        for node in &b.value.nodes {
            if let Node::Var(v) = node
                && !alias.contains_key(v)
                && counts.get(v).copied().unwrap_or(0) > 1
                && !fresh.contains_key(v)
            {
                let name = format!("_{}", letters(fresh.len()));
                fresh.insert(*v, name);
            }
        }
        let var_name = |n: u32| -> String {
            if let Some(q) = alias.get(&n) {
                return q.clone();
            }
            fresh.get(&n).cloned().unwrap_or_else(|| "_".into())
        };
        let text = write_with(db, a, &b.value, &var_name);
        out.push(format!("{} = {}", b.name, text));
    }
    if out.is_empty() {
        "true".into()
    } else {
        out.join(", ")
    }
}

fn letters(n: usize) -> String {
    let letter = (b'A' + (n % 26) as u8) as char;
    if n >= 26 {
        format!("{letter}{}", n / 26)
    } else {
        letter.to_string()
    }
}

/// Writes a value with a variable-naming function.
pub fn write_with(
    db: &Database,
    a: &Answer,
    v: &Value,
    var_name: &dyn Fn(u32) -> String,
) -> String {
    let names = |s| a.name(db, s).to_string();
    let mut w = crate::write::Writer::new(&names, true);
    w.var_name = Some(var_name);
    w.write(v)
}

/// The answer as the term `['X'=V, …]` printed with variables named
/// `A`, `B`, … (as after `numbervars/3`): the form the differential tests
/// compare with SWI-Prolog's `print/1`.
pub fn format_bindings_list(db: &Database, a: &Answer) -> String {
    let var_name = |n: u32| letters(n as usize);
    let parts: Vec<String> = a
        .bindings
        .iter()
        .map(|b| {
            let text = write_with(db, a, &b.value, &var_name);
            let needs_paren = binding_needs_parens(db, a, &b.value);
            let q = crate::write::quote_atom(&b.name);
            if needs_paren {
                format!("{q}=({text})")
            } else {
                let sep = if text.starts_with(|c: char| "#$&*+-./:<=>?@^~\\".contains(c)) {
                    " "
                } else {
                    ""
                };
                format!("{q}={sep}{text}")
            }
        })
        .collect();
    format!("[{}]", parts.join(","))
}

/// True when a value is an operator term of priority above 699 (or an
/// operator atom), so that as the right side of `=` it needs parentheses.
fn binding_needs_parens(db: &Database, a: &Answer, v: &Value) -> bool {
    match v.root() {
        Node::Compound { name, arity, .. } => {
            let n = a.name(db, *name);
            let high_infix = matches!(
                n,
                ":-" | "-->"
                    | ";"
                    | "|"
                    | "->"
                    | "*->"
                    | ","
                    | ":="
                    | "="
                    | "\\="
                    | "=="
                    | "\\=="
                    | "@<"
                    | "@>"
                    | "@=<"
                    | "@>="
                    | "=.."
                    | "is"
                    | "=:="
                    | "=\\="
                    | "<"
                    | ">"
                    | "=<"
                    | ">="
                    | ">:<"
                    | ":<"
                    | "as"
            );
            let high_prefix = matches!(
                n,
                ":-" | "?-"
                    | "\\+"
                    | "dynamic"
                    | "discontiguous"
                    | "initialization"
                    | "meta_predicate"
                    | "module_transparent"
                    | "multifile"
                    | "public"
                    | "thread_local"
                    | "table"
            );
            (*arity == 2 && high_infix) || (*arity == 1 && high_prefix)
        }
        Node::Atom(s) => {
            let n = a.name(db, *s);
            crate::write::is_operator(n)
        }
        _ => false,
    }
}
