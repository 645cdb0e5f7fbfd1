//! Compiling a file, and loading a domain with the problem a command names:
//! what `faber plan`, `faber validate` and `faber pddl export` take.
//!
//! DOMAIN is a `.fab` file or a PDDL domain. For faber, PROBLEM is the
//! name of one of the file's `problem` items (optional when there is only
//! one), or a `.fab` file that `use`s the domain and holds one problem.
//! For PDDL, PROBLEM is the problem file; the plan's names can then be
//! written back in the PDDL input's spelling ([`Loaded::names`]).

use crate::{Error, FsLoader, PddlNames};
use faber_compiler::diag::Diagnostic;
use faber_compiler::{SourceMap, ir, pddl};
use std::path::{Path, PathBuf};

/// True for a `.pddl` file (any case).
pub fn is_pddl(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pddl"))
}

/// Compiles one root file read through `loader`: its IR (when it has no
/// errors) and its diagnostics. `Err` only when the file cannot be read.
pub fn compile_file(
    sources: &mut SourceMap,
    loader: &mut FsLoader,
    path: &Path,
) -> Result<faber_compiler::Reported<ir::Domain>, Error> {
    let (root, not_utf8) = loader.read_source(sources, path)?;
    if let Some(d) = not_utf8 {
        return Ok(faber_compiler::Reported::failed(vec![d]));
    }
    Ok(faber_compiler::compile(sources, root, loader))
}

/// A domain with the problem chosen.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The compiled domain.
    pub domain: ir::Domain,
    /// Index of the chosen problem in `domain.problems`.
    pub problem: usize,
    /// For PDDL inputs, how the input spelt the names faber renamed.
    pub names: Option<PddlNames>,
    /// The warnings found (there are no errors).
    pub warnings: Vec<Diagnostic>,
}

/// Reads and compiles DOMAIN and PROBLEM (see the module doc), adding
/// every file read to `sources`.
pub fn load_problem(
    sources: &mut SourceMap,
    loader: &mut FsLoader,
    domain: &Path,
    problem: Option<&str>,
) -> Result<Loaded, Error> {
    if is_pddl(domain) {
        let Some(problem) = problem else {
            return Err(Error::usage(
                "a PDDL domain needs a PDDL problem file as PROBLEM",
            ));
        };
        return load_pddl(sources, loader, domain, Path::new(problem));
    }
    // faber: PROBLEM is a `.fab` file that uses the domain, or a problem
    // name; DOMAIN a `.fab` file or the folder holding it.
    let (root, name) = match problem {
        Some(p) if p.ends_with(".fab") => (PathBuf::from(p), None),
        other => (crate::domain_file(domain)?, other),
    };
    let faber_compiler::Reported {
        value: ir,
        diagnostics: diags,
    } = compile_file(sources, loader, &root)?;
    let Some(ir) = ir else {
        return Err(Error::Invalid(diags));
    };
    match choose(&ir, name, &root) {
        Ok(problem) => Ok(Loaded {
            domain: ir,
            problem,
            names: None,
            warnings: diags,
        }),
        Err(message) => Err(Error::Usage {
            message,
            diagnostics: diags,
        }),
    }
}

fn load_pddl(
    sources: &mut SourceMap,
    loader: &FsLoader,
    domain: &Path,
    problem: &Path,
) -> Result<Loaded, Error> {
    let (df, bad_domain) = loader.read_source(sources, domain)?;
    let (pf, bad_problem) = loader.read_source(sources, problem)?;
    let not_utf8: Vec<Diagnostic> = bad_domain.into_iter().chain(bad_problem).collect();
    if !not_utf8.is_empty() {
        return Err(Error::Invalid(not_utf8));
    }
    let (dt, pt) = (&sources.get(df).text, &sources.get(pf).text);
    match pddl::read_ir(df, dt, pf, pt).into_result() {
        Ok(((ir, names), warnings)) => Ok(Loaded {
            domain: ir,
            problem: 0,
            names: Some(names),
            warnings,
        }),
        Err(diags) => Err(Error::Invalid(diags)),
    }
}

/// The index of the problem `name` (or of the only problem) of `ir`, or
/// why there is none, listing the problems there are.
fn choose(ir: &ir::Domain, name: Option<&str>, root: &Path) -> Result<usize, String> {
    let names: Vec<&str> = ir.problems.iter().map(|p| ir.name(p.name)).collect();
    let index = match name {
        Some(n) => names.iter().position(|m| *m == n),
        None if names.len() == 1 => Some(0),
        None => None,
    };
    index.ok_or_else(|| {
        let what = match name {
            Some(n) => format!("no problem named `{n}` in {}", root.display()),
            None if names.is_empty() => format!("{} has no `problem` item", root.display()),
            None => format!("{} has several problems; name one", root.display()),
        };
        if names.is_empty() {
            what
        } else {
            format!("{what} (problems: {})", names.join(", "))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain_with(problems: &[&str]) -> ir::Domain {
        let mut text = String::from("module m;\nsort block <: object;\nderived clear(x: block);\n");
        for p in problems {
            text.push_str(&format!(
                "problem {p} {{\n    object {p}_a: block;\n    init: clear({p}_a);\n    goal: clear({p}_a);\n}}\n"
            ));
        }
        let mut sources = SourceMap::new();
        let root = sources.add("m.fab", text);
        let faber_compiler::Reported {
            value: d,
            diagnostics: diags,
        } = faber_compiler::compile(&mut sources, root, &mut faber_compiler::resolve::NoFiles);
        d.unwrap_or_else(|| panic!("{diags:#?}"))
    }

    #[test]
    fn a_problem_is_chosen_by_name_or_as_the_only_one_and_otherwise_the_problems_are_listed() {
        let root = Path::new("m.fab");
        let one = domain_with(&["p"]);
        assert_eq!(choose(&one, None, root), Ok(0));
        let two = domain_with(&["p", "q"]);
        assert_eq!(choose(&two, Some("q"), root), Ok(1));
        assert_eq!(
            choose(&two, None, root),
            Err("m.fab has several problems; name one (problems: p, q)".into())
        );
        assert_eq!(
            choose(&two, Some("r"), root),
            Err("no problem named `r` in m.fab (problems: p, q)".into())
        );
        assert_eq!(
            choose(&domain_with(&[]), None, root),
            Err("m.fab has no `problem` item".into())
        );
    }

    #[test]
    fn a_pddl_domain_without_a_problem_file_is_a_usage_error() {
        let mut sources = SourceMap::new();
        let got = load_problem(
            &mut sources,
            &mut FsLoader::new(),
            Path::new("d.PDDL"),
            None,
        );
        assert!(
            matches!(&got, Err(Error::Usage { message, .. }) if message.contains("PDDL problem file")),
            "{got:?}"
        );
    }
}
