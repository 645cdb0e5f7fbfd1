//! `faber query FILE` with no goal: an interactive top level, as
//! SWI-Prolog 9's users expect it.
//!
//! ```text
//! $ faber query family.pl
//! ?- parent(tom, X).
//! X = bob ;
//! X = liz.
//!
//! ?- halt.
//! ```
//!
//! * A goal is read after the `?- ` prompt and may span lines (`|    `)
//!   until the `.` that ends it ([`goal_end`]); text after that `.` is the
//!   next goal. On a terminal the line is edited with rustyline, and the
//!   history is kept in `$XDG_STATE_HOME/faber/history` (or
//!   `~/.local/state/faber/history`; a history that cannot be read or
//!   written is no error).
//! * Answers come one at a time. An answer after which the query may have
//!   another (a choicepoint is left: `faber_logic::Solutions::may_have_more`)
//!   waits for a key: `;`, `n`, `r`, space or tab ask for the next (` ;` is
//!   printed), Enter, `.`, `c` or `a` stop (` .`); `h` or `?` shows the
//!   keys. An answer with nothing after it ends with `.` at once, a query
//!   with no (more) answers says `false.`, a success without bindings
//!   `true`. `--limit N` makes the N-th answer of a goal its last.
//! * Errors of a goal are rendered as `faber query FILE GOAL` renders
//!   them, at the goal's text; on a `.fab` domain the goal is checked first
//!   as there (until a `.pl` file is consulted into its database). Ctrl-C while a goal runs sets the engine's interrupt flag
//!   (`faber_logic::Options::interrupt`, through a signal-hook SIGINT
//!   handler): the goal ends with E0912 and the top level prints
//!   `% Execution Aborted (E0912: query interrupted)` and prompts again.
//!   Ctrl-C while a line is edited clears it; at the answer's key it stops.
//! * Goals the top level runs itself: `halt.` (exit 0; end of input does
//!   the same), `[F, …].` and `consult(F)` (a `.pl` file's clauses added
//!   to the database, each predicate it defines replacing the one loaded
//!   before, as SWI-Prolog reloads; a `.fab` domain replaces the database,
//!   for a domain has its own symbols and sorts; `F` as given, or with
//!   `.pl` or `.fab` added; diagnostics as `faber query` reports its
//!   FILE's, then `true.`), `help.` and `help(X)` (the keys, and a pointer
//!   to `faber explain`, or for an error code such as `help('E0901')` its
//!   title and `faber explain E0901`). `listing/1` is the engine's.
//!
//! Standard input that is not a terminal (a pipe, a file: scripts and
//! tests) is read line by line, without line editing, raw mode or
//! prompts, so that standard output holds the answers only; the reply to
//! an answer that waits is a line: one that starts with `;`, `n`, `r` or
//! a space asks for the next, an empty line (or `.`, `c`, `a`, or the end
//! of input) stops. The transcript is otherwise the terminal's: ` ;` and
//! ` .` after the answers, an empty line after each goal's replies. Ctrl-C
//! while such a top level waits for input ends faber, as SIGINT does.
//!
//! `--json` needs a GOAL (the top level's replies are a dialogue, not one
//! document): without one it is a usage error (exit 2). The top level
//! exits 0 when it is left with `halt.` or at the end of input; it exits
//! as `faber query` does when FILE cannot be loaded at all (an unreadable
//! file: 2; a domain with errors: 1); a `.pl` FILE with errors is loaded as
//! far as it reads, as SWI-Prolog does.

