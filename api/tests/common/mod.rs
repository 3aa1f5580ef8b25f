//! Helpers of the HTTP tests: a server on an ephemeral port and a plain HTTP/1.1
//! client.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

pub struct Server {
    pub child: Child,
    pub addr: String,
    /// What the server wrote to standard error after its first line (read
    /// to the end by a thread: a closed pipe would make the server's next
    /// `eprintln!` panic).
    pub log: std::sync::Arc<std::sync::Mutex<String>>,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A server on an ephemeral port with its data in a directory of its own (the
/// tests of one binary run in parallel: two servers must not share a store).
pub fn start(workers: usize) -> Server {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    start_in(
        workers,
        &std::env::temp_dir().join(format!(
            "ringpack-http-{}-{workers}-{n}",
            std::process::id()
        )),
    )
}

/// A server on an ephemeral port with its data in `dir`.
pub fn start_in(workers: usize, dir: &std::path::Path) -> Server {
    start_with(workers, dir, &[])
}

/// As [`start_in`], with environment variables.
pub fn start_with(workers: usize, dir: &std::path::Path, env: &[(&str, &str)]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ringpack"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--data-dir",
            dir.to_str().unwrap(),
        ])
        .args(["--workers", &workers.to_string()])
        .envs(env.iter().copied())
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    stderr.read_line(&mut line).unwrap();
    let log = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let sink = log.clone();
    std::thread::spawn(move || {
        let mut rest = String::new();
        while matches!(stderr.read_line(&mut rest), Ok(n) if n > 0) {
            sink.lock().unwrap().push_str(&rest);
            rest.clear();
        }
    });
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    Server { child, addr, log }
}

/// One request; (status, content type, headers, body).
pub fn http(
    addr: &str,
    method: &str,
    path: &str,
    body: &[u8],
    content_type: &str,
) -> (u16, String, String, String) {
    http_with(addr, method, path, body, content_type, "")
}

/// As [`http`], with extra header lines (each ending in CRLF).
pub fn http_with(
    addr: &str,
    method: &str,
    path: &str,
    body: &[u8],
    content_type: &str,
    extra: &str,
) -> (u16, String, String, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n{extra}\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).unwrap();
    let _ = s.write_all(body);
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let text = String::from_utf8_lossy(&raw).to_string();
    let (headers, rest) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let status: u16 = headers
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let ct = headers
        .lines()
        .find_map(|l| {
            l.to_ascii_lowercase()
                .strip_prefix("content-type: ")
                .map(|v| v.to_string())
        })
        .unwrap_or_default();
    (status, ct, headers.to_string(), rest.to_string())
}

pub fn get(addr: &str, path: &str) -> (u16, String, String, String) {
    http(addr, "GET", path, b"", "application/json")
}

pub fn post(addr: &str, path: &str, body: &str) -> (u16, String, String, String) {
    http(addr, "POST", path, body.as_bytes(), "application/json")
}

pub fn is_problem(ct: &str, body: &str, status: u16) -> bool {
    let v: serde_json::Value = serde_json::from_str(body).unwrap_or_default();
    ct.starts_with("application/problem+json") && v["status"] == status && v["title"].is_string()
}

/// Run the `ringpack` binary with `args`, `stdin` on its standard input: its
/// exit code, standard output and standard error.
pub fn ringpack(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ringpack"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn ringpack");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
