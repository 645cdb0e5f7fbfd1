//! Protocol tests: the server binary over its real stdio, driven with
//! JSON-RPC on a copy of `domains/tube_pull`. Each test asserts the
//! results an editor would show: diagnostics at their ranges with their
//! codes, hover text, definition locations (into the stdlib's read-only
//! copies too), references across files, completion in argument position,
//! rename (and its refusals), and formatting to exactly the canonical text.

use crate::common::{Client, pos_of, tube_pull_copy, uri};
use serde_json::{Value, json};

fn range(text: &str, needle: &str, skip: usize, delta: usize, len: usize) -> Value {
    let start = pos_of(text, needle, skip, delta);
    let end = json!({"line": start["line"], "character": start["character"].as_u64().expect("n") + len as u64});
    json!({"start": start, "end": end})
}

fn tdp(u: &str, pos: Value) -> Value {
    json!({"textDocument": {"uri": u}, "position": pos})
}

fn codes(diags: &[Value]) -> Vec<(String, Value)> {
    diags
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap_or("").to_string(),
                d["range"].clone(),
            )
        })
        .collect()
}

/// An error to introduce: its name, the text replaced and its
/// replacement, the code, and where its range starts (a needle, which
/// occurrence, an offset into it) and how long it is.
type Case<'a> = (
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    usize,
    usize,
    usize,
);

#[test]
fn the_shipped_domain_has_no_diagnostics_and_each_kind_of_error_shows_at_its_range() {
    let (root, file) = tube_pull_copy("errors");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, &text);
    assert_eq!(c.diagnostics(&u, Some(0)), Vec::<Value>::new());

    // (name, from, to, code, the range's needle in the new text, skip, delta, length)
    let cover = "% Which half.\nspatial tube_half(o: object, t: tube, s: side) {\n    match s {\n        left => o.xmid <= t.xmid;\n    }\n}\n\n% ---------------------------------------------------------------- actions";
    let cases: Vec<Case> = vec![
        (
            "syntax",
            "object cube: cube;",
            "object cube cube;",
            "E0001",
            "object cube cube;",
            0,
            12,
            4,
        ),
        (
            "sort",
            "add: tool_pose(h, b);\n    does",
            "add: tool_pose(t, b);\n    does",
            "E0206",
            "tool_pose(t, b)",
            0,
            10,
            1,
        ),
        (
            "arity",
            "add: out_of_tube(b, c);",
            "add: out_of_tube(b);",
            "E0304",
            "out_of_tube(b)",
            0,
            0,
            14,
        ),
        (
            "unknown predicate",
            "pre: in_gripper(t), gripping,",
            "pre: in_grippr(t), gripping,",
            "E0302",
            "in_grippr(t)",
            0,
            0,
            12,
        ),
        (
            "uncovered case",
            "% ---------------------------------------------------------------- actions",
            cover,
            "E0410",
            "match s {\n        left",
            0,
            6,
            1,
        ),
    ];
    for (version, (name, from, to, code, needle, skip, delta, len)) in cases.into_iter().enumerate()
    {
        let version = version as i32 + 1;
        assert!(text.contains(from), "{name}");
        let bad = text.replacen(from, to, 1);
        c.change(&u, version, &bad);
        let diags = c.diagnostics(&u, Some(version));
        let want = range(&bad, needle, skip, delta, len);
        assert!(
            codes(&diags).contains(&(code.to_string(), want.clone())),
            "{name}: expected {code} at {want}, got {:?}",
            codes(&diags)
        );
        let d = diags.iter().find(|d| d["code"] == code).expect("found");
        assert_eq!(d["source"], "faber");
        assert_eq!(d["severity"], 1, "an error");
        let href = d["codeDescription"]["href"]
            .as_str()
            .expect("an explanation link");
        let path = lsp_types::Url::parse(href)
            .expect("URL")
            .to_file_path()
            .expect("a file");
        let explanation = std::fs::read_to_string(&path).expect("the explanation file exists");
        assert!(
            explanation.starts_with(&format!("# {code}: ")),
            "{explanation}"
        );
        if code == "E0410" {
            let m = d["message"].as_str().expect("message");
            assert!(
                m.contains("\n\nhelp: add a case for every value of the sort"),
                "{m}"
            );
        }
    }
    // Back to the shipped text: clean again.
    c.change(&u, 10, &text);
    assert_eq!(c.diagnostics(&u, Some(10)), Vec::<Value>::new());

    // A secondary label becomes related information.
    let twice = text.replacen(
        "object tube: tube;",
        "object tube: tube;\nobject bench: table;",
        1,
    );
    c.change(&u, 11, &twice);
    let diags = c.diagnostics(&u, Some(11));
    let d = diags
        .iter()
        .find(|d| d["code"] == "E0103")
        .expect("a duplicate");
    assert_eq!(d["range"], range(&twice, "bench: table", 1, 0, 5));
    let rel = &d["relatedInformation"][0];
    assert_eq!(rel["location"]["uri"], u.as_str());
    assert_eq!(
        rel["location"]["range"],
        range(&twice, "bench: table", 0, 0, 5)
    );
    assert_eq!(rel["message"], "first defined here");
    c.shutdown();
}