use super::Exit;
use super::query::{self, Goal, QueryArgs};
use faber_compiler::{SourceMap, ast, ir};
use faber_logic::toplevel;
use faber_logic::{Database, EngineError, Options, StateIndex};
use std::io::{BufRead, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The prompt of a goal, as SWI-Prolog's.
const PROMPT: &str = "?- ";
/// The prompt of a goal's next line, as SWI-Prolog's.
const MORE: &str = "|    ";
/// What the keys after an answer do (`h` at the answer's prompt, `help.`).
const KEYS: &str = "% after an answer: `;` (or n, r, space) the next one, Enter (or ., c, a) stop";

/// Runs the top level of `faber query FILE`.
pub fn run(args: &QueryArgs) -> Exit {
    if args.json {
        return super::usage(
            "`--json` needs a GOAL: the top level (`faber query FILE` without one) answers interactively; give the goal, as in `faber query FILE 'GOAL' --json`",
        );
    }
    let mut top = match TopLevel::start(args) {
        Ok(t) => t,
        Err(e) => return e,
    };
    let mut input = Input::open();
    top.signals(input.is_terminal());
    top.serve(&mut input);
    input.close();
    Exit::Ok
}

/// The session's state: the database and what it was loaded from.
struct TopLevel<'a> {
    args: &'a QueryArgs,
    db: Database,
    /// The domain, when the database is one's (goals are checked against it).
    domain: Option<ir::Domain>,
    state: Option<StateIndex>,
    /// Set by SIGINT; the engine looks at it while a goal runs.
    interrupt: Arc<AtomicBool>,
    /// Set while a top level on a pipe waits for input: SIGINT then ends
    /// faber (see [`TopLevel::signals`]).
    idle: Arc<AtomicBool>,
}

/// What the user answered after an answer that may have a successor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Key {
    /// `;`: the next answer.
    Next,
    /// Enter: no more.
    Stop,
    /// Not a key of the prompt: show the keys and ask again.
    Help,
}

/// What a goal's text asks of the top level itself, before the engine.
#[derive(Debug, Clone, PartialEq)]
enum Command {
    Halt,
    Consult(Vec<String>),
    Help(Option<String>),
    /// A goal for the engine.
    Goal,
}

