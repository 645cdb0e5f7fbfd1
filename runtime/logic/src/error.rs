//! Engine errors: limits, type and instantiation errors, unknown procedures.
//!
//! Every variant names what went wrong (the limit, the goal, the culprit) and
//! has a stable code in the `E09xx` range (explained in [`crate::codes`]).
//! [`EngineError::formal`] gives the ISO/SWI-Prolog formal error term as text
//! (`existence_error(procedure,foo/0)`), which the differential tests compare
//! with SWI-Prolog's. [`EngineError::to_diagnostic`] makes one a
//! [`Diagnostic`] at a span (the goal's, the clause's), so that engine errors
//! render like compile errors.
//!
//! Built-ins raise their errors without naming the goal (the constructors
//! below leave it empty); the machine names it in one place, when the
//! built-in returns ([`EngineError::in_goal`]).

use faber_compiler::{Diagnostic, Span};
use std::fmt;

/// An error that ends a query.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineError {
    /// More inferences than allowed.
    StepLimit {
        /// The limit that was hit.
        limit: u64,
    },
    /// The wall-clock limit ran out.
    TimeLimit {
        /// The limit in milliseconds.
        millis: u64,
    },
    /// Arithmetic on something that is not a number or not a function.
    ArithType {
        /// What was expected: `evaluable`, `integer`, …
        expected: &'static str,
        /// The offending term (for `evaluable`, `name/arity`).
        culprit: String,
        /// The goal being run.
        goal: String,
    },
    /// A call of a predicate that has no definition.
    UnknownProcedure {
        /// `name/arity`.
        indicator: String,
    },
    /// An argument had to be bound.
    Instantiation {
        /// The goal being run.
        goal: String,
    },
    /// The term store grew past its limit.
    MemoryLimit {
        /// The limit in cells.
        cells: usize,
    },
    /// A spatial predicate was called with no primitive state.
    NoState {
        /// `name/arity`.
        indicator: String,
    },
    /// An arithmetic evaluation error (`zero_divisor`, `undefined`, `int_overflow`).
    Evaluation {
        /// The error kind as SWI names it.
        what: &'static str,
        /// The goal being run.
        goal: String,
    },
    /// A non-arithmetic type or domain error.
    Type {
        /// `type_error` or `domain_error`.
        kind: &'static str,
        /// What was expected (`callable`, `list`, …).
        expected: &'static str,
        /// The offending term.
        culprit: String,
        /// The goal being run.
        goal: String,
    },
    /// A term thrown by `throw/1` that nobody caught.
    Uncaught {
        /// The ball, printed.
        ball: String,
    },
    /// A clause or goal that cannot be loaded (not callable, too deep, …).
    Load {
        /// What is wrong.
        message: String,
    },
    /// The query was stopped from outside: its `Options::interrupt` flag
    /// was set (Ctrl-C at the top level).
    Interrupted,
}

impl EngineError {
    /// An instantiation error; the goal is named later ([`EngineError::in_goal`]).
    pub(crate) fn instantiation() -> EngineError {
        EngineError::Instantiation {
            goal: String::new(),
        }
    }

    /// An arithmetic evaluation error (`zero_divisor`, `undefined`, …); the
    /// goal is named later.
    pub(crate) fn evaluation(what: &'static str) -> EngineError {
        EngineError::Evaluation {
            what,
            goal: String::new(),
        }
    }

    /// An arithmetic type error; the goal is named later.
    pub(crate) fn arith_type(expected: &'static str, culprit: String) -> EngineError {
        EngineError::ArithType {
            expected,
            culprit,
            goal: String::new(),
        }
    }

    /// A type or domain error (`kind` is `type_error`, `domain_error`,
    /// `syntax_error`, …); the goal is named later.
    pub(crate) fn typed(
        kind: &'static str,
        expected: &'static str,
        culprit: String,
    ) -> EngineError {
        EngineError::Type {
            kind,
            expected,
            culprit,
            goal: String::new(),
        }
    }

    /// Names the goal of an error raised without one; an error that names
    /// its goal already, or has none to name, is returned as it is. `goal`
    /// is called only when needed (showing a goal costs a term walk).
    pub(crate) fn in_goal(mut self, goal: impl FnOnce() -> String) -> EngineError {
        if let EngineError::ArithType { goal: g, .. }
        | EngineError::Instantiation { goal: g }
        | EngineError::Evaluation { goal: g, .. }
        | EngineError::Type { goal: g, .. } = &mut self
            && g.is_empty()
        {
            *g = goal();
        }
        self
    }

