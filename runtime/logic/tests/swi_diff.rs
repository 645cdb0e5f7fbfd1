//! Differential tests against SWI-Prolog: the corpus in `tests/prolog/` and
//! 200+ random Horn programs, answer for answer and in order, twice: as
//! terms (below), and as the top levels print answers, text for text
//! (`corpus_toplevel_matches_swi`: SWI's own `'$toplevel'` code against
//! `toplevel::format_answer`, spaces, line breaks and depth cuts included).
//!
//! Each corpus file is a program with goals on `%? GOAL` lines. Both systems
//! print every answer of every goal (at most 50) as the list of bindings
//! `['X'=…,…]` after `numbervars/3` (so fresh variables are `A`, `B`, … on
//! both sides), with `print/1`; an error prints `error(Formal)`; each goal
//! ends with `end`. SWI runs `swipl -q -g main -t halt driver.pl`; faber runs
//! in-process. The texts must be identical.
//!
//! Where faber and SWI must differ (none in the corpus): integers are 64-bit
//! (SWI has unbounded integers, faber raises `evaluation_error(int_overflow)`),
//! and faber's resource limits have no SWI counterpart; goals that would show
//! either are not in the corpus.
//!
//! When `swipl` is missing the tests fail, saying to install
//! `swi-prolog-nox`, unless `FABER_SKIP_SWI=1` is set: then each says
//! `SKIPPED …` on the terminal (past libtest's capture) and passes.

use faber_logic::{Database, Options, toplevel};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const MAX_ANSWERS: usize = 50;

/// The variable that lets the differential tests be skipped where `swipl`
/// is missing.
const SKIP_VAR: &str = "FABER_SKIP_SWI";

/// Whether the differential tests run: `true` when `swipl` runs. When it
/// does not, they fail, unless `FABER_SKIP_SWI=1` asks to skip them; the
/// skip is written straight to the terminal's stderr, which libtest does
/// not capture, so that it shows in every run.
fn swipl_available(test: &str) -> bool {
    let ok = Command::new("swipl")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if ok {
        return true;
    }
    assert!(
        std::env::var(SKIP_VAR).is_ok_and(|v| v == "1"),
        "swipl is not installed: install swi-prolog-nox (apt-get install \
         swi-prolog-nox) to run the differential tests, or set {SKIP_VAR}=1 to skip them"
    );
    let _ = writeln!(
        std::io::stderr().lock(),
        "SKIPPED {test}: swipl not found and {SKIP_VAR}=1"
    );
    false
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/prolog")
}

fn goals_of(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("%? "))
        .map(|g| g.trim().to_string())
        .collect()
}

/// The driver's `run/1` that prints each answer as the binding list `['X'=…]`.
fn print_driver() -> String {
    format!(
        r#"
main :- forall(goal(A), run(A)).
run(A) :-
    (   catch(read_term_from_atom(A, G, [variable_names(Bs0)]), _, fail)
    ->  exclude([N=_]>>sub_atom(N, 0, 1, _, '_'), Bs0, Bs),
        catch(forall(limit({MAX_ANSWERS}, G), (copy_term(Bs, B), numbervars(B, 0, _), print(B), nl)),
              E, (E = error(F, _) -> print(error(F)), nl ; print(error(E)), nl))
    ;   writeln(syntax_error)
    ),
    writeln(end).
"#
    )
}

