//! The Prolog top level: a [`Session`] runs one goal and replies as a top
//! level does, and [`format_answer`] writes an answer as SWI-Prolog 9's top
//! level prints it: `X = a,\nY = [1, 2]`, `true`, variables bound to the
//! same value joined (`X = Y, Y = 1`), an unbound variable shared between
//! bindings named after the last query variable bound to it, other fresh
//! variables `_A`, `_B` (or `_` when they occur once), subterms deeper than
//! 10 cut (`[1, 2, 3, 4, 5, 6, 7, 8, 9|...]`) unless asked in full
//! ([`format_answer_with`]), cyclic values with SWI's names and `% where`
//! lines (`X = f(X)`, `X = f(_S1), % where\n    _S1 = g(_S1)`; see
//! [`crate::Binding::cycles`]).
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

/// The depth at which SWI-Prolog's top level cuts answers (its
/// `answer_write_options` flag has `max_depth(10)`).
pub const ANSWER_MAX_DEPTH: usize = 10;

/// Formats one answer as SWI-Prolog 9's top level prints it (`true` when
/// there is nothing to show), cut at [`ANSWER_MAX_DEPTH`]: see
/// [`format_answer_with`].
pub fn format_answer(db: &Database, a: &Answer) -> String {
    format_answer_with(db, a, Some(ANSWER_MAX_DEPTH))
}

/// Formats one answer as SWI-Prolog 9's top level does, with subterms
/// deeper than `max_depth` cut (`None`: in full). Query variables bound to
/// the same value are joined (`X = Y, Y = f(a)`), an unbound one is named
/// after the last query variable bound to it, other variables are `_A`,
/// `_B`, … where they occur more than once and `_` where once; each binding
/// is on its own line (`X = 1,\nY = 2`), written with a space after
/// argument commas (`f(A, B)`, `[1, 2]`) and in parentheses when its
/// priority is above 699 (`X = (a:-b)`). A binding's `% where`
/// substitutions ([`crate::Binding::cycles`]) follow it as SWI lays them
/// out: `X = f(_S1), % where`, then `    _S1 = g(_S1)` a line.
///
/// One difference remains: query variables named `_X` are not among an
/// answer's bindings (the engine leaves them out), where SWI-Prolog 9.0.4
/// shows `_X = 1`; inside other bindings they print as fresh variables.
pub fn format_answer_with(db: &Database, a: &Answer, max_depth: Option<usize>) -> String {
    // join the query variables bound to the same value, in order
    // (names, value, `% where` substitutions)
    type Group<'a> = (Vec<&'a str>, &'a Value, &'a [(String, Value)]);
    let mut groups: Vec<Group> = Vec::new();
    for b in &a.bindings {
        match groups
            .iter_mut()
            .find(|(_, v, _)| same_term(v, 0, &b.value, 0))
        {
            Some((names, _, _)) => names.push(&b.name),
            None => groups.push((vec![&b.name], &b.value, &b.cycles)),
        }
    }
    // an unbound group is named after its last variable, which is not shown
    let mut alias: HashMap<u32, String> = HashMap::new();
    for (names, v, _) in &mut groups {
        if let Node::Var(n) = v.root()
            && let Some(last) = names.pop()
        {
            alias.insert(*n, last.to_string());
        }
    }
    groups.retain(|(names, _, _)| !names.is_empty());
    // the other variables: `_A`, `_B`, … when they occur more than once
    let mut counts: HashMap<u32, usize> = HashMap::new();
    let mut order: Vec<u32> = Vec::new();
    for (_, v, cycles) in &groups {
        for v in std::iter::once(*v).chain(cycles.iter().map(|(_, v)| v)) {
            for_each_var(v, |n| {
                let c = counts.entry(n).or_insert(0);
                if *c == 0 {
                    order.push(n);
                }
                *c += 1;
            });
        }
    }
    let mut fresh: HashMap<u32, String> = HashMap::new();
    for n in order {
        if !alias.contains_key(&n) && counts.get(&n).copied().unwrap_or(0) > 1 {
            let name = format!("_{}", letters(fresh.len()));
            fresh.insert(n, name);
        }
    }
    let var_name = |n: u32| -> String {
        alias
            .get(&n)
            .or_else(|| fresh.get(&n))
            .cloned()
            .unwrap_or_else(|| "_".into())
    };
    let names = |s| a.name(db, s).to_string();
    let mut out = Vec::new();
    for (group, v, cycles) in &groups {
        let mut w = crate::write::Writer::new(&names, true);
        w.var_name = Some(&var_name);
        w.spacing = true;
        w.max_depth = max_depth;
        let text = w.write_prec(v, 699);
        let mut line = String::new();
        for pair in group.windows(2) {
            line.push_str(&format!("{} = {}, ", pair[0], pair[1]));
        }
        let last = group.last().copied().unwrap_or_default();
        line.push_str(&format!("{last} = {text}"));
        // a cyclic value's substitutions, as SWI lays them out
        for (k, (name, v)) in cycles.iter().enumerate() {
            let text = w.write_prec(v, 699);
            let sep = if k == 0 { ", % where\n    " } else { ",\n    " };
            line.push_str(&format!("{sep}{name} = {text}"));
        }
        out.push(line);
    }
    if out.is_empty() {
        "true".into()
    } else {
        out.join(",\n")
    }
}