impl<'a> TopLevel<'a> {
    /// Loads FILE (with `--hypothesis` and `--state` as `faber query`).
    fn start(args: &'a QueryArgs) -> Result<TopLevel<'a>, Exit> {
        let (mut db, domain) = if query::is_prolog(&args.file) {
            if !args.hypothesis.is_empty() {
                // refused by `faber query`'s loader before it reads anything
                query::load(args)?;
            }
            let mut db = Database::new();
            if consult_prolog(&mut db, &args.file).is_none() {
                return Err(Exit::Usage);
            }
            (db, None)
        } else {
            let (mut db, domain) = query::load(args)?;
            if let Some(d) = &domain {
                query::load_hypotheses(args, &mut db, d)?;
            }
            (db, domain)
        };
        let state = query::load_state(args, &mut db, domain.as_ref())?;
        Ok(TopLevel {
            args,
            db,
            domain,
            state,
            interrupt: Arc::new(AtomicBool::new(false)),
            idle: Arc::new(AtomicBool::new(false)),
        })
    }

    /// Installs the SIGINT handlers: the interrupt flag, and on a pipe the
    /// default action (ending faber) while it waits for input. On a
    /// terminal, line editing and the answer's key read Ctrl-C as a key.
    fn signals(&self, terminal: bool) {
        use signal_hook::consts::SIGINT;
        let set = signal_hook::flag::register(SIGINT, Arc::clone(&self.interrupt));
        let idle = if terminal {
            Ok(())
        } else {
            signal_hook::flag::register_conditional_default(SIGINT, Arc::clone(&self.idle))
                .map(|_| ())
        };
        if let Err(e) = set.and(idle) {
            eprintln!("faber: warning: Ctrl-C will end faber, not only a goal: {e}");
        }
    }

    /// Reads and answers goals until `halt.` or the end of input.
    fn serve(&mut self, input: &mut Input) {
        loop {
            self.idle.store(true, Ordering::SeqCst);
            let goal = input.read_goal();
            self.idle.store(false, Ordering::SeqCst);
            let Some(goal) = goal else {
                break;
            };
            if goal.trim().is_empty() {
                continue;
            }
            input.add_history(&goal);
            match command(&goal) {
                Command::Halt => break,
                Command::Consult(files) => self.consult(&files),
                Command::Help(topic) => help(topic.as_deref()),
                Command::Goal => self.answer(&goal, input),
            }
            println!();
            flush();
        }
    }

    /// Loads files into the session's database: `true.` when each was
    /// read (its diagnostics shown), else `false.`.
    fn consult(&mut self, files: &[String]) {
        let mut all = true;
        for f in files {
            let Some(path) = find_file(f) else {
                eprintln!("faber: {f}: no such file (nor {f}.pl, {f}.fab)");
                all = false;
                continue;
            };
            all &= if query::is_prolog(&path) {
                // the database is no longer the domain's alone: its goals
                // may call the file's predicates, which the checker does
                // not know
                self.domain = None;
                consult_prolog(&mut self.db, &path).is_some()
            } else {
                self.consult_domain(&path)
            };
        }
        println!("{}", if all { "true." } else { "false." });
    }

    /// Makes a `.fab` domain the session's database (the `--state` file's
    /// objects interned in it again); false when it does not compile.
    fn consult_domain(&mut self, path: &Path) -> bool {
        let Ok(d) = query::compile(self.args, path) else {
            return false;
        };
        let Ok(mut db) = super::database(path, &d) else {
            return false;
        };
        let Ok(state) = query::load_state(self.args, &mut db, Some(&d)) else {
            return false;
        };
        self.db = db;
        self.domain = Some(d);
        self.state = state;
        true
    }

    /// Runs one goal, one answer at a time.
    fn answer(&mut self, text: &str, input: &mut Input) {
        let goal = Goal::new(text);
        if let Some(d) = &self.domain
            && !query::goal_checks(self.args, d, &goal)
        {
            return;
        }
        let prepared = self.db.query_source(&goal.sources, goal.file);
        let Some(q) = prepared.value else {
            goal.emit(&prepared.diagnostics, false);
            return;
        };
        let opts = Options {
            max_steps: Some(self.args.max_steps),
            timeout: self.args.timeout_ms.map(Duration::from_millis),
            max_cells: query::machine_max_cells(),
            occurs_check: self.args.occurs_check,
            interrupt: Some(Arc::clone(&self.interrupt)),
            ..Options::default()
        };
        let depth = (!self.args.full).then_some(toplevel::ANSWER_MAX_DEPTH);
        let limit = self.args.limit.unwrap_or(usize::MAX);
        let db = &self.db;
        self.interrupt.store(false, Ordering::SeqCst);
        let mut sols = db.solve(&q, opts, self.state.clone());
        let mut answers = 0;
        loop {
            let next = sols.next();
            print!("{}", sols.take_output());
            match next {
                None => println!("false."),
                Some(Err(EngineError::Interrupted)) => {
                    // on a terminal, past the `^C` it echoed
                    if input.is_terminal() {
                        println!();
                    }
                    println!("% Execution Aborted ({})", EngineError::Interrupted);
                }
                Some(Err(e)) => {
                    flush();
                    goal.emit(&[toplevel::error_diagnostic(db, &e, goal.span())], false);
                }
                Some(Ok(a)) => {
                    answers += 1;
                    let text = toplevel::format_answer_with(db, &a, depth);
                    if answers >= limit || !sols.may_have_more() {
                        println!("{text}{}", toplevel::answer_end(&text, true));
                        break;
                    }
                    print!("{text} ");
                    if input.answer_key(&text) == Key::Next {
                        println!(";");
                        continue;
                    }
                    println!(".");
                }
            }
            break;
        }
        flush();
    }
}

/// Flushes standard output (before a prompt, a key, standard error).
fn flush() {
    let _ = std::io::stdout().flush();
}

/// Loads a Prolog file into the database as `faber query` loads its FILE
/// (directives' output printed, diagnostics rendered), each predicate the
/// file defines emptied first, as SWI-Prolog does when it reloads a file
/// or a file redefines a predicate. `None` when it cannot be read.
fn consult_prolog(db: &mut Database, path: &Path) -> Option<()> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("faber: {}: {e}", path.display());
            return None;
        }
    };
    let mut sources = SourceMap::new();
    let file = sources.add(path.display().to_string(), text);
    let (clauses, _) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    for c in &clauses {
        let (name, arity) = match &c.head {
            ir::Term::Atom(a) => (*a, 0),
            ir::Term::Compound(f, args) => (*f, args.len()),
            _ => continue,
        };
        if db.symbols().name(name) != ":-" {
            db.abolish_clauses(name, arity as u32);
        }
    }
    let loaded = db.consult_source(&sources, file);
    if let Some(report) = &loaded.value {
        print!("{}", report.output);
    }
    flush();
    crate::render::emit_some(&sources, &loaded.diagnostics, false);
    Some(())
}

