//! Writing terms as SWI-Prolog's `print/1` and `writeq/1` do: standard
//! operators (the compiler's one table, `faber_compiler::ops`, every entry
//! of it) with the fewest parentheses, atoms quoted where needed and
//! escaped as the compiler's printer escapes them (`faber_compiler::escape`),
//! lists in bracket notation, `'$VAR'(N)` as a variable name, floats in SWI's shortest
//! round-trip form (`1.0`, `1.0e+15`, `1.5e-5`).
//!
//! Writing is iterative (a task stack), so a million-element list or a
//! deeply nested term prints without growing the Rust stack. Spaces are
//! inserted exactly where two tokens would otherwise read as one (`1- -1`,
//! `a= \+b`, `- 1`), and after an infix operator that needed one before it
//! (`... + 1`), as SWI-Prolog does.
//!
//! Two of SWI's write options are here for its top level, which prints
//! answers with `[quoted(true), portray(true), max_depth(10),
//! spacing(next_argument)]`: [`Writer::spacing`] puts a space after the comma
//! of arguments, list elements and the `,` operator (`f(A, B)`, `[1, 2]`,
//! `(a, b)`), and [`Writer::max_depth`] cuts a term as SWI cuts it: a
//! subterm deeper than the limit is `...`, and a list stops after the
//! element at the limit with `|...]` (`[1, 2, 3, 4, 5, 6, 7, 8, 9|...]`).

use crate::term::{Node, Value};
use faber_compiler::escape::{Quote, escape_into};
use faber_compiler::ir::{Symbol, Term};
use faber_compiler::ops::{self, Fix};

/// An infix operator: its priority and type.
fn infix_op(name: &str) -> Option<(u32, Fix)> {
    ops::infix(name).map(|o| (u32::from(o.priority), o.fix))
}

/// A prefix operator: its priority and type.
fn prefix_op(name: &str) -> Option<(u32, Fix)> {
    ops::prefix(name).map(|o| (u32::from(o.priority), o.fix))
}

/// True when `name` is a standard operator.
pub fn is_operator(name: &str) -> bool {
    is_op(name)
}

fn is_op(name: &str) -> bool {
    ops::is_op(name)
}

fn is_symbol_char(c: char) -> bool {
    "#$&*+-./:<=>?@^~\\".contains(c)
}

fn is_alnum(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// True when an atom can be written without quotes.
fn bare_atom(s: &str) -> bool {
    let mut cs = s.chars();
    let Some(first) = cs.next() else {
        return false;
    };
    if matches!(s, "[]" | "!" | ";" | "{}") {
        return true;
    }
    if first.is_lowercase() {
        return s.chars().all(is_alnum);
    }
    if s == "." {
        return false;
    }
    s.chars().all(is_symbol_char)
}

/// An atom as `writeq` writes it.
pub fn quote_atom(s: &str) -> String {
    if bare_atom(s) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 2);
    out.push('\'');
    escape_into(s, Quote::Atom, &mut out);
    out.push('\'');
    out
}

/// A float as SWI-Prolog writes it: the shortest digits that read back to
/// the same float, in fixed notation when the exponent is in `-4..15`.
pub fn format_float(x: f64) -> String {
    if x.is_nan() {
        return "1.5NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "1.0Inf".into()
        } else {
            "-1.0Inf".into()
        };
    }
    let sci = format!("{x:e}");
    let (mant, exp) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (sign, mant) = match mant.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mant),
    };
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    if (-4..15).contains(&exp) {
        let mut s = String::from(sign);
        if exp < 0 {
            s.push_str("0.");
            for _ in 0..(-exp - 1) {
                s.push('0');
            }
            s.push_str(&digits);
        } else {
            let point = exp as usize + 1;
            if digits.len() <= point {
                s.push_str(&digits);
                for _ in digits.len()..point {
                    s.push('0');
                }
                s.push_str(".0");
            } else {
                s.push_str(&digits[..point]);
                s.push('.');
                s.push_str(&digits[point..]);
            }
        }
        s
    } else {
        let rest = if digits.len() > 1 { &digits[1..] } else { "0" };
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{}.{rest}e{esign}{:02}", &digits[..1], exp.abs())
            .replace("e+0", "e+")
            .replace("e-0", "e-")
    }
}

