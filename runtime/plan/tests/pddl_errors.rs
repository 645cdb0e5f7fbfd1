//! Data-driven PDDL error cases: every file in `tests/pddl/errors/` states
//! the code and line:column it must be reported with (see the folder's
//! README).

use faber_compiler::diag::Diagnostic;
use faber_compiler::pddl::read;
use faber_compiler::span::SourceMap;
use std::path::PathBuf;

fn run_case(dir: &std::path::Path, name: &str, text: &str) -> Result<(), String> {
    let expect = text
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("; expect: "))
        .ok_or(format!("{name}: first line must be `; expect: …`"))?
        .trim()
        .to_string();
    let mut map = SourceMap::new();
    let diags: Vec<Diagnostic> = match text
        .lines()
        .nth(1)
        .and_then(|l| l.strip_prefix("; domain: "))
    {
        Some(dom) => {
            let dt = std::fs::read_to_string(dir.join(dom.trim()))
                .map_err(|e| format!("{name}: {e}"))?;
            let df = map.add(dom.trim(), dt.clone());
            let (d, _) = read::read_domain(df, &dt)
                .into_result()
                .map_err(|e| format!("{name}: domain fails: {e:?}"))?;
            let f = map.add(name, text.to_string());
            match read::read_problem(f, text, &d).into_result() {
                Ok((_, w)) => w,
                Err(e) => e,
            }
        }
        None => {
            let f = map.add(name, text.to_string());
            match read::read_domain(f, text).into_result() {
                Ok((_, w)) => w,
                Err(e) => e,
            }
        }
    };
    if expect == "ok" {
        return if diags.is_empty() {
            Ok(())
        } else {
            Err(format!("{name}: unexpected {diags:#?}"))
        };
    }
    // An `E…` expectation is about the first error (warnings may come before it).
    let first = if expect.starts_with('E') {
        diags.iter().find(|d| d.is_error())
    } else {
        diags.first()
    };
    let Some(d) = first else {
        return Err(format!("{name}: expected {expect}, got nothing"));
    };
    let (line, col) = map.get(d.primary.file).line_col(d.primary.start as usize);
    let got = format!("{} at {line}:{col}", d.code);
    if got == expect {
        Ok(())
    } else {
        Err(format!(
            "{name}: expected {expect}, got {got} ({})",
            d.message
        ))
    }
}

#[test]
fn every_pddl_error_case_reports_its_code_at_its_place() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/pddl/errors");
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "pddl"))
        .collect();
    entries.sort();
    assert!(
        entries.len() >= 10,
        "expected the error cases in {}",
        dir.display()
    );
    let failures: Vec<String> = entries
        .iter()
        .filter_map(|p| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let text = std::fs::read_to_string(p).ok()?;
            run_case(&dir, &name, &text).err()
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}
