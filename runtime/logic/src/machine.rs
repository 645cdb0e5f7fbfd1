//! The resolution machine: iterative SLD resolution with a trail and
//! choicepoints.
//!
//! Architecture: one heap of [`Cell`]s (terms built by calls), an environment
//! stack (one slot per clause variable; slots are write-once so never
//! trailed), a continuation arena of [`Frame`]s (what to run after the current
//! goal: a position in a compiled goal sequence, a goal term from the heap, or
//! a control marker), and a choicepoint stack. Nothing recurses in Rust on
//! goals or on term depth: unification, copying and comparison use explicit
//! work stacks, so a million-deep recursion and a million-element list run in
//! bounded Rust stack.
//!
//! Cut: every frame carries the choicepoint height at which its clause was
//! called (its barrier); `!` truncates the choicepoint stack to it. The
//! condition of `->` and the goal of `\+`, `call/N` and `findall/3` get a
//! barrier of their own (they are opaque to cut), as in ISO Prolog.
//!
//! Head unification: an argument that is simple, or a flat list cell or
//! compound (all its arguments simple), is matched against the call's cell
//! or built on the heap directly (as WAM `get_list`/`unify_variable` do);
//! deeper head terms go through a work stack. In a head made only of such
//! arguments, first occurrences of variables are `T::First` nodes, met in
//! the order of their slots: each pushes its slot onto the new environment
//! (no slot is first written unset and then overwritten; the body's own
//! variables are added unset after the head). Cells are written straight to their place:
//! a 16-byte cell assembled in a temporary and copied stalls store
//! forwarding (see BENCH.md).
//!
//! Calls: a clause body starts from the goal register (no frame pushed for
//! it); a body that is one last call of a user predicate (`app/3`'s
//! second clause) is called in [`Machine::call_user`]'s own loop, without
//! the round trip through the main loop (same steps, same order; the main
//! loop's safe point is not skipped, see there).
//!
//! Memory: heap, environments and frames are reclaimed on backtracking; a
//! frame that no choicepoint can see is reused in place, so deterministic
//! tail-recursive loops run in constant continuation space; and when the
//! heap reaches a threshold (at least [`GC_MIN`] cells, then twice what was
//! live after the last collection) the main loop collects its garbage
//! between two goals ([`Machine::collect_garbage`], a sliding mark-compact
//! collector), so a long deterministic run holds only its live data.
//!
//! Limits: every inference and every retry of a built-in's alternative
//! (`between/3`, `length/2`, …) counts a step; the clock and the memory
//! (heap, environments, trails, frames, choicepoints and `findall` bags,
//! see [`Machine::cells_used`]) are looked at every 4096 steps, and a
//! built-in that allocates much (`length/2`, `functor/3`, `findall/3`,
//! `tab/1`) asks first ([`Machine::reserve`]). Walks over terms
//! (unification, comparison, copying, `ground/1`, answers) look at all
//! three every [`WALK_TICK`] cells and charge one step per
//! [`WORK_PER_STEP`] cells; one that runs into a limit gives up and the
//! limit's error is raised when its built-in returns.
//!
//! Cyclic terms (made by `X = f(X)` without the occurs check) are rational
//! trees: a walk that has gone [`WALK_TICK`] cells remembers the compounds
//! (or pairs of them) it met and does not go into one twice, so
//! unification, comparison, `ground/1` and `term_variables/2` end; copies
//! keep the cycles; answers and `write/1` write the finite forms SWI-Prolog
//! 9 writes (`X = f(X)`, `_S1` with `% where` lines, `@(S_1,[S_1=f(S_1)])`;
//! see [`Machine::cycle_heads`] and [`Machine::extract_answer`]).

use crate::db::{CompiledClause, Database, Goal, Key, Pred, PredKind};
use crate::error::{EngineError, Result};
use crate::spatial::StateIndex;
use crate::term::{Cell, Node, T, Value};
use faber_compiler::ir::{self, Symbol};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Limits and switches of one query.
#[derive(Debug, Clone)]
pub struct Options {
    /// Maximum number of inferences (predicate calls), `None` for no limit.
    pub max_steps: Option<u64>,
    /// Wall-clock limit.
    pub timeout: Option<Duration>,
    /// Maximum number of term cells (16 bytes each) the query may hold:
    /// its heap, environments, trail, choicepoints and `findall/3` bags
    /// together. The default fits the machine
    /// ([`crate::limits::default_max_cells`]).
    pub max_cells: usize,
    /// Unify with the occurs check (SWI-Prolog's `occurs_check` flag set
    /// to `true`): a unification that would make a cyclic term fails. Off
    /// by default, as in SWI-Prolog: `X = f(X)` then makes a cyclic term
    /// (a rational tree), which unification, comparison, copying,
    /// `ground/1`, `term_variables/2` and writing handle (see
    /// `docs/engine.md`).
    pub occurs_check: bool,
    /// Let calls of unknown procedures fail instead of raising an error.
    pub unknown_fails: bool,
    /// A flag another thread may set (a SIGINT handler: Ctrl-C at the top
    /// level) to stop the query: it is looked at where the wall clock is
    /// (every 4096 inferences, and by the walkers over big terms), and the
    /// query then ends with [`EngineError::Interrupted`] (E0912), which
    /// `catch/3` does not catch. The caller clears it between queries.
    pub interrupt: Option<Arc<AtomicBool>>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_steps: Some(100_000_000),
            timeout: None,
            max_cells: crate::limits::default_max_cells(),
            occurs_check: false,
            unknown_fails: false,
            interrupt: None,
        }
    }
}

/// The index of the bottom frame (`FK::Done`) in the continuation arena:
/// a continuation that reaches it has answered the query.
pub(crate) const DONE: u32 = 0;

/// A limit a walk over terms ran into (see [`Machine::walk_poll`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Limit {
    /// `Options::max_steps`.
    Steps,
    /// `Options::timeout`.
    Time,
    /// `Options::max_cells`.
    Memory,
    /// `Options::interrupt` was set.
    Interrupt,
}

/// Cells a walker (unification, comparison, copying, …) visits between two
/// looks at the limits.
pub(crate) const WALK_TICK: u32 = 1 << 12;
/// Cells visited by walkers that count as one inference against the step
/// limit: a built-in that walks a term of a million cells costs ~16,000
/// inferences, so that `--max-steps` bounds built-ins too.
pub(crate) const WORK_PER_STEP: u64 = 64;
/// The heap length below which the garbage collector does not run.
pub(crate) const GC_MIN: usize = 1 << 20;

/// What a walk over a cyclic term writes for a compound it does not go
/// into (see [`Machine::cycle_heads`]): a variable (`write/1`'s `S_1`) or
/// `'$VAR'(Name)` (an answer's `X`, `_S1`).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Leaf {
    /// A variable of this number.
    Var(u32),
    /// `'$VAR'(Name)`.
    Named(Symbol),
}

/// The compounds (by address) a walk writes as [`Leaf`]s.
pub(crate) type Leaves = crate::db::FxMap<u32, Leaf>;

/// An answer's `% where` substitutions: `_S1 = Value`, in order.
pub(crate) type Substs = Vec<(String, Value)>;

/// The heap address of a compound or list cell.
fn address(c: Cell) -> u32 {
    match c {
        Cell::Str(p) | Cell::Lis(p) => p,
        _ => u32::MAX,
    }
}

/// Puts `v` into `out` at node `slot` (its other nodes appended).
fn graft(out: &mut Value, slot: usize, v: Value) {
    let shift = out.nodes.len() as u32 - 1;
    let moved = |n: Node| match n {
        Node::Compound { name, first, arity } => Node::Compound {
            name,
            first: first + shift,
            arity,
        },
        other => other,
    };
    let mut nodes = v.nodes.into_iter();
    if let Some(root) = nodes.next() {
        out.nodes[slot] = moved(root);
    }
    out.nodes.extend(nodes.map(moved));
}

/// True when the pair of compounds at `p` and `q` is in `seen` (and adds it
/// if not); false when no pairs are remembered.
#[inline]
pub(crate) fn seen_before(seen: &mut Option<crate::db::FxSet<u64>>, p: u32, q: u32) -> bool {
    match seen {
        Some(s) => !s.insert(u64::from(p) << 32 | u64::from(q)),
        None => false,
    }
}

/// True for a compound code node.
#[inline(always)]
fn is_compound(t: T) -> bool {
    matches!(t, T::Str(..) | T::Lis(_))
}

/// What a continuation frame does when the machine reaches it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum FK {
    /// The bottom frame (at [`DONE`]): reaching it is an answer.
    Done,
    /// Run goal `pc` of goal sequence `seq` (`db.seqs[seq]`) in the frame's
    /// environment; the next goal is a new frame, or this one advanced in
    /// place when no choicepoint can see it.
    Seq(u32, u32),
    /// Call a goal term from the heap (`call/1`, the parts of a conjunction
    /// or disjunction met inside one).
    Goal(Cell),
    /// The condition of `->` succeeded: cut to this choicepoint height
    /// (dropping the else branch and the condition's alternatives), then go
    /// on to the then branch (`next`).
    IteCut(u32),
    /// The goal of `\+` succeeded: cut to this height (dropping the
    /// choicepoint that would make `\+` succeed) and fail.
    NotCut(u32),
    /// A `findall` answer: copy the template out into the innermost bag,
    /// then fail into the goal's next answer.
    Collect(Cell),
    /// The goal of `catch/3` succeeded: pop the catch choicepoint at this
    /// index when it is the newest (see the main loop).
    PopCatch(u32),
}

/// A continuation frame: what to run after the current goal. Frames form
/// linked lists through `next` in the arena `Machine::conts`; a frame below
/// the newest choicepoint's `conts` height is shared with that choicepoint
/// and is never changed in place.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// What to run.
    pub kind: FK,
    /// The base of the clause's environment in `Machine::envs` (variable
    /// `v` of the clause is slot `env + v`); 0 for goal terms.
    pub env: u32,
    /// The cut barrier: the choicepoint height `!` truncates to (the height
    /// when the clause was called, or an opaque goal's own).
    pub cutb: u32,
    /// The frame to run after this one.
    pub next: u32,
}

/// How a `findall`-like collection ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BagMode {
    List,
    /// `findall/4`: the list ends in this tail.
    ListTail(Cell),
    Count,
    Sum,
    Max,
    Min,
    Set,
}

/// The alternative a choicepoint offers when the machine backtracks to it.
#[derive(Debug, Clone)]
pub(crate) enum Alt {
    /// The remaining clauses of a call: position `pos` of index list `list`
    /// of predicate (functor) `pred`; the call's arguments were saved at
    /// `Machine::argstack[args..args + arity]`.
    Clauses {
        /// The predicate's functor id.
        pred: u32,
        /// Which of its index's clause lists.
        list: u32,
        /// The next clause to try, in that list.
        pos: u32,
        /// Offset of the saved arguments in `argstack`.
        args: u32,
    },
    /// Continue at this frame: the right branch of `;`, the else branch of
    /// `->`, the success of `\+` after its goal failed.
    Resume(u32),
    /// The bottom of a `findall`-like collection: backtracking here means
    /// the goal has no more answers, so the bag becomes `result`.
    Findall {
        /// Unified with the collection.
        result: Cell,
        /// List, count, sum, …
        mode: BagMode,
        /// The goal, for error messages.
        goal: Cell,
    },
    /// `between/3`: bind `var` (a heap address) to `next`, up to `hi`.
    Between {
        /// The unbound variable.
        var: u32,
        /// The next value.
        next: i64,
        /// The last value (`None`: `inf`).
        hi: Option<i64>,
    },
    /// Enumerated answers of a built-in (`arg/3`, `atom_concat/3`,
    /// `sub_atom/5`, spatial literals): unify `args` with `alts[pos]`.
    Cells {
        /// The cells to unify.
        args: Vec<Cell>,
        /// One row of values per answer.
        alts: Vec<Vec<Cell>>,
        /// The next row.
        pos: usize,
    },
    /// `length(L, N)` on a partial list with `N` unbound: bind `tail` to
    /// `extra` fresh elements and `N` to `prefix + extra`, `extra` growing.
    Length {
        /// The list's unbound tail (a heap address).
        tail: u32,
        /// The length argument.
        n: Cell,
        /// Elements before the tail.
        prefix: i64,
        /// Elements the next alternative adds.
        extra: i64,
    },
    /// A `catch/3` marker: not an alternative (backtracking pops it);
    /// `throw/1` unwinds to the newest one whose catcher unifies.
    Catch {
        /// The catcher term.
        catcher: Cell,
        /// The recovery goal.
        recovery: Cell,
        /// The cut barrier of the recovery goal.
        cutb: u32,
    },
}

/// A choicepoint: an alternative and the machine's heights when it was
/// made, to which backtracking restores the stacks (bindings made since
/// are undone through the trails).
#[derive(Debug, Clone)]
pub(crate) struct Cp {
    /// What to try next.
    pub alt: Alt,
    /// `trail` length.
    pub trail: u32,
    /// Heap height (also `hb` while this is the newest choicepoint).
    pub heap: u32,
    /// Environment stack height (also `eb` while this is the newest).
    pub envs: u32,
    /// Continuation arena height: frames below it are shared with this
    /// choicepoint and are not reused in place.
    pub conts: u32,
    /// `argstack` height.
    pub argtop: u32,
    /// `etrail` length.
    pub etrail: u32,
    /// The continuation after the call that made the choicepoint: where an
    /// alternative goes on when it succeeds.
    pub k: u32,
}

