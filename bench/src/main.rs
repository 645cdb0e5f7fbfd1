//! The planning benchmark: faber against pyperplan and Fast Downward, side
//! by side in one run, on `bench/data/pddl/` (46 IPC STRIPS problems).
//!
//! ```text
//! cargo run --release -p faber-bench --bin plan_bench -- [--peers] [--optimal] [--timeout S] [--dir DIR]
//! cargo run --release -p faber-bench --bin plan_bench -- single DOMAIN PROBLEM [--astar] [--plan-file F]
//! cargo run --release -p faber-bench --bin plan_bench -- --derived [--timeout S]
//! ```
//!
//! `--derived` runs the domains with derived predicates instead
//! (`bench/data/pddl-derived/`): faber's GBFS h_FF against Fast Downward's
//! lama-first, solved counts and plan lengths (pyperplan has no derived
//! predicates).
//!
//! Every planner runs as its own process (faber as this binary in `single`
//! mode), so every time is whole-process wall time: reading, parsing,
//! grounding and search for faber; the Python start-up and translator too
//! for the peers. Problems alternate between planners. Each faber plan is
//! validated by faber's validator and, with `--peers`, by pyperplan's own
//! parser and grounder (a second opinion, `bench/pyperplan_validate.py`).

use faber_compiler::pddl;
use faber_compiler::span::SourceMap;
use faber_plan::{Algorithm, Heuristic, Limits, Options, Outcome};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("single") {
        return single(&args[1..]);
    }
    suite(&args)
}

/// Plans one problem; prints `solved LEN` / `unsolvable` / `limit`; exit 0 when solved.
fn single(args: &[String]) -> ExitCode {
    let (Some(dom), Some(prob)) = (args.first(), args.get(1)) else {
        eprintln!("usage: plan_bench single DOMAIN PROBLEM [--astar] [--plan-file F]");
        return ExitCode::from(2);
    };
    let astar = args.iter().any(|a| a == "--astar");
    let plan_file = args
        .iter()
        .position(|a| a == "--plan-file")
        .and_then(|i| args.get(i + 1));
    let (dt, pt) = match (std::fs::read_to_string(dom), std::fs::read_to_string(prob)) {
        (Ok(a), Ok(b)) => (a, b),
        _ => {
            eprintln!("cannot read {dom} or {prob}");
            return ExitCode::from(2);
        }
    };
    let mut map = SourceMap::new();
    let df = map.add(dom.clone(), dt.clone());
    let pf = map.add(prob.clone(), pt.clone());
    let ((ir, _), _) = match pddl::read_ir(df, &dt, pf, &pt).into_result() {
        Ok(x) => x,
        Err(e) => {
            for d in e {
                eprintln!("{}: {}", d.code, d.message);
            }
            return ExitCode::from(2);
        }
    };
    let opts = Options {
        algorithm: if astar {
            Algorithm::Astar
        } else {
            Algorithm::Gbfs
        },
        heuristic: if astar {
            Heuristic::LmCut
        } else {
            Heuristic::Ff
        },
        limits: Limits::default(),
    };
    let Some(problem) = ir.problems.first() else {
        return ExitCode::from(2);
    };
    match faber_plan::plan(&ir, problem, &opts) {
        Ok(r) => {
            let Outcome::Solved(steps) = &r.outcome else {
                let status = match r.outcome {
                    Outcome::Limit(_) => "limit",
                    _ => "unsolvable",
                };
                println!("{status} {}", r.outcome.reason().unwrap_or_default());
                return ExitCode::from(1);
            };
            // faber's names (`pick_up`): the second opinion reads `-` as `_`.
            let texts = faber_plan::texts(&ir, steps, None);
            if let Err(f) = faber_plan::validate(&ir, problem, steps) {
                println!("invalid {}", f.message(&texts));
                return ExitCode::from(3);
            }
            if let Some(f) = plan_file {
                let text: String = texts.iter().map(|s| format!("{s}\n")).collect();
                if std::fs::write(f, text).is_err() {
                    eprintln!("cannot write {f}");
                }
            }
            println!(
                "solved {} expanded {} facts {} operators {}",
                steps.len(),
                r.stats.expanded,
                r.grounding.facts,
                r.grounding.operators
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            println!("error {e}");
            ExitCode::from(2)
        }
    }
}

struct Run {
    solved: bool,
    secs: f64,
    length: Option<usize>,
}

/// Runs `cmd` to completion or `timeout`, whichever comes first. Its output
/// is discarded (never piped: a child filling an undrained pipe would block
/// and be timed as a timeout).
fn timed(mut cmd: Command, timeout: Duration) -> Run {
    let t0 = Instant::now();
    let failed = Run {
        solved: false,
        secs: 0.0,
        length: None,
    };
    let Ok(mut child) = cmd.stdout(Stdio::null()).stderr(Stdio::null()).spawn() else {
        return failed;
    };
    loop {
        match child.try_wait() {
            Ok(Some(status)) => {
                return Run {
                    solved: status.success(),
                    secs: t0.elapsed().as_secs_f64(),
                    length: None,
                };
            }
            Ok(None) if t0.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return Run {
                    secs: timeout.as_secs_f64(),
                    ..failed
                };
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(2)),
            Err(_) => return failed,
        }
    }
}