#[test]
fn hover_shows_kinds_sorts_docs_parts_and_explanations() {
    let (root, file) = tube_pull_copy("hover");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, &text);
    c.diagnostics(&u, Some(0));
    let hover = |c: &mut Client, needle: &str, skip: usize, delta: usize| -> String {
        let h = c.request(
            "textDocument/hover",
            tdp(&u, pos_of(&text, needle, skip, delta)),
        );
        h["contents"]["value"].as_str().unwrap_or("").to_string()
    };
    // A fluent with its argument sorts and its doc comment.
    let h = hover(&mut c, "add: tool_pose(h, b)", 0, 6);
    assert!(h.contains("fluent tool_pose(h: part, b: cube)"), "{h}");
    assert!(h.contains("The concept to learn"), "{h}");
    // A stdlib predicate: where it comes from.
    let h = hover(&mut c, "in_gripper(t), gripping", 0, 1);
    assert!(h.contains("fluent in_gripper(o: object)"), "{h}");
    assert!(h.contains("std::gripper"), "{h}");
    // A spatial predicate shows its constraints.
    let with_spatial = text.replacen(
        "goal: out_of_tube(cube, tube);",
        "goal: out_of_tube(cube, tube), in_tube_side(cube, tube, left);",
        1,
    );
    c.change(&u, 1, &with_spatial);
    c.diagnostics(&u, Some(1));
    let h = c.request(
        "textDocument/hover",
        tdp(&u, pos_of(&with_spatial, "in_tube_side(cube", 0, 2)),
    );
    let h = h["contents"]["value"].as_str().unwrap_or("");
    assert!(
        h.contains("spatial in_tube_side(o: object, t: tube, s: side)"),
        "{h}"
    );
    assert!(h.contains("left => o.xmid <= t.xmid;"), "{h}");
    c.change(&u, 2, &text);
    c.diagnostics(&u, Some(2));
    // A sort: its supersorts and members.
    let h = hover(&mut c, "sort cube <: object", 0, 5);
    assert!(h.contains("sort cube <: object;"), "{h}");
    assert!(h.contains("supersorts: ") && h.contains("`object`"), "{h}");
    assert!(h.contains("members: `cube`"), "{h}");
    // A tool: its parts and derived facts.
    let h = hover(&mut c, "tool hook_w1 =", 0, 5);
    assert!(h.contains("tool hook_w1 = right_hook(0.03, 0.02);"), "{h}");
    assert!(h.contains("`handle` (`hook_w1_handle`)"), "{h}");
    assert!(h.contains("`hook` (`hook_w1_hook`)"), "{h}");
    assert!(h.contains("handle_of(hook_w1_handle, hook_w1)"), "{h}");
    // A diagnostic's explanation.
    let bad = text.replacen(
        "pre: in_gripper(t), gripping,",
        "pre: in_grippr(t), gripping,",
        1,
    );
    c.change(&u, 3, &bad);
    c.diagnostics(&u, Some(3));
    let h = c.request(
        "textDocument/hover",
        tdp(&u, pos_of(&bad, "in_grippr", 0, 2)),
    );
    let h = h["contents"]["value"].as_str().unwrap_or("");
    assert!(h.contains("**E0302**"), "{h}");
    c.shutdown();
}

fn location_line(l: &Value) -> (String, u64) {
    (
        l["uri"].as_str().unwrap_or("").to_string(),
        l["range"]["start"]["line"].as_u64().unwrap_or(u64::MAX),
    )
}

