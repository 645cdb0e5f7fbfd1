//! The engine's registry of runtime error codes (`E09xx`) and their long
//! explanations, in the one format of [`CodeInfo`] (see
//! `faber_compiler::codes`; `faber explain` chains this table after the
//! compiler's).
//!
//! Every [`EngineError`](crate::EngineError) has one of these codes
//! (`EngineError::code()`), and its message names the limit, the goal or
//! the culprit. `EngineError::formal()` gives the ISO / SWI-Prolog formal
//! error term (`existence_error(procedure,foo/0)`); errors other than limits
//! can be caught with `catch/3` as `error(Formal, _)`.
//!
//! The examples are run by `tests/codes.rs`: a block is a program (Prolog,
//! or a faber domain when it declares a `spatial` predicate, queried with
//! the domain's first `state`) followed by `?- goal.` lines. The erroneous
//! example must end with its code (while loading or from a query); the
//! corrected one must load cleanly and every query must have an answer. A
//! query line may end with `% --timeout-ms N`, the limit `faber query`
//! takes, or with `% --interrupt`: the query runs with its interrupt flag
//! already set, as after Ctrl-C at the top level; otherwise the test runs
//! with a step limit of 1,000,000 and a memory limit of 2^20 cells.

pub use faber_compiler::CodeInfo;