enum Task {
    Text(String),
    /// An infix operator: a space after it when one was needed before it.
    Infix(String),
    /// A node, the priority of its context, and its depth (the root is 1).
    Term(usize, u32, usize),
    /// A token that needs a space before it when it follows a prefix operator.
    Open,
}

/// Writes [`Value`]s.
pub struct Writer<'a> {
    names: &'a dyn Fn(Symbol) -> String,
    quoted: bool,
    /// Names for variables (by number); default `_G<n>`.
    pub var_name: Option<&'a dyn Fn(u32) -> String>,
    /// Stop after about this many characters (with `...`).
    pub limit: Option<usize>,
    /// Write `'$VAR'(N)` as a compound rather than a variable name.
    pub ignore_numbervars: bool,
    /// SWI's `spacing(next_argument)`: a space after each argument comma.
    pub spacing: bool,
    /// SWI's `max_depth(N)`: subterms deeper than this are `...`, lists are
    /// cut after this many elements, less their own depth.
    pub max_depth: Option<usize>,
    out: String,
    /// Set after an infix operator that needed a space before it: the next
    /// token gets one too.
    space_next: bool,
    /// Set after a prefix operator (true for a sign): a following `(` (or,
    /// after a sign, a digit) needs a space.
    after_prefix: Option<bool>,
}

impl<'a> Writer<'a> {
    /// A writer that looks names up with `names`; `quoted` as in `writeq`.
    pub fn new(names: &'a dyn Fn(Symbol) -> String, quoted: bool) -> Writer<'a> {
        Writer {
            names,
            quoted,
            var_name: None,
            limit: None,
            ignore_numbervars: false,
            spacing: false,
            max_depth: None,
            out: String::new(),
            space_next: false,
            after_prefix: None,
        }
    }

    fn atom_text(&self, s: &str) -> String {
        if self.quoted {
            quote_atom(s)
        } else {
            s.to_string()
        }
    }

    /// Appends a token, with a space before it where it would otherwise
    /// glue to the last one; true when a space was put.
    fn emit(&mut self, tok: &str) {
        self.emit_spaced(tok);
    }

    /// [`Writer::emit`], saying whether a space was put before the token.
    fn emit_spaced(&mut self, tok: &str) -> bool {
        let mut spaced = false;
        if let (Some(last), Some(first)) = (self.out.chars().last(), tok.chars().next()) {
            let glue = (is_symbol_char(last) && is_symbol_char(first))
                || (is_alnum(last) && is_alnum(first));
            let after = match self.after_prefix {
                Some(sign) => first == '(' || (sign && first.is_ascii_digit()),
                None => false,
            };
            if glue || after || (self.space_next && last != ' ' && first != ' ') {
                self.out.push(' ');
                spaced = true;
            }
        }
        self.after_prefix = None;
        self.space_next = false;
        self.out.push_str(tok);
        spaced
    }

    /// The separator of arguments and list elements.
    fn comma(&self) -> &'static str {
        if self.spacing { ", " } else { "," }
    }

    /// True when a subterm at `depth` is cut to `...`.
    fn too_deep(&self, depth: usize) -> bool {
        self.max_depth.is_some_and(|m| m > 0 && depth > m)
    }

    /// Writes a value as text.
    pub fn write(&mut self, v: &Value) -> String {
        self.write_prec(v, 1200)
    }

    /// Writes a value as the argument of an operator of priority `prec`
    /// (699 for the right side of `=`, as a top level writes bindings).
    pub fn write_prec(&mut self, v: &Value, prec: u32) -> String {
        self.write_node(v, 0, prec)
    }