/// The answer as SWI-Prolog's top level ends it: ` ;` when another answer
/// follows, `.` after the last (` .` after a symbol character, so that the
/// stop does not glue to it).
pub fn answer_end(text: &str, last: bool) -> &'static str {
    if !last {
        " ;"
    } else if text
        .chars()
        .last()
        .is_some_and(|c| "#$&*+-./:<=>?@^~\\".contains(c))
    {
        " ."
    } else {
        "."
    }
}

/// Calls `f` on each variable of a value, in order of appearance (depth
/// first, left to right; iterative).
fn for_each_var(v: &Value, mut f: impl FnMut(u32)) {
    let mut todo = vec![0usize];
    while let Some(i) = todo.pop() {
        match &v.nodes[i] {
            Node::Var(n) => f(*n),
            Node::Compound { .. } => todo.extend(v.arg_indices(i).rev()),
            _ => {}
        }
    }
}

/// True when two subterms are the same term (`==`; variables are numbered
/// across an answer). Iterative.
fn same_term(a: &Value, i: usize, b: &Value, j: usize) -> bool {
    let mut todo = vec![(i, j)];
    while let Some((i, j)) = todo.pop() {
        let same = match (&a.nodes[i], &b.nodes[j]) {
            (Node::Var(x), Node::Var(y)) => x == y,
            (Node::Atom(x), Node::Atom(y)) => x == y,
            (Node::Int(x), Node::Int(y)) => x == y,
            (Node::Float(x), Node::Float(y)) => x.to_bits() == y.to_bits(),
            (Node::Str(x), Node::Str(y)) => x == y,
            (
                Node::Compound {
                    name: f, arity: n, ..
                },
                Node::Compound {
                    name: g, arity: m, ..
                },
            ) if f == g && n == m => {
                todo.extend(a.arg_indices(i).zip(b.arg_indices(j)));
                true
            }
            _ => false,
        };
        if !same {
            return false;
        }
    }
    true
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

/// An engine error as a diagnostic at `span` (the goal's text), with what
/// the database knows for an unknown procedure: when the name is defined
/// with other arities, the checker's arity message (`` `app` takes 3
/// arguments, found 2 arguments ``, with the arities defined); otherwise a
/// predicate of a similar name, if there is one, as a did-you-mean. The
/// code stays the engine's (`E0904`: the error is `existence_error` at run
/// time).
pub fn error_diagnostic(
    db: &Database,
    e: &EngineError,
    span: faber_compiler::Span,
) -> faber_compiler::Diagnostic {
    use crate::db::PredKind;
    let d = e.to_diagnostic(span);
    let EngineError::UnknownProcedure { indicator } = e else {
        return d;
    };
    let Some((name, arity)) = indicator
        .rsplit_once('/')
        .and_then(|(n, a)| Some((n.trim_matches('\''), a.parse::<u32>().ok()?)))
    else {
        return d;
    };
    let defined: Vec<(&str, u32)> = db
        .functors
        .iter()
        .zip(&db.preds)
        .filter(|(_, p)| match p.kind {
            PredKind::User => !p.clauses.is_empty(),
            PredKind::Builtin(_) | PredKind::Spatial(_) => true,
            PredKind::Undefined => false,
        })
        .filter_map(|(&(n, a), _)| Some((db.symbols().try_name(n)?, a)))
        .filter(|(n, _)| !n.starts_with('$'))
        .collect();
    let plural = |k: u32| if k == 1 { "" } else { "s" };
    let mut arities: Vec<u32> = defined
        .iter()
        .filter(|(n, _)| *n == name)
        .map(|&(_, a)| a)
        .collect();
    arities.sort_unstable();
    arities.dedup();
    if !arities.is_empty() {
        let takes = match arities.as_slice() {
            [k] => format!("{k} argument{}", plural(*k)),
            ks => {
                let list: Vec<String> = ks.iter().map(u32::to_string).collect();
                format!("{} arguments", list.join(" or "))
            }
        };
        let list: Vec<String> = arities.iter().map(|a| format!("`{name}/{a}`")).collect();
        return faber_compiler::Diagnostic::error(
            d.code,
            span,
            format!(
                "`{name}` takes {takes}, found {arity} argument{}",
                plural(arity)
            ),
        )
        .with_primary_label(format!("{arity} argument{}", plural(arity)))
        .with_note(format!("defined: {}", list.join(", ")));
    }
    let mut best: Option<(usize, u32, &str)> = None;
    for &(n, a) in &defined {
        let dist = faber_compiler::check::edit_distance(name, n);
        // a predicate of the same arity first, then the nearest, then by name
        let key = (dist, u32::from(a != arity), n);
        // At most a third of the name's letters changed (as rustc's
        // suggestions): `foo` is no misspelt `not`, `lenght` is `length`.
        let len = name.chars().count();
        if dist <= 2 && dist < len && dist * 3 <= len.max(3) && best.is_none_or(|b| key < b) {
            best = Some(key);
        }
    }
    let d = d.with_primary_label("no clauses and not a built-in");
    match best {
        Some((_, _, n)) => d.with_help(format!("a predicate with a similar name exists: `{n}`")),
        None => d.with_help(format!(
            "define `{name}/{arity}` with clauses, or check its spelling"
        )),
    }
}
