//! A small WebSocket client (RFC 6455) on `std::net` for the tests that talk to a local
//! server — Chromium's DevTools, the Foxglove live view — without a client dependency:
//! the opening handshake (optionally offering a subprotocol), masked text frames out, text
//! and binary messages in (fragments joined, pings and pongs skipped). Loopback only;
//! every read is bounded by the socket's read timeout.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::time::Duration;

/// A message received.
#[derive(Debug)]
pub enum Message {
    /// A text message.
    Text(String),
    /// A binary message.
    Binary(Vec<u8>),
    /// The server closed the connection.
    Close,
}

/// An open WebSocket.
pub struct WebSocket {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl WebSocket {
    /// Connects to `ws://127.0.0.1:{port}{path}`, offering `protocol` when given; every
    /// read waits at most `timeout`.
    pub fn connect(port: u16, path: &str, protocol: Option<&str>, timeout: Duration) -> Self {
        let mut s = TcpStream::connect(("127.0.0.1", port)).expect("a local WebSocket server");
        s.set_read_timeout(Some(timeout)).unwrap();
        let offer = protocol
            .map(|p| format!("Sec-WebSocket-Protocol: {p}\r\n"))
            .unwrap_or_default();
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n{offer}\r\n"
        )
        .unwrap();
        let mut reader = BufReader::new(s.try_clone().unwrap());
        let mut status = String::new();
        reader.read_line(&mut status).unwrap();
        assert!(status.contains(" 101 "), "WebSocket handshake: {status}");
        loop {
            let mut line = String::new();
            reader.read_line(&mut line).unwrap();
            if line == "\r\n" || line.is_empty() {
                break;
            }
        }
        WebSocket { reader, writer: s }
    }

    /// Sends a text message (one masked frame).
    pub fn send_text(&mut self, text: &str) {
        let payload = text.as_bytes();
        let mut frame = vec![0x81u8];
        let n = payload.len();
        if n < 126 {
            frame.push(0x80 | n as u8);
        } else if n < 65536 {
            frame.push(0x80 | 126);
            frame.extend_from_slice(&(n as u16).to_be_bytes());
        } else {
            frame.push(0x80 | 127);
            frame.extend_from_slice(&(n as u64).to_be_bytes());
        }
        let mask = [0x5a, 0x13, 0xc4, 0x7e];
        frame.extend_from_slice(&mask);
        frame.extend(payload.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
        self.writer.write_all(&frame).unwrap();
    }

    /// The next message: `Close` also when the server drops the connection (panics when
    /// the read times out).
    pub fn receive(&mut self) -> Message {
        use std::io::ErrorKind::{ConnectionAborted, ConnectionReset, UnexpectedEof};
        let mut message = Vec::new();
        let mut binary = false;
        loop {
            let mut head = [0u8; 2];
            match self.reader.read_exact(&mut head) {
                Ok(()) => {}
                Err(e)
                    if matches!(
                        e.kind(),
                        UnexpectedEof | ConnectionReset | ConnectionAborted
                    ) =>
                {
                    return Message::Close
                }
                Err(e) => panic!("no WebSocket frame before the read timeout: {e}"),
            }
            let fin = head[0] & 0x80 != 0;
            let opcode = head[0] & 0x0f;
            let mut n = u64::from(head[1] & 0x7f);
            if n == 126 {
                let mut b = [0u8; 2];
                self.reader.read_exact(&mut b).unwrap();
                n = u64::from(u16::from_be_bytes(b));
            } else if n == 127 {
                let mut b = [0u8; 8];
                self.reader.read_exact(&mut b).unwrap();
                n = u64::from_be_bytes(b);
            }
            let mut payload = vec![0u8; n as usize];
            self.reader.read_exact(&mut payload).unwrap();
            match opcode {
                0x8 => return Message::Close,
                0x9 | 0xa => continue,
                0x2 => binary = true,
                _ => {}
            }
            message.extend_from_slice(&payload);
            if fin {
                return if binary {
                    Message::Binary(message)
                } else {
                    Message::Text(String::from_utf8(message).expect("UTF-8 text frame"))
                };
            }
        }
    }

    /// The next text message (binary ones skipped; panics on close).
    pub fn receive_text(&mut self) -> String {
        loop {
            match self.receive() {
                Message::Text(t) => return t,
                Message::Binary(_) => continue,
                Message::Close => panic!("the server closed the WebSocket"),
            }
        }
    }
}
