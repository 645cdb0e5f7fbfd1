//! faber's language server, `faber lsp`: the compiler's diagnostics,
//! names and printer behind the Language Server Protocol (synchronous,
//! on `lsp-server`; see `lsp/README.md` for what editors need to know).
//!
//! It reaches the compiler only through its public API
//! (`faber_compiler::ide`: the analysis of a root file with its partial
//! IR, the definition table and the index of every name; the line index
//! in UTF-16 columns; `print` for formatting), so there is no second
//! parser or checker. Capabilities: full text sync; diagnostics on open
//! and change (coalesced and debounced) with codes, related information
//! and an explanation link; hover; go to definition; references; rename of
//! predicates, sorts and variables; completion; formatting (document and
//! range); document and workspace symbols; semantic tokens.
//!
//! Modules: [`transport`] (framing that survives bad input), [`world`]
//! (documents over the disk, snapshots, span ↔ range), [`stdlib`] (the
//! read-only stdlib copies and explanation files), [`diagnostics`],
//! [`hover`], [`nav`] (definition, references, rename, symbols),
//! [`complete`], [`format`], [`semantic`], and `server` (the loop).
//!
//! Library crate rules hold: it prints nothing (logging goes through the
//! caller's callback); it does the file IO a server must (reading the
//! workspace's files, writing the stdlib's copies).

pub mod complete;
pub mod diagnostics;
pub mod format;
pub mod hover;
pub mod nav;
pub mod semantic;
mod server;
pub mod stdlib;
pub mod transport;
pub mod world;

pub use server::capabilities;

use std::path::PathBuf;
use std::time::Duration;

/// How the server runs.
#[derive(Debug, Clone)]
pub struct Options {
    /// Where the stdlib's read-only copies go (see [`stdlib`]); the
    /// default folder when `None`.
    pub stdlib_dir: Option<PathBuf>,
    /// How long after the last change diagnostics wait for more changes.
    pub debounce: Duration,
    /// Accept the `faber/panic` request, which panics (for the tests of
    /// the panic handling).
    pub test_hooks: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            stdlib_dir: None,
            debounce: Duration::from_millis(2),
            test_hooks: false,
        }
    }
}

/// Serves one client on `conn` until it says `exit` or goes away.
/// `log` receives one line per event worth a line on standard error.
pub fn serve(
    conn: lsp_server::Connection,
    options: &Options,
    log: &mut dyn FnMut(&str),
) -> Result<(), String> {
    let stdlib = match stdlib::Stdlib::materialise(options.stdlib_dir.clone()) {
        Ok(s) => s,
        Err(e) => {
            log(&format!("faber lsp: {e}; using the temporary folder"));
            let dir = std::env::temp_dir().join(format!("faber-stdlib-{}", std::process::id()));
            stdlib::Stdlib::materialise(Some(dir))?
        }
    };
    let world = world::Workspace::new(stdlib);
    server::Server::new(conn, world, options, log).run()
}

/// Serves one client over standard input and output.
pub fn serve_stdio(options: &Options, log: &mut dyn FnMut(&str)) -> Result<(), String> {
    let (conn, threads) = transport::stdio();
    let r = serve(conn, options, log);
    threads.join();
    r
}
