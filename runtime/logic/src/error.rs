//! Engine errors: limits, type and instantiation errors, unknown procedures.
//!
//! Every variant names what went wrong (the limit, the goal, the culprit) and
//! has a stable code in the `E09xx` range (see `runtime/logic/CODES.md`).
//! [`EngineError::formal`] gives the ISO/SWI-Prolog formal error term as text
//! (`existence_error(procedure,foo/0)`), which the differential tests compare
//! with SWI-Prolog's.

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
}

impl EngineError {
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
        }
    }
}

impl fmt::Display for EngineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let code = self.code();
        match self {
            EngineError::StepLimit { limit } => {
                write!(
                    f,
                    "{code}: step limit exceeded: more than {limit} inferences"
                )
            }
            EngineError::TimeLimit { millis } => {
                write!(
                    f,
                    "{code}: time limit exceeded: the query ran longer than {millis} ms"
                )
            }
            EngineError::ArithType {
                expected,
                culprit,
                goal,
            } => write!(
                f,
                "{code}: arithmetic type error in `{goal}`: expected {expected}, found `{culprit}`"
            ),
            EngineError::UnknownProcedure { indicator } => {
                write!(f, "{code}: unknown procedure `{indicator}`")
            }
            EngineError::Instantiation { goal } => write!(
                f,
                "{code}: instantiation error in `{goal}`: arguments are not sufficiently instantiated"
            ),
            EngineError::MemoryLimit { cells } => {
                write!(
                    f,
                    "{code}: memory limit exceeded: more than {cells} term cells"
                )
            }
            EngineError::NoState { indicator } => write!(
                f,
                "{code}: spatial predicate `{indicator}` called without a primitive state"
            ),
            EngineError::Evaluation { what, goal } => {
                write!(f, "{code}: arithmetic evaluation error in `{goal}`: {what}")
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
                    "{code}: {what} error in `{goal}`: expected {expected}, found `{culprit}`"
                )
            }
            EngineError::Uncaught { ball } => write!(f, "{code}: uncaught exception `{ball}`"),
            EngineError::Load { message } => write!(f, "{code}: cannot load: {message}"),
        }
    }
}

impl std::error::Error for EngineError {}

/// Result of engine operations.
pub type Result<T> = std::result::Result<T, EngineError>;
