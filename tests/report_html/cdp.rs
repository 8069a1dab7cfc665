//! A small client of Chromium's DevTools protocol over a pipe: headless
//! Chromium reads JSON commands on file descriptor 3 and writes replies
//! and events on descriptor 4, each message ended by a NUL byte. The
//! tests load a page, then read what happened while it loaded (console
//! messages, exceptions, log entries, every request) and take a
//! screenshot; [`problems`] turns that record into findings.

use serde_json::{json, Value};
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

pub const INSTALL: &str = "apt-get install -y chromium";

/// Long enough for a cold start on a busy 2-core machine.
const TIMEOUT: Duration = Duration::from_secs(90);

/// `/usr/bin/chromium` (Debian), else `chromium` on the PATH. Missing,
/// the test fails and says how to install it: it never skips.
fn chromium() -> PathBuf {
    let debian = Path::new("/usr/bin/chromium");
    if debian.exists() {
        return debian.to_path_buf();
    }
    let on_path = std::env::var_os("PATH").and_then(|p| std::env::split_paths(&p).map(|d| d.join("chromium")).find(|c| c.exists()));
    on_path.unwrap_or_else(|| panic!("headless Chromium is needed to render report.html and was not found (no /usr/bin/chromium, no `chromium` on PATH); install it with: {INSTALL}"))
}

fn pipe() -> (OwnedFd, OwnedFd) {
    let mut fds = [0; 2];
    // SAFETY: pipe2 fills both descriptors on success; each is then owned once.
    let r = unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) };
    assert_eq!(r, 0, "pipe2: {}", std::io::Error::last_os_error());
    unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) }
}

/// What happened while a page loaded.
pub struct Loaded {
    pub url: String,
    /// Every event of the page's session, in arrival order.
    pub events: Vec<Value>,
    /// `document.body.innerText` once loaded.
    pub text: String,
    pub screenshot_png: Vec<u8>,
}

struct Browser {
    child: Child,
    to: File,
    from: Receiver<Value>,
    next_id: u64,
    events: Vec<Value>,
    profile: tempfile::TempDir,
}