/// The file a `consult/1` argument names: as given, or with `.pl` or
/// `.fab` added.
fn find_file(name: &str) -> Option<PathBuf> {
    [
        name.to_string(),
        format!("{name}.pl"),
        format!("{name}.fab"),
    ]
    .into_iter()
    .map(PathBuf::from)
    .find(|p| p.is_file())
}

/// What a goal's text asks the top level to do itself (text that does not
/// read is a goal, for the engine's reader to report).
fn command(text: &str) -> Command {
    let Some(t) = faber_compiler::syntax::parse_term(faber_compiler::FileId(0), text).value else {
        return Command::Goal;
    };
    let name = |t: &ast::Term| match &t.kind {
        ast::TermKind::Atom(a) | ast::TermKind::Str(a) => Some(a.clone()),
        _ => None,
    };
    let files = |t: &ast::Term| match &t.kind {
        ast::TermKind::List { items, tail: None } => items.iter().map(name).collect(),
        _ => name(t).map(|n| vec![n]),
    };
    match &t.kind {
        ast::TermKind::Atom(a) if a == "halt" => Command::Halt,
        ast::TermKind::Atom(a) if a == "help" => Command::Help(None),
        ast::TermKind::Atom(a) if a == "[]" => Command::Consult(Vec::new()),
        ast::TermKind::List { tail: None, .. } => files(&t).map_or(Command::Goal, Command::Consult),
        ast::TermKind::Compound { functor, args } if args.len() == 1 => {
            match functor.as_str() {
                "consult" => files(&args[0]).map_or(Command::Goal, Command::Consult),
                // `help(E0901)` (a variable) names the code too
                "help" => Command::Help(Some(match &args[0].kind {
                    ast::TermKind::Atom(a) | ast::TermKind::Str(a) | ast::TermKind::Var(a) => {
                        a.clone()
                    }
                    _ => {
                        let s = args[0].span;
                        text.get(s.start as usize..s.end as usize)
                            .unwrap_or_default()
                            .to_string()
                    }
                })),
                _ => Command::Goal,
            }
        }
        _ => Command::Goal,
    }
}

/// `help.` and `help(X)`: the top level's keys and commands, and where the
/// manuals are.
fn help(topic: Option<&str>) {
    let code = topic.and_then(|t| {
        super::explain::REGISTRIES
            .into_iter()
            .flatten()
            .find(|c| c.code.eq_ignore_ascii_case(t))
    });
    match (topic, code) {
        (_, Some(c)) => println!(
            "% {}: {}; `faber explain {}` explains it, with examples",
            c.code, c.title, c.code
        ),
        (Some(t), None) => println!(
            "% no help on `{t}` here: `faber explain` lists the error codes (`faber explain CODE` explains one), and docs/reference.md and docs/engine.md describe the language and the engine"
        ),
        (None, None) => {
            println!(
                "% a goal ends with `.`; `halt.` or the end of input (Ctrl-D) leaves; Ctrl-C stops a running goal"
            );
            println!("{KEYS}");
            println!(
                "% [file]. or consult(file) loads a .pl or .fab file; listing(Name/Arity) shows clauses"
            );
            println!(
                "% help('E0901') names an error code; `faber explain` lists them, `faber explain CODE` explains one"
            );
        }
    }
    println!("true.");
}

