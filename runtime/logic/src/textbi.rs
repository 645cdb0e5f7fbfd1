//! Built-ins on atoms, strings and numbers as text, `format/2`, and reading
//! terms from text (`term_to_atom/2`, error terms for `catch/3`).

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

    fn need_text(&self, c: Cell, goal: &str) -> Result<String> {
        match self.deref(c) {
            Cell::Ref(_) => Err(EngineError::Instantiation {
                goal: goal.to_string(),
            }),
            other => self
                .text_of(other)
                .ok_or_else(|| self.type_error("atomic", other, goal)),
        }
    }

    fn bound(&self, c: Cell) -> bool {
        !matches!(self.deref(c), Cell::Ref(_))
    }

    pub(crate) fn bi_text(
        &mut self,
        b: Builtin,
        _f: u32,
        a0: Cell,
        a1: Cell,
        a2: Cell,
        _after: u32,
    ) -> Result<bool> {
        use Builtin as B;
        let g = String::new();
        Ok(match b {
            B::AtomCodes | B::AtomChars | B::StringChars | B::StringCodes => {
                let string = matches!(b, B::StringChars | B::StringCodes);
                let as_codes = matches!(b, B::AtomCodes | B::StringCodes);
                if self.bound(a0) {
                    let s = self.need_text(a0, &g)?;
                    let l = if as_codes {
                        self.codes(&s)
                    } else {
                        self.chars(&s)
                    };
                    self.unify(a1, l)
                } else {
                    let s = self.need_text(a1, &g)?;
                    let v = if string {
                        self.new_text(s)
                    } else {
                        self.atom_cell(&s)
                    };
                    self.unify(a0, v)
                }
            }
            B::CharCode => match self.deref(a0) {
                Cell::Atom(a) => {
                    let c = self.atom_name(a).chars().next().map_or(0, |c| c as i64);
                    self.unify(a1, Cell::Int(c))
                }
                Cell::Ref(_) => match self.int_arg(a1, &g)? {
                    Some(code) => {
                        let ch = u32::try_from(code)
                            .ok()
                            .and_then(char::from_u32)
                            .ok_or_else(|| self.domain_error("character_code", a1, &g))?;
                        let mut buf = [0u8; 4];
                        let at = self.atom_cell(ch.encode_utf8(&mut buf));
                        self.unify(a0, at)
                    }
                    None => return Err(EngineError::Instantiation { goal: g }),
                },
                other => return Err(self.type_error("character", other, &g)),
            },
            B::AtomLength | B::StringLength => {
                let s = self.need_text(a0, &g)?;
                let _ = self.int_arg(a1, &g)?;
                self.unify(a1, Cell::Int(s.chars().count() as i64))
            }
            B::AtomNumber => {
                if self.bound(a0) {
                    let s = self.need_text(a0, &g)?;
                    match parse_number(&s) {
                        Some(n) => self.unify(a1, n),
                        None => false,
                    }
                } else {
                    match self.deref(a1) {
                        n @ (Cell::Int(_) | Cell::Flt(_)) => {
                            let s = self.text_of(n).unwrap_or_default();
                            let at = self.atom_cell(&s);
                            self.unify(a0, at)
                        }
                        Cell::Ref(_) => return Err(EngineError::Instantiation { goal: g }),
                        other => return Err(self.type_error("number", other, &g)),
                    }
                }
            }
            B::NumberCodes | B::NumberString => {
                if self.bound(a0) {
                    let s = self.need_text(a0, &g)?;
                    let l = if b == B::NumberCodes {
                        self.codes(&s)
                    } else {
                        self.new_text(s)
                    };
                    self.unify(a1, l)
                } else {
                    let s = self.need_text(a1, &g)?;
                    match parse_number(&s) {
                        Some(n) => self.unify(a0, n),
                        None => {
                            return Err(EngineError::Type {
                                kind: "syntax_error",
                                expected: "illegal_number",
                                culprit: s,
                                goal: g,
                            });
                        }
                    }
                }
            }
            B::AtomicListConcat2 | B::AtomicListConcat3 => {
                let sep = if b == B::AtomicListConcat3 {
                    self.need_text(a1, &g)?
                } else {
                    String::new()
                };
                let result = if b == B::AtomicListConcat3 { a2 } else { a1 };
                match self.list_shape(a0) {
                    ListShape::Proper(items) if items.iter().all(|c| self.bound(*c)) => {
                        let mut parts = Vec::new();
                        for it in items {
                            parts.push(self.need_text(it, &g)?);
                        }
                        let at = self.atom_cell(&parts.join(&sep));
                        self.unify(result, at)
                    }
                    _ if b == B::AtomicListConcat3 && !sep.is_empty() && self.bound(result) => {
                        let whole = self.need_text(result, &g)?;
                        let parts: Vec<Cell> = whole
                            .split(sep.as_str())
                            .map(|p| p.to_string())
                            .collect::<Vec<_>>()
                            .iter()
                            .map(|p| self.atom_cell(p))
                            .collect();
                        let nil = Cell::Atom(self.db.atoms.nil);
                        let l = self.make_list(&parts, nil);
                        self.unify(a0, l)
                    }
                    _ => return Err(EngineError::Instantiation { goal: g }),
                }
            }
            B::UpcaseAtom | B::DowncaseAtom => {
                let s = self.need_text(a0, &g)?;
                let t = if b == B::UpcaseAtom {
                    s.to_uppercase()
                } else {
                    s.to_lowercase()
                };
                let at = self.atom_cell(&t);
                self.unify(a1, at)
            }
            B::AtomString | B::StringToAtom => {
                let (atom, string) = if b == B::AtomString {
                    (a0, a1)
                } else {
                    (a1, a0)
                };
                if self.bound(atom) {
                    let s = self.need_text(atom, &g)?;
                    let t = self.new_text(s);
                    self.unify(string, t)
                } else {
                    let s = self.need_text(string, &g)?;
                    let at = self.atom_cell(&s);
                    self.unify(atom, at)
                }
            }
            B::StringConcat => {
                let x = self.need_text(a0, &g)?;
                let y = self.need_text(a1, &g)?;
                let t = self.new_text(x + &y);
                self.unify(a2, t)
            }
            B::TermToAtom => {
                if self.bound(a0) {
                    let s = self.write_text(a0, true, false);
                    let at = self.atom_cell(&s);
                    self.unify(a1, at)
                } else {
                    let s = self.need_text(a1, &g)?;
                    let t = self.parse_term_text(&s)?;
                    self.unify(a0, t)
                }
            }
            _ => false,
        })
    }

    pub(crate) fn bi_text_nondet(&mut self, b: Builtin, _f: u32, after: u32) -> Result<()> {
        let g = String::new();
        let args: Vec<Cell> = self.args.clone();
        if b == Builtin::AtomConcat {
            let (x, y, z) = (args[0], args[1], args[2]);
            if self.bound(x) && self.bound(y) {
                let s = self.need_text(x, &g)? + &self.need_text(y, &g)?;
                let at = self.atom_cell(&s);
                let ok = self.unify(z, at);
                self.det(ok, after);
                return Ok(());
            }
            let whole = self.need_text(z, &g)?;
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
        let s = self.need_text(args[0], &g)?;
        let chars: Vec<char> = s.chars().collect();
        let n = chars.len();
        let mut alts = Vec::new();
        let fixed_sub = if self.bound(args[4]) {
            Some(self.need_text(args[4], &g)?)
        } else {
            None
        };
        let bb = self.int_arg(args[1], &g)?;
        let ll = self.int_arg(args[2], &g)?;
        let aa = self.int_arg(args[3], &g)?;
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
    pub(crate) fn format(&mut self, fmt: &str, args: &[Cell], goal: &str) -> Result<String> {
        let mut out = String::new();
        let mut it = args.iter();
        let mut cs = fmt.chars().peekable();
        let fmt_err = |m: &str| EngineError::Type {
            kind: "format",
            expected: "format_argument",
            culprit: m.to_string(),
            goal: goal.to_string(),
        };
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
                        other => return Err(self.type_error("integer", other, goal)),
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
                    let x = match self.eval(a, goal)? {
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
        let (t, _) = faber_compiler::prolog::parse_query(text, &mut syms).map_err(|d| {
            EngineError::Type {
                kind: "syntax_error",
                expected: "term",
                culprit: d.message,
                goal: format!("reading {text:?}"),
            }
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