    /// Writes the subterm at node `i` of a value, in a context of priority
    /// `prec`.
    pub fn write_node(&mut self, v: &Value, i: usize, prec: u32) -> String {
        self.out.clear();
        self.space_next = false;
        self.after_prefix = None;
        let mut tasks = vec![Task::Term(i, prec, 1)];
        while let Some(t) = tasks.pop() {
            if let Some(l) = self.limit
                && self.out.len() > l
            {
                self.out.push_str("...");
                break;
            }
            match t {
                Task::Text(s) => self.emit(&s),
                Task::Infix(s) => {
                    let spaced = self.emit_spaced(&s);
                    self.space_next = spaced;
                }
                Task::Open => {
                    self.emit("(");
                }
                Task::Term(i, prec, depth) => {
                    if self.too_deep(depth) {
                        self.emit("...");
                    } else {
                        self.term(v, i, prec, depth, &mut tasks);
                    }
                }
            }
        }
        std::mem::take(&mut self.out)
    }

    fn term(&mut self, v: &Value, i: usize, prec: u32, depth: usize, tasks: &mut Vec<Task>) {
        match &v.nodes[i] {
            Node::Var(n) => {
                let s = match self.var_name {
                    Some(f) => f(*n),
                    None => format!("_G{n}"),
                };
                self.emit(&s);
            }
            Node::Int(n) => self.emit(&n.to_string()),
            Node::Float(x) => self.emit(&format_float(*x)),
            Node::Str(s) => {
                if self.quoted {
                    let mut o = String::from("\"");
                    escape_into(s, Quote::Str, &mut o);
                    o.push('"');
                    self.emit(&o);
                } else {
                    self.emit(s);
                }
            }
            Node::Atom(a) => {
                let name = (self.names)(*a);
                let t = self.atom_text(&name);
                if prec < 1200 && is_op(&name) && prec < 999 {
                    self.emit("(");
                    self.emit(&t);
                    self.emit(")");
                } else {
                    self.emit(&t);
                }
            }
            Node::Compound { name, first, arity } => {
                let name_s = (self.names)(*name);
                let first = *first as usize;
                let arity = *arity as usize;
                if name_s == "[|]" && arity == 2 {
                    self.list(v, i, depth, tasks);
                    return;
                }
                if name_s == "{}" && arity == 1 {
                    tasks.push(Task::Text("}".into()));
                    tasks.push(Task::Term(first, 1200, depth + 1));
                    self.emit("{");
                    return;
                }
                if name_s == "$VAR" && arity == 1 && !self.ignore_numbervars {
                    match &v.nodes[first] {
                        Node::Int(n) if *n >= 0 => {
                            let letter = (b'A' + (*n % 26) as u8) as char;
                            let s = if *n >= 26 {
                                format!("{letter}{}", n / 26)
                            } else {
                                letter.to_string()
                            };
                            self.emit(&s);
                            return;
                        }
                        Node::Atom(a) => {
                            let s = (self.names)(*a);
                            self.emit(&s);
                            return;
                        }
                        _ => {}
                    }
                }
                if arity == 2
                    && let Some((p, fix)) = infix_op(&name_s)
                {
                    let (lp, rp) = match fix {
                        Fix::Xfx => (p - 1, p - 1),
                        Fix::Xfy => (p - 1, p),
                        _ => (p, p - 1),
                    };
                    let paren = p > prec;
                    if paren {
                        tasks.push(Task::Text(")".into()));
                    }
                    tasks.push(Task::Term(first + 1, rp, depth + 1));
                    // The comma and the bar are solo characters, bare as
                    // operators though quoted as atoms.
                    let op = if name_s == "," {
                        self.comma().to_string()
                    } else if name_s == "|" {
                        name_s.clone()
                    } else {
                        self.atom_text(&name_s)
                    };
                    if op.chars().next().is_some_and(is_alnum) {
                        tasks.push(Task::Text(format!(" {op} ")));
                    } else {
                        tasks.push(Task::Infix(op));
                    }
                    tasks.push(Task::Term(first, lp, depth + 1));
                    if paren {
                        tasks.push(Task::Open);
                    }
                    return;
                }
                if arity == 1
                    && let Some((p, fix)) = prefix_op(&name_s)
                {
                    {
                        let ap = if fix == Fix::Fy { p } else { p - 1 };
                        let paren = p > prec;
                        if paren {
                            tasks.push(Task::Text(")".into()));
                        }
                        tasks.push(Task::Term(first, ap, depth + 1));
                        let op = self.atom_text(&name_s);
                        if paren {
                            self.emit("(");
                        }
                        self.emit(&op);
                        let arg = &v.nodes[first];
                        match arg {
                            Node::Atom(a) if is_op(&(self.names)(*a)) => self.out.push(' '),
                            _ if self.too_deep(depth + 1) => self.out.push(' '),
                            _ => self.after_prefix = Some(name_s == "-" || name_s == "+"),
                        }
                        return;
                    }
                }
                // canonical f(a1,...,an)
                let f = self.atom_text(&name_s);
                self.emit(&f);
                self.out.push('(');
                self.after_prefix = None;
                tasks.push(Task::Text(")".into()));
                for j in (0..arity).rev() {
                    tasks.push(Task::Term(first + j, 999, depth + 1));
                    if j > 0 {
                        tasks.push(Task::Text(self.comma().into()));
                    }
                }
            }
        }
    }