impl Browser {
    fn launch() -> Browser {
        let profile = tempfile::tempdir().expect("a temp dir for the browser profile");
        let (cmd_read, cmd_write) = pipe();
        let (event_read, event_write) = pipe();
        let (r, w) = (cmd_read.as_raw_fd(), event_write.as_raw_fd());
        let stderr = File::create(profile.path().join("stderr.txt")).expect("chromium's stderr file");
        let mut cmd = Command::new(chromium());
        // The networking flags keep Chromium's own background traffic
        // (updates, sync, QUIC probes) off this closed network.
        cmd.args(["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--remote-debugging-pipe"])
            .arg(format!("--user-data-dir={}", profile.path().join("user-data").display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(stderr);
        // SAFETY: only async-signal-safe calls between fork and exec. The
        // ends go through descriptors >= 10 first, so placing one on 3 or
        // 4 cannot close the other; dup2 leaves 3 and 4 open across exec.
        unsafe {
            cmd.pre_exec(move || {
                let a = libc::fcntl(r, libc::F_DUPFD, 10);
                let b = libc::fcntl(w, libc::F_DUPFD, 10);
                if a < 0 || b < 0 || libc::dup2(a, 3) < 0 || libc::dup2(b, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                libc::close(a);
                libc::close(b);
                Ok(())
            });
        }
        let child = cmd.spawn().unwrap_or_else(|e| panic!("cannot start chromium ({e}); install it with: {INSTALL}"));
        drop((cmd_read, event_write));
        let (tx, rx) = channel();
        let mut reader = BufReader::new(File::from(event_read));
        std::thread::spawn(move || loop {
            let mut buf = Vec::new();
            match reader.read_until(0, &mut buf) {
                Ok(0) | Err(_) => break,
                Ok(_) => {
                    buf.pop_if(|b| *b == 0);
                    let Ok(v) = serde_json::from_slice::<Value>(&buf) else { continue };
                    if tx.send(v).is_err() {
                        break;
                    }
                }
            }
        });
        Browser { child, to: File::from(cmd_write), from: rx, next_id: 0, events: Vec::new(), profile }
    }

    /// Chromium's stderr so far, for a failure message.
    fn stderr_tail(&self) -> String {
        let text = std::fs::read_to_string(self.profile.path().join("stderr.txt")).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        lines[lines.len().saturating_sub(15)..].join("\n")
    }

    fn next_message(&mut self, deadline: Instant, waiting_for: &str) -> Value {
        let left = deadline.saturating_duration_since(Instant::now());
        self.from.recv_timeout(left).unwrap_or_else(|e| panic!("chromium: no {waiting_for} within {TIMEOUT:?} ({e}); its stderr ends:\n{}", self.stderr_tail()))
    }

    /// Sends a command and waits for its reply, keeping the events that
    /// arrive meanwhile.
    fn call(&mut self, method: &str, params: Value, session: Option<&str>) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut msg = json!({ "id": id, "method": method, "params": params });
        if let Some(s) = session {
            msg["sessionId"] = json!(s);
        }
        let mut bytes = serde_json::to_vec(&msg).unwrap();
        bytes.push(0);
        self.to.write_all(&bytes).unwrap_or_else(|e| panic!("chromium: cannot send {method}: {e}; its stderr ends:\n{}", self.stderr_tail()));
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let m = self.next_message(deadline, &format!("reply to {method}"));
            if m.get("id").and_then(Value::as_u64) == Some(id) {
                if let Some(err) = m.get("error") {
                    panic!("chromium refused {method}: {err}");
                }
                return m["result"].clone();
            }
            self.events.push(m);
        }
    }

    /// Waits for an event of the session (one that already came counts).
    fn wait_for(&mut self, method: &str, session: &str) {
        let is_it = |e: &Value| e["method"] == method && e["sessionId"] == session;
        let deadline = Instant::now() + TIMEOUT;
        while !self.events.iter().any(is_it) {
            let m = self.next_message(deadline, method);
            self.events.push(m);
        }
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Loads `url` in a fresh headless Chromium at `width` × `height` CSS
/// pixels, records what happened and takes a screenshot of the viewport
/// (of the whole page when `full_page`).
pub fn load(url: &str, (width, height): (u32, u32), full_page: bool) -> Loaded {
    let mut b = Browser::launch();
    let target = b.call("Target.createTarget", json!({ "url": "about:blank" }), None);
    let target_id = target["targetId"].as_str().expect("a target id").to_string();
    let attached = b.call("Target.attachToTarget", json!({ "targetId": target_id, "flatten": true }), None);
    let session = attached["sessionId"].as_str().expect("a session id").to_string();
    let s = Some(session.as_str());
    for domain in ["Page", "Runtime", "Log", "Network"] {
        b.call(&format!("{domain}.enable"), json!({}), s);
    }
    b.call("Emulation.setDeviceMetricsOverride", json!({ "width": width, "height": height, "deviceScaleFactor": 1, "mobile": false }), s);
    let nav = b.call("Page.navigate", json!({ "url": url }), s);
    assert!(nav.get("errorText").is_none(), "chromium could not open {url}: {nav}");
    b.wait_for("Page.loadEventFired", &session);
    // Replies come in order, so an evaluation after the load also flushes
    // every event the load caused.
    let text = b.call("Runtime.evaluate", json!({ "expression": "document.body.innerText", "returnByValue": true }), s);
    let text = text["result"]["value"].as_str().unwrap_or_default().to_string();
    let mut shot = json!({ "format": "png" });
    if full_page {
        let m = b.call("Page.getLayoutMetrics", json!({}), s);
        let size = &m["cssContentSize"];
        shot = json!({ "format": "png", "captureBeyondViewport": true, "clip": { "x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1 } });
    }
    let shot = b.call("Page.captureScreenshot", shot, s);
    let screenshot_png = super::png::base64_decode(shot["data"].as_str().expect("screenshot data"));
    let events = b.events.iter().filter(|e| e["sessionId"] == session.as_str()).cloned().collect();
    let _ = b.call("Browser.close", json!({}), None);
    Loaded { url: url.to_string(), events, text, screenshot_png }
}

/// Everything a clean self-contained page must not do: a console message,
/// an uncaught exception, a warning or error in the log (a refused load
/// is one), a request for anything but the page itself.
pub fn problems(page: &Loaded) -> Vec<String> {
    let mut found = Vec::new();
    for e in &page.events {
        let p = &e["params"];
        match e["method"].as_str().unwrap_or_default() {
            "Runtime.consoleAPICalled" => {
                let args: Vec<String> = p["args"].as_array().into_iter().flatten().map(|a| a.get("value").or(a.get("description")).map_or_else(|| a.to_string(), |v| v.to_string())).collect();
                found.push(format!("console.{}: {}", p["type"].as_str().unwrap_or("?"), args.join(" ")));
            }
            "Runtime.exceptionThrown" => found.push(format!("exception: {}", p["exceptionDetails"])),
            "Log.entryAdded" => {
                let entry = &p["entry"];
                if matches!(entry["level"].as_str(), Some("error" | "warning")) {
                    found.push(format!("log {} ({}): {} {}", entry["level"], entry["source"], entry["text"], entry["url"]));
                }
            }
            "Network.requestWillBeSent" => {
                let url = p["request"]["url"].as_str().unwrap_or_default();
                if url != page.url {
                    found.push(format!("request: {url}"));
                }
            }
            _ => {}
        }
    }
    found
}