/// The byte offset just past the `.` that ends the first clause of
/// `text`, if it has one: a `.` followed by white space, `%` or the end,
/// outside quotes (`'…'`, `"…"`, `` `…` ``, `0'c`) and comments, and not
/// part of a symbol-char atom (`=..`).
fn goal_end(text: &str) -> Option<usize> {
    const SYMBOL: &str = "#$&*+-./:<=>?@^~\\";
    let b = text.as_bytes();
    let mut i = 0;
    // the previous significant byte (0 at the start and after a comment)
    let mut prev = 0u8;
    while i < b.len() {
        let c = b[i];
        match c {
            b'%' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                prev = b' ';
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                    i += 1;
                }
                i += 2;
                prev = b' ';
                continue;
            }
            b'\''
                if prev == b'0'
                    && !b[..i.saturating_sub(1)]
                        .last()
                        .is_some_and(|p| p.is_ascii_alphanumeric() || *p == b'_') =>
            {
                // `0'c`: a character code; `0'\n` escaped
                i += if b.get(i + 1) == Some(&b'\\') { 3 } else { 2 };
                prev = b'a';
                continue;
            }
            b'\'' | b'"' | b'`' => {
                i += 1;
                while i < b.len() && b[i] != c {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                if i >= b.len() {
                    return None;
                }
                prev = c;
            }
            b'.' if !SYMBOL.as_bytes().contains(&prev)
                && b.get(i + 1)
                    .is_none_or(|n| n.is_ascii_whitespace() || *n == b'%') =>
            {
                return Some(i + 1);
            }
            _ => prev = if c.is_ascii_whitespace() { b' ' } else { c },
        }
        i += 1;
    }
    None
}

/// Where goals and replies come from: a terminal (rustyline, and raw mode
/// for the answer's key) or lines of a pipe.
enum Input {
    Terminal {
        editor: Box<rustyline::DefaultEditor>,
        history: Option<PathBuf>,
        /// Text read after the end of the last goal.
        pending: String,
    },
    Pipe {
        lines: std::io::StdinLock<'static>,
        pending: String,
    },
}

impl Input {
    /// A terminal's input when standard input and output are terminals
    /// and rustyline starts, else the pipe's.
    fn open() -> Input {
        let tty = std::io::stdin().is_terminal() && std::io::stdout().is_terminal();
        if tty && let Ok(mut editor) = rustyline::DefaultEditor::new() {
            let history = history_file();
            if let Some(h) = &history {
                let _ = editor.load_history(h);
            }
            return Input::Terminal {
                editor: Box::new(editor),
                history,
                pending: String::new(),
            };
        }
        Input::Pipe {
            lines: std::io::stdin().lock(),
            pending: String::new(),
        }
    }

    fn is_terminal(&self) -> bool {
        matches!(self, Input::Terminal { .. })
    }

    /// Reads one goal (with its final `.`); `None` at the end of input.
    /// Unfinished text at the end of input is a goal too.
    fn read_goal(&mut self) -> Option<String> {
        loop {
            let pending = match self {
                Input::Terminal { pending, .. } | Input::Pipe { pending, .. } => pending,
            };
            if let Some(end) = goal_end(pending) {
                let goal: String = pending.drain(..end).collect();
                let rest = pending.trim_start().to_string();
                *pending = rest;
                return Some(goal);
            }
            let prompt = if pending.trim().is_empty() {
                PROMPT
            } else {
                MORE
            };
            match self.read_line(prompt) {
                Line::Text(l) => {
                    let pending = match self {
                        Input::Terminal { pending, .. } | Input::Pipe { pending, .. } => pending,
                    };
                    pending.push_str(&l);
                    pending.push('\n');
                }
                Line::Cleared => {
                    if let Input::Terminal { pending, .. } = self {
                        pending.clear();
                    }
                }
                Line::End => {
                    let pending = match self {
                        Input::Terminal { pending, .. } | Input::Pipe { pending, .. } => pending,
                    };
                    let rest = std::mem::take(pending);
                    return (!rest.trim().is_empty()).then_some(rest);
                }
            }
        }
    }

