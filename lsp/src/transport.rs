//! The wire: `Content-Length`-framed JSON-RPC messages on a byte stream,
//! read and written on their own threads and handed to the server as
//! [`lsp_server::Message`]s over channels.
//!
//! Unlike `lsp_server::Connection::stdio`, a bad frame does not end the
//! connection: a body that is not UTF-8 is decoded with replacement
//! characters, and a frame that is not a JSON-RPC message becomes a
//! [`BAD_MESSAGE`] notification for the server to log, after which
//! reading goes on with the next frame.

use crossbeam_channel::{Receiver, Sender, unbounded};
use lsp_server::{Connection, Message, Notification};
use std::io::{BufRead, Read, Write};
use std::thread::JoinHandle;

/// The method of the notification the reader makes of a frame it could
/// not read; its parameter is the reason, as a string.
pub const BAD_MESSAGE: &str = "$/faber/badMessage";

/// The reader and writer threads of a connection.
pub struct IoThreads {
    reader: JoinHandle<()>,
    writer: JoinHandle<()>,
}

impl IoThreads {
    /// Waits for both threads to end (the reader at the end of its input
    /// or after `exit`, the writer when the server drops its sender).
    pub fn join(self) {
        let _ = self.reader.join();
        let _ = self.writer.join();
    }
}

/// A connection over standard input and output.
pub fn stdio() -> (Connection, IoThreads) {
    connect(std::io::BufReader::new(std::io::stdin()), std::io::stdout())
}

/// A connection over any byte streams (the tests use pipes).
pub fn connect(
    input: impl BufRead + Send + 'static,
    output: impl Write + Send + 'static,
) -> (Connection, IoThreads) {
    let (to_server, from_client) = unbounded::<Message>();
    let (to_client, from_server) = unbounded::<Message>();
    let reader = std::thread::spawn(move || read_loop(input, to_server));
    let writer = std::thread::spawn(move || write_loop(output, from_server));
    (
        Connection {
            sender: to_client,
            receiver: from_client,
        },
        IoThreads { reader, writer },
    )
}

fn write_loop(mut output: impl Write, messages: Receiver<Message>) {
    for m in messages {
        if m.write(&mut output).is_err() {
            break;
        }
    }
}

fn read_loop(input: impl BufRead, sender: Sender<Message>) {
    let mut frames = Frames {
        input,
        pending: Vec::new(),
    };
    loop {
        let frame = match frames.next_frame() {
            Ok(Some(f)) => f,
            Ok(None) => return,
            Err(reason) => {
                if sender.send(bad(reason)).is_err() {
                    return;
                }
                continue;
            }
        };
        let msg = match serde_json::from_slice::<Message>(&frame) {
            Ok(m) => m,
            Err(_) if std::str::from_utf8(&frame).is_err() => {
                let text = String::from_utf8_lossy(&frame);
                match serde_json::from_str::<Message>(&text) {
                    Ok(m) => m,
                    Err(e) => frames.not_a_message(&frame, e),
                }
            }
            Err(e) => frames.not_a_message(&frame, e),
        };
        let exit = matches!(&msg, Message::Notification(n) if n.method == "exit");
        if sender.send(msg).is_err() || exit {
            return;
        }
    }
}

fn bad(reason: String) -> Message {
    Message::Notification(Notification::new(BAD_MESSAGE.to_string(), reason))
}

/// The longest body the reader takes (a 2 MB document is about 2.2 MB of
/// JSON): a longer `Content-Length` is refused before anything is
/// allocated, and its frame skipped.
pub const MAX_BODY: usize = 64 << 20;

/// The header that starts a frame, as the reader looks for it to find the
/// next frame after a bad one.
const HEADER: &[u8] = b"content-length:";

/// The frames of a byte stream, with the bytes read too far (a body whose
/// `Content-Length` was too long, holding the next frame) put back.
struct Frames<R> {
    input: R,
    /// Bytes to read before `input`'s.
    pending: Vec<u8>,
}

