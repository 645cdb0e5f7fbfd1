//! Inputs at scale and bad framing (issue 25, items 4 and 8): a document
//! holding a chain of 200,000 `->` (a term 200,000 deep, on one line) is
//! indexed, not a stack overflow, and hover, definition and semantic
//! tokens answer in time; 2 MB of garbage gives at most 101 diagnostics (100 and
//! one `E0010` counting the rest) and hover still answers; a
//! `Content-Length` of 1 GiB, and ones that are too short or too long, do
//! not end the server, which reads the next message.

use crate::common::{Client, temp_dir, uri};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

fn tdp(u: &str, line: u32, character: u32) -> Value {
    json!({"textDocument": {"uri": u}, "position": {"line": line, "character": character}})
}

#[test]
fn a_200000_link_arrow_chain_is_checked_and_hovered() {
    let root = temp_dir("chain");
    let file = root.join("chain.fab");
    let chain = vec!["q"; 200_001].join(" -> ");
    let text = format!("module m;\nderived p;\nderived q;\nq.\np :- {chain}.\n");
    std::fs::write(&file, &text).expect("write");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, &text);
    assert_eq!(c.diagnostics(&u, Some(0)), Vec::<Value>::new());
    let r = c.request("textDocument/hover", tdp(&u, 4, 5));
    let shown = r["contents"]["value"].as_str().unwrap_or("");
    assert!(shown.contains("q"), "{r}");
    let def = c.request("textDocument/definition", tdp(&u, 4, 5));
    assert_eq!(def["range"]["start"]["line"], 2, "{def}");
    let tokens = c.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": u}}),
    );
    // Five numbers per token: at least one token per link (each found
    // without walking the 1.2 MB line).
    let n = tokens["data"].as_array().map_or(0, Vec::len);
    assert!(n >= 5 * 200_001, "{n} numbers");
    c.shutdown();
}

/// Text like `base64 -w100 /dev/urandom | head -c LEN`, from a fixed seed.
fn garbage(len: usize) -> String {
    const B64: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut x: u64 = 25;
    let mut out = String::with_capacity(len);
    while out.len() < len {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        if out.len() % 101 == 100 {
            out.push('\n');
        } else {
            out.push(B64[(x >> 58) as usize] as char);
        }
    }
    out
}

#[test]
fn two_megabytes_of_garbage_give_capped_diagnostics_and_hover_answers() {
    let root = temp_dir("garbage");
    let file = root.join("garbage.fab");
    let text = garbage(2_000_000);
    std::fs::write(&file, &text).expect("write");
    let u = uri(&file);
    let mut c = Client::start(&root);
    let start = Instant::now();
    c.open(&u, &text);
    let d = c.diagnostics(&u, Some(0));
    assert_eq!(d.len(), 101, "100 errors and one E0010");
    let last = &d[100];
    assert_eq!(last["code"], "E0010", "{last}");
    assert!(
        last["message"].as_str().unwrap_or("").starts_with("and "),
        "{last}"
    );
    // Hover on the analysed text answers at once (the analysis is reused).
    let asked = Instant::now();
    let r = c.request_raw("textDocument/hover", tdp(&u, 10, 5));
    assert!(r.get("error").is_none(), "{r}");
    let hover = asked.elapsed();
    assert!(hover < Duration::from_secs(2), "hover took {hover:?}");
    // The whole analysis of 2 MB, unoptimised, in well under the 30 s a
    // release build used to take.
    assert!(
        start.elapsed() < Duration::from_secs(25),
        "took {:?}",
        start.elapsed()
    );
    c.shutdown();
}

#[test]
fn a_huge_or_lying_content_length_does_not_end_the_server() {
    let root = temp_dir("framing");
    let file = root.join("a.fab");
    let text = "module a;\nsort cube;\n";
    std::fs::write(&file, text).expect("write");
    let u = uri(&file);
    let mut c = Client::start(&root);
    c.open(&u, text);
    assert_eq!(c.diagnostics(&u, Some(0)), Vec::<Value>::new());
    // 1 GiB announced, a few bytes sent: refused, nothing allocated.
    c.send_raw(b"Content-Length: 1073741824\r\n\r\n{\"jsonrpc\":");
    let change = |v: i32, t: &str| {
        let body = json!({"jsonrpc": "2.0", "method": "textDocument/didChange",
            "params": {"textDocument": {"uri": u, "version": v}, "contentChanges": [{"text": t}]}})
        .to_string();
        body.into_bytes()
    };
    // The next message is read.
    let body = change(1, "module a;\nsort cube;\nsort 1;\n");
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    frame.extend(&body);
    c.send_raw(&frame);
    let d = c.diagnostics(&u, Some(1));
    assert_eq!(d.len(), 1, "{d:?}");
    // A length too short: that message is lost, the next one is read.
    let body = change(2, "module a;\n");
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len() - 5).into_bytes();
    frame.extend(&body);
    c.send_raw(&frame);
    let body = change(3, "module a;\nsort cube;\n");
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    frame.extend(&body);
    c.send_raw(&frame);
    assert_eq!(c.diagnostics(&u, Some(3)), Vec::<Value>::new());
    // A length too long: it runs into the next message, which is read.
    let body = change(4, "module a;\n");
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len() + 40).into_bytes();
    frame.extend(&body);
    c.send_raw(&frame);
    let body = change(5, "module a;\nsort 2;\n");
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    frame.extend(&body);
    c.send_raw(&frame);
    assert_eq!(c.diagnostics(&u, Some(5)).len(), 1);
    c.shutdown();
}
