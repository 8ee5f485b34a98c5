//! A small client of Chromium's DevTools protocol for the report tests: Chromium started
//! headless with `--remote-debugging-port=0`, its page target found through `/json/list`,
//! and commands sent over the tests' own WebSocket client (`support/websocket.rs`, which
//! the including test declares as `websocket`), so the tests need no browser-automation
//! dependency.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::websocket::WebSocket;

/// The Chromium to use: `/usr/bin/chromium`, or `None` (the caller skips, or fails under
/// `CI=true`).
pub fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

/// Whether the tests run in CI, where a missing browser is a failure.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// A headless Chromium and one page's WebSocket.
pub struct Browser {
    child: Child,
    socket: WebSocket,
    next_id: u64,
    /// Console errors and uncaught exceptions seen so far.
    pub console_errors: Vec<String>,
    profile: PathBuf,
}

impl Browser {
    /// Starts Chromium on `about:blank` with a window of `width` × `height` px.
    pub fn start(chromium: &Path, profile: &Path, width: u32, height: u32) -> Browser {
        let _ = std::fs::remove_dir_all(profile);
        std::fs::create_dir_all(profile).unwrap();
        let child = Command::new(chromium)
            .args([
                "--headless",
                "--no-sandbox",
                "--no-first-run",
                "--remote-debugging-port=0",
                "--enable-unsafe-swiftshader",
                &format!("--window-size={width},{height}"),
                &format!("--user-data-dir={}", profile.display()),
                "about:blank",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromium starts");
        let port_file = profile.join("DevToolsActivePort");
        let start = Instant::now();
        let port: u16 = loop {
            if let Ok(text) = std::fs::read_to_string(&port_file) {
                if let Some(p) = text.lines().next().and_then(|l| l.trim().parse().ok()) {
                    break p;
                }
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "chromium wrote no DevToolsActivePort"
            );
            std::thread::sleep(Duration::from_millis(100));
        };
        let list = http_get(port, "/json/list");
        let targets: Value = serde_json::from_str(&list).expect("target list is JSON");
        let ws = targets
            .as_array()
            .and_then(|a| a.iter().find(|t| t["type"] == "page"))
            .and_then(|t| t["webSocketDebuggerUrl"].as_str())
            .expect("a page target")
            .to_string();
        let path = ws
            .split_once(&format!("127.0.0.1:{port}"))
            .map(|(_, p)| p.to_string())
            .expect("a local WebSocket address");
        let socket = WebSocket::connect(port, &path, None, Duration::from_secs(120));
        let mut b = Browser {
            child,
            socket,
            next_id: 1,
            console_errors: Vec::new(),
            profile: profile.to_path_buf(),
        };
        b.call("Runtime.enable", json!({}));
        b.call("Page.enable", json!({}));
        b
    }

    /// Sends a command and waits for its answer (events met on the way are kept).
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let text = json!({"id": id, "method": method, "params": params}).to_string();
        self.socket.send_text(&text);
        loop {
            let message: Value =
                serde_json::from_str(&self.socket.receive_text()).expect("DevTools JSON");
            if message["id"] == id {
                if let Some(e) = message.get("error") {
                    panic!("DevTools `{method}` failed: {e}");
                }
                return message["result"].clone();
            }
            self.event(&message);
        }
    }

    fn event(&mut self, m: &Value) {
        match m["method"].as_str() {
            Some("Runtime.exceptionThrown") => {
                let d = &m["params"]["exceptionDetails"];
                self.console_errors.push(format!(
                    "uncaught: {} {}",
                    d["text"], d["exception"]["description"]
                ));
            }
            Some("Runtime.consoleAPICalled") if m["params"]["type"] == "error" => {
                self.console_errors
                    .push(format!("console.error: {}", m["params"]["args"]));
            }
            _ => {}
        }
    }

    /// Loads `url` and waits until `ready` (a JavaScript expression) is true.
    pub fn open(&mut self, url: &str, ready: &str) {
        self.call("Page.navigate", json!({ "url": url }));
        let start = Instant::now();
        loop {
            let r = self.evaluate(&format!("Boolean({ready})"), false);
            if r == Value::Bool(true) {
                return;
            }
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "the page did not become ready ({ready})"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Evaluates `expression` in the page (awaiting a promise when `await_promise`) and
    /// returns its value.
    pub fn evaluate(&mut self, expression: &str, await_promise: bool) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "awaitPromise": await_promise, "returnByValue": true}),
        );
        if let Some(e) = r.get("exceptionDetails") {
            panic!("`{expression}` threw: {e}");
        }
        r["result"]["value"].clone()
    }

    /// A PNG screenshot of the viewport.
    pub fn screenshot(&mut self) -> Vec<u8> {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let data = r["data"].as_str().expect("screenshot data");
        agimus_runtime::artifact::base64::decode(data).expect("the protocol sends padded base64")
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

fn http_get(port: u16, path: &str) -> String {
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("DevTools HTTP");
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    // The server keeps the connection open: read the headers, then Content-Length bytes.
    let mut reader = BufReader::new(s);
    let mut length = 0usize;
    loop {
        let mut line = String::new();
        reader.read_line(&mut line).unwrap();
        if line == "\r\n" || line.is_empty() {
            break;
        }
        if let Some((k, v)) = line.split_once(':') {
            if k.eq_ignore_ascii_case("content-length") {
                length = v.trim().parse().expect("a Content-Length");
            }
        }
    }
    let mut body = vec![0u8; length];
    reader.read_exact(&mut body).unwrap();
    String::from_utf8(body).expect("UTF-8 body")
}