impl<R: BufRead> Frames<R> {
    /// One line (its `\n` included); empty at the end of the input.
    fn line(&mut self) -> Vec<u8> {
        if let Some(n) = self.pending.iter().position(|b| *b == b'\n') {
            let rest = self.pending.split_off(n + 1);
            return std::mem::replace(&mut self.pending, rest);
        }
        let mut line = std::mem::take(&mut self.pending);
        // A header line is short: a longer one is junk, read in pieces
        // that overlap by a header's length less one, so that a header in
        // it is found whole in one of them.
        let mut limited = (&mut self.input).take(4096);
        let _ = limited.read_until(b'\n', &mut line);
        if !line.ends_with(b"\n") && line.len() >= 4096 {
            let keep = line.len() - (HEADER.len() - 1);
            self.pending = line[keep..].to_vec();
            line.truncate(keep);
        }
        line
    }

    /// `n` bytes of body; `None` when the input ends first.
    fn body(&mut self, n: usize) -> Option<Vec<u8>> {
        let mut body = std::mem::take(&mut self.pending);
        if body.len() > n {
            self.pending = body.split_off(n);
            return Some(body);
        }
        // Read as the bytes come: a length the sender does not follow up
        // allocates nothing.
        let want = (n - body.len()) as u64;
        let got = (&mut self.input).take(want).read_to_end(&mut body).ok()?;
        (got as u64 == want).then_some(body)
    }

    /// The next frame's body; `Ok(None)` at the end of the input; `Err`
    /// for a frame that cannot be read. Bytes that are no header (what is
    /// left of a body whose `Content-Length` was too short) are skipped up
    /// to the next `Content-Length` header, even one in mid-line.
    fn next_frame(&mut self) -> Result<Option<Vec<u8>>, String> {
        // `Some(None)`: a `Content-Length` whose value is no number.
        let mut length: Option<Option<usize>> = None;
        let mut other_header = false;
        loop {
            let line = self.line();
            if line.is_empty() {
                return Ok(None);
            }
            let line = trim_line(&line);
            if line.is_empty() {
                if length.is_some() {
                    break;
                }
                if other_header {
                    return Err("a message header without a Content-Length".to_string());
                }
                continue;
            }
            let lower = line.to_ascii_lowercase();
            if let Some(at) = find(&lower, HEADER) {
                let value = String::from_utf8_lossy(&line[at + HEADER.len()..]);
                length = Some(value.trim().parse().ok());
            } else if is_header(line) {
                other_header = true;
            }
        }
        let Some(Some(n)) = length else {
            return Err("a message header without a valid Content-Length".to_string());
        };
        if n > MAX_BODY {
            return Err(format!(
                "a message of {n} bytes is longer than the limit of {MAX_BODY}: it is skipped"
            ));
        }
        Ok(self.body(n))
    }

    /// A frame that is not a JSON-RPC message: its notification. When its
    /// `Content-Length` was too long, the body ran into the next frame:
    /// that frame's bytes are put back, to be read next.
    fn not_a_message(&mut self, frame: &[u8], e: serde_json::Error) -> Message {
        let lower = frame.to_ascii_lowercase();
        if let Some(at) = find(&lower, HEADER).filter(|&at| at > 0) {
            let rest = frame[at..].to_vec();
            self.pending.splice(0..0, rest);
            return bad(format!(
                "not a JSON-RPC message: {e} (its Content-Length ran into the next message, which is read next)"
            ));
        }
        bad(format!("not a JSON-RPC message: {e}"))
    }
}

/// Whether a line reads `Name: value`, a header.
fn is_header(line: &[u8]) -> bool {
    match line.iter().position(|b| *b == b':') {
        Some(at) if at > 0 => line[..at]
            .iter()
            .all(|b| b.is_ascii_alphanumeric() || *b == b'-'),
        _ => false,
    }
}

/// A line without its `\r\n`.
fn trim_line(line: &[u8]) -> &[u8] {
    let mut end = line.len();
    while end > 0 && matches!(line[end - 1], b'\r' | b'\n') {
        end -= 1;
    }
    &line[..end]
}