/// faber, as this binary in `single` mode, writing its plan to `plan`.
fn run_faber(
    me: &Path,
    domain: &Path,
    problem: &Path,
    plan: &Path,
    astar: bool,
    timeout: Duration,
) -> Run {
    let mut c = Command::new(me);
    c.arg("single")
        .arg(domain)
        .arg(problem)
        .arg("--plan-file")
        .arg(plan);
    if astar {
        c.arg("--astar");
    }
    let mut r = timed(c, timeout);
    r.length = if r.solved { plan_length(plan) } else { None };
    r
}

/// Fast Downward (`fd`, its `fast-downward.py`): A* LM-cut when `optimal`,
/// else lama-first; solved only when it wrote a plan.
fn run_fd(
    fd: &Path,
    domain: &Path,
    problem: &Path,
    tmp: &Path,
    optimal: bool,
    timeout: Duration,
) -> Run {
    let fd_plan = tmp.join("fd.plan");
    let _ = std::fs::remove_file(&fd_plan);
    let mut c = Command::new("python3");
    c.arg(fd)
        .arg("--overall-time-limit")
        .arg(format!("{}s", timeout.as_secs()))
        .arg("--plan-file")
        .arg(&fd_plan);
    if optimal {
        c.arg(domain)
            .arg(problem)
            .args(["--search", "astar(lmcut())"]);
    } else {
        c.args(["--alias", "lama-first"]).arg(domain).arg(problem);
    }
    c.current_dir(tmp);
    let mut r = timed(c, timeout + Duration::from_secs(5));
    r.length = if r.solved {
        plan_length(&fd_plan)
    } else {
        None
    };
    r.solved &= r.length.is_some();
    r
}

fn plan_length(path: &Path) -> Option<usize> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        text.lines()
            .filter(|l| l.trim_start().starts_with('('))
            .count(),
    )
}