#[test]
fn definitions_go_into_the_file_and_the_read_only_stdlib() {
    let (root, file) = tube_pull_copy("definition");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, &text);
    c.diagnostics(&u, Some(0));
    let def = |c: &mut Client, needle: &str, skip: usize, delta: usize| {
        c.request(
            "textDocument/definition",
            tdp(&u, pos_of(&text, needle, skip, delta)),
        )
    };
    // A fluent of the file.
    let l = def(&mut c, "add: tool_pose(h, b)", 0, 7);
    assert_eq!(l["uri"], u.as_str());
    assert_eq!(l["range"], range(&text, "fluent tool_pose", 0, 7, 9));
    // A tool, a part object (defined by its tool), a sort, a parameter.
    let l = def(&mut c, "on_table(hook_w1)", 0, 10);
    assert_eq!(l["range"], range(&text, "tool hook_w1 =", 0, 5, 7));
    let l = def(&mut c, "hook_n3_handle, cube);", 0, 3);
    assert_eq!(l["range"], range(&text, "tool hook_n3 =", 0, 5, 7));
    let l = def(&mut c, "object cube: cube", 0, 13);
    assert_eq!(l["range"], range(&text, "sort cube", 0, 5, 4));
    let l = def(&mut c, "handle_of(h, t);\n    add: tool_pose", 0, 13);
    assert_eq!(l["range"], range(&text, "position_tool(t: tool", 0, 14, 1));
    // Into the stdlib: a read-only file under the stdlib folder.
    let l = def(&mut c, "in_gripper(t), gripping", 0, 2);
    let (luri, line) = location_line(&l);
    let path = lsp_types::Url::parse(&luri)
        .expect("URL")
        .to_file_path()
        .expect("file");
    assert!(path.starts_with(&c.stdlib), "{path:?} in {:?}", c.stdlib);
    assert!(path.ends_with("gripper.fab"), "{path:?}");
    let std_text = std::fs::read_to_string(&path).expect("readable");
    assert_eq!(std_text, faber_stdlib_text("gripper"));
    assert_eq!(
        line as usize,
        std_text
            .lines()
            .position(|l| l.starts_with("fluent in_gripper"))
            .expect("there")
    );
    assert!(
        std::fs::metadata(&path)
            .expect("meta")
            .permissions()
            .readonly()
    );
    // From the stdlib document, definitions go on within the stdlib.
    let std_uri = luri.clone();
    c.open(&std_uri, &std_text);
    let l = c.request(
        "textDocument/definition",
        tdp(&std_uri, pos_of(&std_text, "in_gripper(o), gripping", 0, 1)),
    );
    assert_eq!(location_line(&l), (std_uri.clone(), line));
    c.shutdown();
}

fn faber_stdlib_text(name: &str) -> String {
    faber_compiler::stdlib::source(name)
        .expect("a module")
        .to_string()
}

