//! Built-ins on atoms, strings and numbers as text, `format/2`, and reading
//! terms from text (`term_to_atom/2`, error terms for `catch/3`).
//!
//! `bi_text` dispatches the deterministic ones to one method per family
//! (text and code/char lists, characters, atoms and numbers, concatenation,
//! atoms and strings, terms); `bi_text_nondet` enumerates `atom_concat/3`
//! and `sub_atom/5`.

use crate::builtins::{Builtin, ListShape};
use crate::error::{EngineError, Result};
use crate::machine::Machine;
use crate::term::Cell;
use faber_compiler::ir;

/// Parses Prolog number syntax (as `atom_number/2` does).
pub(crate) fn parse_number(s: &str) -> Option<Cell> {
    let t = s.trim();
    let (neg, body) = match t.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    if body.is_empty() || !body.starts_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    let int = |v: i64| Some(Cell::Int(if neg { -v } else { v }));
    if let Some(rest) = body.strip_prefix("0'") {
        let mut cs = rest.chars();
        let c = cs.next()?;
        if cs.next().is_some() {
            return None;
        }
        return int(c as i64);
    }
    for (p, radix) in [("0x", 16), ("0o", 8), ("0b", 2)] {
        if let Some(rest) = body.strip_prefix(p) {
            return i64::from_str_radix(rest, radix).ok().and_then(int);
        }
    }
    let clean: String = body.chars().filter(|&c| c != '_').collect();
    if clean.chars().all(|c| c.is_ascii_digit()) {
        return clean.parse::<i64>().ok().and_then(int);
    }
    if clean == "1.0Inf" || clean == "1.5NaN" {
        let x = if clean.ends_with("Inf") {
            f64::INFINITY
        } else {
            f64::NAN
        };
        return Some(Cell::Flt(if neg { -x } else { x }));
    }
    // digits [. digits] [e [+-] digits], with a fraction or an exponent
    let b = clean.as_bytes();
    let mut i = 0;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut float = false;
    if i < b.len() && b[i] == b'.' {
        let j = i + 1;
        let mut k = j;
        while k < b.len() && b[k].is_ascii_digit() {
            k += 1;
        }
        if k == j {
            return None;
        }
        i = k;
        float = true;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut k = i + 1;
        if k < b.len() && (b[k] == b'+' || b[k] == b'-') {
            k += 1;
        }
        let st = k;
        while k < b.len() && b[k].is_ascii_digit() {
            k += 1;
        }
        if k == st {
            return None;
        }
        i = k;
        float = true;
    }
    if i != b.len() || !float {
        return None;
    }
    clean
        .parse::<f64>()
        .ok()
        .map(|x| Cell::Flt(if neg { -x } else { x }))
}