fn fd_script() -> Option<PathBuf> {
    let out = Command::new("python3")
        .args([
            "-c",
            "import importlib.util as u; print(u.find_spec('up_fast_downward').submodule_search_locations[0])",
        ])
        .output()
        .ok()?;
    let dir = String::from_utf8(out.stdout).ok()?;
    let p = PathBuf::from(dir.trim()).join("downward/fast-downward.py");
    p.exists().then_some(p)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn suite(args: &[String]) -> ExitCode {
    let flag = |f: &str| args.iter().any(|a| a == f);
    let value = |f: &str| {
        args.iter()
            .position(|a| a == f)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    if flag("--derived") {
        let timeout = value("--timeout")
            .and_then(|s| s.parse().ok())
            .unwrap_or(60.0);
        return derived_suite(Duration::from_secs_f64(timeout));
    }
    let peers = flag("--peers");
    let optimal = flag("--optimal");
    let runs: usize = value("--runs").and_then(|s| s.parse().ok()).unwrap_or(1);
    let timeout = Duration::from_secs_f64(
        value("--timeout")
            .and_then(|s| s.parse().ok())
            .unwrap_or(60.0),
    );
    let dir = value("--dir")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("data/pddl"));
    let Ok(tsv) = std::fs::read_to_string(dir.join("OPTIMAL_PLAN_LENGTHS.tsv")) else {
        eprintln!(
            "cannot read {}: pass --dir to the benchmark folder",
            dir.join("OPTIMAL_PLAN_LENGTHS.tsv").display()
        );
        return ExitCode::from(2);
    };
    let Ok(me) = std::env::current_exe() else {
        return ExitCode::from(2);
    };
    let fd = if peers { fd_script() } else { None };
    if peers && fd.is_none() {
        eprintln!(
            "note: Fast Downward not found (pip install up-fast-downward); running without it"
        );
    }
    let validator = Path::new(env!("CARGO_MANIFEST_DIR")).join("pyperplan_validate.py");
    let tmp = std::env::temp_dir().join(format!("faber_bench_{}", std::process::id()));
    let _ = std::fs::create_dir_all(&tmp);
    let mode = if optimal {
        "A* LM-cut"
    } else {
        "GBFS h_FF / lama-first"
    };
    println!(
        "# faber plan benchmark ({mode}), timeout {} s, {runs} run(s), median wall time",
        timeout.as_secs_f64()
    );
    println!(
        "{:<12} {:<20} {:>4} | {:>8} {:>4} | {:>8} {:>4} | {:>8} {:>4} | second opinion",
        "domain", "problem", "opt", "faber s", "len", "pyper s", "len", "FD s", "len",
    );
    let mut tot = [0.0f64; 3];
    let mut cov = [0usize; 3];
    let mut n = 0;
    let mut opt_ok = 0;
    let mut opt_known = 0;
    let mut second_ok = 0;
    let mut failures = 0;
    for line in tsv.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cols: Vec<&str> = line.split('\t').collect();
        if cols.len() < 3 {
            continue;
        }
        let (dom_name, prob_name, opt) = (cols[0], cols[1], cols[2]);
        let domain = dir.join(dom_name).join("domain.pddl");
        let problem = dir.join(dom_name).join(format!("{prob_name}.pddl"));
        n += 1;
        let mut times: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut res: [Option<Run>; 3] = [None, None, None];
        let faber_plan = tmp.join(format!("{dom_name}_{prob_name}.faber.plan"));
        for _ in 0..runs {
            let r = run_faber(&me, &domain, &problem, &faber_plan, optimal, timeout);
            times[0].push(r.secs);
            res[0] = Some(r);
            if peers {
                let mut c = Command::new("pyperplan");
                if optimal {
                    c.args(["-s", "astar", "-H", "lmcut"]);
                } else {
                    c.args(["-s", "gbf", "-H", "hff"]);
                }
                c.arg(&domain).arg(&problem);
                let mut r = timed(c, timeout);
                let soln = PathBuf::from(format!("{}.soln", problem.display()));
                r.length = if r.solved { plan_length(&soln) } else { None };
                r.solved &= r.length.is_some();
                let _ = std::fs::remove_file(&soln);
                times[1].push(r.secs);
                res[1] = Some(r);
                if let Some(fd) = &fd {
                    let r = run_fd(fd, &domain, &problem, &tmp, optimal, timeout);
                    times[2].push(r.secs);
                    res[2] = Some(r);
                }
            }
        }
        let mut cells = Vec::new();
        for (i, r) in res.iter().enumerate() {
            match r {
                Some(r) => {
                    let t = median(times[i].clone());
                    tot[i] += t;
                    if r.solved {
                        cov[i] += 1;
                    }
                    let len = r.length.map_or("-".to_string(), |l| l.to_string());
                    cells.push(format!("{t:>8.3} {len:>4}"));
                }
                None => cells.push(format!("{:>8} {:>4}", "", "")),
            }
        }
        let flen = res[0].as_ref().and_then(|r| r.length);
        if let (Ok(o), Some(l)) = (opt.parse::<usize>(), flen) {
            opt_known += 1;
            if optimal && l == o {
                opt_ok += 1;
            } else if optimal {
                failures += 1;
            }
        }
        let second = if peers && flen.is_some() && validator.exists() {
            let out = Command::new("python3")
                .arg(&validator)
                .arg(&domain)
                .arg(&problem)
                .arg(&faber_plan)
                .output();
            match out {
                Ok(o) if o.status.success() => {
                    second_ok += 1;
                    "pyperplan: valid".to_string()
                }
                Ok(o) => {
                    failures += 1;
                    format!(
                        "pyperplan: INVALID {}",
                        String::from_utf8_lossy(&o.stdout).trim()
                    )
                }
                Err(e) => format!("pyperplan validator did not run: {e}"),
            }
        } else {
            String::new()
        };
        println!(
            "{dom_name:<12} {prob_name:<20} {opt:>4} | {} | {} | {} | {second}",
            cells[0], cells[1], cells[2]
        );
    }
    println!();
    println!("coverage: faber {}/{n}", cov[0]);
    if peers {
        println!(
            "coverage: pyperplan {}/{n}, Fast Downward {}/{n}",
            cov[1], cov[2]
        );
    }
    println!("total wall time: faber {:.2} s", tot[0]);
    if peers {
        println!(
            "total wall time: pyperplan {:.2} s, Fast Downward {:.2} s",
            tot[1], tot[2]
        );
        if tot[0] > 0.0 {
            println!(
                "ratio: pyperplan / faber = {:.1}x, Fast Downward / faber = {:.2}x",
                tot[1] / tot[0],
                tot[2] / tot[0]
            );
        }
        println!(
            "second opinion (pyperplan's grounder accepts faber's plan): {second_ok}/{}",
            cov[0]
        );
    }
    if optimal {
        println!("optimal lengths matching OPTIMAL_PLAN_LENGTHS.tsv: {opt_ok}/{opt_known} known");
    }
    let _ = std::fs::remove_dir_all(&tmp);
    if failures > 0 {
        println!("FAILURES: {failures}");
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}

/// `--derived`: every problem of `data/pddl-derived/*/`, faber (GBFS h_FF,
/// plans validated by faber's validator in `single`) beside Fast Downward
/// (lama-first) when it is installed.
fn derived_suite(timeout: Duration) -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/pddl-derived");
    let Ok(me) = std::env::current_exe() else {
        return ExitCode::from(2);
    };
    let fd = fd_script();
    let tmp = std::env::temp_dir().join(format!("faber_bench_derived_{}", std::process::id()));
    let _ = std::fs::create_dir_all(&tmp);
    let mut domains: Vec<PathBuf> = std::fs::read_dir(&root)
        .map(|r| {
            r.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default();
    domains.sort();
    println!(
        "# derived predicates: faber GBFS h_FF / Fast Downward lama-first, timeout {} s",
        timeout.as_secs_f64()
    );
    println!(
        "{:<14} {:<16} | {:>8} {:>4} | {:>8} {:>4}",
        "domain", "problem", "faber s", "len", "FD s", "len"
    );
    let (mut n, mut cov) = (0, [0usize; 2]);
    for dom in domains {
        let mut problems: Vec<PathBuf> = std::fs::read_dir(&dom)
            .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        problems
            .retain(|p| p.extension().is_some_and(|x| x == "pddl") && !p.ends_with("domain.pddl"));
        problems.sort();
        let domain = dom.join("domain.pddl");
        for problem in problems {
            n += 1;
            let plan = tmp.join("faber.plan");
            let mine = run_faber(&me, &domain, &problem, &plan, false, timeout);
            let mut cells = vec![cell(&mine)];
            cov[0] += usize::from(mine.solved);
            if let Some(fd) = &fd {
                let r = run_fd(fd, &domain, &problem, &tmp, false, timeout);
                cov[1] += usize::from(r.solved);
                cells.push(cell(&r));
            }
            let name = |p: &Path| {
                p.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            };
            println!(
                "{:<14} {:<16} | {}",
                name(&dom),
                name(&problem),
                cells.join(" | ")
            );
        }
    }
    println!();
    println!("coverage: faber {}/{n}", cov[0]);
    if fd.is_some() {
        println!("coverage: Fast Downward {}/{n}", cov[1]);
    } else {
        println!("note: Fast Downward not found (pip install up-fast-downward)");
    }
    let _ = std::fs::remove_dir_all(&tmp);
    if cov[0] == n {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn cell(r: &Run) -> String {
    let len = r.length.map_or("-".to_string(), |l| l.to_string());
    format!("{:>8.3} {len:>4}", r.secs)
}