#[test]
fn references_span_files_and_rename_edits_them_or_refuses() {
    let (root, file) = tube_pull_copy("rename");
    let text = std::fs::read_to_string(&file).expect("copy");
    let near = file.parent().expect("dir").join("variants/near.fab");
    let near_text = std::fs::read_to_string(&near).expect("copy");
    let (u, nu) = (uri(&file), uri(&near));
    let mut c = Client::start(&root);
    c.open(&u, &text);
    c.diagnostics(&u, Some(0));
    let at = pos_of(&text, "spatial out_of_tube", 0, 8);
    let refs = c.request(
        "textDocument/references",
        json!({"textDocument": {"uri": u}, "position": at, "context": {"includeDeclaration": true}}),
    );
    let mut got: Vec<(String, u64)> = refs
        .as_array()
        .expect("list")
        .iter()
        .map(location_line)
        .collect();
    got.sort();
    let line = |t: &str, n: &str| t[..t.find(n).expect("there")].matches('\n').count() as u64;
    let mut want = vec![
        (u.clone(), line(&text, "spatial out_of_tube")),
        (u.clone(), line(&text, "add: out_of_tube")),
        (u.clone(), line(&text, "goal: out_of_tube")),
        (nu.clone(), line(&near_text, "goal: out_of_tube")),
    ];
    want.sort();
    assert_eq!(got, want);
    // Without the declaration.
    let refs = c.request(
        "textDocument/references",
        json!({"textDocument": {"uri": u}, "position": at, "context": {"includeDeclaration": false}}),
    );
    assert_eq!(refs.as_array().expect("list").len(), 3);

    // Rename across both files; applying the edits leaves clean files.
    let edit = c.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": u}, "position": at, "newName": "outside_tube"}),
    );
    let changes = edit["changes"].as_object().expect("changes");
    assert_eq!(changes.len(), 2, "{edit}");
    let apply = |t: &str, edits: &Value| -> String {
        let e: Vec<lsp_types::TextEdit> = serde_json::from_value(edits.clone()).expect("edits");
        faber_lsp::format::apply(t, &e)
    };
    let new_text = apply(&text, &changes[u.as_str()]);
    let new_near = apply(&near_text, &changes[nu.as_str()]);
    assert_eq!(new_text, text.replace("out_of_tube", "outside_tube"));
    assert_eq!(new_near, near_text.replace("out_of_tube", "outside_tube"));

    // Refusals: a clash with a predicate of the same arity, a clash of
    // sorts, a name used in the read-only stdlib, an invalid name.
    for (needle, delta, new, why) in [
        ("spatial out_of_tube", 8, "in_tube", "exists already"),
        ("sort cube", 5, "table", "exists already"),
        ("in_gripper(t), gripping", 1, "held", "read-only stdlib"),
        ("spatial out_of_tube", 8, "Out", "not a valid name"),
    ] {
        let r = c.request_raw(
            "textDocument/rename",
            json!({"textDocument": {"uri": u}, "position": pos_of(&text, needle, 0, delta), "newName": new}),
        );
        let msg = r["error"]["message"].as_str().unwrap_or("");
        assert!(msg.contains(why), "renaming at {needle} to {new}: {r}");
    }
    // A parameter: only within its action.
    let edit = c.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": u}, "position": pos_of(&text, "pull(t: tool", 0, 5), "newName": "held"}),
    );
    let edits = edit["changes"][u.as_str()].as_array().expect("edits");
    // `t` in `pull(t: tool`, `in_gripper(t)`, `handle_of(h, t)`, `pull_back(t, 0.3)`.
    assert_eq!(edits.len(), 4, "{edit}");
    let first = line(&text, "action pull(");
    for e in edits {
        let l = e["range"]["start"]["line"].as_u64().expect("line");
        assert!((first..first + 6).contains(&l), "{e}");
    }
    c.shutdown();
}

#[test]
fn completion_offers_what_fits_the_argument() {
    let (root, file) = tube_pull_copy("completion");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let half = text.replacen(
        "goal: out_of_tube(cube, tube);",
        "goal: out_of_tube(cube, tube), in_tube_end(cube, tube, );",
        1,
    );
    let mut c = Client::start(&root);
    c.open(&u, &half);
    c.diagnostics(&u, Some(0));
    let labels = |c: &mut Client, pos: Value| -> Vec<String> {
        let r = c.request("textDocument/completion", tdp(&u, pos));
        let mut v: Vec<String> = r
            .as_array()
            .expect("items")
            .iter()
            .map(|i| i["label"].as_str().unwrap_or("").to_string())
            .collect();
        v.sort();
        v
    };
    // The third argument of in_tube_end is an `end`.
    assert_eq!(
        labels(&mut c, pos_of(&half, "tube, );", 0, 6)),
        ["back", "front"]
    );
    // The second is a `tube`: the one object of that sort.
    assert_eq!(
        labels(&mut c, pos_of(&half, "in_tube_end(cube, ", 0, 18)),
        ["tube"]
    );
    // The first is any object: tools and their parts, not values.
    let any = labels(&mut c, pos_of(&half, "in_tube_end(", 0, 12));
    for want in ["bench", "cube", "hook_w1", "hook_n3_handle", "tube"] {
        assert!(any.contains(&want.to_string()), "{want} in {any:?}");
    }
    // At the start of a goal: predicates as snippets with their sorts.
    let r = c.request(
        "textDocument/completion",
        tdp(&u, pos_of(&half, "out_of_tube(cube, tube), in", 0, 25)),
    );
    let item = r
        .as_array()
        .expect("items")
        .iter()
        .find(|i| i["label"] == "in_tube_end")
        .expect("offered");
    assert_eq!(
        item["insertText"],
        "in_tube_end(${1:object}, ${2:tube}, ${3:end})"
    );
    assert_eq!(item["insertTextFormat"], 2);
    // After `use`: the stdlib's modules.
    let r = c.request(
        "textDocument/completion",
        tdp(&u, pos_of(&half, "use std::tools;", 0, 4)),
    );
    let mods: Vec<&str> = r
        .as_array()
        .expect("items")
        .iter()
        .filter_map(|i| i["label"].as_str())
        .collect();
    assert!(
        mods.contains(&"std::geometry") && mods.contains(&"std::gripper"),
        "{mods:?}"
    );
    c.shutdown();
}

