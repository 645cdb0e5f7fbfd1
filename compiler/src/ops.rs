//! The Prolog operator table: the one place that says which names are
//! operators, at what priority and of what type.
//!
//! Everything that reads or writes operators derives from [`TABLE`]: the
//! Pratt parser in `syntax/lower.rs` (which orders its precedence levels by
//! these priorities), the printer in `print.rs` (which parenthesises by them)
//! and the engine's `writeq` (`faber-logic`'s `write.rs`, which writes
//! every entry as SWI-Prolog 9 does). The grammar `syntax/faber.pest` has to
//! spell the operators out as pest rules; a test in `syntax/lower.rs` checks
//! that its operator alternatives are exactly the entries read by faber
//! ([`Op::faber`]), each rule holding operators of one priority and type.
//!
//! The priorities and types are SWI-Prolog 9's (`current_op/3`), except that
//! `.` (dicts) is left out, as faber has no dicts.

/// An operator's type, as in `op/3`: where its arguments stand and how a
/// chain of equal operators groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fix {
    /// Infix, non-associative.
    Xfx,
    /// Infix, right-associative.
    Xfy,
    /// Infix, left-associative.
    Yfx,
    /// Prefix, its argument may have the same priority.
    Fy,
    /// Prefix, its argument must have a lower priority.
    Fx,
}

impl Fix {
    /// Whether the type is a prefix one.
    pub fn is_prefix(self) -> bool {
        matches!(self, Fix::Fy | Fix::Fx)
    }
}

/// One operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Op {
    /// The operator's name (the atom).
    pub name: &'static str,
    /// Its priority, 1 (binds tightest) to 1200.
    pub priority: u16,
    /// Its type.
    pub fix: Fix,
    /// Whether faber's reader (and so its printer) knows it as an operator.
    /// The others are written as operators by the engine only, as SWI does.
    pub faber: bool,
}

impl Op {
    /// The highest priorities the left and right arguments of an infix
    /// operator may have (`(p - 1, p - 1)` for `xfx` and so on). For a
    /// prefix operator both are the argument's.
    pub fn arg_priorities(self) -> (u16, u16) {
        let (p, q) = (self.priority, self.priority.saturating_sub(1));
        match self.fix {
            Fix::Xfx => (q, q),
            Fix::Xfy => (q, p),
            Fix::Yfx => (p, q),
            Fix::Fy => (p, p),
            Fix::Fx => (q, q),
        }
    }

    /// Whether faber's reader groups a chain of this infix operator to the
    /// right (`xfy`). Its Pratt parser has no non-associative operators and
    /// groups `xfx` chains to the left, as `yfx`.
    pub fn groups_right(self) -> bool {
        self.fix == Fix::Xfy
    }
}

const fn op(name: &'static str, priority: u16, fix: Fix, faber: bool) -> Op {
    Op {
        name,
        priority,
        fix,
        faber,
    }
}

use Fix::*;