/// Copied-out terms of one `findall` (they must survive the backtracking
/// that looks for the next answer, so they live off the heap).
#[derive(Debug, Default)]
pub(crate) struct Bag {
    /// The blocks made by [`Machine::copy_out`], one per answer, back to back.
    pub cells: Vec<Cell>,
    /// Where each answer's block starts in `cells`.
    pub starts: Vec<u32>,
}

/// The machine state of one query.
pub(crate) struct Machine<'d> {
    /// The clauses, read only while the query runs.
    pub db: &'d Database,
    /// The query's limits and switches.
    pub opts: Options,
    /// Term cells made by the query. A variable is a `Ref` to itself; only
    /// cells above the newest choicepoint's height can be dropped, which
    /// backtracking does.
    pub heap: Vec<Cell>,
    /// Heap addresses bound while they were older than the newest
    /// choicepoint (`< hb`): backtracking resets them to unbound.
    pub trail: Vec<u32>,
    /// The environment stack: one slot per clause variable, `Unset` until
    /// its first value and written once (a slot's later bindings are on
    /// the heap), so slots need no trail except `etrail`.
    pub envs: Vec<Cell>,
    /// The continuation arena (see [`Frame`]); index [`DONE`] is the bottom
    /// frame.
    pub conts: Vec<Frame>,
    /// The choicepoint stack, newest last.
    pub cps: Vec<Cp>,
    /// Saved argument registers of calls with clauses left to try
    /// (`Alt::Clauses::args`); truncated with the choicepoints.
    pub argstack: Vec<Cell>,
    /// The argument registers of the call being made.
    pub args: Vec<Cell>,
    /// Heap height at the newest choicepoint (0 with none): binding a cell
    /// below it is trailed.
    pub hb: u32,
    /// Environment length at the newest choicepoint: slots below it that
    /// get their first value are trailed in `etrail`.
    pub eb: u32,
    /// Environment slots below `eb` given their first value: backtracking
    /// makes them `Unset` again.
    pub etrail: Vec<u32>,
    /// The current continuation: the frame to run when no body is pending.
    pub k: u32,
    /// Set when the current goal failed: the main loop backtracks next.
    pub failing: bool,
    /// The goal register: a clause body to start (sequence, environment,
    /// cut barrier, continuation) without pushing a frame for it.
    pub body: Option<(u32, u32, u32, u32)>,
    /// Inferences (predicate calls) so far.
    pub steps: u64,
    /// See [`Machine::next_step_mark`].
    pub step_mark: u64,
    /// When the query started (the wall-clock limit, `statistics/2`).
    pub start: Instant,
    /// Collections of the `findall`s running, innermost last.
    pub bags: Vec<Bag>,
    /// Atoms the query made that the database's table lacks: atom
    /// `Symbol(db.syms.len() + i)` is `local_atoms[i]`.
    pub local_atoms: Vec<String>,
    /// Functors the query made: functor id `db.functors.len() + i`.
    pub local_functors: Vec<(Symbol, u32)>,
    /// Strings the query made: `Cell::Text(db.strings.len() + i)`.
    pub local_strings: Vec<String>,
    /// The primitive state spatial predicates are evaluated on.
    pub state: Option<StateIndex>,
    /// Text written by the query, taken by the caller between answers.
    pub out: String,
    /// The work stack of [`Machine::unify`] (kept to reuse its allocation;
    /// a call uses only the part above its own base, and leaves it so).
    pub ustack: Vec<(Cell, Cell)>,
    /// The work stack of head unification: `(code node, heap cell)` pairs
    /// still to match; same discipline as `ustack`.
    pub hstack: Vec<(u32, Cell)>,
    /// The work stack of building code on the heap: `(code node, heap
    /// slot)` of compound arguments still to build; same discipline.
    pub bstack: Vec<(u32, u32)>,
    /// The work stack of [`Machine::occurs`].
    ostack: Vec<Cell>,
    /// Set by a walker that ran into a limit (walkers borrow the machine
    /// immutably and give up with a neutral result): the built-in that
    /// called it, or the main loop, raises the limit's error.
    pub interrupt: std::cell::Cell<Option<Limit>>,
    /// Cells visited by walkers so far (see [`WORK_PER_STEP`]).
    pub work: std::cell::Cell<u64>,
    /// The heap length at which the main loop next collects garbage.
    pub gc_at: usize,
    /// Garbage collections so far.
    pub gcs: u64,
    /// The mark bits of the collector (kept to reuse the allocation).
    gc_marks: Vec<u64>,
}

thread_local! {
    /// Heap and environment buffers of finished queries, kept so that the
    /// next query on this thread writes to memory that is already mapped.
    static POOL: std::cell::RefCell<Vec<(Vec<Cell>, Vec<Cell>)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

impl Drop for Machine<'_> {
    fn drop(&mut self) {
        let mut heap = std::mem::take(&mut self.heap);
        let mut envs = std::mem::take(&mut self.envs);
        heap.clear();
        envs.clear();
        POOL.with(|p| {
            let mut p = p.borrow_mut();
            if p.len() < 2 {
                p.push((heap, envs));
            }
        });
    }
}