#[test]
fn formatting_gives_exactly_the_canonical_text() {
    let (root, file) = tube_pull_copy("format");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let messy = text
        .replacen("object bench: table;", "object   bench :table ;", 1)
        .replacen("sort cube <: object;", "sort cube<:object;", 1)
        .replacen(
            "    goal: out_of_tube(cube, tube);",
            "  goal:out_of_tube( cube,tube );",
            1,
        );
    let mut c = Client::start(&root);
    c.open(&u, &messy);
    c.diagnostics(&u, Some(0));
    let r = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": u}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    let edits: Vec<lsp_types::TextEdit> = serde_json::from_value(r).expect("edits");
    assert!(edits.len() >= 3, "{edits:?}");
    assert_eq!(
        faber_lsp::format::apply(&messy, &edits),
        text,
        "the shipped file is canonical"
    );
    // A range: only the edits on its lines.
    let line = messy[..messy.find("object   bench").expect("there")]
        .matches('\n')
        .count() as u32;
    let r = c.request(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": u}, "range": {"start": {"line": line, "character": 0}, "end": {"line": line, "character": 3}}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    let edits: Vec<lsp_types::TextEdit> = serde_json::from_value(r).expect("edits");
    assert_eq!(edits.len(), 1, "{edits:?}");
    assert_eq!(edits[0].new_text, "object bench: table;\n");
    // The canonical text needs nothing; a text that does not parse gets nothing.
    c.change(&u, 1, &text);
    let r = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": u}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    assert_eq!(r, json!([]));
    c.change(&u, 2, "sort a");
    let r = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": u}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    assert_eq!(r, json!([]));
    c.shutdown();
}

#[test]
fn outline_workspace_symbols_and_semantic_tokens() {
    let (root, file) = tube_pull_copy("symbols");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, &text);
    c.diagnostics(&u, Some(0));
    let syms = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": u}}),
    );
    let names: Vec<&str> = syms
        .as_array()
        .expect("list")
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    for want in [
        "tube_pull",
        "cube",
        "bench",
        "right_hook",
        "hook_w1",
        "tool_pose",
        "position_tool",
        "tube_world",
        "teacher_placed",
        "teacher",
        "cube_out",
    ] {
        assert!(names.contains(&want), "{want} in {names:?}");
    }
    let hook = syms
        .as_array()
        .expect("list")
        .iter()
        .find(|s| s["name"] == "right_hook")
        .expect("there");
    let parts: Vec<&str> = hook["children"]
        .as_array()
        .expect("parts")
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(parts, ["handle", "hook"]);
    // Workspace symbols find both files' and the stdlib's definitions.
    let ws = c.request("workspace/symbol", json!({"query": "cube_out"}));
    let files: Vec<String> = ws
        .as_array()
        .expect("list")
        .iter()
        .map(|s| s["location"]["uri"].as_str().unwrap_or("").to_string())
        .collect();
    assert!(
        files.iter().any(|f| f.ends_with("tube_pull.fab"))
            && files.iter().any(|f| f.ends_with("near.fab")),
        "{files:?}"
    );
    let ws = c.request("workspace/symbol", json!({"query": "in_tube_side"}));
    assert!(
        ws.as_array()
            .expect("list")
            .iter()
            .any(|s| s["location"]["uri"]
                .as_str()
                .unwrap_or("")
                .ends_with("geometry.fab")),
        "{ws}"
    );
    // Semantic tokens: `handle_of` (structural) and `in_gripper` (fluent)
    // get different types; decode the first token of each.
    let toks = c.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": u}}),
    );
    let data: Vec<u64> = toks["data"]
        .as_array()
        .expect("data")
        .iter()
        .filter_map(Value::as_u64)
        .collect();
    let (mut line, mut col) = (0u64, 0u64);
    let mut found = std::collections::HashMap::new();
    for t in data.chunks(5) {
        line += t[0];
        col = if t[0] == 0 { col + t[1] } else { t[1] };
        let line_text = text.lines().nth(line as usize).unwrap_or("");
        let word: String = line_text
            .encode_utf16()
            .skip(col as usize)
            .take(t[2] as usize)
            .map(|u| u as u8 as char)
            .collect();
        found.entry(word).or_insert(t[3]);
    }
    let ty = |w: &str| *found.get(w).unwrap_or_else(|| panic!("a token for {w}"));
    assert_ne!(ty("handle_of"), ty("in_gripper"));
    assert_ne!(ty("cube_place"), ty("handle_of"));
    assert_eq!(ty("hook_w1"), ty("hook_w2"));
    c.shutdown();
}

