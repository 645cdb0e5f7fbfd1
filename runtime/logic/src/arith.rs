//! Arithmetic: `is/2` evaluation and numeric comparison, as SWI-Prolog does
//! them with its default flags (`prefer_rationals=false`, `iso=false`):
//! `/` of two integers is an integer when exact, `**` of two integers is an
//! integer for a non-negative exponent, `//` truncates toward zero, `mod`
//! takes the divisor's sign. Integers are 64-bit: where SWI would move to
//! unbounded integers, faber raises an `int_overflow` evaluation error.
//!
//! Evaluation uses an explicit stack, so a deeply nested expression cannot
//! overflow the Rust stack.

use crate::error::{EngineError, Result};
use crate::machine::Machine;
use crate::term::Cell;
use std::cmp::Ordering;

/// A number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Num {
    I(i64),
    F(f64),
}

impl Num {
    pub fn cell(self) -> Cell {
        match self {
            Num::I(i) => Cell::Int(i),
            Num::F(x) => Cell::Flt(x),
        }
    }
    fn f(self) -> f64 {
        match self {
            Num::I(i) => i as f64,
            Num::F(x) => x,
        }
    }
}

/// Numeric comparison (integers exactly, mixed via floats).
pub(crate) fn cmp_num(a: Num, b: Num) -> Ordering {
    match (a, b) {
        (Num::I(x), Num::I(y)) => x.cmp(&y),
        _ => a.f().partial_cmp(&b.f()).unwrap_or(Ordering::Equal),
    }
}

fn overflow() -> EngineError {
    EngineError::evaluation("int_overflow")
}

fn undefined() -> EngineError {
    EngineError::evaluation("undefined")
}

fn zero_div() -> EngineError {
    EngineError::evaluation("zero_divisor")
}

pub(crate) fn add(a: Num, b: Num) -> Result<Num> {
    Ok(match (a, b) {
        (Num::I(x), Num::I(y)) => Num::I(x.checked_add(y).ok_or_else(overflow)?),
        _ => check_float(a.f() + b.f())?,
    })
}

fn check_float(x: f64) -> Result<Num> {
    if x.is_nan() {
        return Err(undefined());
    }
    if x.is_infinite() {
        return Err(EngineError::evaluation("float_overflow"));
    }
    Ok(Num::F(x))
}

fn int_of(n: Num) -> Result<i64> {
    match n {
        Num::I(i) => Ok(i),
        Num::F(x) => Err(EngineError::arith_type(
            "integer",
            crate::write::format_float(x),
        )),
    }
}

fn to_int(x: f64) -> Result<Num> {
    if x.is_nan() || x.is_infinite() || x.abs() >= 9.223_372_036_854_775e18 {
        return Err(undefined());
    }
    Ok(Num::I(x as i64))
}

enum Task {
    Eval(Cell),
    Apply(&'static str, usize),
}

fn lookup(name: &str, arity: u32) -> Option<&'static str> {
    const OPS: &[(&str, u32)] = &[
        ("+", 2),
        ("-", 2),
        ("*", 2),
        ("/", 2),
        ("//", 2),
        ("mod", 2),
        ("rem", 2),
        ("div", 2),
        ("min", 2),
        ("max", 2),
        ("**", 2),
        ("^", 2),
        (">>", 2),
        ("<<", 2),
        ("/\\", 2),
        ("\\/", 2),
        ("xor", 2),
        ("atan2", 2),
        ("atan", 2),
        ("copysign", 2),
        ("gcd", 2),
        ("truncate", 1),
        ("-", 1),
        ("+", 1),
        ("abs", 1),
        ("sign", 1),
        ("float", 1),
        ("integer", 1),
        ("float_integer_part", 1),
        ("float_fractional_part", 1),
        ("round", 1),
        ("ceiling", 1),
        ("floor", 1),
        ("sqrt", 1),
        ("sin", 1),
        ("cos", 1),
        ("tan", 1),
        ("asin", 1),
        ("acos", 1),
        ("atan", 1),
        ("exp", 1),
        ("log", 1),
        ("\\", 1),
        ("msb", 1),
        ("succ", 1),
        ("pi", 0),
        ("e", 0),
        ("inf", 0),
        ("infinite", 0),
        ("nan", 0),
        ("epsilon", 0),
        ("max_tagged_integer", 0),
        ("min_tagged_integer", 0),
    ];
    OPS.iter()
        .find(|(n, a)| *n == name && *a == arity)
        .map(|(n, _)| *n)
}