/// The driver's `run/1` that prints each answer as SWI's top level does, by
/// its own code: `'$toplevel':translate_bindings/4` (joining, naming),
/// `'$toplevel':name_vars/3` (`_A`, `_`) and the `query(yes(…))` message
/// (layout, `answer_write_options`: spacing and `max_depth(10)`); no answer
/// is the `query(no)` message.
fn toplevel_driver() -> String {
    format!(
        r#"
main :- forall(goal(A), run(A)).
show(Bs) :-
    \+ \+ ( '$toplevel':translate_bindings(Bs, B1, [], user:Res),
            '$toplevel':name_vars(B1, Res, true),
            '$messages':translate_message(query(yes(B1, true, Res)), Lines, []),
            print_message_lines(user_output, '', Lines) ).
run(A) :-
    (   catch(read_term_from_atom(A, G, [variable_names(Bs0)]), _, fail)
    ->  exclude([N=_]>>sub_atom(N, 0, 1, _, '_'), Bs0, Bs),
        nb_setval(answers, 0),
        catch(( forall(limit({MAX_ANSWERS}, G),
                       ( nb_getval(answers, K), K1 is K + 1, nb_setval(answers, K1), show(Bs) )),
                (   nb_getval(answers, 0)
                ->  '$messages':translate_message(query(no), NL, []),
                    print_message_lines(user_output, '', NL)
                ;   true
                ) ),
              E, (E = error(F, _) -> print(error(F)), nl ; print(error(E)), nl))
    ;   writeln(syntax_error)
    ),
    writeln(end).
"#
    )
}

/// Runs the goals in SWI-Prolog; the program is in `prog`.
fn run_swi(prog: &Path, goals: &[String], tag: &str) -> String {
    run_swi_with(prog, goals, tag, &print_driver())
}