/// Where `needle` first occurs in `hay`.
fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    //! Frames with bad bytes or bad JSON are reported and skipped.
    use super::*;

    fn frame(body: &[u8]) -> Vec<u8> {
        let mut v = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        v.extend_from_slice(body);
        v
    }

    #[test]
    fn bad_frames_become_notifications_and_reading_goes_on() {
        let mut input = frame(b"{\"jsonrpc\":\"2.0\",\"method\":\"a\",\"params\":\"\xff\"}");
        input.extend(frame(b"not json"));
        input.extend(b"X-Other: 1\r\n\r\n");
        input.extend(frame(b"{\"jsonrpc\":\"2.0\",\"method\":\"exit\"}"));
        let (tx, rx) = unbounded();
        read_loop(std::io::Cursor::new(input), tx);
        let got: Vec<String> = rx
            .iter()
            .map(|m| match m {
                Message::Notification(n) => n.method,
                other => format!("{other:?}"),
            })
            .collect();
        assert_eq!(got, ["a", BAD_MESSAGE, BAD_MESSAGE, "exit"]);
    }

    /// What `read_loop` makes of `input`: each message's method, or the
    /// reason of a bad one (`!reason`).
    fn read_all(input: Vec<u8>) -> Vec<String> {
        let (tx, rx) = unbounded();
        read_loop(std::io::Cursor::new(input), tx);
        rx.iter()
            .map(|m| match m {
                Message::Notification(n) if n.method == BAD_MESSAGE => {
                    format!("!{}", n.params.as_str().unwrap_or(""))
                }
                Message::Notification(n) => n.method,
                other => format!("{other:?}"),
            })
            .collect()
    }

    fn note(method: &str) -> Vec<u8> {
        frame(format!("{{\"jsonrpc\":\"2.0\",\"method\":\"{method}\"}}").as_bytes())
    }

    #[test]
    fn a_huge_content_length_is_refused_and_the_next_frame_read() {
        // Issue 25, item 8: a header could make the reader allocate 1 GiB.
        let mut input = b"Content-Length: 1073741824\r\n\r\n{\"jsonrpc\":".to_vec();
        input.extend(note("after"));
        let got = read_all(input);
        assert_eq!(got.len(), 2, "{got:?}");
        assert!(got[0].starts_with("!a message of 1073741824 bytes is longer than the limit"));
        assert_eq!(got[1], "after");
        // Just over the limit, with nothing after: refused, not awaited.
        let got = read_all(format!("Content-Length: {}\r\n\r\n", MAX_BODY + 1).into_bytes());
        assert_eq!(got.len(), 1, "{got:?}");
    }

    #[test]
    fn after_a_lying_content_length_the_next_frame_is_found() {
        // Too short: the rest of the body is skipped up to the next header.
        let body = b"{\"jsonrpc\":\"2.0\",\"method\":\"short\"}";
        let mut input = format!("Content-Length: {}\r\n\r\n", body.len() - 10).into_bytes();
        input.extend(body);
        input.extend(note("second"));
        input.extend(note("third"));
        let got = read_all(input);
        assert_eq!(got.len(), 3, "{got:?}");
        assert!(got[0].starts_with("!not a JSON-RPC message"), "{got:?}");
        assert_eq!(got[1..], ["second", "third"]);
        // Too long: the body runs into the next frame, which is read next.
        let body = b"{\"jsonrpc\":\"2.0\",\"method\":\"long\"}";
        let mut input = format!("Content-Length: {}\r\n\r\n", body.len() + 20).into_bytes();
        input.extend(body);
        input.extend(note("second"));
        input.extend(note("third"));
        let got = read_all(input);
        assert_eq!(got.len(), 3, "{got:?}");
        assert!(got[0].contains("ran into the next message"), "{got:?}");
        assert_eq!(got[1..], ["second", "third"]);
        // Junk between frames, a header broken across a long junk line.
        let mut input = note("first");
        input.extend(vec![b'x'; 4090]);
        input.extend(note("second"));
        let got = read_all(input);
        assert_eq!(got, ["first", "second"]);
    }
}
