//! Answers as a Prolog top level prints them: `X = a, Y = [1,2]`, `true`,
//! `false`, variables shared between bindings named after the first query
//! variable bound to them, other fresh variables `_A`, `_B` (or `_` when they
//! occur once).

use crate::term::{Node, Value};
use crate::{Answer, Database};
use std::collections::HashMap;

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