    /// A list at `depth`: its k-th element at `depth + k`; with a depth
    /// limit, the elements after the one at the limit are `|...`.
    fn list(&mut self, v: &Value, i: usize, depth: usize, tasks: &mut Vec<Task>) {
        let mut items = Vec::new();
        let mut cur = i;
        loop {
            match &v.nodes[cur] {
                Node::Compound { name, first, arity }
                    if *arity == 2 && (self.names)(*name) == "[|]" =>
                {
                    items.push(*first as usize);
                    cur = *first as usize + 1;
                }
                _ => break,
            }
        }
        let nil = matches!(&v.nodes[cur], Node::Atom(a) if (self.names)(*a) == "[]");
        // SWI checks the depth after each element that has a successor
        let mut shown = items.len();
        let mut cut = false;
        if let Some(m) = self.max_depth.filter(|&m| m > 0) {
            for k in 1..=items.len() {
                if k == items.len() && nil {
                    break;
                }
                if depth + k >= m {
                    shown = k;
                    cut = true;
                    break;
                }
            }
        }
        tasks.push(Task::Text("]".into()));
        if cut {
            tasks.push(Task::Text("|...".into()));
        } else if !nil {
            tasks.push(Task::Term(cur, 999, depth + items.len() + 1));
            tasks.push(Task::Text("|".into()));
        }
        let comma = self.comma();
        for (n, &it) in items.iter().enumerate().take(shown).rev() {
            tasks.push(Task::Term(it, 999, depth + n + 1));
            if n > 0 {
                tasks.push(Task::Text(comma.into()));
            }
        }
        self.emit("[");
    }
}

/// An IR term as a [`Value`] (each compound's arguments contiguous), built
/// without recursion.
pub fn value_of(t: &Term) -> Value {
    let mut v = Value {
        nodes: vec![Node::Int(0)],
    };
    let mut todo = vec![(t, 0usize)];
    while let Some((t, at)) = todo.pop() {
        v.nodes[at] = match t {
            Term::Var(n) => Node::Var(*n),
            Term::Atom(a) => Node::Atom(*a),
            Term::Int(i) => Node::Int(*i),
            Term::Float(f) => Node::Float(*f),
            Term::Str(s) => Node::Str(s.clone()),
            Term::Compound(f, args) => {
                let first = v.nodes.len();
                v.nodes.extend(args.iter().map(|_| Node::Int(0)));
                todo.extend(args.iter().enumerate().map(|(j, a)| (a, first + j)));
                Node::Compound {
                    name: *f,
                    first: first as u32,
                    arity: args.len() as u32,
                }
            }
        };
    }
    v
}