/// The engine's codes (sorted by code).
pub const ENGINE: &[CodeInfo] = &[
    CodeInfo {
        code: "E0901",
        title: "step limit exceeded",
        explanation: r#"The query made more inferences (predicate calls) than its step limit
allows, which usually means it recurses without end. Built-ins count too:
each retry of `between/3`, `length/2` and the like is a step, and a walk
over a big term (unification, comparison, copying) costs a step per 64
cells it visits.

Erroneous example:

    loop(X) :- loop(X).
    ?- loop(1).

Corrected example:

    count(N, N).
    count(I, N) :- I < N, J is I + 1, count(J, N).
    ?- count(0, 10).

Fix the recursion (a missing base case, a left-recursive rule, a goal
called with too few arguments bound), or raise the limit with `faber
query --max-steps N` (or `Options::max_steps`) when the query is just
big."#,
    },
    CodeInfo {
        code: "E0902",
        title: "time limit exceeded",
        explanation: r#"The query ran longer than its wall-clock limit (`faber query
--timeout-ms N`, `Options::timeout`).

Erroneous example:

    loop(X) :- loop(X).
    ?- loop(1).   % --timeout-ms 1

Corrected example:

    count(N, N).
    count(I, N) :- I < N, J is I + 1, count(J, N).
    ?- count(0, 10).   % --timeout-ms 1000

As with E0901, look for unbounded search first; raise the limit when the
work is genuinely large."#,
    },
    CodeInfo {
        code: "E0903",
        title: "arithmetic type error",
        explanation: r#"An arithmetic goal (`is/2`, `=:=/2`, `</2`, …) met something that is
not a number or not an arithmetic function; `X is 5.0 // 2` is one too,
as `//` needs integers. The message names the goal and the culprit.

Erroneous example:

    ?- X is foo + 1.

Corrected example:

    ?- X is 2 + 1.

Make sure the expression contains only numbers, bound variables and
arithmetic functions (`+ - * / // mod rem min max abs sign float integer
truncate round ceiling floor sqrt ** ^ >> << /\ \/ xor sin cos tan exp
log …`). Integer-only functions (`//`, `mod`, `rem`, bit operations)
need integers."#,
    },
    CodeInfo {
        code: "E0904",
        title: "unknown procedure",
        explanation: r#"A goal calls a predicate that has no clauses and was never declared
(`existence_error(procedure, Name/Arity)`, as in SWI-Prolog).

Erroneous example:

    ?- lenght([a], N).

Corrected example:

    ?- length([a], N).

Check the spelling and the arity. In a `.pl` file, `:- dynamic p/1.`
declares a predicate that has no clauses yet (calling it then fails). In
a faber domain every declared predicate is known."#,
    },
    CodeInfo {
        code: "E0905",
        title: "instantiation error",
        explanation: r#"A built-in needed a bound argument and got an unbound variable, e.g.
`X is Y + 1` with `Y` unbound, `functor(T, N, A)` with all three
unbound, or `call(G)` with `G` unbound.

Erroneous example:

    ?- X is Y + 1, Y = 2.

Corrected example:

    ?- Y = 2, X is Y + 1.

Bind the argument first (reorder the goals)."#,
    },
    CodeInfo {
        code: "E0906",
        title: "memory limit exceeded",
        explanation: r#"The query's memory grew past its limit (`Options::max_cells`, 16 bytes
a cell: the heap of terms, environments, choicepoints and the answers a
`findall/3` has collected), which usually means a recursion that builds
ever larger terms, or a built-in asked for more than fits
(`length(L, 9223372036854775807)`). `faber query` sets the limit to a
quarter of the memory the process may use (the smallest of `ulimit -v`,
the cgroup's limit and the machine's memory).

Erroneous example:

    grow(L) :- grow([x|L]).
    ?- grow([]).

Corrected example:

    grow(0, L, L).
    grow(N, L, R) :- N > 0, M is N - 1, grow(M, [x|L], R).
    ?- grow(3, [], L).

The engine reclaims memory on backtracking and collects the garbage of
its heap as it runs, so a long computation ends here only when the terms
it keeps alive do not fit."#,
    },
    CodeInfo {
        code: "E0907",
        title: "spatial predicate without a state",
        explanation: r#"A spatial predicate (defined by linear constraints over object extents)
was called but the query has no primitive state to evaluate it on.

Erroneous example:

    object a, b: object;
    spatial left_of(p: object, q: object) {
        p.xmax <= q.xmin;
    }
    ?- left_of(a, b).

Corrected example:

    object a, b: object;
    spatial left_of(p: object, q: object) {
        p.xmax <= q.xmin;
    }
    state seen { a: (0.0, 0.0, 0.1, 0.1); b: (0.2, 0.0, 0.3, 0.1); }
    ?- left_of(a, b).

Give a state: a `state` item in FILE itself (`faber query` then uses its
first, or `--state-name NAME`), `faber query FILE GOAL --state STATE.fab`
(that file's `state` item), or `Database::solve(..., Some(state))` from
Rust."#,
    },
    CodeInfo {
        code: "E0908",
        title: "arithmetic evaluation error",
        explanation: r#"Arithmetic that has no value: `zero_divisor` (`1 / 0`, `1 mod 0`),
`undefined` (`sqrt(-1)`, `log(-1)`), `float_overflow` (`1.0e308 * 10`,
`log(0)`), or `int_overflow`: faber's integers are 64-bit, where
SWI-Prolog would move to unbounded integers.

Erroneous example:

    ?- X is 1 mod 0.

Corrected example:

    ?- X is 1 mod 3.

Check the divisor or the argument before evaluating, or catch the error
with `catch/3` as `error(evaluation_error(What), _)`."#,
    },
    CodeInfo {
        code: "E0909",
        title: "type or domain error",
        explanation: r#"A built-in got an argument of the wrong type or outside its domain,
e.g. `atom_length(f(x), N)` (`type_error(atomic, f(x))`), `length(L,
-1)` (`domain_error(not_less_than_zero, -1)`), `arg(x, f(a), A)`,
`call(1)` (`type_error(callable, 1)`). The message names the goal.

Erroneous example:

    ?- atom_length(f(x), N).

Corrected example:

    ?- atom_length(fx, N).

Pass an argument of the type the built-in documents."#,
    },
    CodeInfo {
        code: "E0910",
        title: "uncaught exception",
        explanation: r#"`throw(Ball)` was called and no `catch/3` around it unified with
`Ball`.

Erroneous example:

    ?- throw(oops).

Corrected example:

    ?- catch(throw(oops), oops, true).

Catch the ball where it can be handled, or let the query fail instead
of throwing."#,
    },
    CodeInfo {
        code: "E0911",
        title: "clause cannot be loaded",
        explanation: r#"A clause could not be added: its head is not callable, or it tries to
redefine a built-in predicate (`no permission to modify static
procedure`).

Erroneous example:

    atom_length(empty, 0).

Corrected example:

    name_length(empty, 0).

Give the predicate a name of its own."#,
    },
    CodeInfo {
        code: "E0912",
        title: "query interrupted",
        explanation: r#"The query was stopped from outside before it finished: Ctrl-C (SIGINT)
at `faber query`'s top level, or a program that set the query's
`Options::interrupt` flag. The top level prints `% Execution Aborted`, as
SWI-Prolog's does, and prompts for the next goal; the answers shown
before stay shown. `catch/3` does not catch it. It usually means the goal
runs without end: `repeat, fail`, `between(1, inf, X), fail`, or a
recursion with no base case.

Erroneous example:

    loop(X) :- loop(X).
    ?- loop(1).   % --interrupt

Corrected example:

    count(N, N).
    count(I, N) :- I < N, J is I + 1, count(J, N).
    ?- count(0, 10).

Look for the search that does not end (a missing base case, a generator
with no bound, a failure-driven loop over an infinite generator); bound a
long goal with `faber query --max-steps N` or `--timeout-ms N`, which end
it with E0901 or E0902 instead of waiting for Ctrl-C."#,
    },
];
