//! Parse + check throughput on a generated domain of 100,000 clauses.
//!
//! Run with `cargo bench -p faber-compiler --bench parse_check`. Prints the
//! time of each of several runs, the median, and lines and clauses per second.
//! Nothing is asserted: these machines are shared and noisy.

use faber_compiler::resolve::NoFiles;
use faber_compiler::{SourceMap, compile};
use std::fmt::Write;
use std::time::Instant;

fn generate(clauses: usize) -> String {
    let mut s = String::new();
    let nodes = 1000;
    s.push_str("module bench;\n\nsort node <: object;\nsort colour = red | green | blue;\n\n");
    for i in 0..nodes {
        let _ = writeln!(s, "object n{i}: node;");
    }
    s.push_str(
        "\nderived edge(a: node, b: node);\nderived path(a: node, b: node);\n\
         derived coloured(a: node, c: colour);\nderived weight(a: node, w: number);\n\n",
    );
    let colours = ["red", "green", "blue"];
    for i in 0..clauses {
        let a = i % nodes;
        let b = (i * 7 + 3) % nodes;
        match i % 5 {
            0 | 1 => {
                let _ = writeln!(s, "edge(n{a}, n{b}).");
            }
            2 => {
                let _ = writeln!(s, "coloured(n{a}, {}).", colours[i % 3]);
            }
            3 => {
                let _ = writeln!(s, "weight(n{a}, {}.5).", i % 100);
            }
            _ => {
                let _ = writeln!(
                    s,
                    "path(X, Y) :-\n    edge(X, Z),\n    coloured(Z, C),\n    C \\= red,\n    weight(Z, W),\n    W < {},\n    path(Z, Y).",
                    i % 100
                );
            }
        }
    }
    s
}

/// This process's CPU time (user + system) in seconds, from `/proc/self/stat`
/// (on a shared machine, wall time includes waiting for a core; CPU time
/// does not). `None` where `/proc` is not there.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name, which is in parentheses.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() {
    let n: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(100_000);
    let text = generate(n);
    let lines = text.lines().count();
    let mut times = vec![];
    let mut cpu_times = vec![];
    for run in 0..5 {
        let mut sources = SourceMap::new();
        let root = sources.add("bench.fab", text.clone());
        let t = Instant::now();
        let c0 = cpu_seconds();
        let faber_compiler::Reported {
            value: domain,
            diagnostics: diags,
        } = compile(&mut sources, root, &mut NoFiles);
        let dt = t.elapsed().as_secs_f64();
        if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
            cpu_times.push(b - a);
        }
        let errors = diags.iter().filter(|d| d.is_error()).count();
        assert!(
            domain.is_some() && errors == 0,
            "generated domain must check: {:?}",
            diags.first()
        );
        println!(
            "run {run}: {dt:.3} s wall, {:.2} s cpu",
            cpu_times.last().copied().unwrap_or(f64::NAN)
        );
        times.push(dt);
    }
    times.sort_by(f64::total_cmp);
    cpu_times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    if let Some(c) = cpu_times.get(cpu_times.len() / 2) {
        println!(
            "median cpu time {c:.2} s: {:.0} lines/s, {:.0} clauses/s of cpu",
            lines as f64 / c,
            n as f64 / c
        );
    }
    println!(
        "parse+check {n} clauses ({lines} lines, {:.1} MB): median wall {median:.3} s, {:.0} lines/s, {:.0} clauses/s",
        text.len() as f64 / 1e6,
        lines as f64 / median,
        n as f64 / median
    );
}