#[test]
fn bad_input_never_ends_the_server_and_a_panic_is_an_error_response() {
    let (root, file) = tube_pull_copy("robust");
    let text = std::fs::read_to_string(&file).expect("copy");
    let u = uri(&file);
    let mut c = Client::start_with(&root, &[("FABER_LSP_TEST_HOOKS", "1")]);
    c.open(&u, &text);
    c.diagnostics(&u, Some(0));
    // A body that is not UTF-8, a body that is not JSON, a header without a length.
    let body = format!(
        "{{\"jsonrpc\":\"2.0\",\"method\":\"textDocument/didChange\",\"params\":{{\"textDocument\":{{\"uri\":\"{u}\",\"version\":1}},\"contentChanges\":[{{\"text\":\"sort a\u{ff};\"}}]}}}}"
    );
    let mut bytes = body.into_bytes();
    // Replace the two bytes of U+00FF with one invalid byte.
    let s = bytes
        .windows(2)
        .position(|w| w == [0xc3, 0xbf])
        .expect("there");
    bytes.splice(s..s + 2, [0xff]);
    let mut frame = format!("Content-Length: {}\r\n\r\n", bytes.len()).into_bytes();
    frame.extend(&bytes);
    c.send_raw(&frame);
    let d = c.diagnostics(&u, Some(1));
    assert!(!d.is_empty(), "the replaced byte is an error");
    c.send_raw(b"Content-Length: 8\r\n\r\nnot json");
    c.send_raw(b"X-Nothing: 1\r\n\r\n");
    // A panic inside a request: an error response, and the server goes on.
    let r = c.request_raw("faber/panic", Value::Null);
    assert_eq!(r["error"]["code"], -32603, "{r}");
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap_or("")
            .contains("panic"),
        "{r}"
    );
    // Half-typed text, a `use` cycle, a `use` of a missing file.
    for (v, t) in [
        (2, "sort a <: "),
        (3, "tool t { part h: bar(1, 2"),
        (4, "action a(x: "),
        (5, "use \"tube_pull.fab\";\nsort extra;"),
        (6, "use \"gone.fab\";"),
        (7, "p(X) :- q(X, [1, 2 | T], \"s\", 'a b'"),
        (8, ""),
    ] {
        c.change(&u, v, t);
        let d = c.diagnostics(&u, Some(v));
        if v == 6 {
            assert!(d.iter().any(|d| d["code"] == "E0102"), "{d:?}");
        }
        for method in [
            "textDocument/hover",
            "textDocument/definition",
            "textDocument/completion",
        ] {
            let n = t.len();
            let r = c.request_raw(method, tdp(&u, pos_of(t, "", 0, n / 2)));
            assert!(r.get("error").is_none(), "{method} on {t:?}: {r}");
        }
    }
    // A file deleted while open: its text is the editor's, so nothing changes.
    std::fs::remove_file(&file).expect("delete");
    c.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": u, "type": 3}]}),
    );
    c.change(&u, 9, &text);
    assert_eq!(c.diagnostics(&u, Some(9)), Vec::<Value>::new());
    let r = c.request(
        "textDocument/hover",
        tdp(&u, pos_of(&text, "sort cube", 0, 6)),
    );
    assert!(
        r["contents"]["value"]
            .as_str()
            .unwrap_or("")
            .contains("sort cube")
    );
    c.shutdown();
}