    /// One line, without its newline.
    fn read_line(&mut self, prompt: &str) -> Line {
        match self {
            Input::Terminal { editor, .. } => match editor.readline(prompt) {
                Ok(l) => Line::Text(l),
                Err(rustyline::error::ReadlineError::Interrupted) => Line::Cleared,
                Err(_) => {
                    println!();
                    Line::End
                }
            },
            Input::Pipe { lines, .. } => {
                let mut l = String::new();
                match lines.read_line(&mut l) {
                    Ok(0) | Err(_) => Line::End,
                    Ok(_) => Line::Text(l.trim_end_matches(['\n', '\r']).to_string()),
                }
            }
        }
    }

    /// The reply to an answer (`text`, printed) that may have a successor;
    /// after a key that is not a reply, the keys and the answer again.
    fn answer_key(&mut self, text: &str) -> Key {
        flush();
        loop {
            let key = match self {
                Input::Terminal { .. } => read_key(),
                Input::Pipe { lines, .. } => {
                    let mut l = String::new();
                    match lines.read_line(&mut l) {
                        Ok(0) | Err(_) => Key::Stop,
                        Ok(_) => key_of_line(&l),
                    }
                }
            };
            if key != Key::Help {
                return key;
            }
            print!("\n{KEYS}\n{text} ");
            flush();
        }
    }

    /// Adds a goal to the history (a terminal's), saved at once.
    fn add_history(&mut self, goal: &str) {
        if let Input::Terminal {
            editor, history, ..
        } = self
        {
            let _ = editor.add_history_entry(goal.trim());
            if let Some(h) = history {
                if let Some(dir) = h.parent() {
                    let _ = std::fs::create_dir_all(dir);
                }
                let _ = editor.save_history(h);
            }
        }
    }

    /// Leaves the terminal as it was found.
    fn close(self) {
        flush();
    }
}

/// A line read for a goal.
enum Line {
    Text(String),
    /// Ctrl-C while editing: the goal typed so far is dropped.
    Cleared,
    /// The end of input (Ctrl-D).
    End,
}

/// The reply a line of a pipe gives (see the module docs).
fn key_of_line(line: &str) -> Key {
    match line.trim_end_matches(['\n', '\r']).chars().next() {
        Some(';' | 'n' | 'r' | ' ' | '\t') => Key::Next,
        None | Some('.' | 'c' | 'a') => Key::Stop,
        Some(c) => key_of_char(c),
    }
}

/// The reply a key gives.
fn key_of_char(c: char) -> Key {
    match c {
        ';' | 'n' | 'r' | ' ' | '\t' => Key::Next,
        // Enter, `.`, `c`, `a`; Ctrl-C and Ctrl-D stop too
        '\r' | '\n' | '.' | 'c' | 'a' | '\u{3}' | '\u{4}' => Key::Stop,
        _ => Key::Help,
    }
}

/// Reads one key from the terminal in raw mode (no echo, no line
/// buffering, Ctrl-C a key), restoring the terminal's mode after it.
#[cfg(unix)]
fn read_key() -> Key {
    use nix::sys::termios::{self, LocalFlags, SetArg, SpecialCharacterIndices};
    let stdin = std::io::stdin();
    let Ok(saved) = termios::tcgetattr(&stdin) else {
        return read_key_line();
    };
    let mut raw = saved.clone();
    raw.local_flags
        .remove(LocalFlags::ICANON | LocalFlags::ECHO | LocalFlags::ISIG | LocalFlags::IEXTEN);
    raw.control_chars[SpecialCharacterIndices::VMIN as usize] = 1;
    raw.control_chars[SpecialCharacterIndices::VTIME as usize] = 0;
    if termios::tcsetattr(&stdin, SetArg::TCSADRAIN, &raw).is_err() {
        return read_key_line();
    }
    let mut buf = [0u8; 16];
    let key = match nix::unistd::read(&stdin, &mut buf) {
        Ok(n) if n > 0 => key_of_char(char::from(buf[0])),
        _ => Key::Stop,
    };
    let _ = termios::tcsetattr(&stdin, SetArg::TCSADRAIN, &saved);
    key
}

/// Without termios the key is the first of a line.
#[cfg(not(unix))]
fn read_key() -> Key {
    read_key_line()
}

