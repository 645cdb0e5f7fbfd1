//! The validator's codes (`E0808`–`E0810`) are registered with the other
//! PDDL codes in `faber_compiler::codes::PDDL`, whose test reads every
//! example; this one replays those three codes' examples (a domain, a
//! problem and a plan, split by `codes::pddl_example`) through the
//! validator: the erroneous plan must fail with its code, the corrected
//! one must be valid. Both replays give the same code: the one on the IR
//! ([`faber_plan::validate`]) and the one on the files as written
//! ([`faber_plan::validate::adl::validate_written`], `faber validate`'s
//! for ADL domains).

use faber_compiler::codes::{PDDL, examples, pddl_example};
use faber_compiler::pddl::{self, plan::read_plan};
use faber_compiler::span::{FileId, Span};
use faber_plan::{resolve, validate};

/// The codes the validator reports.
const VALIDATOR_CODES: [&str; 3] = ["E0808", "E0809", "E0810"];

/// The code validating an example's plan gives (`None` for a valid plan),
/// or why the example could not be read.
fn validated(block: &str) -> Result<Option<&'static str>, String> {
    let parts = pddl_example(block);
    let (Some(domain), Some(problem), Some(plan)) = (parts.domain, parts.problem, parts.plan)
    else {
        return Err("needs a domain, a problem and a plan".into());
    };
    let ((d, _), _) = pddl::read_ir(FileId(0), &domain, FileId(1), &problem)
        .into_result()
        .map_err(|e| format!("does not read: {e:?}"))?;
    let (written, _) = read_plan(FileId(2), &plan)
        .into_result()
        .map_err(|e| format!("plan: {e:?}"))?;
    let p = &d.problems[0];
    let failure = match resolve(&d, p, &written) {
        Ok(steps) => validate(&d, p, &steps).err(),
        Err(f) => Some(f),
    };
    let (md, _) = pddl::read::read_domain(FileId(0), &domain)
        .into_result()
        .map_err(|e| format!("does not read: {e:?}"))?;
    let (mp, _) = pddl::read::read_problem(FileId(1), &problem, &md)
        .into_result()
        .map_err(|e| format!("does not read: {e:?}"))?;
    let as_written = faber_plan::validate::adl::validate_written(&md, &mp, &written).err();
    let spans: Vec<Span> = written.iter().map(|s| s.span).collect();
    let whole = Span::new(FileId(2), 0, plan.len());
    let code = |f: Option<faber_plan::Failure>| f.map(|f| f.diagnostic(&[], &spans, whole).code);
    let (a, b) = (code(failure), code(as_written));
    if a != b {
        return Err(format!("the IR replay gives {a:?}, the written one {b:?}"));
    }
    Ok(a)
}

#[test]
fn validator_examples_report_their_code_and_fixes_are_valid() {
    let mut wrong = vec![];
    for c in PDDL.iter().filter(|c| VALIDATOR_CODES.contains(&c.code)) {
        let blocks = examples(c.explanation);
        let [bad, good, ..] = blocks.as_slice() else {
            wrong.push(format!("{}: needs two examples", c.code));
            continue;
        };
        match validated(bad) {
            Ok(Some(code)) if code == c.code => {}
            got => wrong.push(format!("{}: the erroneous plan gives {got:?}", c.code)),
        }
        match validated(good) {
            Ok(None) => {}
            got => wrong.push(format!("{}: the corrected plan gives {got:?}", c.code)),
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert_eq!(
        PDDL.iter()
            .filter(|c| VALIDATOR_CODES.contains(&c.code))
            .count(),
        3,
        "every validator code has an entry"
    );
}
