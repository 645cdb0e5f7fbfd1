//! Plans in PDDL plan format: one `(action obj …)` per line.
//!
//! Accepted as other planners write them: `;` comments (Fast Downward's
//! `; cost = 6 (unit cost)`), a step number or time before a colon
//! (`0: (pick a)`, `1.000: (pick a) [1.000]`), a bracketed duration after
//! the step. Names are mangled like PDDL imports ([`super::mangle`]) so that
//! a plan written for the PDDL names validates against the imported domain.

use super::mangle;
use crate::diag::Diagnostic;
use crate::span::{FileId, Span};

/// One ground step of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The action's faber name.
    pub action: String,
    /// Its arguments' faber names.
    pub args: Vec<String>,
    /// The step as written (`(pick-up a)`).
    pub text: String,
    /// Where.
    pub span: Span,
}

/// Reads a plan file: its steps when it reads without errors.
pub fn read_plan(file: FileId, text: &str) -> crate::Reported<Vec<Step>> {
    match plan_inner(file, text) {
        Ok(steps) => crate::Reported::new(Some(steps), vec![]),
        Err(errors) => crate::Reported::failed(errors),
    }
}

fn plan_inner(file: FileId, text: &str) -> Result<Vec<Step>, Vec<Diagnostic>> {
    let mut steps = Vec::new();
    let mut errs = Vec::new();
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let line_start = offset;
        offset += raw.len();
        let line = raw.split(';').next().unwrap_or("");
        let trimmed = line.trim_end();
        if trimmed.trim().is_empty() {
            continue;
        }
        let Some(open) = trimmed.find('(') else {
            let lead = trimmed.len() - trimmed.trim_start().len();
            errs.push(
                Diagnostic::error(
                    "E0807",
                    Span::new(file, line_start + lead, line_start + trimmed.len()),
                    "expected a plan step `(action obj …)`",
                )
                .with_help("write one parenthesised ground action per line"),
            );
            continue;
        };
        let prefix = trimmed[..open].trim();
        if !(prefix.is_empty()
            || prefix
                .strip_suffix(':')
                .is_some_and(|n| n.trim().parse::<f64>().is_ok()))
        {
            errs.push(Diagnostic::error(
                "E0807",
                Span::new(file, line_start, line_start + open),
                format!("unexpected `{prefix}` before a plan step"),
            ).with_help("only a step number or time with a colon may precede a step, as in `0: (pick a)`"));
            continue;
        }
        let Some(close) = trimmed[open..].find(')').map(|c| c + open) else {
            errs.push(
                Diagnostic::error(
                    "E0807",
                    Span::new(file, line_start + open, line_start + open + 1),
                    "plan step is never closed",
                )
                .with_help("add the `)` at the end of the step"),
            );
            continue;
        };
        let rest = trimmed[close + 1..].trim();
        if !(rest.is_empty() || (rest.starts_with('[') && rest.ends_with(']'))) {
            errs.push(Diagnostic::error(
                "E0807",
                Span::new(file, line_start + close + 1, line_start + trimmed.len()),
                format!("unexpected `{rest}` after a plan step"),
            ));
            continue;
        }
        let inner = &trimmed[open + 1..close];
        if inner.contains('(') {
            errs.push(Diagnostic::error(
                "E0807",
                Span::new(file, line_start + open, line_start + close + 1),
                "a plan step is one flat list `(action obj …)`",
            ));
            continue;
        }
        let mut words = inner.split_whitespace();
        let Some(action) = words.next() else {
            errs.push(Diagnostic::error(
                "E0807",
                Span::new(file, line_start + open, line_start + close + 1),
                "empty plan step",
            ));
            continue;
        };
        steps.push(Step {
            action: mangle(action),
            args: words.map(mangle).collect(),
            text: trimmed[open..=close].to_string(),
            span: Span::new(file, line_start + open, line_start + close + 1),
        });
    }
    if errs.is_empty() {
        Ok(steps)
    } else {
        Err(errs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_formats_other_planners_write() {
        let text = "; a plan\n(pick-up A)\n0: (stack a b)\n1.000: (unstack b c) [1.000]\n; cost = 3 (unit cost)\n";
        let s = read_plan(FileId(0), text).value.expect("reads");
        assert_eq!(s.len(), 3);
        assert_eq!(s[0].action, "pick_up");
        assert_eq!(s[0].args, vec!["a"]);
        assert_eq!(&text[s[1].span.range()], "(stack a b)");
        assert_eq!(s[2].args, vec!["b", "c"]);
    }

    #[test]
    fn malformed_steps_are_errors_at_their_line() {
        let text = "(pick a)\n(stack a b\nhello\n";
        let e = read_plan(FileId(0), text).into_result().expect_err("bad");
        assert_eq!(e.len(), 2);
        assert!(e.iter().all(|d| d.code == "E0807"));
        assert_eq!(e[0].primary.start, 9);
        assert_eq!(&text[e[1].primary.range()], "hello");
    }
}
