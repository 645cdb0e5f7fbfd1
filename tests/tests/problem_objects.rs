//! A problem's objects are the domain's and its own, never another
//! problem's locals (the planner grounds over them).

use faber_compiler::resolve::NoFiles;
use faber_compiler::{SourceMap, compile};

#[test]
fn each_problem_sees_its_own_locals_only() {
    let src = "sort block <: object;\nobject shared: block;\nderived clear(x: block);\n\
               problem one { object a: block; init: clear(a); goal: clear(shared); }\n\
               problem two { object b: block; init: clear(b); goal: clear(shared); }\n";
    let mut sources = SourceMap::new();
    let root = sources.add("p.fab", src);
    let faber_compiler::Reported {
        value: d,
        diagnostics: diags,
    } = compile(&mut sources, root, &mut NoFiles);
    assert!(diags.is_empty(), "{diags:#?}");
    let d = d.expect("compiles");
    let names = |i: usize| -> Vec<String> {
        d.problems[i]
            .objects
            .iter()
            .map(|o| d.name(d.objects[o.0 as usize].name).to_string())
            .collect()
    };
    assert_eq!(names(0), ["shared", "a"]);
    assert_eq!(names(1), ["shared", "b"]);
}