impl<'d> Machine<'d> {
    pub fn new(db: &'d Database, opts: Options, state: Option<StateIndex>) -> Machine<'d> {
        let (heap, envs) = POOL
            .with(|p| p.borrow_mut().pop())
            .unwrap_or_else(|| (Vec::with_capacity(1 << 12), Vec::with_capacity(1 << 10)));
        Machine {
            db,
            opts,
            heap,
            trail: Vec::new(),
            envs,
            conts: vec![Frame {
                kind: FK::Done,
                env: 0,
                cutb: 0,
                next: DONE,
            }],
            cps: Vec::new(),
            argstack: Vec::new(),
            args: Vec::with_capacity(16),
            hb: 0,
            eb: 0,
            etrail: Vec::new(),
            k: DONE,
            failing: false,
            body: None,
            steps: 0,
            step_mark: 0,
            start: Instant::now(),
            bags: Vec::new(),
            local_atoms: Vec::new(),
            local_functors: Vec::new(),
            local_strings: Vec::new(),
            state,
            out: String::new(),
            ustack: Vec::new(),
            hstack: Vec::new(),
            bstack: Vec::new(),
            ostack: Vec::new(),
            interrupt: std::cell::Cell::new(None),
            work: std::cell::Cell::new(0),
            gc_at: GC_MIN,
            gcs: 0,
            gc_marks: Vec::new(),
        }
    }

    /// Clears the machine for another query, keeping its allocations.
    pub fn reset(&mut self, state: Option<StateIndex>) {
        self.heap.clear();
        self.trail.clear();
        self.envs.clear();
        self.conts.truncate(1);
        self.cps.clear();
        self.argstack.clear();
        self.args.clear();
        self.hb = 0;
        self.eb = 0;
        self.etrail.clear();
        self.k = DONE;
        self.failing = false;
        self.body = None;
        self.steps = 0;
        self.step_mark = 0;
        self.start = Instant::now();
        self.bags.clear();
        self.local_strings.clear();
        self.state = state;
        self.out.clear();
        self.interrupt.set(None);
        self.work.set(0);
        self.gc_at = GC_MIN;
    }

    /// Sets up a query: its environment (all slots fresh variables) and frame.
    pub fn start_query(&mut self, seq: u32, nvars: u32) -> u32 {
        let base = self.envs.len() as u32;
        for _ in 0..nvars {
            let v = self.new_var();
            self.envs.push(v);
        }
        self.k = self.push_frame(Frame {
            kind: FK::Seq(seq, 0),
            env: base,
            cutb: 0,
            next: DONE,
        });
        base
    }

    // ----- names ---------------------------------------------------------

    pub fn atom_name(&self, s: Symbol) -> &str {
        let n = self.db.syms.len();
        let i = s.0 as usize;
        if i < n {
            self.db.syms.name(s)
        } else {
            self.local_atoms.get(i - n).map_or("?", String::as_str)
        }
    }

    /// A symbol for a name without interning (`[]` when it is unknown).
    pub fn intern_existing(&self, name: &str) -> Symbol {
        self.db.syms.get(name).unwrap_or(self.db.atoms.nil)
    }

    pub fn intern(&mut self, name: &str) -> Symbol {
        if let Some(s) = self.db.syms.get(name) {
            return s;
        }
        let n = self.db.syms.len();
        if let Some(i) = self.local_atoms.iter().position(|a| a == name) {
            return Symbol((n + i) as u32);
        }
        self.local_atoms.push(name.to_string());
        Symbol((n + self.local_atoms.len() - 1) as u32)
    }

    pub fn functor_of(&self, f: u32) -> (Symbol, u32) {
        let n = self.db.functors.len();
        let i = f as usize;
        if i < n {
            self.db.functors[i]
        } else {
            self.local_functors[i - n]
        }
    }

    pub fn functor_id(&mut self, name: Symbol, arity: u32) -> u32 {
        if let Some(f) = self.db.functor_id(name, arity) {
            return f;
        }
        let n = self.db.functors.len();
        if let Some(i) = self
            .local_functors
            .iter()
            .position(|&(s, a)| s == name && a == arity)
        {
            return (n + i) as u32;
        }
        self.local_functors.push((name, arity));
        (n + self.local_functors.len() - 1) as u32
    }

    pub fn text(&self, i: u32) -> &str {
        let n = self.db.strings.len();
        let i = i as usize;
        if i < n {
            &self.db.strings[i]
        } else {
            self.local_strings.get(i - n).map_or("", String::as_str)
        }
    }

    pub fn new_text(&mut self, s: String) -> Cell {
        self.local_strings.push(s);
        Cell::Text((self.db.strings.len() + self.local_strings.len() - 1) as u32)
    }

    // ----- heap ----------------------------------------------------------

    #[inline]
    pub fn new_var(&mut self) -> Cell {
        let h = self.heap.len() as u32;
        self.heap.push(Cell::Ref(h));
        Cell::Ref(h)
    }

    /// Gives an environment slot its first value (trailed when a
    /// choicepoint may come back to a time before it had one).
    #[inline(always)]
    fn set_env(&mut self, e: usize, c: Cell) {
        self.envs[e] = c;
        if (e as u32) < self.eb {
            self.etrail.push(e as u32);
        }
    }

    #[inline(always)]
    pub fn deref(&self, mut c: Cell) -> Cell {
        while let Cell::Ref(a) = c {
            let v = self.heap[a as usize];
            if matches!(v, Cell::Ref(b) if b == a) {
                return c;
            }
            c = v;
        }
        c
    }

    #[inline(always)]
    pub fn bind(&mut self, a: u32, c: Cell) {
        self.heap[a as usize] = c;
        if a < self.hb {
            self.trail.push(a);
        }
    }

    /// Unifies two heap cells.
    ///
    /// Cyclic terms (rational trees) unify too: a unification that has
    /// visited [`WALK_TICK`] pairs remembers the pairs of compounds it has
    /// met and does not go into one twice, which ends the walk on a cycle.
    pub fn unify(&mut self, a: Cell, b: Cell) -> bool {
        let base = self.ustack.len();
        self.ustack.push((a, b));
        let mut tick = 0u32;
        let mut seen: Option<crate::db::FxSet<u64>> = None;
        while self.ustack.len() > base {
            let Some((a, b)) = self.ustack.pop() else {
                break;
            };
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                seen.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, self.ustack.len()) {
                    self.ustack.truncate(base);
                    return false;
                }
            }
            let a = self.deref(a);
            let b = self.deref(b);
            if a == b {
                continue;
            }
            let ok = match (a, b) {
                (Cell::Ref(x), Cell::Ref(y)) => {
                    if x < y {
                        self.bind(y, a);
                    } else {
                        self.bind(x, b);
                    }
                    true
                }
                (Cell::Ref(x), _) => self.bind_checked(x, b),
                (_, Cell::Ref(y)) => self.bind_checked(y, a),
                (Cell::Str(p), Cell::Str(q)) => {
                    let (fp, fq) = (self.heap[p as usize], self.heap[q as usize]);
                    match fp {
                        _ if fp != fq => false,
                        _ if seen_before(&mut seen, p, q) => true,
                        Cell::Fun(f) => {
                            let n = self.functor_of(f).1;
                            for i in (1..=n).rev() {
                                self.ustack.push((
                                    self.heap[(p + i) as usize],
                                    self.heap[(q + i) as usize],
                                ));
                            }
                            true
                        }
                        _ => false,
                    }
                }
                (Cell::Lis(p), Cell::Lis(q)) => {
                    if !seen_before(&mut seen, p, q) {
                        self.ustack
                            .push((self.heap[p as usize + 1], self.heap[q as usize + 1]));
                        self.ustack
                            .push((self.heap[p as usize], self.heap[q as usize]));
                    }
                    true
                }
                (Cell::Flt(x), Cell::Flt(y)) => x.to_bits() == y.to_bits(),
                (Cell::Text(x), Cell::Text(y)) => self.text(x) == self.text(y),
                _ => false,
            };
            if !ok {
                self.ustack.truncate(base);
                return false;
            }
        }
        true
    }

    #[inline(always)]
    fn bind_checked(&mut self, v: u32, t: Cell) -> bool {
        if self.opts.occurs_check {
            return self.bind_occurs(v, t);
        }
        self.bind(v, t);
        true
    }

    #[inline(never)]
    fn bind_occurs(&mut self, v: u32, t: Cell) -> bool {
        if self.occurs(v, t) {
            return false;
        }
        self.bind(v, t);
        true
    }

    /// True when variable `v` occurs in `t` (also when the walk ran into a
    /// limit: the unification then fails and the limit is raised).
    pub fn occurs(&mut self, v: u32, t: Cell) -> bool {
        // the common case in a head: a list cell or compound just built,
        // of atomic arguments and fresh or atomic-valued variables
        let mut stack = std::mem::take(&mut self.ostack);
        stack.clear();
        stack.push(t);
        let mut found = false;
        let mut tick = 0u32;
        // compounds met, once the walk is long (shared subterms)
        let mut met: Option<crate::db::FxSet<u32>> = None;
        while let Some(c) = stack.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                met.get_or_insert_with(Default::default);
                if self.walk_poll(WALK_TICK, stack.len()) {
                    found = true;
                    break;
                }
            }
            match self.deref(c) {
                Cell::Ref(a) if a == v => {
                    found = true;
                    break;
                }
                Cell::Str(p) | Cell::Lis(p) if met.as_mut().is_some_and(|s| !s.insert(p)) => {}
                Cell::Str(p) => {
                    if let Cell::Fun(f) = self.heap[p as usize] {
                        let n = self.functor_of(f).1;
                        for i in 1..=n {
                            let a = self.heap[(p + i) as usize];
                            if !matches!(a, Cell::Atom(_) | Cell::Int(_)) {
                                stack.push(a);
                            }
                        }
                    }
                }
                Cell::Lis(p) => {
                    let (h, t) = (self.heap[p as usize], self.heap[p as usize + 1]);
                    if !matches!(h, Cell::Atom(_) | Cell::Int(_)) {
                        stack.push(h);
                    }
                    if !matches!(t, Cell::Atom(_) | Cell::Int(_)) {
                        stack.push(t);
                    }
                }
                _ => {}
            }
        }
        self.ostack = stack;
        found
    }

    /// Builds the argument registers of a call from a block of code nodes,
    /// writing each cell in place (no round trip through the stack).
    #[inline(always)]
    fn build_args(&mut self, at: u32, arity: u32, env: u32) {
        self.args.clear();
        let db = self.db;
        let block = &db.code[at as usize..(at + arity) as usize];
        for (i, &t) in block.iter().enumerate() {
            // each arm pushes its cell directly (see `push_simple`)
            match t {
                T::Var(v) | T::First(v) => {
                    let e = (env + v) as usize;
                    match self.envs[e] {
                        Cell::Unset => {
                            let h = self.heap.len() as u32;
                            self.heap.push(Cell::Ref(h));
                            self.set_env(e, Cell::Ref(h));
                            self.args.push(Cell::Ref(h));
                        }
                        Cell::Ref(a) => self.args.push(Cell::Ref(a)),
                        Cell::Lis(a) => self.args.push(Cell::Lis(a)),
                        Cell::Str(a) => self.args.push(Cell::Str(a)),
                        Cell::Atom(a) => self.args.push(Cell::Atom(a)),
                        c => self.args.push(c),
                    }
                }
                T::Void => {
                    let h = self.heap.len() as u32;
                    self.heap.push(Cell::Ref(h));
                    self.args.push(Cell::Ref(h));
                }
                T::Atom(a) => self.args.push(Cell::Atom(a)),
                T::Int(n) => self.args.push(Cell::Int(n)),
                T::Flt(x) => self.args.push(Cell::Flt(x)),
                T::Text(x) => self.args.push(Cell::Text(x)),
                T::Str(..) | T::Lis(_) => {
                    let c = self.build_compound(at + i as u32, env);
                    self.args.push(c);
                }
            }
        }
    }

    /// Builds a code node on the heap, with environment `env`.
    #[inline(always)]
    pub fn build(&mut self, t: u32, env: u32) -> Cell {
        let code = &self.db.code;
        match code[t as usize] {
            T::Var(v) | T::First(v) => {
                let slot = (env + v) as usize;
                let c = self.envs[slot];
                if matches!(c, Cell::Unset) {
                    let nv = self.new_var();
                    self.set_env(slot, nv);
                    nv
                } else {
                    c
                }
            }
            T::Void => self.new_var(),
            T::Atom(a) => Cell::Atom(a),
            T::Int(i) => Cell::Int(i),
            T::Flt(x) => Cell::Flt(x),
            T::Text(s) => Cell::Text(s),
            T::Str(..) | T::Lis(_) => self.build_compound(t, env),
        }
    }

    /// Builds a compound code node on the heap (iteratively; the top cell
    /// is returned, not stored).
    #[inline(never)]
    fn build_compound(&mut self, t: u32, env: u32) -> Cell {
        let base = self.bstack.len();
        let top = self.build_node(t, env);
        while self.bstack.len() > base {
            let Some((t, slot)) = self.bstack.pop() else {
                break;
            };
            let c = self.build_node(t, env);
            self.heap[slot as usize] = c;
        }
        top
    }

    /// Builds one code node: a compound's cells are pushed (its compound
    /// arguments queued on the build stack) and its cell returned.
    #[inline(always)]
    fn build_node(&mut self, t: u32, env: u32) -> Cell {
        match self.db.code[t as usize] {
            T::Str(f, at) => {
                let n = self.db.functors[f as usize].1;
                let p = self.heap.len() as u32;
                self.heap.push(Cell::Fun(f));
                self.build_children(at, n, env);
                Cell::Str(p)
            }
            T::Lis(at) => {
                let p = self.heap.len() as u32;
                self.build_children(at, 2, env);
                Cell::Lis(p)
            }
            other => {
                // not reached (only compounds are queued); a fresh variable
                // gets its own cell
                let h = self.heap.len() as u32;
                let c = self.simple_cell(other, h, env).unwrap_or(Cell::Unset);
                if matches!(c, Cell::Ref(x) if x == h) {
                    self.heap.push(c);
                }
                c
            }
        }
    }

    /// The cell for a simple code node placed at heap index `slot`, or
    /// `None` for a compound.
    #[inline(always)]
    fn simple_cell(&mut self, t: T, slot: u32, env: u32) -> Option<Cell> {
        Some(match t {
            T::Var(v) | T::First(v) => {
                let e = (env + v) as usize;
                let c = self.envs[e];
                if matches!(c, Cell::Unset) {
                    self.set_env(e, Cell::Ref(slot));
                    Cell::Ref(slot)
                } else {
                    c
                }
            }
            T::Void => Cell::Ref(slot),
            T::Atom(a) => Cell::Atom(a),
            T::Int(i) => Cell::Int(i),
            T::Flt(x) => Cell::Flt(x),
            T::Text(s) => Cell::Text(s),
            T::Str(..) | T::Lis(_) => return None,
        })
    }

    /// Pushes the cell of a simple code node onto the heap; false (nothing
    /// pushed) for a compound. Each arm stores its cell directly (building a
    /// 16-byte cell in a temporary and copying it stalls store forwarding).
    #[inline(always)]
    fn push_simple(&mut self, t: T, env: u32) -> bool {
        let slot = self.heap.len() as u32;
        match t {
            T::First(v) => {
                // the next slot of a new environment (see
                // `CompiledClause::firsts`): above `eb`, never trailed
                debug_assert_eq!(self.envs.len(), (env + v) as usize);
                self.envs.push(Cell::Ref(slot));
                self.heap.push(Cell::Ref(slot));
            }
            T::Var(v) => {
                let e = (env + v) as usize;
                match self.envs[e] {
                    Cell::Unset => {
                        self.set_env(e, Cell::Ref(slot));
                        self.heap.push(Cell::Ref(slot));
                    }
                    Cell::Ref(a) => self.heap.push(Cell::Ref(a)),
                    Cell::Lis(a) => self.heap.push(Cell::Lis(a)),
                    Cell::Str(a) => self.heap.push(Cell::Str(a)),
                    Cell::Atom(a) => self.heap.push(Cell::Atom(a)),
                    c => self.heap.push(c),
                }
            }
            T::Void => self.heap.push(Cell::Ref(slot)),
            T::Atom(a) => self.heap.push(Cell::Atom(a)),
            T::Int(i) => self.heap.push(Cell::Int(i)),
            T::Flt(x) => self.heap.push(Cell::Flt(x)),
            T::Text(s) => self.heap.push(Cell::Text(s)),
            T::Str(..) | T::Lis(_) => return false,
        }
        true
    }

    /// Pushes the cells of `n` code nodes starting at `at` (simple ones
    /// directly, compounds as placeholders queued on the build stack).
    #[inline]
    fn build_children(&mut self, at: u32, n: u32, env: u32) {
        for i in 0..n {
            let t = self.db.code[(at + i) as usize];
            if !self.push_simple(t, env) {
                let slot = self.heap.len() as u32;
                self.heap.push(Cell::Unset);
                self.bstack.push((at + i, slot));
            }
        }
    }

    /// Unifies a simple head node with a cell; `None` for a compound node.
    #[inline(always)]
    fn head_simple(&mut self, t: T, c: Cell, env: u32) -> Option<bool> {
        Some(match t {
            T::Void => true,
            T::First(v) => {
                debug_assert_eq!(self.envs.len(), (env + v) as usize);
                self.envs.push(c);
                true
            }
            T::Var(v) => {
                let e = (env + v) as usize;
                let old = self.envs[e];
                if matches!(old, Cell::Unset) {
                    self.set_env(e, c);
                    true
                } else {
                    self.unify(old, c)
                }
            }
            T::Atom(a) => match self.deref(c) {
                Cell::Atom(b) => a == b,
                Cell::Ref(r) => {
                    self.bind(r, Cell::Atom(a));
                    true
                }
                _ => false,
            },
            T::Int(i) => match self.deref(c) {
                Cell::Int(j) => i == j,
                Cell::Ref(r) => {
                    self.bind(r, Cell::Int(i));
                    true
                }
                _ => false,
            },
            T::Flt(_) | T::Text(_) => {
                let b = match t {
                    T::Flt(x) => Cell::Flt(x),
                    T::Text(s) => Cell::Text(s),
                    _ => return None,
                };
                self.unify(b, c)
            }
            T::Str(..) | T::Lis(_) => return None,
        })
    }

    /// Unifies head list node `t` (`[A|B]`, code of `A` at `at`) with heap
    /// cell `c`: the common case of simple `A` and `B` without the general
    /// work loop (WAM `get_list` with `unify_variable`/`unify_value`).
    #[inline(always)]
    fn head_list(&mut self, t: u32, at: u32, c: Cell, env: u32) -> bool {
        let code = &self.db.code;
        let (ht, tt) = (code[at as usize], code[at as usize + 1]);
        if is_compound(ht) || is_compound(tt) {
            return self.unify_head(t, c, env);
        }
        self.head_flat_list(ht, tt, c, env)
    }

    /// [`Machine::head_list`] for simple `ht` and `tt`.
    #[inline(always)]
    fn head_flat_list(&mut self, ht: T, tt: T, c: Cell, env: u32) -> bool {
        match self.deref(c) {
            Cell::Lis(p) => {
                let (h, tl) = (self.heap[p as usize], self.heap[p as usize + 1]);
                self.head_simple(ht, h, env) == Some(true)
                    && self.head_simple(tt, tl, env) == Some(true)
            }
            Cell::Ref(r) => {
                let p = self.heap.len() as u32;
                self.push_simple(ht, env);
                self.push_simple(tt, env);
                if self.opts.occurs_check {
                    return self.bind_occurs(r, Cell::Lis(p));
                }
                self.heap[r as usize] = Cell::Lis(p);
                if r < self.hb {
                    self.trail.push(r);
                }
                true
            }
            _ => false,
        }
    }

    /// Unifies head compound node `t` (`f(..)`, arguments at `at`) with heap
    /// cell `c`, without the general work loop when its arguments are simple.
    #[inline(always)]
    fn head_struct(&mut self, t: u32, f: u32, at: u32, c: Cell, env: u32) -> bool {
        let n = self.db.functors[f as usize].1;
        let code = &self.db.code;
        if code[at as usize..(at + n) as usize]
            .iter()
            .any(|&x| is_compound(x))
        {
            return self.unify_head(t, c, env);
        }
        self.head_flat_struct(f, at, n, c, env)
    }

    /// [`Machine::head_struct`] for simple arguments.
    #[inline(always)]
    fn head_flat_struct(&mut self, f: u32, at: u32, n: u32, c: Cell, env: u32) -> bool {
        match self.deref(c) {
            Cell::Str(p) => {
                if !matches!(self.heap[p as usize], Cell::Fun(g) if g == f) {
                    return false;
                }
                for i in 0..n {
                    let sub = self.heap[(p + 1 + i) as usize];
                    let st = self.db.code[(at + i) as usize];
                    if self.head_simple(st, sub, env) != Some(true) {
                        return false;
                    }
                }
                true
            }
            Cell::Ref(r) => {
                let p = self.heap.len() as u32;
                self.heap.push(Cell::Fun(f));
                for i in 0..n {
                    let st = self.db.code[(at + i) as usize];
                    self.push_simple(st, env);
                }
                if self.opts.occurs_check {
                    return self.bind_occurs(r, Cell::Str(p));
                }
                self.heap[r as usize] = Cell::Str(p);
                if r < self.hb {
                    self.trail.push(r);
                }
                true
            }
            _ => false,
        }
    }

    /// Unifies head code node `t` (environment `env`) with heap cell `c`.
    fn unify_head(&mut self, t: u32, c: Cell, env: u32) -> bool {
        let base = self.hstack.len();
        let mut cur = Some((t, c));
        loop {
            let (t, c) = match cur.take() {
                Some(x) => x,
                None => {
                    if self.hstack.len() <= base {
                        return true;
                    }
                    match self.hstack.pop() {
                        Some(x) => x,
                        None => return true,
                    }
                }
            };
            let node = self.db.code[t as usize];
            let ok = match node {
                T::Str(f, at) => match self.deref(c) {
                    Cell::Str(p) => {
                        if !matches!(self.heap[p as usize], Cell::Fun(g) if g == f) {
                            false
                        } else {
                            let n = self.db.functors[f as usize].1;
                            let mut ok = true;
                            for i in 0..n {
                                let sub = self.heap[(p + 1 + i) as usize];
                                let st = self.db.code[(at + i) as usize];
                                match self.head_simple(st, sub, env) {
                                    Some(true) => {}
                                    Some(false) => {
                                        ok = false;
                                        break;
                                    }
                                    None => self.hstack.push((at + i, sub)),
                                }
                            }
                            ok
                        }
                    }
                    Cell::Ref(r) => {
                        let b = self.build(t, env);
                        self.bind_checked(r, b)
                    }
                    _ => false,
                },
                T::Lis(at) => match self.deref(c) {
                    Cell::Lis(p) => {
                        let (h, tl) = (self.heap[p as usize], self.heap[p as usize + 1]);
                        let ht = self.db.code[at as usize];
                        match self.head_simple(ht, h, env) {
                            Some(true) => {
                                let tt = self.db.code[at as usize + 1];
                                match self.head_simple(tt, tl, env) {
                                    Some(ok) => ok,
                                    None => {
                                        cur = Some((at + 1, tl));
                                        true
                                    }
                                }
                            }
                            Some(false) => false,
                            None => {
                                self.hstack.push((at, h));
                                cur = Some((at + 1, tl));
                                true
                            }
                        }
                    }
                    Cell::Ref(r) => {
                        let b = self.build(t, env);
                        self.bind_checked(r, b)
                    }
                    _ => false,
                },
                other => self.head_simple(other, c, env).unwrap_or(false),
            };
            if !ok {
                self.hstack.truncate(base);
                return false;
            }
        }
    }

    // ----- frames and choicepoints ----------------------------------------

    #[inline]
    pub fn push_frame(&mut self, f: Frame) -> u32 {
        self.conts.push(f);
        self.conts.len() as u32 - 1
    }

    #[inline]
    fn floor(&self) -> u32 {
        self.cps.last().map_or(1, |c| c.conts)
    }

    #[inline]
    fn release(&mut self, fi: u32) {
        if fi as usize + 1 == self.conts.len() && fi >= self.floor() {
            self.conts.pop();
        }
    }

    pub fn push_cp(&mut self, alt: Alt, k: u32) {
        self.hb = self.heap.len() as u32;
        self.eb = self.envs.len() as u32;
        self.cps.push(Cp {
            alt,
            trail: self.trail.len() as u32,
            heap: self.heap.len() as u32,
            envs: self.envs.len() as u32,
            conts: self.conts.len() as u32,
            argtop: self.argstack.len() as u32,
            etrail: self.etrail.len() as u32,
            k,
        });
    }

    pub fn cut(&mut self, b: u32) {
        if (b as usize) < self.cps.len() {
            self.cps.truncate(b as usize);
            self.after_pop();
        }
    }

    fn after_pop(&mut self) {
        match self.cps.last() {
            Some(c) => {
                self.hb = c.heap;
                self.eb = c.envs;
                self.argstack.truncate(c.argtop as usize);
            }
            None => {
                self.hb = 0;
                self.eb = 0;
                self.argstack.clear();
            }
        }
    }

    pub fn restore(&mut self, i: usize) {
        let cp = &self.cps[i];
        let et = cp.etrail as usize;
        let (tr, hp, ev, ct) = (
            cp.trail as usize,
            cp.heap as usize,
            cp.envs as usize,
            cp.conts as usize,
        );
        for j in tr..self.trail.len() {
            let a = self.trail[j] as usize;
            if a < hp {
                self.heap[a] = Cell::Ref(a as u32);
            }
        }
        self.trail.truncate(tr);
        for j in et..self.etrail.len() {
            let e = self.etrail[j] as usize;
            if e < ev {
                self.envs[e] = Cell::Unset;
            }
        }
        self.etrail.truncate(et);
        self.heap.truncate(hp);
        self.envs.truncate(ev);
        self.conts.truncate(ct);
        self.hb = hp as u32;
        self.eb = ev as u32;
    }

    pub fn pop_cp(&mut self) {
        self.cps.pop();
        self.after_pop();
    }

    // ----- garbage collection ----------------------------------------------

    /// Collects the heap's garbage: marks the cells reachable from the
    /// machine's roots and slides them down in order (a sliding mark-compact
    /// collector), so that a deterministic computation runs in memory
    /// bounded by its live data.
    ///
    /// Roots: every environment slot, the argument registers (empty at the
    /// safe point) and the saved arguments, every continuation frame and every choicepoint's cells.
    /// What a choicepoint would restore is reachable from these (slots and
    /// cells are written once, frames it can see are not changed in place),
    /// so backtracking after a collection finds what it left. Sliding keeps
    /// the order of cells, so each choicepoint's heap mark becomes the
    /// number of live cells below it and bindings keep their trailing test
    /// (`a < hb`). Trail entries of dead cells are dropped.
    ///
    /// Runs only at the main loop's safe point (between goals, no cell held
    /// in a Rust local); marking uses an explicit stack, so cyclic and deep
    /// terms are fine.
    pub fn collect_garbage(&mut self) {
        let n = self.heap.len();
        let words = n.div_ceil(64) + 1;
        let mut marks = std::mem::take(&mut self.gc_marks);
        marks.clear();
        marks.resize(words, 0);
        let mut stack: Vec<u32> = Vec::new();
        // roots
        let root = |c: Cell, marks: &mut Vec<u64>, stack: &mut Vec<u32>| {
            Self::mark_value(
                &self.heap,
                c,
                marks,
                stack,
                &self.db.functors,
                &self.local_functors,
            );
        };
        for &c in &self.envs {
            root(c, &mut marks, &mut stack);
        }
        for &c in self.args.iter().chain(&self.argstack) {
            root(c, &mut marks, &mut stack);
        }
        for f in &self.conts {
            if let FK::Goal(c) | FK::Collect(c) = f.kind {
                root(c, &mut marks, &mut stack);
            }
        }
        for cp in &self.cps {
            match &cp.alt {
                Alt::Findall { result, mode, goal } => {
                    root(*result, &mut marks, &mut stack);
                    root(*goal, &mut marks, &mut stack);
                    if let BagMode::ListTail(t) = mode {
                        root(*t, &mut marks, &mut stack);
                    }
                }
                Alt::Between { var, .. } => root(Cell::Ref(*var), &mut marks, &mut stack),
                Alt::Cells { args, alts, .. } => {
                    for &c in args.iter().chain(alts.iter().flatten()) {
                        root(c, &mut marks, &mut stack);
                    }
                }
                Alt::Length { tail, n, .. } => {
                    root(Cell::Ref(*tail), &mut marks, &mut stack);
                    root(*n, &mut marks, &mut stack);
                }
                Alt::Catch {
                    catcher, recovery, ..
                } => {
                    root(*catcher, &mut marks, &mut stack);
                    root(*recovery, &mut marks, &mut stack);
                }
                Alt::Clauses { .. } | Alt::Resume(_) => {}
            }
        }
        // the cells reachable from the roots
        while let Some(a) = stack.pop() {
            let c = self.heap[a as usize];
            Self::mark_value(
                &self.heap,
                c,
                &mut marks,
                &mut stack,
                &self.db.functors,
                &self.local_functors,
            );
        }
        // forwarding: the new address of cell `a` is the number of live
        // cells below it (`before[w]` counts those of the words below `w`)
        let mut before = Vec::with_capacity(words);
        let mut total = 0u32;
        for &w in &marks {
            before.push(total);
            total += w.count_ones();
        }
        let fwd = |a: u32| -> u32 {
            let (w, b) = ((a / 64) as usize, a % 64);
            before[w] + (marks[w] & ((1u64 << b) - 1)).count_ones()
        };
        let move_cell = |c: Cell| -> Cell {
            match c {
                Cell::Ref(a) => Cell::Ref(fwd(a)),
                Cell::Str(p) => Cell::Str(fwd(p)),
                Cell::Lis(p) => Cell::Lis(fwd(p)),
                other => other,
            }
        };
        let mut to = 0usize;
        for (w, &bits) in marks.iter().enumerate() {
            let mut bits = bits;
            while bits != 0 {
                let a = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                self.heap[to] = move_cell(self.heap[a]);
                to += 1;
            }
        }
        self.heap.truncate(to);
        for c in self
            .envs
            .iter_mut()
            .chain(&mut self.args)
            .chain(&mut self.argstack)
        {
            *c = move_cell(*c);
        }
        for f in &mut self.conts {
            match &mut f.kind {
                FK::Goal(c) | FK::Collect(c) => *c = move_cell(*c),
                _ => {}
            }
        }
        // trail entries of live cells, and each choicepoint's trail length
        // as the number of entries kept below it
        let mut kept = 0usize;
        let mut ci = 0usize;
        for j in 0..self.trail.len() {
            while ci < self.cps.len() && self.cps[ci].trail as usize <= j {
                self.cps[ci].trail = kept as u32;
                ci += 1;
            }
            let a = self.trail[j];
            if marks[(a / 64) as usize] & (1u64 << (a % 64)) != 0 {
                self.trail[kept] = fwd(a);
                kept += 1;
            }
        }
        for cp in &mut self.cps[ci..] {
            cp.trail = kept as u32;
        }
        self.trail.truncate(kept);
        for cp in &mut self.cps {
            cp.heap = fwd(cp.heap);
            match &mut cp.alt {
                Alt::Findall { result, mode, goal } => {
                    *result = move_cell(*result);
                    *goal = move_cell(*goal);
                    if let BagMode::ListTail(t) = mode {
                        *t = move_cell(*t);
                    }
                }
                Alt::Between { var, .. } => *var = fwd(*var),
                Alt::Cells { args, alts, .. } => {
                    for c in args.iter_mut().chain(alts.iter_mut().flatten()) {
                        *c = move_cell(*c);
                    }
                }
                Alt::Length { tail, n, .. } => {
                    *tail = fwd(*tail);
                    *n = move_cell(*n);
                }
                Alt::Catch {
                    catcher, recovery, ..
                } => {
                    *catcher = move_cell(*catcher);
                    *recovery = move_cell(*recovery);
                }
                Alt::Clauses { .. } | Alt::Resume(_) => {}
            }
        }
        self.hb = self.cps.last().map_or(0, |c| c.heap);
        self.gc_marks = marks;
        self.gcs += 1;
        // next time when the heap has doubled (at least GC_MIN), within the
        // limit while there is room
        let live = self.heap.len();
        let room = self.opts.max_cells.saturating_sub(live);
        self.gc_at = live + (live.max(GC_MIN)).min(room / 2).max(1 << 12);
    }

    /// Marks what cell value `c` points at and queues the newly marked
    /// cells whose contents are still to be looked at.
    #[inline]
    fn mark_value(
        heap: &[Cell],
        c: Cell,
        marks: &mut [u64],
        stack: &mut Vec<u32>,
        functors: &[(Symbol, u32)],
        local: &[(Symbol, u32)],
    ) {
        let mut mark = |a: u32, stack: &mut Vec<u32>| {
            let (w, b) = ((a / 64) as usize, 1u64 << (a % 64));
            if (a as usize) < heap.len() && marks[w] & b == 0 {
                marks[w] |= b;
                stack.push(a);
            }
        };
        match c {
            Cell::Ref(a) => mark(a, stack),
            Cell::Lis(p) => {
                mark(p, stack);
                mark(p + 1, stack);
            }
            Cell::Str(p) => {
                let Cell::Fun(f) = heap[p as usize] else {
                    return;
                };
                let n = match functors.get(f as usize) {
                    Some(&(_, n)) => n,
                    None => local
                        .get(f as usize - functors.len())
                        .map_or(0, |&(_, n)| n),
                };
                for i in 0..=n {
                    mark(p + i, stack);
                }
            }
            _ => {}
        }
    }

    // ----- the main loop ---------------------------------------------------

    /// Runs until an answer (`Ok(true)`) or until no alternatives are left.
    /// Catchable errors unwind to an active `catch/3`.
    pub fn run(&mut self) -> Result<bool> {
        loop {
            match self.run_inner() {
                Err(e) => {
                    if !self.cps.iter().any(|c| matches!(c.alt, Alt::Catch { .. })) {
                        return Err(e);
                    }
                    self.body = None;
                    let Some(ball) = self.error_ball(&e) else {
                        return Err(e);
                    };
                    match self.throw(ball) {
                        Ok(()) => continue,
                        Err(EngineError::Uncaught { .. }) => return Err(e),
                        Err(other) => return Err(other),
                    }
                }
                ok => return ok,
            }
        }
    }

    fn run_inner(&mut self) -> Result<bool> {
        loop {
            if self.heap.len() >= self.gc_at || self.interrupt.get().is_some() {
                self.safe_point()?;
            }
            if self.failing {
                self.failing = false;
                self.body = None;
                if !self.backtrack()? {
                    return Ok(false);
                }
            }
            if let Some((s, env, cutb, next)) = self.body.take() {
                let goals = &self.db.seqs[s as usize];
                let g = goals[0];
                let after = if goals.len() == 1 {
                    next
                } else {
                    self.push_frame(Frame {
                        kind: FK::Seq(s, 1),
                        env,
                        cutb,
                        next,
                    })
                };
                self.exec(g, env, cutb, after)?;
                continue;
            }
            let fi = self.k;
            let fr = self.conts[fi as usize];
            match fr.kind {
                FK::Done => return Ok(true),
                FK::Seq(s, pc) => {
                    let goals = &self.db.seqs[s as usize];
                    let g = goals[pc as usize];
                    let after = if pc as usize + 1 == goals.len() {
                        self.release(fi);
                        fr.next
                    } else if fi as usize + 1 == self.conts.len() && fi >= self.floor() {
                        self.conts[fi as usize].kind = FK::Seq(s, pc + 1);
                        fi
                    } else {
                        self.push_frame(Frame {
                            kind: FK::Seq(s, pc + 1),
                            ..fr
                        })
                    };
                    self.exec(g, fr.env, fr.cutb, after)?;
                }
                FK::Goal(c) => {
                    self.release(fi);
                    self.call_term(c, fr.cutb, fr.next)?;
                }
                FK::IteCut(b) => {
                    self.release(fi);
                    self.cut(b);
                    self.k = fr.next;
                }
                FK::NotCut(b) => {
                    self.cut(b);
                    self.failing = true;
                }
                FK::Collect(t) => {
                    self.collect(t)?;
                    self.failing = true;
                }
                FK::PopCatch(idx) => {
                    // The catch goal succeeded: its catch choicepoint stays
                    // (so that errors on backtracking into the goal are
                    // caught) unless the goal left no choicepoints of its own.
                    self.release(fi);
                    if self.cps.len() == idx as usize + 1
                        && matches!(self.cps[idx as usize].alt, Alt::Catch { .. })
                    {
                        self.pop_cp();
                    }
                    self.k = fr.next;
                }
            }
        }
    }

    #[inline(always)]
    fn exec(&mut self, g: Goal, env: u32, cutb: u32, after: u32) -> Result<()> {
        match g {
            Goal::Call(f, at) => {
                let arity = self.db.functors[f as usize].1;
                self.build_args(at, arity, env);
                self.call_pred(f, after)
            }
            Goal::CallLast(f, at) => {
                let arity = self.db.functors[f as usize].1;
                self.build_args(at, arity, env);
                // No frame refers to this environment any more; unless a
                // choicepoint may come back to it, its slots are free.
                // (`eb` is the environment height of the newest choicepoint)
                if self.eb <= env {
                    self.envs.truncate(env as usize);
                }
                self.call_pred(f, after)
            }
            Goal::Cut => {
                self.cut(cutb);
                self.k = after;
                Ok(())
            }
            Goal::True => {
                self.k = after;
                Ok(())
            }
            Goal::Fail => {
                self.failing = true;
                Ok(())
            }
            Goal::Disj(a, b) => {
                let e = self.push_frame(Frame {
                    kind: FK::Seq(b, 0),
                    env,
                    cutb,
                    next: after,
                });
                self.push_cp(Alt::Resume(e), after);
                self.k = self.push_frame(Frame {
                    kind: FK::Seq(a, 0),
                    env,
                    cutb,
                    next: after,
                });
                Ok(())
            }
            Goal::Ite(c, t, e) => {
                let ef = self.push_frame(Frame {
                    kind: FK::Seq(e, 0),
                    env,
                    cutb,
                    next: after,
                });
                let b = self.cps.len() as u32;
                self.push_cp(Alt::Resume(ef), after);
                let tf = self.push_frame(Frame {
                    kind: FK::Seq(t, 0),
                    env,
                    cutb,
                    next: after,
                });
                let ic = self.push_frame(Frame {
                    kind: FK::IteCut(b),
                    env,
                    cutb,
                    next: tf,
                });
                self.k = self.push_frame(Frame {
                    kind: FK::Seq(c, 0),
                    env,
                    cutb: b + 1,
                    next: ic,
                });
                Ok(())
            }
            Goal::Not(s) => {
                let b = self.cps.len() as u32;
                self.push_cp(Alt::Resume(after), after);
                let nc = self.push_frame(Frame {
                    kind: FK::NotCut(b),
                    env,
                    cutb,
                    next: after,
                });
                self.k = self.push_frame(Frame {
                    kind: FK::Seq(s, 0),
                    env,
                    cutb: b + 1,
                    next: nc,
                });
                Ok(())
            }
            Goal::CallT(t) => {
                let c = self.build(t, env);
                let b = self.cps.len() as u32;
                self.call_term(c, b, after)
            }
        }
    }

    #[inline]
    fn count_step(&mut self) -> Result<()> {
        self.steps += 1;
        if self.steps >= self.step_mark {
            return self.step_slow();
        }
        Ok(())
    }

    /// The step count at which [`Machine::count_step`] next looks at the
    /// limits: past the step limit, or every 4096 steps for the others.
    fn next_step_mark(&self) -> u64 {
        let tick = (self.steps | 0xfff).saturating_add(1);
        match self.opts.max_steps {
            Some(max) => tick.min(max.saturating_add(1)),
            None => tick,
        }
    }

    #[cold]
    #[inline(never)]
    fn step_slow(&mut self) -> Result<()> {
        if let Some(max) = self.opts.max_steps
            && self.steps.saturating_add(self.work.get() / WORK_PER_STEP) > max
        {
            return Err(EngineError::StepLimit { limit: max });
        }
        if self.steps & 0xfff == 0 {
            self.check_resources()?;
        }
        self.step_mark = self.next_step_mark();
        Ok(())
    }

    pub fn check_resources(&self) -> Result<()> {
        if self.interrupted() {
            return Err(EngineError::Interrupted);
        }
        if let Some(t) = self.opts.timeout
            && self.start.elapsed() > t
        {
            return Err(EngineError::TimeLimit {
                millis: t.as_millis() as u64,
            });
        }
        if self.cells_used() > self.opts.max_cells {
            return Err(self.limit_error(Limit::Memory));
        }
        Ok(())
    }

    /// True when a choicepoint other than a `catch/3` marker is left: the
    /// query may have another answer (backtracking into it may still fail).
    pub fn has_alternatives(&self) -> bool {
        self.cps.iter().any(|c| !matches!(c.alt, Alt::Catch { .. }))
    }

    /// True when `Options::interrupt` is set.
    fn interrupted(&self) -> bool {
        self.opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// The memory the query holds, in cells: its heap, environments,
    /// trails, frames, choicepoints, saved arguments, `findall` bags and
    /// output (each counted at its size in 16-byte cells).
    pub fn cells_used(&self) -> usize {
        let bags: usize = self
            .bags
            .iter()
            .map(|b| b.cells.len() + b.starts.len() / 4)
            .sum();
        self.heap.len()
            + self.envs.len()
            + (self.trail.len() + self.etrail.len()) / 4
            + self.conts.len() * 3
            + self.cps.len() * 6
            + self.argstack.len()
            + bags
            + self.out.len() / 16
    }

    /// Fails with the memory limit's error unless `extra` more cells fit.
    pub fn reserve(&self, extra: usize) -> Result<()> {
        if self.cells_used().saturating_add(extra) > self.opts.max_cells {
            return Err(self.limit_error(Limit::Memory));
        }
        Ok(())
    }

    /// The error of a limit.
    pub fn limit_error(&self, l: Limit) -> EngineError {
        match l {
            Limit::Steps => EngineError::StepLimit {
                limit: self.opts.max_steps.unwrap_or(u64::MAX),
            },
            Limit::Time => EngineError::TimeLimit {
                millis: self.opts.timeout.map_or(0, |t| t.as_millis() as u64),
            },
            Limit::Memory => EngineError::MemoryLimit {
                cells: self.opts.max_cells,
            },
            Limit::Interrupt => EngineError::Interrupted,
        }
    }

    /// Called by a walker every [`WALK_TICK`] cells (`n` visited since the
    /// last call, `extra` cells of its own work space): true when a limit
    /// is reached, which is then recorded in `interrupt` for the built-in
    /// or the main loop to raise. The walker gives up with a neutral result.
    #[cold]
    #[inline(never)]
    pub fn walk_poll(&self, n: u32, extra: usize) -> bool {
        if self.interrupt.get().is_some() {
            return true;
        }
        let w = self.work.get() + u64::from(n);
        self.work.set(w);
        let hit = if self.interrupted() {
            Some(Limit::Interrupt)
        } else if self
            .opts
            .max_steps
            .is_some_and(|m| self.steps.saturating_add(w / WORK_PER_STEP) > m)
        {
            Some(Limit::Steps)
        } else if self.opts.timeout.is_some_and(|t| self.start.elapsed() > t) {
            Some(Limit::Time)
        } else if self.cells_used().saturating_add(extra) > self.opts.max_cells {
            Some(Limit::Memory)
        } else {
            None
        };
        self.interrupt.set(hit);
        hit.is_some()
    }

    /// The limit a walker ran into, as an error (clearing it).
    pub fn take_interrupt(&self) -> Option<EngineError> {
        self.interrupt.take().map(|l| self.limit_error(l))
    }

    /// Where the main loop stops between goals when the heap reached
    /// `gc_at` or a walker ran into a limit: raises the limit, or collects
    /// garbage.
    #[cold]
    #[inline(never)]
    fn safe_point(&mut self) -> Result<()> {
        if let Some(e) = self.take_interrupt() {
            return Err(e);
        }
        if self.heap.len() >= self.gc_at {
            // between goals the argument registers are spent (head
            // unification has used them; saved ones are in `argstack`)
            self.args.clear();
            self.collect_garbage();
            self.check_resources()?;
        }
        Ok(())
    }

    /// Calls predicate `f` with `self.args`; continues at `after`.
    #[inline(always)]
    pub fn call_pred(&mut self, f: u32, after: u32) -> Result<()> {
        self.count_step()?;
        let db = self.db;
        let Some(pred) = db.preds.get(f as usize) else {
            return self.call_undefined(f);
        };
        match pred.kind {
            PredKind::User => self.call_user(pred, f, after),
            PredKind::Builtin(b) => self.builtin(b, f, after),
            PredKind::Spatial(i) => self.call_spatial(i, f, after),
            PredKind::Undefined => self.call_undefined(f),
        }
    }

    /// A call of predicate `f`, which has no definition: fails under
    /// `Options::unknown_fails`, else an existence error.
    #[cold]
    #[inline(never)]
    fn call_undefined(&mut self, f: u32) -> Result<()> {
        if self.opts.unknown_fails {
            self.failing = true;
            Ok(())
        } else {
            let (n, a) = self.functor_of(f);
            Err(EngineError::UnknownProcedure {
                indicator: format!("{}/{a}", crate::write::quote_atom(self.atom_name(n))),
            })
        }
    }

    fn key(&self, c: Cell) -> Option<Key> {
        match self.deref(c) {
            Cell::Atom(a) => Some(Key::Atom(a)),
            Cell::Int(i) => Some(Key::Int(i)),
            Cell::Flt(x) => Some(Key::Flt(x.to_bits())),
            Cell::Str(p) => match self.heap[p as usize] {
                Cell::Fun(f) => Some(Key::Fun(f)),
                _ => None,
            },
            Cell::Lis(_) => Some(Key::Lis),
            _ => None,
        }
    }

    /// Calls user predicate `pred` (functor `f`) with `self.args`: selects
    /// its clauses by the first argument and tries the first (leaving a
    /// choicepoint for the others).
    ///
    /// A clause whose body is one last call of a user predicate (`app/3`'s
    /// second clause) makes that call here, in a loop, instead of going back
    /// to the main loop with the body in the goal register: the same steps
    /// in the same order (its arguments built, the environment freed, the
    /// inference counted), less the round trip. The main loop's safe point
    /// comes first: when the heap has reached the collector's threshold or a
    /// walker ran into a limit, the body is left in the goal register.
    fn call_user(&mut self, mut pred: &'d Pred, mut f: u32, after: u32) -> Result<()> {
        let db = self.db;
        loop {
            // (writing the dereferenced first argument back, to spare the
            // head its walk, made nrev slower: the head then loads as one
            // 16-byte value what was just stored as two scalars, see BENCH.md)
            let lid = match self.args.first() {
                None => 0,
                Some(&a) => match self.deref(a) {
                    Cell::Lis(_) => pred.index.lis,
                    Cell::Ref(_) => 0,
                    c => pred.index.select(self.key(c)),
                },
            };
            let list = &pred.index.lists[lid as usize];
            let cutb = self.cps.len() as u32;
            match list.len() {
                0 => {
                    self.failing = true;
                    return Ok(());
                }
                1 => {}
                _ => {
                    let off = self.argstack.len() as u32;
                    self.argstack.extend_from_slice(&self.args);
                    self.push_cp(
                        Alt::Clauses {
                            pred: f,
                            list: lid,
                            pos: 1,
                            args: off,
                        },
                        after,
                    );
                }
            }
            if !self.try_clause(&pred.clauses[list[0] as usize], cutb, after) {
                self.failing = true;
                return Ok(());
            }
            // a body of one last call of a user predicate: make it here
            let Some((s, env, _, next)) = self.body else {
                return Ok(());
            };
            let (g, at) = match db.seqs[s as usize][..] {
                [Goal::CallLast(g, at)] => (g, at),
                _ => return Ok(()),
            };
            let Some(p) = db.preds.get(g as usize) else {
                return Ok(());
            };
            if p.kind != PredKind::User
                || self.heap.len() >= self.gc_at
                || self.interrupt.get().is_some()
            {
                return Ok(());
            }
            self.body = None;
            let arity = db.functors[g as usize].1;
            self.build_args(at, arity, env);
            if self.eb <= env {
                self.envs.truncate(env as usize);
            }
            self.count_step()?;
            debug_assert_eq!(next, after);
            pred = p;
            f = g;
        }
    }

    #[inline(always)]
    fn try_clause(&mut self, c: &'d CompiledClause, cutb: u32, after: u32) -> bool {
        let db = self.db;
        let env = self.envs.len() as u32;
        let slots = (env + c.nvars) as usize;
        if c.firsts == 0 {
            self.envs.resize(slots, Cell::Unset);
        }
        let n = self.args.len();
        let head = &db.code[c.head as usize..c.head as usize + n];
        for (i, &node) in head.iter().enumerate() {
            let t = c.head + i as u32;
            // The first four arms repeat `head_simple` on purpose: matched
            // here, ahead of the list and structure arms, nrev runs ~15%
            // faster (0.62x against 0.53x SWI when they are left to the
            // fallback), though `head_simple` is inlined either way.
            //
            // Each arm reads the argument register itself, by its parts
            // where it can: `build_args` has just written it as two scalars,
            // and loading it whole (one 16-byte load) would stall on store
            // forwarding (see BENCH.md).
            let ok = match node {
                T::Void => true,
                T::First(v) => {
                    debug_assert_eq!(self.envs.len(), (env + v) as usize);
                    match self.args[i] {
                        Cell::Ref(x) => self.envs.push(Cell::Ref(x)),
                        Cell::Lis(x) => self.envs.push(Cell::Lis(x)),
                        Cell::Str(x) => self.envs.push(Cell::Str(x)),
                        Cell::Atom(x) => self.envs.push(Cell::Atom(x)),
                        Cell::Int(x) => self.envs.push(Cell::Int(x)),
                        other => self.envs.push(other),
                    }
                    true
                }
                T::Var(v) => {
                    let a = self.args[i];
                    let e = (env + v) as usize;
                    let old = self.envs[e];
                    if matches!(old, Cell::Unset) {
                        self.set_env(e, a);
                        true
                    } else {
                        self.unify(old, a)
                    }
                }
                T::Atom(s) => match self.deref(self.args[i]) {
                    Cell::Atom(b) => s == b,
                    Cell::Ref(r) => {
                        self.bind(r, Cell::Atom(s));
                        true
                    }
                    _ => false,
                },
                T::Lis(at) if c.flat & (1 << (i & 63)) != 0 && i < 64 => {
                    match db.code[at as usize..at as usize + 2] {
                        [ht, tt] => self.head_flat_list(ht, tt, self.args[i], env),
                        _ => false,
                    }
                }
                T::Str(f, at) if c.flat & (1 << (i & 63)) != 0 && i < 64 => {
                    let n = db.functors[f as usize].1;
                    self.head_flat_struct(f, at, n, self.args[i], env)
                }
                other => self.head_arg(other, t, self.args[i], env),
            };
            if !ok {
                return false;
            }
        }
        if c.firsts != 0 {
            // the slots the head did not push: those of the body's variables
            self.envs.resize(slots, Cell::Unset);
        }
        match c.body {
            Some(b) => self.body = Some((b, env, cutb, after)),
            None => self.k = after,
        }
        true
    }

    /// Unifies head argument `node` (code node `t`) with cell `a`: the
    /// arguments [`Machine::try_clause`] does not match itself (deeper
    /// compounds, numbers, strings). Out of line, so that the common arms
    /// keep their registers.
    #[inline(never)]
    fn head_arg(&mut self, node: T, t: u32, a: Cell, env: u32) -> bool {
        match node {
            T::Lis(at) => self.head_list(t, at, a, env),
            T::Str(f, at) => self.head_struct(t, f, at, a, env),
            other => self.head_simple(other, a, env).unwrap_or(false),
        }
    }

    /// Backtracks to the newest choicepoint that yields an alternative;
    /// `Ok(false)` when none is left.
    fn backtrack(&mut self) -> Result<bool> {
        loop {
            let Some(top) = self.cps.len().checked_sub(1) else {
                return Ok(false);
            };
            self.restore(top);
            let k = self.cps[top].k;
            match self.cps[top].alt.clone() {
                Alt::Clauses {
                    pred,
                    list,
                    pos,
                    args,
                } => {
                    let db = self.db;
                    let l = &db.preds[pred as usize].index.lists[list as usize];
                    let ci = l[pos as usize];
                    let arity = db.functors[pred as usize].1 as usize;
                    self.args.clear();
                    let a = args as usize;
                    self.args.extend_from_slice(&self.argstack[a..a + arity]);
                    let cutb = top as u32;
                    if pos as usize + 1 == l.len() {
                        self.pop_cp();
                    } else if let Alt::Clauses { pos: p, .. } = &mut self.cps[top].alt {
                        *p += 1;
                    }
                    let clause = &db.preds[pred as usize].clauses[ci as usize];
                    if self.try_clause(clause, cutb, k) {
                        return Ok(true);
                    }
                }
                Alt::Resume(frame) => {
                    self.pop_cp();
                    self.k = frame;
                    return Ok(true);
                }
                Alt::Findall { result, mode, goal } => {
                    self.pop_cp();
                    if self.finish_bag(result, mode, goal)? {
                        self.k = k;
                        return Ok(true);
                    }
                }
                Alt::Between { var, next, hi } => {
                    self.count_step()?;
                    if hi == Some(next) {
                        self.pop_cp();
                    } else if let Alt::Between { next: n, .. } = &mut self.cps[top].alt {
                        *n = n.saturating_add(1);
                    }
                    self.bind(var, Cell::Int(next));
                    self.k = k;
                    return Ok(true);
                }
                Alt::Cells { args, alts, pos } => {
                    self.count_step()?;
                    if pos + 1 == alts.len() {
                        self.pop_cp();
                    } else if let Alt::Cells { pos: p, .. } = &mut self.cps[top].alt {
                        *p += 1;
                    }
                    let mut ok = true;
                    for (a, b) in args.iter().zip(&alts[pos]) {
                        if !self.unify(*a, *b) {
                            ok = false;
                            break;
                        }
                    }
                    if ok {
                        self.k = k;
                        return Ok(true);
                    }
                }
                Alt::Length {
                    tail,
                    n,
                    prefix,
                    extra,
                } => {
                    self.count_step()?;
                    if let Alt::Length { extra: e, .. } = &mut self.cps[top].alt {
                        *e += 1;
                    }
                    let list = self.fresh_list(extra as usize)?;
                    self.bind(tail, list);
                    if self.unify(n, Cell::Int(prefix + extra)) {
                        self.k = k;
                        return Ok(true);
                    }
                }
                Alt::Catch { .. } => {
                    self.pop_cp();
                }
            }
        }
    }

    /// A list of `n` fresh variables (the memory limit's error when it
    /// does not fit).
    pub fn fresh_list(&mut self, n: usize) -> Result<Cell> {
        self.reserve(n.saturating_mul(2))?;
        let mut tail = Cell::Atom(self.db.atoms.nil);
        for _ in 0..n {
            let p = self.heap.len() as u32;
            self.heap.push(Cell::Ref(p));
            self.heap.push(tail);
            tail = Cell::Lis(p);
        }
        Ok(tail)
    }

    /// Runs a goal term from the heap with barrier `cutb`, then `after`.
    pub fn call_term(&mut self, goal: Cell, cutb: u32, after: u32) -> Result<()> {
        let a = self.db.atoms;
        let mut goal = self.deref(goal);
        let mut next = after;
        let mut cutb = cutb;
        loop {
            match goal {
                Cell::Ref(_) => {
                    return Err(EngineError::instantiation().in_goal(|| "call(_)".into()));
                }
                Cell::Atom(s) => {
                    if s == a.cut {
                        self.cut(cutb);
                        self.k = next;
                        return Ok(());
                    }
                    if s == a.true_ {
                        self.k = next;
                        return Ok(());
                    }
                    if s == a.fail || s == a.false_ {
                        self.failing = true;
                        return Ok(());
                    }
                    let f = self.functor_id(s, 0);
                    self.args.clear();
                    return self.call_pred(f, next);
                }
                Cell::Str(p) => {
                    let Cell::Fun(f) = self.heap[p as usize] else {
                        return Err(self
                            .type_error("callable", goal)
                            .in_goal(|| "call/1".into()));
                    };
                    let (name, n) = self.functor_of(f);
                    let arg = |m: &Self, i: u32| m.heap[(p + i) as usize];
                    if n == 2 && name == a.comma {
                        next = self.push_frame(Frame {
                            kind: FK::Goal(arg(self, 2)),
                            env: 0,
                            cutb,
                            next,
                        });
                        goal = self.deref(arg(self, 1));
                        continue;
                    }
                    if n == 2 && name == a.semicolon {
                        let left = self.deref(arg(self, 1));
                        if let Some((c, t)) = self.as_binary(left, a.arrow) {
                            let ef = self.push_frame(Frame {
                                kind: FK::Goal(arg(self, 2)),
                                env: 0,
                                cutb,
                                next,
                            });
                            let b = self.cps.len() as u32;
                            self.push_cp(Alt::Resume(ef), next);
                            let tf = self.push_frame(Frame {
                                kind: FK::Goal(t),
                                env: 0,
                                cutb,
                                next,
                            });
                            next = self.push_frame(Frame {
                                kind: FK::IteCut(b),
                                env: 0,
                                cutb,
                                next: tf,
                            });
                            cutb = b + 1;
                            goal = self.deref(c);
                            continue;
                        }
                        let ef = self.push_frame(Frame {
                            kind: FK::Goal(arg(self, 2)),
                            env: 0,
                            cutb,
                            next,
                        });
                        self.push_cp(Alt::Resume(ef), next);
                        goal = left;
                        continue;
                    }
                    if n == 2 && name == a.arrow {
                        let b = self.cps.len() as u32;
                        // a choicepoint that just fails stands for the missing else
                        let ff = self.push_frame(Frame {
                            kind: FK::Goal(Cell::Atom(a.fail)),
                            env: 0,
                            cutb,
                            next,
                        });
                        self.push_cp(Alt::Resume(ff), next);
                        let tf = self.push_frame(Frame {
                            kind: FK::Goal(arg(self, 2)),
                            env: 0,
                            cutb,
                            next,
                        });
                        next = self.push_frame(Frame {
                            kind: FK::IteCut(b),
                            env: 0,
                            cutb,
                            next: tf,
                        });
                        cutb = b + 1;
                        goal = self.deref(arg(self, 1));
                        continue;
                    }
                    if n == 1 && name == a.not {
                        let b = self.cps.len() as u32;
                        self.push_cp(Alt::Resume(next), next);
                        next = self.push_frame(Frame {
                            kind: FK::NotCut(b),
                            env: 0,
                            cutb,
                            next,
                        });
                        cutb = b + 1;
                        goal = self.deref(arg(self, 1));
                        continue;
                    }
                    self.args.clear();
                    for i in 1..=n {
                        let c = self.heap[(p + i) as usize];
                        self.args.push(c);
                    }
                    return self.call_pred(f, next);
                }
                Cell::Lis(_) => {
                    // `[H|T]` as a goal: a list, which SWI would consult
                    return Err(self
                        .type_error("callable", goal)
                        .in_goal(|| "call/1".into()));
                }
                _ => {
                    return Err(self
                        .type_error("callable", goal)
                        .in_goal(|| "call/1".into()));
                }
            }
        }
    }

    pub fn as_binary(&self, c: Cell, name: Symbol) -> Option<(Cell, Cell)> {
        if let Cell::Str(p) = self.deref(c)
            && let Cell::Fun(f) = self.heap[p as usize]
            && self.functor_of(f) == (name, 2)
        {
            return Some((self.heap[p as usize + 1], self.heap[p as usize + 2]));
        }
        None
    }

    // ----- findall ---------------------------------------------------------

    /// Starts collecting instances of `template` for each solution of `goal`.
    pub fn start_bag(
        &mut self,
        template: Cell,
        goal: Cell,
        result: Cell,
        mode: BagMode,
        after: u32,
    ) -> Result<()> {
        self.bags.push(Bag::default());
        self.push_cp(Alt::Findall { result, mode, goal }, after);
        let b = self.cps.len() as u32;
        let col = self.push_frame(Frame {
            kind: FK::Collect(template),
            env: 0,
            cutb: b,
            next: DONE,
        });
        self.call_term(goal, b, col)
    }

    fn collect(&mut self, t: Cell) -> Result<()> {
        let mut bag = self.bags.pop().unwrap_or_default();
        bag.starts.push(bag.cells.len() as u32);
        self.copy_out(t, &mut bag.cells);
        self.bags.push(bag);
        if let Some(e) = self.take_interrupt() {
            return Err(e);
        }
        self.reserve(0)
    }

    fn finish_bag(&mut self, result: Cell, mode: BagMode, goal: Cell) -> Result<bool> {
        // the answers come onto the heap and, as a list, take two cells more each
        let need = self.bags.last().map_or(0, |b| b.starts.len() * 2);
        self.reserve(need)?;
        let bag = self.bags.pop().unwrap_or_default();
        let mut items = Vec::with_capacity(bag.starts.len());
        for (i, &s) in bag.starts.iter().enumerate() {
            let end = bag
                .starts
                .get(i + 1)
                .map_or(bag.cells.len(), |&e| e as usize);
            items.push(self.copy_in(&bag.cells[s as usize..end]));
        }
        let value = match mode {
            BagMode::List => self.make_list(&items, Cell::Atom(self.db.atoms.nil)),
            BagMode::ListTail(t) => self.make_list(&items, t),
            BagMode::Count => Cell::Int(items.len() as i64),
            BagMode::Set => {
                let mut v = items;
                self.sort_cells(&mut v, true);
                self.make_list(&v, Cell::Atom(self.db.atoms.nil))
            }
            BagMode::Sum | BagMode::Max | BagMode::Min => {
                let in_goal = |m: &Self, e: EngineError| e.in_goal(|| m.show(goal));
                let mut acc: Option<crate::arith::Num> = None;
                for c in items {
                    let v = self.eval(c).map_err(|e| in_goal(self, e))?;
                    acc = Some(match (acc, mode) {
                        (None, _) => v,
                        (Some(a), BagMode::Sum) => {
                            crate::arith::add(a, v).map_err(|e| in_goal(self, e))?
                        }
                        (Some(a), BagMode::Max) => {
                            if crate::arith::cmp_num(v, a).is_gt() {
                                v
                            } else {
                                a
                            }
                        }
                        (Some(a), _) => {
                            if crate::arith::cmp_num(v, a).is_lt() {
                                v
                            } else {
                                a
                            }
                        }
                    });
                }
                match (acc, mode) {
                    (Some(n), _) => n.cell(),
                    (None, BagMode::Sum) => Cell::Int(0),
                    (None, _) => return Ok(false),
                }
            }
        };
        Ok(self.unify(result, value))
    }

    /// A proper list of `items` ending in `tail`.
    pub fn make_list(&mut self, items: &[Cell], tail: Cell) -> Cell {
        let mut t = tail;
        for &c in items.iter().rev() {
            let p = self.heap.len() as u32;
            self.heap.push(c);
            self.heap.push(t);
            t = Cell::Lis(p);
        }
        t
    }

    /// Copies a term out of the heap into `out` (addresses relative to the
    /// start of `out`'s block); unbound variables become fresh ones. A long
    /// copy looks once whether the term is cyclic; if it is, the copy
    /// starts again sharing each compound's copy, so that a cyclic term is
    /// copied as the same cyclic term.
    pub fn copy_out(&self, t: Cell, out: &mut Vec<Cell>) {
        let base = out.len();
        if !self.copy_walk(t, out, false) {
            out.truncate(base);
            self.copy_walk(t, out, true);
        }
    }

    /// [`Machine::copy_out`]'s walk: false when, not `sharing`, the term
    /// turned out to be cyclic.
    fn copy_walk(&self, t: Cell, out: &mut Vec<Cell>, sharing: bool) -> bool {
        let base = out.len() as u32;
        let mut map: crate::db::FxMap<u32, u32> = Default::default();
        // compound address → its copy's cell
        let mut shared: Option<crate::db::FxMap<u32, Cell>> = sharing.then(Default::default);
        let mut checked = false;
        out.push(Cell::Unset);
        let mut work = vec![(t, base)];
        let mut tick = 0u32;
        while let Some((c, slot)) = work.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                if !sharing && !checked {
                    checked = true;
                    if self.is_cyclic(t) {
                        return false;
                    }
                }
                if self.walk_poll(WALK_TICK, out.len() + work.len()) {
                    // a cyclic term (made without the occurs check) or one
                    // too big: the limit is raised by the caller
                    out[slot as usize] = Cell::Atom(self.db.atoms.nil);
                    for (_, s) in work.drain(..) {
                        out[s as usize] = Cell::Atom(self.db.atoms.nil);
                    }
                    break;
                }
            }
            let c = self.deref(c);
            if let (Cell::Str(p) | Cell::Lis(p), Some(sh)) = (c, &shared)
                && let Some(&copy) = sh.get(&p)
            {
                out[slot as usize] = copy;
                continue;
            }
            let v = match c {
                Cell::Ref(a) => {
                    let r = *map.entry(a).or_insert(slot - base);
                    Cell::Ref(r)
                }
                Cell::Str(p) => {
                    let Cell::Fun(f) = self.heap[p as usize] else {
                        continue;
                    };
                    let n = self.functor_of(f).1;
                    let q = out.len() as u32;
                    out.push(Cell::Fun(f));
                    for i in 1..=n {
                        out.push(Cell::Unset);
                        work.push((self.heap[(p + i) as usize], q + i));
                    }
                    Cell::Str(q - base)
                }
                Cell::Lis(p) => {
                    let q = out.len() as u32;
                    out.push(Cell::Unset);
                    out.push(Cell::Unset);
                    work.push((self.heap[p as usize + 1], q + 1));
                    work.push((self.heap[p as usize], q));
                    Cell::Lis(q - base)
                }
                other => other,
            };
            if let (Cell::Str(p) | Cell::Lis(p), Some(sh)) = (c, &mut shared) {
                sh.insert(p, v);
            }
            out[slot as usize] = v;
        }
        true
    }

    /// Copies a block made by [`Machine::copy_out`] onto the heap.
    pub fn copy_in(&mut self, block: &[Cell]) -> Cell {
        let base = self.heap.len() as u32;
        for &c in block {
            let moved = match c {
                Cell::Ref(a) => Cell::Ref(a + base),
                Cell::Str(p) => Cell::Str(p + base),
                Cell::Lis(p) => Cell::Lis(p + base),
                other => other,
            };
            self.heap.push(moved);
        }
        // a variable's first occurrence points at itself (relative index of its slot)
        self.heap[base as usize]
    }

    /// A fresh copy of `t` on the heap.
    pub fn copy_term(&mut self, t: Cell) -> Cell {
        let mut block = Vec::new();
        self.copy_out(t, &mut block);
        self.copy_in(&block)
    }

    // ----- answers ---------------------------------------------------------

    /// Copies a heap term into an owned [`Value`] as `write/1` writes it;
    /// `vars` numbers unbound variables across the terms of one answer. A
    /// cyclic term comes out as SWI-Prolog's finite form of it,
    /// `@(Template, [S_1 = Value, …])`, its `S_<k>` as variables numbered
    /// from the second result on (see [`Machine::cycle_heads`]).
    pub fn extract(&self, t: Cell, vars: &mut crate::db::FxMap<u32, u32>) -> (Value, u32) {
        if let Some(v) = self.extract_walk(t, vars, None) {
            return (v, u32::MAX);
        }
        vars.clear();
        let heads = self.cycle_heads(t, &Default::default());
        // the `S_<k>` are numbered after the term's variables, once known
        const S: u32 = u32::MAX / 2;
        let leaves: Leaves = heads
            .iter()
            .enumerate()
            .map(|(k, &h)| (address(h), Leaf::Var(S + k as u32)))
            .collect();
        let template = self.extract_leaves(t, false, &leaves, vars);
        let substs: Vec<Value> = heads
            .iter()
            .map(|&h| self.extract_leaves(h, true, &leaves, vars))
            .collect();
        // @(Template, [S_1 = V_1, …])
        let a = &self.db.atoms;
        let base = vars.len() as u32;
        let mut out = Value {
            nodes: vec![
                Node::Compound {
                    name: a.at,
                    first: 1,
                    arity: 2,
                },
                Node::Int(0),
                Node::Int(0),
            ],
        };
        graft(&mut out, 1, template);
        let mut slot = 2;
        for (k, v) in substs.into_iter().enumerate() {
            let first = out.nodes.len();
            out.nodes[slot] = Node::Compound {
                name: a.dot,
                first: first as u32,
                arity: 2,
            };
            out.nodes
                .extend([Node::Int(0), Node::Int(0), Node::Var(S + k as u32)]);
            out.nodes.push(Node::Int(0));
            out.nodes[first] = Node::Compound {
                name: a.eq,
                first: first as u32 + 2,
                arity: 2,
            };
            graft(&mut out, first + 3, v);
            slot = first + 1;
        }
        out.nodes[slot] = Node::Atom(a.nil);
        for n in &mut out.nodes {
            if let Node::Var(x) = n
                && *x >= S
            {
                *x = *x - S + base;
            }
        }
        (out, base)
    }

    /// The values of an answer's bindings (`(name, cell)`, in order) as
    /// SWI-Prolog 9's top level writes them, each with its `% where`
    /// substitutions. An acyclic answer is copied as it is. In a cyclic
    /// one, the bindings with `==` values are joined (the group's value
    /// is its last variable's, as SWI's `join_same_bindings` keeps it), and
    /// each group's value is factorized ([`Machine::cycle_heads`]): when
    /// the only compound to name is the value itself, it is named after
    /// the group's last variable (`X = f(X)`); otherwise each compound to
    /// name is `_S1`, `_S2`, … (names of query variables skipped) and its
    /// value a `% where` substitution. A compound named so is written by
    /// its name wherever a later binding meets it below its root
    /// (`X = f(Y), Y = g(X)` answers `X = f(g(X)), Y = g(X)`). Names are
    /// `'$VAR'(Name)` terms, which every writer of answers writes as the
    /// bare name; they are interned here.
    pub(crate) fn extract_answer(&mut self, named: &[(&str, Cell)]) -> Vec<(Value, Substs)> {
        let mut vars = Default::default();
        let mut out = Vec::with_capacity(named.len());
        for &(_, c) in named {
            match self.extract_walk(c, &mut vars, None) {
                Some(v) => out.push((v, Vec::new())),
                None => break,
            }
        }
        if out.len() == named.len() {
            return out;
        }
        vars.clear();
        // SWI's join_same_bindings: each binding with the later ones `==` to it
        let mut group_of = vec![usize::MAX; named.len()];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for i in 0..named.len() {
            if group_of[i] != usize::MAX {
                continue;
            }
            let mut members = vec![i];
            group_of[i] = groups.len();
            for j in i + 1..named.len() {
                if group_of[j] == usize::MAX
                    && self.compare(named[i].1, named[j].1) == std::cmp::Ordering::Equal
                {
                    group_of[j] = groups.len();
                    members.push(j);
                }
            }
            groups.push(members);
        }
        let mut named_so_far: Leaves = Default::default();
        let mut next_s = 1usize;
        let mut values: Vec<Option<(Value, Substs)>> = vec![None; named.len()];
        for members in &groups {
            let Some(&last) = members.last() else {
                continue;
            };
            let (name, root) = named[last];
            let heads = self.cycle_heads(root, &named_so_far);
            let root_head = match self.deref(root) {
                Cell::Str(p) | Cell::Lis(p) => heads.len() == 1 && address(heads[0]) == p,
                _ => false,
            };
            let value = if root_head {
                // SWI's bind_query_vars: `X = f(X)`
                let s = self.intern(name);
                named_so_far.insert(address(heads[0]), Leaf::Named(s));
                (
                    self.extract_leaves(root, true, &named_so_far, &mut vars),
                    Vec::new(),
                )
            } else {
                let mut names = Vec::with_capacity(heads.len());
                for &h in &heads {
                    let s_name = loop {
                        let n = format!("_S{next_s}");
                        next_s += 1;
                        if named.iter().all(|&(q, _)| q != n) {
                            break n;
                        }
                    };
                    let s = self.intern(&s_name);
                    named_so_far.insert(address(h), Leaf::Named(s));
                    names.push(s_name);
                }
                // the root is written as its name only when it is one to name
                let expand = !matches!(self.deref(root), Cell::Str(p) | Cell::Lis(p)
                    if heads.iter().any(|&h| address(h) == p));
                let template = self.extract_leaves(root, expand, &named_so_far, &mut vars);
                let substs = names
                    .into_iter()
                    .zip(&heads)
                    .map(|(n, &h)| (n, self.extract_leaves(h, true, &named_so_far, &mut vars)))
                    .collect();
                (template, substs)
            };
            for &m in members {
                values[m] = Some(value.clone());
            }
        }
        values.into_iter().flatten().collect()
    }

    /// The compounds a finite form of the cyclic term `t` names, as
    /// SWI-Prolog's `'$factorize_term'/3` and its top level's
    /// `only_cycles` choose them: the compounds met twice in a depth-first,
    /// left-to-right walk from the root, in the order of their second
    /// meeting, less each one that lies on no cycle once those before it
    /// that are not named are written in full and the others (and those
    /// after it) are names. Compounds in `cut` (named already) are not gone
    /// into, below the root. Empty when the walk runs into a limit.
    pub(crate) fn cycle_heads(&self, t: Cell, cut: &Leaves) -> Vec<Cell> {
        /// A compound met twice: not decided yet, named, or written in full.
        #[derive(Clone, Copy, PartialEq)]
        enum Head {
            Pending,
            Named,
            Full,
        }
        let mut seen: crate::db::FxSet<u32> = Default::default();
        let mut state: crate::db::FxMap<u32, Head> = Default::default();
        let mut shared: Vec<Cell> = Vec::new();
        let mut work = vec![t];
        let mut root = true;
        let mut tick = 0u32;
        while let Some(c) = work.pop() {
            let at_root = std::mem::replace(&mut root, false);
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                if self.walk_poll(WALK_TICK, seen.len() + work.len()) {
                    return Vec::new();
                }
            }
            let c = self.deref(c);
            let (Cell::Str(p) | Cell::Lis(p)) = c else {
                continue;
            };
            if !at_root && cut.contains_key(&p) {
                continue;
            }
            if !seen.insert(p) {
                if let std::collections::hash_map::Entry::Vacant(e) = state.entry(p) {
                    e.insert(Head::Pending);
                    shared.push(c);
                }
                continue;
            }
            let (_, n, first) = self.compound_parts(c);
            for i in (0..n).rev() {
                work.push(self.heap[(first + i) as usize]);
            }
        }
        // only_cycles: is the compound reachable from itself?
        let mut named = Vec::new();
        let mut visited: crate::db::FxSet<u32> = Default::default();
        for &h in &shared {
            let hp = address(h);
            visited.clear();
            work.clear();
            let (_, n, first) = self.compound_parts(h);
            work.extend((0..n).map(|i| self.heap[(first + i) as usize]));
            let mut cycle = false;
            while let Some(c) = work.pop() {
                tick += 1;
                if tick == WALK_TICK {
                    tick = 0;
                    if self.walk_poll(WALK_TICK, seen.len() + visited.len() + work.len()) {
                        return Vec::new();
                    }
                }
                let c = self.deref(c);
                let (Cell::Str(p) | Cell::Lis(p)) = c else {
                    continue;
                };
                if p == hp {
                    cycle = true;
                    break;
                }
                if cut.contains_key(&p)
                    || matches!(state.get(&p), Some(Head::Pending | Head::Named))
                    || !visited.insert(p)
                {
                    continue;
                }
                let (_, n, first) = self.compound_parts(c);
                work.extend((0..n).map(|i| self.heap[(first + i) as usize]));
            }
            state.insert(hp, if cycle { Head::Named } else { Head::Full });
            if cycle {
                named.push(h);
            }
        }
        named
    }

    /// A term's copy with the compounds of `leaves` written as their
    /// names (the root too unless `expand_root`), so that a cyclic term
    /// whose cycles all pass through them comes out finite.
    fn extract_leaves(
        &self,
        t: Cell,
        expand_root: bool,
        leaves: &Leaves,
        vars: &mut crate::db::FxMap<u32, u32>,
    ) -> Value {
        self.extract_walk(t, vars, Some((leaves, expand_root)))
            .unwrap_or_else(|| Value {
                nodes: vec![Node::Atom(self.intern_existing("..."))],
            })
    }

    /// [`Machine::extract`]'s walk. Without `leaves` it gives up (`None`)
    /// when a long walk finds the term cyclic; with them, a compound in
    /// `leaves` is written as its name (the root only when the flag is
    /// false). A walk that runs into a limit cuts the rest to `...`.
    fn extract_walk(
        &self,
        t: Cell,
        vars: &mut crate::db::FxMap<u32, u32>,
        leaves: Option<(&Leaves, bool)>,
    ) -> Option<Value> {
        let mut nodes = vec![Node::Int(0)];
        let mut work = vec![(t, 0usize)];
        let mut tick = 0u32;
        let mut cut = false;
        let mut checked = false;
        let dots = || Node::Atom(self.intern_existing("..."));
        while let Some((c, slot)) = work.pop() {
            tick += 1;
            if tick == WALK_TICK {
                tick = 0;
                if leaves.is_none() && !checked {
                    // a long walk: once, whether the term ends at all
                    checked = true;
                    if self.is_cyclic(t) {
                        return None;
                    }
                }
                // a node is 32 bytes: two cells
                cut = cut || self.walk_poll(WALK_TICK, 2 * nodes.len());
            }
            if cut {
                // a term too big: cut it off (the limit is raised by the caller)
                nodes[slot] = dots();
                continue;
            }
            let c = self.deref(c);
            if let (Cell::Str(p) | Cell::Lis(p), Some((leaves, expand_root))) = (c, leaves)
                && (slot != 0 || !expand_root)
                && let Some(&leaf) = leaves.get(&p)
            {
                nodes[slot] = match leaf {
                    Leaf::Var(n) => Node::Var(n),
                    Leaf::Named(s) => {
                        let first = nodes.len() as u32;
                        nodes.push(Node::Atom(s));
                        Node::Compound {
                            name: self.db.atoms.var_,
                            first,
                            arity: 1,
                        }
                    }
                };
                continue;
            }
            let node = match c {
                Cell::Ref(a) => {
                    let n = vars.len() as u32;
                    Node::Var(*vars.entry(a).or_insert(n))
                }
                Cell::Atom(s) => Node::Atom(s),
                Cell::Int(i) => Node::Int(i),
                Cell::Flt(x) => Node::Float(x),
                Cell::Text(s) => Node::Str(self.text(s).to_string()),
                Cell::Str(p) => {
                    let Cell::Fun(f) = self.heap[p as usize] else {
                        continue;
                    };
                    let (name, n) = self.functor_of(f);
                    let first = nodes.len();
                    for _ in 1..=n {
                        nodes.push(Node::Int(0));
                    }
                    for i in (1..=n).rev() {
                        work.push((self.heap[(p + i) as usize], first + i as usize - 1));
                    }
                    Node::Compound {
                        name,
                        first: first as u32,
                        arity: n,
                    }
                }
                Cell::Lis(p) => {
                    let first = nodes.len();
                    nodes.push(Node::Int(0));
                    nodes.push(Node::Int(0));
                    work.push((self.heap[p as usize + 1], first + 1));
                    work.push((self.heap[p as usize], first));
                    Node::Compound {
                        name: self.db.atoms.dot,
                        first: first as u32,
                        arity: 2,
                    }
                }
                Cell::Fun(_) | Cell::Unset => Node::Int(0),
            };
            nodes[slot] = node;
        }
        Some(Value { nodes })
    }

    /// True when `t` is a cyclic term (a compound that contains itself).
    /// A depth-first walk that colours each compound: on the path, or done.
    pub fn is_cyclic(&self, t: Cell) -> bool {
        // compound address → done (false while it is on the path)
        let mut color: crate::db::FxMap<u32, bool> = Default::default();
        // (address, next argument, arity, first argument address)
        let mut path: Vec<(u32, u32, u32, u32)> = Vec::new();
        let mut next = Some(t);
        let mut tick = 0u32;
        loop {
            if let Some(c) = next.take() {
                tick += 1;
                if tick == WALK_TICK {
                    tick = 0;
                    if self.walk_poll(WALK_TICK, path.len() + color.len()) {
                        return false;
                    }
                }
                let c = self.deref(c);
                if let Cell::Str(_) | Cell::Lis(_) = c {
                    let (_, n, first) = self.compound_parts(c);
                    let key = match c {
                        Cell::Str(p) | Cell::Lis(p) => p,
                        _ => 0,
                    };
                    match color.get(&key) {
                        Some(false) => return true,
                        Some(true) => {}
                        None => {
                            color.insert(key, false);
                            path.push((key, 0, n, first));
                        }
                    }
                }
            }
            let Some(top) = path.last_mut() else {
                return false;
            };
            if top.1 < top.2 {
                next = Some(self.heap[(top.3 + top.1) as usize]);
                top.1 += 1;
            } else {
                color.insert(top.0, true);
                path.pop();
            }
        }
    }

    /// A term as text (quoted, operators), for error messages.
    pub fn show(&self, t: Cell) -> String {
        self.write_cell(t, true, true, Some(200))
    }

    /// A term as `write/1` (`quoted`: `writeq/1`) writes it, a cyclic one
    /// as `@(Template, [S_1 = Value, …])` (its `S_<k>` as `_G<n>` when not
    /// `numbervars`, as `write_canonical/1` writes them), cut after about
    /// `limit` characters.
    pub(crate) fn write_cell(
        &self,
        t: Cell,
        quoted: bool,
        numbervars: bool,
        limit: Option<usize>,
    ) -> String {
        let (v, s_base) = self.extract(t, &mut Default::default());
        let names = |s: Symbol| self.atom_name(s).to_string();
        let var_name = |n: u32| match n.checked_sub(s_base) {
            Some(k) if numbervars => format!("S_{}", k + 1),
            _ => format!("_G{n}"),
        };
        let mut w = crate::write::Writer::new(&names, quoted);
        w.var_name = Some(&var_name);
        w.ignore_numbervars = !numbervars;
        w.limit = limit;
        w.write(&v)
    }

    /// The goal `f(args)` as text.
    pub fn show_goal(&mut self, f: u32) -> String {
        let (name, n) = self.functor_of(f);
        if n == 0 {
            return self.show(Cell::Atom(name));
        }
        let p = self.heap.len() as u32;
        self.heap.push(Cell::Fun(f));
        for i in 0..n as usize {
            let a = self.args[i];
            self.heap.push(a);
        }
        let s = self.show(Cell::Str(p));
        self.heap.truncate(p as usize);
        s
    }

    /// A type error about `culprit` (the goal is named later, see
    /// [`EngineError::in_goal`]).
    pub fn type_error(&self, expected: &'static str, culprit: Cell) -> EngineError {
        EngineError::typed("type_error", expected, self.show(culprit))
    }

    /// Builds an IR term onto the heap; `vars` maps IR variables to cells.
    pub fn build_ir(&mut self, t: &ir::Term, vars: &mut Vec<Option<Cell>>) -> Cell {
        let slot = self.heap.len() as u32;
        self.heap.push(Cell::Unset);
        let mut work = vec![(t, slot)];
        while let Some((t, slot)) = work.pop() {
            let c = match t {
                ir::Term::Var(v) => {
                    let v = *v as usize;
                    if vars.len() <= v {
                        vars.resize(v + 1, None);
                    }
                    match vars[v] {
                        Some(c) => c,
                        None => {
                            vars[v] = Some(Cell::Ref(slot));
                            Cell::Ref(slot)
                        }
                    }
                }
                ir::Term::Atom(a) => Cell::Atom(*a),
                ir::Term::Int(i) => Cell::Int(*i),
                ir::Term::Float(x) => Cell::Flt(*x),
                ir::Term::Str(s) => self.new_text(s.clone()),
                ir::Term::Compound(f, args) => {
                    if *f == self.db.atoms.dot && args.len() == 2 {
                        let p = self.heap.len() as u32;
                        self.heap.push(Cell::Unset);
                        self.heap.push(Cell::Unset);
                        work.push((&args[1], p + 1));
                        work.push((&args[0], p));
                        Cell::Lis(p)
                    } else {
                        let fid = self.functor_id(*f, args.len() as u32);
                        let p = self.heap.len() as u32;
                        self.heap.push(Cell::Fun(fid));
                        for (i, a) in args.iter().enumerate() {
                            self.heap.push(Cell::Unset);
                            work.push((a, p + 1 + i as u32));
                        }
                        Cell::Str(p)
                    }
                }
            };
            self.heap[slot as usize] = c;
        }
        self.heap[slot as usize]
    }
}
