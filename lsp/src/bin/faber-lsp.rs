//! `faber-lsp`: the language server on its own, the same code as `faber
//! lsp` (which editors start), for this crate's protocol tests and bench
//! to spawn a binary Cargo built for them.

fn main() -> std::process::ExitCode {
    let options = faber_lsp::Options {
        test_hooks: std::env::var_os("FABER_LSP_TEST_HOOKS").is_some(),
        ..faber_lsp::Options::default()
    };
    std::panic::set_hook(Box::new(|info| {
        eprintln!("faber-lsp: internal error: {info}")
    }));
    match faber_lsp::serve_stdio(&options, &mut |line| eprintln!("{line}")) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("faber-lsp: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