/// The reply as a line of standard input.
fn read_key_line() -> Key {
    let mut l = String::new();
    match std::io::stdin().read_line(&mut l) {
        Ok(0) | Err(_) => Key::Stop,
        Ok(_) => key_of_line(&l),
    }
}

/// `$XDG_STATE_HOME/faber/history`, or `~/.local/state/faber/history`.
fn history_file() -> Option<PathBuf> {
    let nonempty = |v: std::ffi::OsString| (!v.is_empty()).then(|| PathBuf::from(v));
    let state = std::env::var_os("XDG_STATE_HOME")
        .and_then(nonempty)
        .or_else(|| {
            std::env::var_os("HOME")
                .and_then(nonempty)
                .map(|h| h.join(".local").join("state"))
        })?;
    Some(state.join("faber").join("history"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_goal_ends_at_its_final_full_stop() {
        // (text read so far, the goal it ends with, if it has ended)
        let cases: &[(&str, Option<&str>)] = &[
            ("X = 1.", Some("X = 1.")),
            ("X = 1.\n", Some("X = 1.")),
            ("X = 1. Y = 2.", Some("X = 1.")),
            ("X = 1", None),
            ("member(X,\n", None),
            ("member(X,\n [a, b]).\n", Some("member(X,\n [a, b]).")),
            ("X = 1.5", None),
            ("X = 1.5.", Some("X = 1.5.")),
            ("X = '.'", None),
            ("X = 'a. b'.", Some("X = 'a. b'.")),
            ("X = \"a. b", None),
            ("X = \"a\\\". b\".", Some("X = \"a\\\". b\".")),
            ("X =.. L", None),
            ("T =.. L.", Some("T =.. L.")),
            ("X = a. % done", Some("X = a.")),
            ("X = a % not. yet\n", None),
            ("X = /* a. b */ c.", Some("X = /* a. b */ c.")),
            ("X = 0'., Y = 1.", Some("X = 0'., Y = 1.")),
            ("X = [a|b].", Some("X = [a|b].")),
            ("halt.", Some("halt.")),
            ("", None),
        ];
        for (text, want) in cases {
            let got = goal_end(text).map(|e| &text[..e]);
            assert_eq!(got, *want, "{text:?}");
        }
    }

    #[test]
    fn the_top_level_runs_halt_consult_and_help_itself() {
        let consult = |fs: &[&str]| Command::Consult(fs.iter().map(|f| f.to_string()).collect());
        let cases: &[(&str, Command)] = &[
            ("halt.", Command::Halt),
            ("halt", Command::Halt),
            ("[family].", consult(&["family"])),
            ("['a.pl', b].", consult(&["a.pl", "b"])),
            ("consult(family).", consult(&["family"])),
            ("consult([a, \"b.pl\"]).", consult(&["a", "b.pl"])),
            ("help.", Command::Help(None)),
            ("help('E0901').", Command::Help(Some("E0901".into()))),
            ("help(listing).", Command::Help(Some("listing".into()))),
            ("help(E0912).", Command::Help(Some("E0912".into()))),
            ("help(listing/1).", Command::Help(Some("listing/1".into()))),
            ("[X].", Command::Goal),
            ("[].", Command::Consult(vec![])),
            ("halt, true.", Command::Goal),
            ("member(X, [a]).", Command::Goal),
            ("X = .", Command::Goal),
        ];
        for (text, want) in cases {
            assert_eq!(&command(text), want, "{text}");
        }
    }

    #[test]
    fn replies_from_keys_and_lines() {
        for (line, want) in [
            (";\n", Key::Next),
            ("n\n", Key::Next),
            (" \n", Key::Next),
            ("\n", Key::Stop),
            ("", Key::Stop),
            (".\n", Key::Stop),
            ("a\n", Key::Stop),
            ("x\n", Key::Help),
        ] {
            assert_eq!(key_of_line(line), want, "{line:?}");
        }
        for (c, want) in [
            (';', Key::Next),
            ('\r', Key::Stop),
            ('\u{3}', Key::Stop),
            ('h', Key::Help),
        ] {
            assert_eq!(key_of_char(c), want, "{c:?}");
        }
    }
}
