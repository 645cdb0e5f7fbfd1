//! Every example of the language reference (`docs/reference.md`) is a
//! whole file that compiles with no diagnostic at all (with the stdlib and
//! no other file) and is already in `faber fmt`'s layout: each fenced block
//! whose info string is `fab`. Fragments and wrong examples are `text`
//! blocks, which this test does not read.

use faber_compiler::resolve::NoFiles;
use faber_compiler::{SourceMap, compile, print, syntax};

/// The reference's `fab` blocks: (line of the opening fence, text).
fn examples(doc: &str) -> Vec<(usize, String)> {
    let mut out = vec![];
    let mut open: Option<(usize, String)> = None;
    for (i, line) in doc.lines().enumerate() {
        match &mut open {
            None if line.trim_start() == "```fab" => open = Some((i + 1, String::new())),
            Some((at, text)) if line.trim_start() == "```" => {
                out.push((*at, std::mem::take(text)));
                open = None;
            }
            Some((_, text)) => {
                text.push_str(line);
                text.push('\n');
            }
            None => {}
        }
    }
    assert!(open.is_none(), "a `fab` block is never closed");
    out
}

#[test]
fn every_example_of_the_reference_compiles_cleanly_and_is_formatted() {
    let path = faber_tests::workspace_root().join("docs/reference.md");
    let doc = std::fs::read_to_string(&path).expect("docs/reference.md");
    let found = examples(&doc);
    assert!(
        found.len() >= 20,
        "the reference has an example per item: {} found",
        found.len()
    );
    let mut failures = vec![];
    for (line, text) in &found {
        let mut sources = SourceMap::new();
        let id = sources.add(format!("reference.md:{line}"), text.clone());
        let reported = compile(&mut sources, id, &mut NoFiles);
        if !reported.diagnostics.is_empty() || reported.value.is_none() {
            failures.push(format!(
                "line {line}: {:?}",
                reported
                    .diagnostics
                    .iter()
                    .map(|d| format!("{} {}", d.code, d.message))
                    .collect::<Vec<_>>()
            ));
            continue;
        }
        let (module, _) = syntax::parse(id, text);
        let formatted = print::module(&module, text);
        if &formatted != text {
            failures.push(format!(
                "line {line}: not in `faber fmt`'s layout:\n{formatted}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
