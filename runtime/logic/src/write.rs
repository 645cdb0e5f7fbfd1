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
//! `a= \+b`, `- 1`).

use crate::term::{Node, Value};
use faber_compiler::escape::{Quote, escape_into};
use faber_compiler::ir::Symbol;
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
    Term(usize, u32),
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
    out: String,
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
            out: String::new(),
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

    fn emit(&mut self, tok: &str) {
        if let (Some(last), Some(first)) = (self.out.chars().last(), tok.chars().next()) {
            let glue = (is_symbol_char(last) && is_symbol_char(first))
                || (is_alnum(last) && is_alnum(first));
            let after = match self.after_prefix {
                Some(sign) => first == '(' || (sign && first.is_ascii_digit()),
                None => false,
            };
            if glue || after {
                self.out.push(' ');
            }
        }
        self.after_prefix = None;
        self.out.push_str(tok);
    }

    /// Writes a value as text.
    pub fn write(&mut self, v: &Value) -> String {
        self.out.clear();
        let mut tasks = vec![Task::Term(0, 1200)];
        while let Some(t) = tasks.pop() {
            if let Some(l) = self.limit
                && self.out.len() > l
            {
                self.out.push_str("...");
                break;
            }
            match t {
                Task::Text(s) => self.emit(&s),
                Task::Open => {
                    self.emit("(");
                }
                Task::Term(i, prec) => self.term(v, i, prec, &mut tasks),
            }
        }
        std::mem::take(&mut self.out)
    }

    fn term(&mut self, v: &Value, i: usize, prec: u32, tasks: &mut Vec<Task>) {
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
                    self.list(v, i, tasks);
                    return;
                }
                if name_s == "{}" && arity == 1 {
                    tasks.push(Task::Text("}".into()));
                    tasks.push(Task::Term(first, 1200));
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
                    tasks.push(Task::Term(first + 1, rp));
                    // The comma and the bar are solo characters, bare as
                    // operators though quoted as atoms.
                    let op = if name_s == "," || name_s == "|" {
                        name_s.clone()
                    } else {
                        self.atom_text(&name_s)
                    };
                    if op.chars().next().is_some_and(is_alnum) {
                        tasks.push(Task::Text(format!(" {op} ")));
                    } else {
                        tasks.push(Task::Text(op));
                    }
                    tasks.push(Task::Term(first, lp));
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
                        tasks.push(Task::Term(first, ap));
                        let op = self.atom_text(&name_s);
                        if paren {
                            self.emit("(");
                        }
                        self.emit(&op);
                        let arg = &v.nodes[first];
                        match arg {
                            Node::Atom(a) if is_op(&(self.names)(*a)) => self.out.push(' '),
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
                    tasks.push(Task::Term(first + j, 999));
                    if j > 0 {
                        tasks.push(Task::Text(",".into()));
                    }
                }
            }
        }
    }

    fn list(&mut self, v: &Value, i: usize, tasks: &mut Vec<Task>) {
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
        tasks.push(Task::Text("]".into()));
        if !nil {
            tasks.push(Task::Term(cur, 999));
            tasks.push(Task::Text("|".into()));
        }
        for (n, &it) in items.iter().enumerate().rev() {
            tasks.push(Task::Term(it, 999));
            if n > 0 {
                tasks.push(Task::Text(",".into()));
            }
        }
        self.emit("[");
    }
}

#[cfg(test)]
mod tests {
    //! Operators and escapes as SWI-Prolog 9.0.4's `writeq/1` writes them
    //! (each expectation was taken from it); the differential tests in
    //! `tests/swi_diff.rs` compare whole programs' answers.

    use super::*;
    use faber_compiler::ir::{Interner, Term};
    use faber_compiler::prolog::parse_query;

    /// `t` laid out as a [`Value`]: each compound's arguments contiguous.
    fn value(t: &Term) -> Value {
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

    fn writeq(text: &str) -> String {
        let mut symbols = Interner::default();
        let ((t, _), _) = parse_query(text, &mut symbols)
            .into_result()
            .unwrap_or_else(|d| panic!("{text}: {d:?}"));
        let names = |s: Symbol| symbols.name(s).to_string();
        Writer::new(&names, true).write(&value(&t))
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