impl Machine<'_> {
    /// The text of an atomic term or a code/char list.
    pub(crate) fn text_of(&self, c: Cell) -> Option<String> {
        match self.deref(c) {
            Cell::Atom(a) => Some(self.atom_name(a).to_string()),
            Cell::Text(s) => Some(self.text(s).to_string()),
            Cell::Int(i) => Some(i.to_string()),
            Cell::Flt(x) => Some(crate::write::format_float(x)),
            l @ Cell::Lis(_) => {
                let ListShape::Proper(items) = self.list_shape(l) else {
                    return None;
                };
                let mut s = String::new();
                for it in items {
                    match self.deref(it) {
                        Cell::Int(code) => s.push(char::from_u32(u32::try_from(code).ok()?)?),
                        Cell::Atom(a) => {
                            let n = self.atom_name(a);
                            let mut cs = n.chars();
                            let ch = cs.next()?;
                            if cs.next().is_some() {
                                return None;
                            }
                            s.push(ch);
                        }
                        _ => return None,
                    }
                }
                Some(s)
            }
            _ => None,
        }
    }

    fn atom_cell(&mut self, s: &str) -> Cell {
        Cell::Atom(self.intern(s))
    }

    fn codes(&mut self, s: &str) -> Cell {
        let items: Vec<Cell> = s.chars().map(|c| Cell::Int(c as i64)).collect();
        let nil = Cell::Atom(self.db.atoms.nil);
        self.make_list(&items, nil)
    }

    fn chars(&mut self, s: &str) -> Cell {
        let mut items = Vec::new();
        for c in s.chars() {
            let mut b = [0u8; 4];
            items.push(self.atom_cell(c.encode_utf8(&mut b)));
        }
        let nil = Cell::Atom(self.db.atoms.nil);
        self.make_list(&items, nil)
    }

    fn need_text(&self, c: Cell) -> Result<String> {
        match self.deref(c) {
            Cell::Ref(_) => Err(EngineError::instantiation()),
            other => self
                .text_of(other)
                .ok_or_else(|| self.type_error("atomic", other)),
        }
    }

    fn bound(&self, c: Cell) -> bool {
        !matches!(self.deref(c), Cell::Ref(_))
    }

    /// The deterministic text built-ins, by family: conversions between
    /// text and lists of codes or characters, atoms, strings, numbers.
    pub(crate) fn bi_text(&mut self, b: Builtin, a0: Cell, a1: Cell, a2: Cell) -> Result<bool> {
        use Builtin as B;
        match b {
            B::AtomCodes | B::AtomChars | B::StringChars | B::StringCodes => {
                self.bi_text_list(b, a0, a1)
            }
            B::CharCode => self.bi_char_code(a0, a1),
            B::AtomLength | B::StringLength => {
                let s = self.need_text(a0)?;
                let _ = self.int_arg(a1)?;
                Ok(self.unify(a1, Cell::Int(s.chars().count() as i64)))
            }
            B::AtomNumber => self.bi_atom_number(a0, a1),
            B::NumberCodes | B::NumberString => self.bi_number_text(b == B::NumberCodes, a0, a1),
            B::AtomicListConcat2 => self.bi_atomic_list_concat(a0, None, a1),
            B::AtomicListConcat3 => self.bi_atomic_list_concat(a0, Some(a1), a2),
            B::UpcaseAtom | B::DowncaseAtom => {
                let s = self.need_text(a0)?;
                let t = if b == B::UpcaseAtom {
                    s.to_uppercase()
                } else {
                    s.to_lowercase()
                };
                let at = self.atom_cell(&t);
                Ok(self.unify(a1, at))
            }
            B::AtomString => self.bi_atom_string(a0, a1),
            B::StringToAtom => self.bi_atom_string(a1, a0),
            B::StringConcat => {
                let x = self.need_text(a0)?;
                let y = self.need_text(a1)?;
                let t = self.new_text(x + &y);
                Ok(self.unify(a2, t))
            }
            B::TermToAtom => self.bi_term_to_atom(a0, a1),
            _ => Ok(false),
        }
    }

    /// `atom_codes/2`, `atom_chars/2`, `string_chars/2`, `string_codes/2`:
    /// text to a list when the first argument is bound, else back.
    fn bi_text_list(&mut self, b: Builtin, text: Cell, list: Cell) -> Result<bool> {
        use Builtin as B;
        if self.bound(text) {
            let s = self.need_text(text)?;
            let l = if matches!(b, B::AtomCodes | B::StringCodes) {
                self.codes(&s)
            } else {
                self.chars(&s)
            };
            return Ok(self.unify(list, l));
        }
        let s = self.need_text(list)?;
        let v = if matches!(b, B::StringChars | B::StringCodes) {
            self.new_text(s)
        } else {
            self.atom_cell(&s)
        };
        Ok(self.unify(text, v))
    }

    /// `char_code(?Char, ?Code)`.
    fn bi_char_code(&mut self, ch: Cell, code: Cell) -> Result<bool> {
        match self.deref(ch) {
            Cell::Atom(a) => {
                let c = self.atom_name(a).chars().next().map_or(0, |c| c as i64);
                Ok(self.unify(code, Cell::Int(c)))
            }
            Cell::Ref(_) => {
                let Some(n) = self.int_arg(code)? else {
                    return Err(EngineError::instantiation());
                };
                let c = u32::try_from(n)
                    .ok()
                    .and_then(char::from_u32)
                    .ok_or_else(|| self.domain_error("character_code", code))?;
                let mut buf = [0u8; 4];
                let at = self.atom_cell(c.encode_utf8(&mut buf));
                Ok(self.unify(ch, at))
            }
            other => Err(self.type_error("character", other)),
        }
    }

    /// `atom_number(?Atom, ?Number)`: an atom that is not a number fails.
    fn bi_atom_number(&mut self, atom: Cell, number: Cell) -> Result<bool> {
        if self.bound(atom) {
            let s = self.need_text(atom)?;
            return Ok(match parse_number(&s) {
                Some(n) => self.unify(number, n),
                None => false,
            });
        }
        match self.deref(number) {
            n @ (Cell::Int(_) | Cell::Flt(_)) => {
                let s = self.text_of(n).unwrap_or_default();
                let at = self.atom_cell(&s);
                Ok(self.unify(atom, at))
            }
            Cell::Ref(_) => Err(EngineError::instantiation()),
            other => Err(self.type_error("number", other)),
        }
    }

    /// `number_codes/2` (`codes`) and `number_string/2`: text that is not a
    /// number is a syntax error.
    fn bi_number_text(&mut self, codes: bool, number: Cell, text: Cell) -> Result<bool> {
        if self.bound(number) {
            let s = self.need_text(number)?;
            let l = if codes {
                self.codes(&s)
            } else {
                self.new_text(s)
            };
            return Ok(self.unify(text, l));
        }
        let s = self.need_text(text)?;
        match parse_number(&s) {
            Some(n) => Ok(self.unify(number, n)),
            None => Err(EngineError::typed("syntax_error", "illegal_number", s)),
        }
    }

    /// `atomic_list_concat/2` and `/3` (`sep`): joins a bound list, or with
    /// a non-empty separator splits a bound result.
    fn bi_atomic_list_concat(
        &mut self,
        list: Cell,
        sep: Option<Cell>,
        result: Cell,
    ) -> Result<bool> {
        let sep_text = match sep {
            Some(s) => self.need_text(s)?,
            None => String::new(),
        };
        match self.list_shape(list) {
            ListShape::Proper(items) if items.iter().all(|c| self.bound(*c)) => {
                let mut parts = Vec::new();
                for it in items {
                    parts.push(self.need_text(it)?);
                }
                let at = self.atom_cell(&parts.join(&sep_text));
                Ok(self.unify(result, at))
            }
            _ if sep.is_some() && !sep_text.is_empty() && self.bound(result) => {
                let whole = self.need_text(result)?;
                let parts: Vec<Cell> = whole
                    .split(sep_text.as_str())
                    .map(|p| p.to_string())
                    .collect::<Vec<_>>()
                    .iter()
                    .map(|p| self.atom_cell(p))
                    .collect();
                let nil = Cell::Atom(self.db.atoms.nil);
                let l = self.make_list(&parts, nil);
                Ok(self.unify(list, l))
            }
            _ => Err(EngineError::instantiation()),
        }
    }

    /// `atom_string(?Atom, ?String)` (and `string_to_atom/2`, arguments
    /// swapped).
    fn bi_atom_string(&mut self, atom: Cell, string: Cell) -> Result<bool> {
        if self.bound(atom) {
            let s = self.need_text(atom)?;
            let t = self.new_text(s);
            return Ok(self.unify(string, t));
        }
        let s = self.need_text(string)?;
        let at = self.atom_cell(&s);
        Ok(self.unify(atom, at))
    }

    /// `term_to_atom(?Term, ?Atom)`: writes a bound term, else reads the atom.
    fn bi_term_to_atom(&mut self, term: Cell, atom: Cell) -> Result<bool> {
        if self.bound(term) {
            let s = self.write_text(term, true, false);
            let at = self.atom_cell(&s);
            return Ok(self.unify(atom, at));
        }
        let s = self.need_text(atom)?;
        let t = self.parse_term_text(&s)?;
        Ok(self.unify(term, t))
    }

    pub(crate) fn bi_text_nondet(&mut self, b: Builtin, after: u32) -> Result<()> {
        let args: Vec<Cell> = self.args.clone();
        if b == Builtin::AtomConcat {
            let (x, y, z) = (args[0], args[1], args[2]);
            if self.bound(x) && self.bound(y) {
                let s = self.need_text(x)? + &self.need_text(y)?;
                let at = self.atom_cell(&s);
                let ok = self.unify(z, at);
                self.det(ok, after);
                return Ok(());
            }
            let whole = self.need_text(z)?;
            let mut alts = Vec::new();
            let idx: Vec<usize> = whole
                .char_indices()
                .map(|(i, _)| i)
                .chain(std::iter::once(whole.len()))
                .collect();
            for i in idx {
                let l = self.atom_cell(&whole[..i]);
                let r = self.atom_cell(&whole[i..]);
                alts.push(vec![l, r]);
            }
            self.alternatives(vec![x, y], alts, after);
            return Ok(());
        }
        // sub_atom(+Atom, ?B, ?L, ?A, ?Sub)
        let s = self.need_text(args[0])?;
        let chars: Vec<char> = s.chars().collect();
        let n = chars.len();
        let mut alts = Vec::new();
        let fixed_sub = if self.bound(args[4]) {
            Some(self.need_text(args[4])?)
        } else {
            None
        };
        let bb = self.int_arg(args[1])?;
        let ll = self.int_arg(args[2])?;
        let aa = self.int_arg(args[3])?;
        for start in 0..=n {
            if bb.is_some_and(|v| v != start as i64) {
                continue;
            }
            for len in 0..=(n - start) {
                if ll.is_some_and(|v| v != len as i64) {
                    continue;
                }
                let after_n = n - start - len;
                if aa.is_some_and(|v| v != after_n as i64) {
                    continue;
                }
                let sub: String = chars[start..start + len].iter().collect();
                if let Some(fs) = &fixed_sub
                    && *fs != sub
                {
                    continue;
                }
                let sc = self.atom_cell(&sub);
                alts.push(vec![
                    Cell::Int(start as i64),
                    Cell::Int(len as i64),
                    Cell::Int(after_n as i64),
                    sc,
                ]);
            }
        }
        self.alternatives(vec![args[1], args[2], args[3], args[4]], alts, after);
        Ok(())
    }

    /// `format/2` directives: `~w ~p ~q ~a ~d ~D ~s ~e ~f ~g ~n ~c ~i ~r ~~`
    /// (column directives `~t ~| ~+` are accepted and ignored).
    pub(crate) fn format(&mut self, fmt: &str, args: &[Cell]) -> Result<String> {
        let mut out = String::new();
        let mut it = args.iter();
        let mut cs = fmt.chars().peekable();
        let fmt_err = |m: &str| EngineError::typed("format", "format_argument", m.to_string());
        while let Some(c) = cs.next() {
            if c != '~' {
                out.push(c);
                continue;
            }
            let mut num = String::new();
            while let Some(&d) = cs.peek() {
                if d.is_ascii_digit() {
                    num.push(d);
                    cs.next();
                } else {
                    break;
                }
            }
            if cs.peek() == Some(&'*') {
                cs.next();
                if let Some(&a) = it.next()
                    && let Cell::Int(n) = self.deref(a)
                {
                    num = n.to_string();
                }
            }
            let Some(d) = cs.next() else {
                break;
            };
            let n: Option<usize> = num.parse().ok();
            let mut next = || {
                it.next()
                    .copied()
                    .ok_or_else(|| fmt_err("not enough arguments"))
            };
            match d {
                '~' => out.push('~'),
                'n' => {
                    for _ in 0..n.unwrap_or(1) {
                        out.push('\n');
                    }
                }
                'w' => {
                    let a = next()?;
                    out.push_str(&self.write_text(a, false, true));
                }
                'p' | 'q' => {
                    let a = next()?;
                    out.push_str(&self.write_text(a, true, true));
                }
                'a' => {
                    let a = next()?;
                    out.push_str(&self.text_of(a).unwrap_or_default());
                }
                'd' | 'D' => {
                    let a = next()?;
                    let v = match self.deref(a) {
                        Cell::Int(i) => i,
                        other => return Err(self.type_error("integer", other)),
                    };
                    let mut s = v.abs().to_string();
                    if let Some(k) = n.filter(|&k| k > 0) {
                        while s.len() <= k {
                            s.insert(0, '0');
                        }
                        s.insert(s.len() - k, '.');
                    } else if d == 'D' {
                        let digits: Vec<char> = s.chars().collect();
                        let mut t = String::new();
                        for (i, ch) in digits.iter().enumerate() {
                            if i > 0 && (digits.len() - i).is_multiple_of(3) {
                                t.push(',');
                            }
                            t.push(*ch);
                        }
                        s = t;
                    }
                    if v < 0 {
                        s.insert(0, '-');
                    }
                    out.push_str(&s);
                }
                'f' | 'e' | 'g' => {
                    let a = next()?;
                    let x = match self.eval(a)? {
                        crate::arith::Num::I(i) => i as f64,
                        crate::arith::Num::F(x) => x,
                    };
                    let p = n.unwrap_or(6);
                    match d {
                        'f' => out.push_str(&format!("{x:.p$}")),
                        'e' => {
                            let s = format!("{x:.p$e}");
                            // C style exponent: e+NN
                            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
                            let ev: i32 = e.parse().unwrap_or(0);
                            let sign = if ev < 0 { '-' } else { '+' };
                            out.push_str(&format!("{m}e{sign}{:02}", ev.abs()));
                        }
                        _ => out.push_str(&format!("{x}")),
                    }
                }
                's' => {
                    let a = next()?;
                    out.push_str(&self.text_of(a).unwrap_or_default());
                }
                'c' => {
                    let a = next()?;
                    if let Cell::Int(code) = self.deref(a)
                        && let Some(ch) = u32::try_from(code).ok().and_then(char::from_u32)
                    {
                        for _ in 0..n.unwrap_or(1) {
                            out.push(ch);
                        }
                    }
                }
                'i' => {
                    next()?;
                }
                'r' => {
                    let a = next()?;
                    if let Cell::Int(v) = self.deref(a) {
                        let radix = n.unwrap_or(8) as u32;
                        out.push_str(&to_radix(v, radix));
                    }
                }
                't' | '|' | '+' => {}
                other => return Err(fmt_err(&format!("unknown directive ~{other}"))),
            }
        }
        Ok(out)
    }

    /// Reads a term from text with the Prolog reader; its variables are fresh.
    pub(crate) fn parse_term_text(&mut self, text: &str) -> Result<Cell> {
        let mut syms = ir::Interner::default();
        let ((t, _), _) = faber_compiler::prolog::parse_query(text, &mut syms)
            .into_result()
            .map_err(|ds| EngineError::Type {
                kind: "syntax_error",
                expected: "term",
                culprit: ds.into_iter().next().map(|d| d.message).unwrap_or_default(),
                goal: format!("reading {text:?}"),
            })?;
        let t = self.remap(&t, &syms);
        Ok(self.build_ir(&t, &mut Vec::new()))
    }

    /// Re-interns the symbols of a term read with another symbol table.
    fn remap(&mut self, t: &ir::Term, syms: &ir::Interner) -> ir::Term {
        match t {
            ir::Term::Atom(a) => ir::Term::Atom(self.intern(syms.name(*a))),
            ir::Term::Compound(f, args) => {
                let nf = self.intern(syms.name(*f));
                ir::Term::Compound(nf, args.iter().map(|a| self.remap(a, syms)).collect())
            }
            other => other.clone(),
        }
    }

    /// The ball `error(Formal, _)` for an engine error, when it is catchable.
    pub(crate) fn error_ball(&mut self, e: &EngineError) -> Option<Cell> {
        match e {
            EngineError::StepLimit { .. }
            | EngineError::TimeLimit { .. }
            | EngineError::MemoryLimit { .. }
            | EngineError::Interrupted
            | EngineError::Uncaught { .. }
            | EngineError::Load { .. } => None,
            _ => self
                .parse_term_text(&format!("error({},_)", e.formal()))
                .ok(),
        }
    }
}

fn to_radix(v: i64, radix: u32) -> String {
    if !(2..=36).contains(&radix) {
        return v.to_string();
    }
    let mut n = v.unsigned_abs();
    let mut s = Vec::new();
    if n == 0 {
        s.push('0');
    }
    while n > 0 {
        let d = (n % u64::from(radix)) as u32;
        s.push(char::from_digit(d, radix).unwrap_or('?'));
        n /= u64::from(radix);
    }
    if v < 0 {
        s.push('-');
    }
    s.iter().rev().collect()
}