/// Every operator. A name may appear twice, once infix and once prefix
/// (`-`, `+`, `:-`).
pub const TABLE: &[Op] = &[
    op(":-", 1200, Xfx, true),
    op("-->", 1200, Xfx, true),
    op("=>", 1200, Xfx, false),
    op(":-", 1200, Fx, false),
    op("?-", 1200, Fx, false),
    op("dynamic", 1150, Fx, false),
    op("discontiguous", 1150, Fx, false),
    op("initialization", 1150, Fx, false),
    op("meta_predicate", 1150, Fx, false),
    op("module_transparent", 1150, Fx, false),
    op("multifile", 1150, Fx, false),
    op("public", 1150, Fx, false),
    op("thread_local", 1150, Fx, false),
    op("thread_initialization", 1150, Fx, false),
    op("volatile", 1150, Fx, false),
    op("table", 1150, Fx, false),
    // faber reads `a | b` as `a ; b` (see `syntax/lower.rs`), so the bar
    // itself is never an operator there: `'|'(a, b)` prints canonically.
    op("|", 1105, Xfy, false),
    op(";", 1100, Xfy, true),
    op("->", 1050, Xfy, true),
    op("*->", 1050, Xfy, true),
    op(",", 1000, Xfy, true),
    op("\\+", 900, Fy, true),
    op(":=", 800, Xfx, false),
    op("=", 700, Xfx, true),
    op("\\=", 700, Xfx, true),
    op("==", 700, Xfx, true),
    op("\\==", 700, Xfx, true),
    op("@<", 700, Xfx, true),
    op("@>", 700, Xfx, true),
    op("@=<", 700, Xfx, true),
    op("@>=", 700, Xfx, true),
    op("=..", 700, Xfx, true),
    op("is", 700, Xfx, true),
    op("=:=", 700, Xfx, true),
    op("=\\=", 700, Xfx, true),
    op("<", 700, Xfx, true),
    op(">", 700, Xfx, true),
    op("=<", 700, Xfx, true),
    op(">=", 700, Xfx, true),
    op("=@=", 700, Xfx, true),
    op("\\=@=", 700, Xfx, true),
    op(">:<", 700, Xfx, false),
    op(":<", 700, Xfx, false),
    op("as", 700, Xfx, false),
    op(":", 600, Xfy, true),
    op("+", 500, Yfx, true),
    op("-", 500, Yfx, true),
    op("/\\", 500, Yfx, true),
    op("\\/", 500, Yfx, true),
    op("xor", 500, Yfx, true),
    op("*", 400, Yfx, true),
    op("/", 400, Yfx, true),
    op("//", 400, Yfx, true),
    op("mod", 400, Yfx, true),
    op("rem", 400, Yfx, true),
    op("<<", 400, Yfx, true),
    op(">>", 400, Yfx, true),
    op("div", 400, Yfx, true),
    op("rdiv", 400, Yfx, true),
    op("**", 200, Xfx, true),
    op("^", 200, Xfy, true),
    op("-", 200, Fy, true),
    op("+", 200, Fy, true),
    op("\\", 200, Fy, true),
    op("$", 1, Fx, false),
];

/// The infix operator `name`, if there is one.
pub fn infix(name: &str) -> Option<Op> {
    TABLE
        .iter()
        .find(|o| o.name == name && !o.fix.is_prefix())
        .copied()
}

/// The prefix operator `name`, if there is one.
pub fn prefix(name: &str) -> Option<Op> {
    TABLE
        .iter()
        .find(|o| o.name == name && o.fix.is_prefix())
        .copied()
}

/// Whether `name` is an operator of any type.
pub fn is_op(name: &str) -> bool {
    TABLE.iter().any(|o| o.name == name)
}

#[cfg(test)]
mod tests {
    //! The table's own consistency; its agreement with the grammar is
    //! tested in `syntax/lower.rs`.

    use super::*;

    #[test]
    fn no_operator_is_listed_twice_with_one_kind() {
        for (i, a) in TABLE.iter().enumerate() {
            for b in &TABLE[i + 1..] {
                assert!(
                    a.name != b.name || a.fix.is_prefix() != b.fix.is_prefix(),
                    "{} twice",
                    a.name
                );
            }
        }
    }

    #[test]
    fn argument_priorities_follow_the_type() {
        let eq = infix("=").map(Op::arg_priorities);
        assert_eq!(eq, Some((699, 699)));
        assert_eq!(infix(",").map(Op::arg_priorities), Some((999, 1000)));
        assert_eq!(infix("-").map(Op::arg_priorities), Some((500, 499)));
        assert_eq!(prefix("-").map(Op::arg_priorities), Some((200, 200)));
        assert_eq!(prefix("?-").map(Op::arg_priorities), Some((1199, 1199)));
        assert!(infix("\\+").is_none() && prefix("\\+").is_some());
    }
}
