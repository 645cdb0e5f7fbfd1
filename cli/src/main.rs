//! The `faber` command line: the only part of faber that does terminal IO.
//!
//! Each subcommand lives in `cmd/` and ends with an exit code
//! (`cmd::Exit`); diagnostics are rendered in `render.rs`; files are found,
//! read and written (atomically) by the `faber_driver` library.

mod cmd;
mod document;
mod learning;
mod plot;
mod progress;
mod render;
mod setup;
mod svg;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// The version and the commit it was built from (`cli/build.rs`).
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("FABER_COMMIT"), ")");

/// faber: write, check, plan and learn robot tool use.
#[derive(Parser, Debug)]
#[command(
    name = "faber",
    version = VERSION,
    about,
    long_about = None,
    after_help = "Examples:\n  \
    faber check domains/tube_pull\n  \
    faber plan domains/blocks/blocks.fab sussman\n  \
    faber sim domains/tube_pull --seed 3\n  \
    faber query examples/family.pl 'ancestor(tom, X)'\n  \
    faber explain E0204\n\n\
    Each command's --help has examples of its own. --json makes a command\n\
    print one JSON document (docs/json.md)."
)]
struct Cli {
    /// No progress on standard error (results, warnings and errors are
    /// still printed).
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check files for errors (exit 0 clean, 1 errors, 2 usage).
    Check(cmd::check::Args),
    /// Compile a file to its IR as JSON.
    Compile(cmd::compile::Args),
    /// Compare the hypotheses and clauses of two files (exit 0 same, 1 different).
    Diff(cmd::diff::Args),
    /// Draw a state, a scene or a tool from above as SVG.
    Draw(cmd::draw::Args),
    /// Run a learned hypothesis on random situations: its success rate.
    Eval(cmd::eval::Args),
    /// Explain a diagnostic code.
    Explain(cmd::explain::Args),
    /// Rewrite files in the canonical layout (`--check` to only look).
    Fmt(cmd::fmt::Args),
    /// Perceive a scene through its camera; print the state (or a scene).
    Perceive(cmd::perceive::Args),
    /// Record a teacher's demonstration in simulation.
    Demo(cmd::demo::Args),
    /// Learn a tool-use concept by experiments: the paper's experiment.
    Learn(cmd::learn::Args),
    /// Run the language server (LSP over stdin/stdout) for editors.
    Lsp(cmd::lsp::Args),
    /// Find a plan for a problem (faber or PDDL inputs).
    Plan(cmd::plan::Args),
    /// Run a trial in the simulated world: plan, solve, act, judge.
    Sim(cmd::sim::Args),
    /// Learn once per seed and evaluate each on held-out scenes, here or on Slurm.
    Study(cmd::study::Args),
    /// Check a plan step by step against a domain and problem.
    Validate(cmd::validate::Args),
    /// Import PDDL into faber, or export faber to PDDL.
    Pddl(cmd::pddl::Args),
    /// Answer a goal against a `.pl` program or a `.fab` domain.
    Query(cmd::query::QueryArgs),
    /// Test hypotheses' hs and hg on their labelled examples.
    Test(cmd::test::Args),
}

fn main() -> ExitCode {
    // Output cut short by the reader (`faber plan … | head`) is not an error
    // of faber's: end quietly, as a program killed by SIGPIPE would. Any other
    // panic is a bug: say so, without Rust's backtrace noise.
    std::panic::set_hook(Box::new(|info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied());
        if !is_broken_pipe(msg) {
            eprintln!(
                "faber: internal error: {info}\nthis is a bug in faber; please report it with the input that caused it"
            );
        }
    }));
    match std::panic::catch_unwind(run) {
        Ok(code) => code,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| payload.downcast_ref::<&str>().copied());
            if is_broken_pipe(msg) {
                return ExitCode::from(141);
            }
            // `--json` promised one document: the error document, exit 101.
            document::error("internal error: this is a bug in faber");
            document::end(101);
            ExitCode::from(101)
        }
    }
}

fn is_broken_pipe(msg: Option<&str>) -> bool {
    msg.is_some_and(|m| m.contains("Broken pipe"))
}

fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            let exit = if e.use_stderr() {
                let args: Vec<String> = std::env::args().collect();
                let text = e.render().to_string();
                document::argument_error(&args, text.lines().next().unwrap_or_default());
                cmd::Exit::Usage
            } else {
                cmd::Exit::Ok
            };
            return exit.into();
        }
    };
    progress::set_quiet(cli.quiet);
    // Every command returns an `Exit`, after which a `--json` run that
    // printed no document prints the error document (`document::end`).
    let exit = match &cli.command {
        Command::Explain(a) => cmd::explain::run(a),
        Command::Check(a) => cmd::check::run(a),
        Command::Compile(a) => cmd::compile::run(a),
        Command::Diff(a) => cmd::diff::run(a),
        Command::Draw(a) => cmd::draw::run(a),
        Command::Eval(a) => cmd::eval::run(a),
        Command::Fmt(a) => cmd::fmt::run(a),
        Command::Perceive(a) => cmd::perceive::run(a),
        Command::Learn(a) => cmd::learn::run(a),
        Command::Lsp(a) => cmd::lsp::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Plan(a) => cmd::plan::run(a),
        Command::Sim(a) => cmd::sim::run(a),
        Command::Study(a) => cmd::study::run(a),
        Command::Validate(a) => cmd::validate::run(a),
        Command::Pddl(a) => cmd::pddl::run(a),
        Command::Query(a) => cmd::query::run(a),
        Command::Test(a) => cmd::test::run(a),
    };
    document::end(exit.code());
    exit.into()
}
