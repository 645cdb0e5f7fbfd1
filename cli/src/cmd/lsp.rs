//! `faber lsp`: the language server over standard input and output
//! (`faber_lsp`); its log lines go to standard error.

use super::Exit;
use std::path::PathBuf;

/// Arguments of `faber lsp`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "An editor starts it and speaks LSP over stdin/stdout; logs go to stderr.\n\nExamples:\n  faber lsp\n  faber lsp --stdlib-dir stdlib-cache\n\nNeovim: vim.lsp.start({ name = 'faber', cmd = { 'faber', 'lsp' } })"
)]
pub struct Args {
    /// Where to write the read-only copies of the stdlib that definitions
    /// point into (default: $FABER_STDLIB_DIR, else $XDG_CACHE_HOME/faber/stdlib/…).
    #[arg(long, value_name = "DIR")]
    pub stdlib_dir: Option<PathBuf>,
    /// Milliseconds to wait after a change for more changes before checking.
    #[arg(long, value_name = "MS", default_value_t = 2)]
    pub debounce: u64,
}

/// Runs `faber lsp` until the client says `exit` or closes the stream.
pub fn run(args: &Args) -> Exit {
    let options = faber_lsp::Options {
        stdlib_dir: args.stdlib_dir.clone(),
        debounce: std::time::Duration::from_millis(args.debounce),
        test_hooks: std::env::var_os("FABER_LSP_TEST_HOOKS").is_some(),
    };
    match faber_lsp::serve_stdio(&options, &mut |line| eprintln!("{line}")) {
        Ok(()) => Exit::Ok,
        Err(e) => super::usage(format!("lsp: {e}")),
    }
}