impl Machine<'_> {
    /// Evaluates an arithmetic expression (errors name no goal: the caller
    /// names it, see [`EngineError::in_goal`]).
    pub(crate) fn eval(&self, t: Cell) -> Result<Num> {
        let mut tasks = vec![Task::Eval(t)];
        let mut vals: Vec<Num> = Vec::new();
        while let Some(task) = tasks.pop() {
            match task {
                Task::Eval(c) => match self.deref(c) {
                    Cell::Int(i) => vals.push(Num::I(i)),
                    Cell::Flt(x) => vals.push(Num::F(x)),
                    Cell::Ref(_) => {
                        return Err(EngineError::instantiation());
                    }
                    Cell::Atom(a) => {
                        let name = self.atom_name(a);
                        let Some(op) = lookup(name, 0) else {
                            return Err(EngineError::arith_type(
                                "evaluable",
                                format!("{}/0", crate::write::quote_atom(name)),
                            ));
                        };
                        vals.push(apply0(op));
                    }
                    Cell::Str(p) => {
                        let Cell::Fun(f) = self.heap[p as usize] else {
                            return Err(undefined());
                        };
                        let (name, n) = self.functor_of(f);
                        let nm = self.atom_name(name);
                        let Some(op) = lookup(nm, n) else {
                            return Err(EngineError::arith_type(
                                "evaluable",
                                format!("{}/{n}", crate::write::quote_atom(nm)),
                            ));
                        };
                        tasks.push(Task::Apply(op, n as usize));
                        for i in (1..=n).rev() {
                            tasks.push(Task::Eval(self.heap[(p + i) as usize]));
                        }
                    }
                    Cell::Lis(p) => {
                        // "[X]" evaluates X, as in SWI-Prolog
                        if self.deref(self.heap[p as usize + 1]) == Cell::Atom(self.db.atoms.nil) {
                            tasks.push(Task::Eval(self.heap[p as usize]));
                        } else {
                            return Err(EngineError::arith_type("evaluable", "'[|]'/2".into()));
                        }
                    }
                    other => {
                        return Err(EngineError::arith_type("evaluable", self.show(other)));
                    }
                },
                Task::Apply(op, n) => {
                    let at = vals.len() - n;
                    let r = if n == 1 {
                        apply1(op, vals[at])?
                    } else {
                        apply2(op, vals[at], vals[at + 1])?
                    };
                    vals.truncate(at);
                    vals.push(r);
                }
            }
        }
        vals.pop().ok_or_else(undefined)
    }
}

fn apply0(op: &str) -> Num {
    match op {
        "pi" => Num::F(std::f64::consts::PI),
        "e" => Num::F(std::f64::consts::E),
        "inf" | "infinite" => Num::F(f64::INFINITY),
        "nan" => Num::F(f64::NAN),
        "epsilon" => Num::F(f64::EPSILON),
        "max_tagged_integer" => Num::I((1 << 60) - 1),
        _ => Num::I(-(1 << 60)),
    }
}

fn apply1(op: &str, a: Num) -> Result<Num> {
    use Num::{F, I};
    Ok(match (op, a) {
        ("-", I(x)) => I(x.checked_neg().ok_or_else(overflow)?),
        ("-", F(x)) => F(-x),
        ("+", _) => a,
        ("abs", I(x)) => I(x.checked_abs().ok_or_else(overflow)?),
        ("abs", F(x)) => F(x.abs()),
        ("sign", I(x)) => I(x.signum()),
        ("sign", F(x)) => F(if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }),
        ("float", _) => F(a.f()),
        ("integer", I(_)) => a,
        ("integer", F(x)) => to_int(x.round())?,
        ("float_integer_part", _) => F(a.f().trunc()),
        ("float_fractional_part", I(_)) => I(0),
        ("float_fractional_part", F(x)) => F(x - x.trunc()),
        ("truncate", I(_)) | ("round", I(_)) | ("ceiling", I(_)) | ("floor", I(_)) => a,
        ("truncate", F(x)) => to_int(x.trunc())?,
        ("round", F(x)) => to_int(x.round())?,
        ("ceiling", F(x)) => to_int(x.ceil())?,
        ("floor", F(x)) => to_int(x.floor())?,
        ("sqrt", _) => {
            if a.f() < 0.0 {
                return Err(undefined());
            }
            F(a.f().sqrt())
        }
        ("sin", _) => F(a.f().sin()),
        ("cos", _) => F(a.f().cos()),
        ("tan", _) => F(a.f().tan()),
        ("asin", _) => check_float(a.f().asin())?,
        ("acos", _) => check_float(a.f().acos())?,
        ("atan", _) => F(a.f().atan()),
        ("exp", _) => check_float(a.f().exp())?,
        ("log", _) => check_float(a.f().ln())?,
        ("\\", _) => I(!int_of(a)?),
        ("msb", _) => {
            let x = int_of(a)?;
            if x <= 0 {
                return Err(undefined());
            }
            I(63 - i64::from(x.leading_zeros()))
        }
        ("succ", _) => I(int_of(a)?.checked_add(1).ok_or_else(overflow)?),
        _ => return Err(undefined()),
    })
}

