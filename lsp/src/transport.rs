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
use std::io::{BufRead, Write};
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

fn read_loop(mut input: impl BufRead, sender: Sender<Message>) {
    loop {
        let frame = match read_frame(&mut input) {
            Ok(Some(f)) => f,
            Ok(None) => return,
            Err(reason) => {
                if sender.send(bad(reason)).is_err() {
                    return;
                }
                continue;
            }
        };
        let text = String::from_utf8_lossy(&frame);
        let msg = match serde_json::from_str::<Message>(&text) {
            Ok(m) => m,
            Err(e) => bad(format!("not a JSON-RPC message: {e}")),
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

/// One frame's body; `Ok(None)` at the end of the input; `Err` for a
/// frame whose header is unreadable (its bytes are skipped).
fn read_frame(input: &mut impl BufRead) -> Result<Option<Vec<u8>>, String> {
    let mut length: Option<usize> = None;
    let mut seen_any = false;
    loop {
        let mut line = Vec::new();
        match input.read_until(b'\n', &mut line) {
            Ok(0) => return Ok(None),
            Ok(_) => {}
            Err(_) => return Ok(None),
        }
        let line = String::from_utf8_lossy(&line);
        let line = line.trim_end_matches(['\r', '\n']);
        if line.is_empty() {
            if !seen_any {
                continue;
            }
            break;
        }
        seen_any = true;
        if let Some((name, value)) = line.split_once(':')
            && name.trim().eq_ignore_ascii_case("content-length")
        {
            length = value.trim().parse().ok();
        }
    }
    let Some(n) = length else {
        return Err("a message header without a valid Content-Length".to_string());
    };
    if n > 1 << 30 {
        return Err(format!("a message of {n} bytes is too long"));
    }
    let mut body = vec![0; n];
    match input.read_exact(&mut body) {
        Ok(()) => Ok(Some(body)),
        Err(_) => Ok(None),
    }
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
}