/// How deep `listing/1` lays out nested control constructs (`( … ; … )`,
/// `\+ ( … )`) on lines of their own; deeper ones are written on one line.
const LAYOUT_DEPTH: usize = 64;

/// Clauses laid out as SWI-Prolog's `portray_clause/1` and `listing/1` lay
/// them out: `Head.` for a fact, else `Head :-` and one goal a line,
/// indented by four, with if-then-else and disjunction in SWI's blocks
/// (`(   C\n    ->  T\n    ;   E\n    )`), goals written quoted with a
/// space after argument commas at priority 999, a variable goal as
/// `call(X)`.
pub struct ClauseLayout<'a> {
    names: &'a dyn Fn(Symbol) -> String,
    var_name: &'a dyn Fn(u32) -> String,
}

impl<'a> ClauseLayout<'a> {
    /// A layout that names atoms with `names` and variables with `var_name`.
    pub fn new(
        names: &'a dyn Fn(Symbol) -> String,
        var_name: &'a dyn Fn(u32) -> String,
    ) -> ClauseLayout<'a> {
        ClauseLayout { names, var_name }
    }

    fn writer(&self) -> Writer<'a> {
        let mut w = Writer::new(self.names, true);
        w.var_name = Some(self.var_name);
        w.spacing = true;
        w
    }

    /// The functor name and arity of node `i`.
    fn functor(&self, v: &Value, i: usize) -> Option<(String, u32)> {
        match &v.nodes[i] {
            Node::Compound { name, arity, .. } => Some(((self.names)(*name), *arity)),
            Node::Atom(a) => Some(((self.names)(*a), 0)),
            _ => None,
        }
    }

    /// A clause, `head` and `body` nodes of `v` (`None` for a fact), with
    /// its final `.` and newline.
    pub fn clause(&self, v: &Value, head: usize, body: Option<usize>) -> String {
        let mut out = self.writer().write_node(v, head, 1199);
        let body = body.filter(|&b| self.functor(v, b) != Some(("true".into(), 0)));
        if let Some(b) = body {
            out.push_str(" :-\n    ");
            self.body(v, b, 4, 0, &mut out);
        }
        if out.ends_with(|c: char| is_symbol_char(c)) {
            out.push(' ');
        }
        out.push_str(".\n");
        out
    }

    /// The goals of a conjunction, flattened (iteratively).
    fn conjuncts(&self, v: &Value, i: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut todo = vec![i];
        while let Some(i) = todo.pop() {
            match self.functor(v, i) {
                Some((n, a)) if n == "," && a >= 2 => todo.extend(v.arg_indices(i).rev()),
                _ => out.push(i),
            }
        }
        out
    }

    /// The alternatives of a disjunction, flattened (iteratively).
    fn alternatives(&self, v: &Value, i: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut cur = i;
        loop {
            match self.functor(v, cur) {
                Some((n, 2)) if n == ";" => {
                    let args = v.arg_indices(cur);
                    out.push(args.start);
                    cur = args.start + 1;
                }
                _ => break,
            }
        }
        out.push(cur);
        out
    }

    /// A body goal at column `col` (the cursor is there already).
    fn body(&self, v: &Value, i: usize, col: usize, depth: usize, out: &mut String) {
        let goals = self.conjuncts(v, i);
        for (k, &g) in goals.iter().enumerate() {
            if k > 0 {
                out.push_str(",\n");
                out.push_str(&" ".repeat(col));
            }
            self.goal(v, g, col, depth, out);
        }
    }

    fn goal(&self, v: &Value, i: usize, col: usize, depth: usize, out: &mut String) {
        let f = self.functor(v, i);
        let block = matches!(&f, Some((n, 2)) if n == ";" || n == "->" || n == "*->");
        if depth < LAYOUT_DEPTH && block {
            let pad = " ".repeat(col);
            out.push_str("(   ");
            for (k, alt) in self.alternatives(v, i).into_iter().enumerate() {
                if k > 0 {
                    out.push('\n');
                    out.push_str(&pad);
                    out.push_str(";   ");
                }
                match self.functor(v, alt) {
                    Some((n, 2)) if n == "->" || n == "*->" => {
                        let args = v.arg_indices(alt);
                        self.body(v, args.start, col + 4, depth + 1, out);
                        out.push('\n');
                        out.push_str(&pad);
                        out.push_str(if n == "->" { "->  " } else { "*-> " });
                        self.body(v, args.start + 1, col + 4, depth + 1, out);
                    }
                    _ => self.body(v, alt, col + 4, depth + 1, out),
                }
            }
            out.push('\n');
            out.push_str(&pad);
            out.push(')');
            return;
        }
        if depth < LAYOUT_DEPTH
            && let Some((n, 1)) = &f
            && n == "\\+"
        {
            let arg = v.arg_indices(i).start;
            let inner = self.functor(v, arg);
            if matches!(&inner, Some((n, a)) if n == "," && *a >= 2) {
                out.push_str("\\+ ( ");
                self.body(v, arg, col + 5, depth + 1, out);
                out.push('\n');
                out.push_str(&" ".repeat(col + 3));
                out.push(')');
            } else {
                out.push_str("\\+ ");
                self.goal(v, arg, col + 3, depth + 1, out);
            }
            return;
        }
        if let Node::Var(_) = v.nodes[i] {
            out.push_str("call(");
            out.push_str(&self.writer().write_node(v, i, 999));
            out.push(')');
            return;
        }
        out.push_str(&self.writer().write_node(v, i, 999));
    }
}