fn ipow(mut b: i64, mut e: i64) -> Result<i64> {
    let mut r: i64 = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = r.checked_mul(b).ok_or_else(overflow)?;
        }
        e >>= 1;
        if e > 0 {
            b = b.checked_mul(b).ok_or_else(overflow)?;
        }
    }
    Ok(r)
}

fn apply2(op: &str, a: Num, b: Num) -> Result<Num> {
    use Num::{F, I};
    Ok(match (op, a, b) {
        ("+", _, _) => add(a, b)?,
        ("-", I(x), I(y)) => I(x.checked_sub(y).ok_or_else(overflow)?),
        ("-", _, _) => check_float(a.f() - b.f())?,
        ("*", I(x), I(y)) => I(x.checked_mul(y).ok_or_else(overflow)?),
        ("*", _, _) => check_float(a.f() * b.f())?,
        ("/", I(x), I(y)) => {
            if y == 0 {
                return Err(zero_div());
            }
            if x % y == 0 {
                I(x.checked_div(y).ok_or_else(overflow)?)
            } else {
                F(x as f64 / y as f64)
            }
        }
        ("/", _, _) => {
            if b.f() == 0.0 {
                return Err(zero_div());
            }
            check_float(a.f() / b.f())?
        }
        ("//", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            if y == 0 {
                return Err(zero_div());
            }
            I(x.checked_div(y).ok_or_else(overflow)?)
        }
        ("rem", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            if y == 0 {
                return Err(zero_div());
            }
            I(x.checked_rem(y).unwrap_or(0))
        }
        ("mod", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            if y == 0 {
                return Err(zero_div());
            }
            let m = x.checked_rem(y).unwrap_or(0);
            I(if m != 0 && (m < 0) != (y < 0) {
                m + y
            } else {
                m
            })
        }
        ("div", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            if y == 0 {
                return Err(zero_div());
            }
            let q = x.checked_div(y).ok_or_else(overflow)?;
            I(if (x % y != 0) && ((x < 0) != (y < 0)) {
                q - 1
            } else {
                q
            })
        }
        // on a tie SWI-Prolog returns the second argument
        ("min", _, _) => {
            if cmp_num(a, b).is_lt() {
                a
            } else {
                b
            }
        }
        ("max", _, _) => {
            if cmp_num(a, b).is_gt() {
                a
            } else {
                b
            }
        }
        ("**", I(x), I(y)) => {
            if y >= 0 {
                I(ipow(x, y)?)
            } else {
                check_float((x as f64).powf(y as f64))?
            }
        }
        ("^", I(x), I(y)) => {
            if y >= 0 {
                I(ipow(x, y)?)
            } else if x == 1 {
                I(1)
            } else if x == -1 {
                I(if y % 2 == 0 { 1 } else { -1 })
            } else if x == 0 {
                return Err(zero_div());
            } else {
                check_float((x as f64).powf(y as f64))?
            }
        }
        ("**", _, _) | ("^", _, _) => check_float(a.f().powf(b.f()))?,
        (">>", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            I(if y >= 64 {
                if x < 0 { -1 } else { 0 }
            } else {
                x >> y.max(0)
            })
        }
        ("<<", _, _) => {
            let (x, y) = (int_of(a)?, int_of(b)?);
            if !(0..64).contains(&y) {
                return Err(overflow());
            }
            let r = x << y;
            if r >> y != x {
                return Err(overflow());
            }
            I(r)
        }
        ("/\\", _, _) => I(int_of(a)? & int_of(b)?),
        ("\\/", _, _) => I(int_of(a)? | int_of(b)?),
        ("xor", _, _) => I(int_of(a)? ^ int_of(b)?),
        ("atan2", _, _) | ("atan", _, _) => F(a.f().atan2(b.f())),
        ("copysign", _, _) => F(a.f().copysign(b.f())),
        ("gcd", _, _) => {
            let (mut x, mut y) = (int_of(a)?.unsigned_abs(), int_of(b)?.unsigned_abs());
            while y != 0 {
                (x, y) = (y, x % y);
            }
            I(i64::try_from(x).map_err(|_| overflow())?)
        }
        _ => return Err(undefined()),
    })
}