/// Runs the goals in SWI-Prolog with the driver's `main/0` and `run/1`.
fn run_swi_with(prog: &Path, goals: &[String], tag: &str, driver_main: &str) -> String {
    let dir = std::env::temp_dir().join(format!("faber_swi_{}_{tag}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let driver = dir.join("driver.pl");
    let mut d = String::new();
    let _ = writeln!(d, ":- style_check(-singleton).");
    let _ = writeln!(d, ":- style_check(-discontiguous).");
    let _ = writeln!(
        d,
        ":- consult('{}').",
        prog.display().to_string().replace('\'', "\\'")
    );
    for g in goals {
        let _ = writeln!(d, "goal({}).", swi_quote(g));
    }
    d.push_str(driver_main);
    let _ = std::fs::write(&driver, d);
    let out = Command::new("swipl")
        .args(["-q", "-g", "main", "-t", "halt"])
        .arg(&driver)
        .output()
        .expect("swipl runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn swi_quote(s: &str) -> String {
    let mut o = String::from("'");
    for c in s.chars() {
        match c {
            '\'' => o.push_str("\\'"),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c => o.push(c),
        }
    }
    o.push('\'');
    o
}

/// Runs the goals in faber, each answer as `format_bindings_list` gives it.
fn run_faber(program: &str, goals: &[String]) -> String {
    run_goals(program, goals, false)
}

/// Runs the goals in faber, printing each answer as `faber query` does
/// (`toplevel::format_answer`), each followed by a blank line as SWI's
/// messages are.
fn run_faber_toplevel(program: &str, goals: &[String]) -> String {
    run_goals(program, goals, true)
}

/// Runs the goals in faber: each answer as a bindings list, or with
/// `top_level` as the top level prints it (and `false.` when there is none).
fn run_goals(program: &str, goals: &[String], top_level: bool) -> String {
    let mut db = Database::new();
    let r = db.consult_text("program.pl", program);
    if r.has_errors() {
        let mut out = String::new();
        for d in &r.diagnostics {
            let _ = writeln!(out, "load: {} {}", d.code, d.message);
        }
        return out;
    }
    let mut out = String::new();
    for g in goals {
        let Some(q) = db.query_text(g).value else {
            let _ = writeln!(out, "syntax_error\nend");
            continue;
        };
        let opts = Options {
            max_steps: Some(50_000_000),
            max_cells: 1 << 24,
            ..Options::default()
        };
        let mut sols = db.solve(&q, opts, None);
        let mut n = 0;
        while n < MAX_ANSWERS {
            let next = sols.next();
            out.push_str(&sols.take_output());
            match next {
                Some(Ok(a)) if top_level => {
                    let text = toplevel::format_answer(&db, &a);
                    let end = toplevel::answer_end(&text, true);
                    let _ = writeln!(out, "{text}{end}\n");
                    n += 1;
                }
                Some(Ok(a)) => {
                    let _ = writeln!(out, "{}", toplevel::format_bindings_list(&db, &a));
                    n += 1;
                }
                Some(Err(e)) => {
                    let _ = writeln!(out, "error({})", e.formal());
                    n = usize::MAX;
                    break;
                }
                None => break,
            }
        }
        if top_level && n == 0 {
            let _ = writeln!(out, "false.\n");
        }
        let _ = writeln!(out, "end");
    }
    out
}

/// Compares goal by goal; returns a report of the differences.
fn compare(name: &str, goals: &[String], swi: &str, faber: &str) -> Option<String> {
    let split = |s: &str| -> Vec<String> {
        let mut v = Vec::new();
        let mut cur = String::new();
        for line in s.lines() {
            if line == "end" {
                v.push(std::mem::take(&mut cur));
            } else {
                cur.push_str(line);
                cur.push('\n');
            }
        }
        v
    };
    let (s, f) = (split(swi), split(faber));
    let mut report = String::new();
    for (i, g) in goals.iter().enumerate() {
        let sv = s.get(i).map_or("<missing>", String::as_str);
        let fv = f.get(i).map_or("<missing>", String::as_str);
        if sv != fv {
            let _ = writeln!(
                report,
                "{name}: ?- {g}\n  swipl:\n{}  faber:\n{}",
                indent(sv),
                indent(fv)
            );
        }
    }
    (!report.is_empty()).then_some(report)
}

fn indent(s: &str) -> String {
    s.lines().map(|l| format!("    {l}\n")).collect()
}

#[test]
fn corpus_matches_swi() {
    if !swipl_available("corpus_matches_swi") {
        return;
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("tests/prolog exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "pl"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 30,
        "the corpus has {} programs, fewer than 30",
        files.len()
    );
    let mut failures = String::new();
    let mut total_goals = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let goals = goals_of(&text);
        assert!(!goals.is_empty(), "{} has no %? goals", f.display());
        total_goals += goals.len();
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let swi = run_swi(f, &goals, &name);
        let faber = run_faber(&text, &goals);
        if let Some(r) = compare(&name, &goals, &swi, &faber) {
            failures.push_str(&r);
        }
    }
    assert!(
        failures.is_empty(),
        "differences from SWI-Prolog:\n{failures}"
    );
    eprintln!(
        "{} programs, {total_goals} goals: identical to SWI-Prolog",
        files.len()
    );
}

/// The corpus files, sorted.
fn corpus_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("tests/prolog exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "pl"))
        .collect();
    files.sort();
    files
}

/// The corpus again, each answer printed as the top levels print it: the
/// texts (spaces, line breaks, `_A`/`_`, joined bindings, `|...` cuts)
/// must be identical.
#[test]
fn corpus_toplevel_matches_swi() {
    if !swipl_available("corpus_toplevel_matches_swi") {
        return;
    }
    let files = corpus_files();
    let mut failures = String::new();
    let mut total_goals = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let goals = goals_of(&text);
        total_goals += goals.len();
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let swi = run_swi_with(f, &goals, &format!("top_{name}"), &toplevel_driver());
        let faber = run_faber_toplevel(&text, &goals);
        if let Some(r) = compare(&name, &goals, &swi, &faber) {
            failures.push_str(&r);
        }
    }
    assert!(
        failures.is_empty(),
        "top-level answers differ from SWI-Prolog's:\n{failures}"
    );
    eprintln!(
        "{} programs, {total_goals} goals: printed as SWI-Prolog's top level prints them",
        files.len()
    );
}

/// A small deterministic generator (xorshift).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
}

const CONSTS: &[&str] = &["a", "b", "c", "0", "1", "2", "f(a)", "[]", "[a]"];
const VARS: &[&str] = &["X", "Y", "Z", "W"];

/// A random stratified program (predicate `p{i}` calls only `p{j}`, j < i,
/// so every goal terminates) with a few goals.
fn random_program(rng: &mut Rng, id: usize) -> (String, Vec<String>) {
    let npred = 3 + rng.below(3);
    let arity: Vec<usize> = (0..npred).map(|_| 1 + rng.below(2)).collect();
    let name = |i: usize| format!("g{id}_p{i}");
    let mut prog = String::new();
    let term = |rng: &mut Rng, vars: bool| -> String {
        if vars && rng.below(3) > 0 {
            rng.pick(VARS).to_string()
        } else {
            rng.pick(CONSTS).to_string()
        }
    };
    for i in 0..npred {
        let nfacts = 1 + rng.below(3);
        for _ in 0..nfacts {
            let args: Vec<String> = (0..arity[i]).map(|_| term(rng, false)).collect();
            let _ = writeln!(prog, "{}({}).", name(i), args.join(", "));
        }
        if i == 0 {
            continue;
        }
        for _ in 0..1 + rng.below(2) {
            let head: Vec<String> = (0..arity[i]).map(|_| term(rng, true)).collect();
            let mut body = Vec::new();
            for _ in 0..1 + rng.below(3) {
                let j = rng.below(i);
                let args: Vec<String> = (0..arity[j]).map(|_| term(rng, true)).collect();
                let call = format!("{}({})", name(j), args.join(", "));
                let g = match rng.below(10) {
                    0 => format!("\\+ {call}"),
                    1 => "!".to_string(),
                    2 => {
                        let k = rng.below(i);
                        let a2: Vec<String> = (0..arity[k]).map(|_| term(rng, true)).collect();
                        format!("( {call} -> {}({}) ; true )", name(k), a2.join(", "))
                    }
                    3 => {
                        let v = rng.pick(VARS);
                        format!("( {call} ; {v} = {} )", term(rng, false))
                    }
                    4 => format!("{} = {}", rng.pick(VARS), term(rng, true)),
                    5 => format!("{} \\= {}", rng.pick(VARS), term(rng, true)),
                    6 => format!(
                        "findall({v}, {call}, {w})",
                        v = rng.pick(VARS),
                        w = rng.pick(VARS)
                    ),
                    _ => call,
                };
                body.push(g);
            }
            let _ = writeln!(
                prog,
                "{}({}) :- {}.",
                name(i),
                head.join(", "),
                body.join(", ")
            );
        }
    }
    let mut goals = Vec::new();
    for _ in 0..2 {
        let i = rng.below(npred);
        let args: Vec<String> = (0..arity[i]).map(|_| term(rng, true)).collect();
        goals.push(format!("{}({})", name(i), args.join(", ")));
    }
    let i = npred - 1;
    let args: Vec<String> = (0..arity[i]).map(|_| term(rng, true)).collect();
    goals.push(format!(
        "findall({}, {}({}), L)",
        args.join("-"),
        name(i),
        args.join(", ")
    ));
    (prog, goals)
}

#[test]
fn random_programs_match_swi() {
    if !swipl_available("random_programs_match_swi") {
        return;
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let n = 240;
    let mut all = String::new();
    let mut goals = Vec::new();
    for id in 0..n {
        let (p, g) = random_program(&mut rng, id);
        all.push_str(&p);
        goals.extend(g);
    }
    let dir = std::env::temp_dir().join(format!("faber_random_{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let prog = dir.join("random.pl");
    std::fs::write(&prog, &all).expect("writable temp dir");
    let swi = run_swi(&prog, &goals, "random");
    let faber = run_faber(&all, &goals);
    if let Some(r) = compare("random", &goals, &swi, &faber) {
        panic!(
            "random programs differ from SWI-Prolog (program in {}):\n{r}",
            prog.display()
        );
    }
    // the same answers, printed as the top levels print them
    let swi = run_swi_with(&prog, &goals, "random_top", &toplevel_driver());
    let faber = run_faber_toplevel(&all, &goals);
    if let Some(r) = compare("random (top level)", &goals, &swi, &faber) {
        panic!(
            "random programs' answers print differently from SWI-Prolog's top level (program in {}):\n{r}",
            prog.display()
        );
    }
    eprintln!(
        "{n} random programs, {} goals: identical to SWI-Prolog",
        goals.len()
    );
}