#[cfg(test)]
mod tests {
    //! Operators and escapes as SWI-Prolog 9.0.4's `writeq/1` writes them
    //! (each expectation was taken from it); the differential tests in
    //! `tests/swi_diff.rs` compare whole programs' answers.

    use super::*;
    use faber_compiler::ir::Interner;
    use faber_compiler::prolog::parse_query;

    fn writeq(text: &str) -> String {
        let mut symbols = Interner::default();
        let ((t, _), _) = parse_query(text, &mut symbols)
            .into_result()
            .unwrap_or_else(|d| panic!("{text}: {d:?}"));
        let names = |s: Symbol| symbols.name(s).to_string();
        Writer::new(&names, true).write(&value_of(&t))
    }

    #[test]
    fn operators_are_written_as_swi_writes_them() {
        for (text, want) in [
            ("(a:b)+c", "(a:b)+c"),
            ("a:(b+c)", "a:b+c"),
            ("a:b:c", "a:b:c"),
            ("'|'(a, b)", "a|b"),
            ("f('|'(a, b))", "f((a|b))"),
            ("a =@= b", "a=@=b"),
            ("a \\=@= b", "a\\=@=b"),
            ("1 rdiv 3", "1 rdiv 3"),
            ("'=>'(a, b)", "a=>b"),
            ("f(':='(a, b))", "f(a:=b)"),
            ("divmod(a, b)", "divmod(a,b)"),
            ("-(a:b)", "- (a:b)"),
            ("(-a):b", "-a:b"),
            ("a^(b:c)", "a^(b:c)"),
            ("dynamic(a)", "dynamic a"),
        ] {
            assert_eq!(writeq(text), want, "{text}");
        }
    }

    #[test]
    fn atoms_and_strings_are_escaped_as_swi_escapes_them() {
        for (text, want) in [
            ("'a\\x0\\'", "'a\\x0\\'"),
            ("'a\\x1B\\'", "'a\\x1B\\'"),
            ("'a\\x7F\\'", "'a\\x7F\\'"),
            ("'a\\n'", "'a\\n'"),
            ("\"a\\x1\\\"", "\"a\\x1\\\""),
            ("'it''s'", "'it\\'s'"),
        ] {
            assert_eq!(writeq(text), want, "{text}");
        }
    }
}