    /// The error as a diagnostic at `span` (the goal or clause it belongs
    /// to), with its code: the form the CLI renders and an editor shows.
    pub fn to_diagnostic(&self, span: Span) -> Diagnostic {
        Diagnostic::error(self.code(), span, self.message())
    }

    /// The stable error code.
    pub fn code(&self) -> &'static str {
        match self {
            EngineError::StepLimit { .. } => "E0901",
            EngineError::TimeLimit { .. } => "E0902",
            EngineError::ArithType { .. } => "E0903",
            EngineError::UnknownProcedure { .. } => "E0904",
            EngineError::Instantiation { .. } => "E0905",
            EngineError::MemoryLimit { .. } => "E0906",
            EngineError::NoState { .. } => "E0907",
            EngineError::Evaluation { .. } => "E0908",
            EngineError::Type { .. } => "E0909",
            EngineError::Uncaught { .. } => "E0910",
            EngineError::Load { .. } => "E0911",
            EngineError::Interrupted => "E0912",
        }
    }

    /// The formal error term as SWI-Prolog would print it inside `error(Formal, _)`.
    pub fn formal(&self) -> String {
        match self {
            EngineError::StepLimit { .. } => "resource_error(steps)".into(),
            EngineError::TimeLimit { .. } => "resource_error(time)".into(),
            EngineError::MemoryLimit { .. } => "resource_error(memory)".into(),
            EngineError::ArithType {
                expected, culprit, ..
            } => format!("type_error({expected},{culprit})"),
            EngineError::UnknownProcedure { indicator } => {
                format!("existence_error(procedure,{indicator})")
            }
            EngineError::Instantiation { .. } => "instantiation_error".into(),
            EngineError::NoState { indicator } => format!("existence_error(state,{indicator})"),
            EngineError::Evaluation { what, .. } => format!("evaluation_error({what})"),
            EngineError::Type {
                kind,
                expected,
                culprit,
                ..
            } => format!("{kind}({expected},{culprit})"),
            EngineError::Uncaught { ball } => ball.clone(),
            EngineError::Load { message } => format!("load_error({message:?})"),
            // SWI-Prolog 9's ball of `abort/0` (and of Ctrl-C, then `a`)
            EngineError::Interrupted => "'$aborted'".into(),
        }
    }
}

impl EngineError {
    /// What went wrong, in words, without the code (the diagnostic's
    /// message; [`fmt::Display`] puts the code in front).
    pub fn message(&self) -> String {
        Message(self).to_string()
    }

    fn fmt_message(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineError::StepLimit { limit } => {
                write!(f, "step limit exceeded: more than {limit} inferences")
            }
            EngineError::TimeLimit { millis } => {
                write!(
                    f,
                    "time limit exceeded: the query ran longer than {millis} ms"
                )
            }
            EngineError::ArithType {
                expected,
                culprit,
                goal,
            } => write!(
                f,
                "arithmetic type error in `{goal}`: expected {expected}, found `{culprit}`"
            ),
            EngineError::UnknownProcedure { indicator } => {
                write!(f, "unknown procedure `{indicator}`")
            }
            EngineError::Instantiation { goal } => write!(
                f,
                "instantiation error in `{goal}`: arguments are not sufficiently instantiated"
            ),
            EngineError::MemoryLimit { cells } => {
                write!(f, "memory limit exceeded: more than {cells} term cells")
            }
            EngineError::NoState { indicator } => write!(
                f,
                "spatial predicate `{indicator}` called without a primitive state"
            ),
            EngineError::Evaluation { what, goal } => {
                write!(f, "arithmetic evaluation error in `{goal}`: {what}")
            }
            EngineError::Type {
                kind,
                expected,
                culprit,
                goal,
            } => {
                let what = if *kind == "domain_error" {
                    "domain"
                } else {
                    "type"
                };
                write!(
                    f,
                    "{what} error in `{goal}`: expected {expected}, found `{culprit}`"
                )
            }
            EngineError::Uncaught { ball } => write!(f, "uncaught exception `{ball}`"),
            EngineError::Load { message } => write!(f, "cannot load: {message}"),
            EngineError::Interrupted => write!(f, "query interrupted"),
        }
    }
}

/// [`EngineError::message`] as a `Display`.
struct Message<'a>(&'a EngineError);

impl fmt::Display for Message<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt_message(f)
    }
}

impl fmt::Display for EngineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.code())?;
        self.fmt_message(f)
    }
}

impl std::error::Error for EngineError {}

/// Result of engine operations.
pub type Result<T> = std::result::Result<T, EngineError>;
