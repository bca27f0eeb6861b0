//! `mii view`: a browser page showing a distributed run live, served over
//! HTTP by this process (std only: a small HTTP/1.1 server, one thread per
//! connection, Server-Sent Events for the live updates, no external script).
//!
//! The viewer is a client of the session like any unit: it subscribes to
//! the coordinator's `view/*` topics ([`crate::view`]) and asks for the run's
//! description, so it can be started before or after the run, on any
//! machine of the network, and several viewers can watch one run.
//!
//! # Routes
//!
//! | route | what |
//! |---|---|
//! | `GET /` | the page, with the latest state embedded (drawn at once) |
//! | `GET /viewer.js`, `GET /viewer.css` | its script and style |
//! | `GET /events` | `text/event-stream`: `info`, `frame`, `event`, `state` |
//! | `GET /state` | the latest state as JSON |
//! | `POST /control/{start,pause,resume,stop}` | a command to the coordinator |

use crate::error::Result;
use crate::keys::Keys;
use crate::net::{Bus, Inbound, NetOptions};
use crate::wire::Command;
use serde_json::{Value, json};
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

const PAGE: &str = include_str!("viewer/viewer.html");
const SCRIPT: &str = include_str!("viewer/viewer.js");
const STYLE: &str = include_str!("viewer/viewer.css");

/// Events kept for late viewers.
const KEPT_EVENTS: usize = 200;
/// Link forces kept for the page's plot.
const KEPT_FORCES: usize = 300;
/// At most this many connections at once.
const MAX_CONNECTIONS: usize = 32;

/// What the viewer knows of the run.
#[derive(Debug, Default)]
struct Latest {
    info: Option<Value>,
    frame: Option<Value>,
    state: Option<Value>,
    events: VecDeque<Value>,
    /// The link force of the last frames, N (the page's plot).
    link: VecDeque<f64>,
    /// Bumped on every change, with what changed.
    seq: u64,
    log: VecDeque<(u64, &'static str, Value)>,
}

impl Latest {
    fn snapshot(&self) -> Value {
        json!({
            "info": self.info,
            "frame": self.frame,
            "state": self.state,
            "events": self.events,
            "link_history": self.link,
        })
    }

    fn update(&mut self, what: &'static str, v: Value) {
        match what {
            "info" => self.info = Some(v.clone()),
            "frame" => {
                if let Some(f) = v["link_force"].as_f64() {
                    if self.link.len() >= KEPT_FORCES {
                        self.link.pop_front();
                    }
                    self.link.push_back(f);
                }
                self.frame = Some(v.clone());
            }
            "state" => self.state = Some(v.clone()),
            "event" => {
                if self.events.len() >= KEPT_EVENTS {
                    self.events.pop_front();
                }
                self.events.push_back(v.clone());
            }
            _ => return,
        }
        self.seq += 1;
        if self.log.len() >= 512 {
            self.log.pop_front();
        }
        self.log.push_back((self.seq, what, v));
    }
}

type Shared = Arc<(Mutex<Latest>, Condvar)>;

/// The options of `mii view`.
#[derive(Clone, Debug)]
pub struct ViewOptions {
    /// The session to watch.
    pub session: String,
    /// The address to serve on (`127.0.0.1:8080`).
    pub bind: String,
    /// The network.
    pub net: NetOptions,
}

/// Serves the page until the process is stopped. Prints the address.
pub fn serve(opts: &ViewOptions) -> Result<()> {
    let keys =
        Keys::new(&opts.session).map_err(|message| crate::error::DistError::Unsupported {
            path: "--session".into(),
            message,
        })?;
    let listener = TcpListener::bind(&opts.bind).map_err(|e| mii::error::Error::Io {
        path: opts.bind.clone().into(),
        source: e,
    })?;
    let addr = listener.local_addr().map_err(|e| mii::error::Error::Io {
        path: opts.bind.clone().into(),
        source: e,
    })?;
    let mut bus = Bus::open(keys.clone(), &opts.net)?;
    bus.subscribe(&keys.view_all())?;
    let shared: Shared = Arc::new((Mutex::new(Latest::default()), Condvar::new()));
    println!("mii view: session '{}' at http://{addr}/", keys.session());
    let commands = bus.publisher(&keys.command())?;
    let commands = Arc::new(Mutex::new(commands));

    let s = Arc::clone(&shared);
    let c = Arc::clone(&commands);
    let connections = Arc::new(AtomicUsize::new(0));
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            if connections.load(Ordering::SeqCst) >= MAX_CONNECTIONS {
                let mut st = stream;
                let _ = respond(&mut st, "503 Service Unavailable", "text/plain", b"busy");
                continue;
            }
            let s = Arc::clone(&s);
            let c = Arc::clone(&c);
            let n = Arc::clone(&connections);
            n.fetch_add(1, Ordering::SeqCst);
            std::thread::spawn(move || {
                let _ = connection(stream, &s, &c);
                n.fetch_sub(1, Ordering::SeqCst);
            });
        }
    });

    // The run's description may have been published before we came: ask.
    let mut asked = Instant::now() - Duration::from_secs(10);
    loop {
        let have_info = shared
            .0
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .info
            .is_some();
        if !have_info && asked.elapsed() > Duration::from_secs(1) {
            asked = Instant::now();
            if let Ok(answers) = bus.query(&keys.view("info"), Duration::from_millis(500))
                && let Some((_, p)) = answers.into_iter().find(|(_, p)| !p.is_empty())
                && let Ok(v) = serde_json::from_slice::<Value>(&p)
            {
                publish(&shared, "info", v);
            }
        }
        if let Some(Inbound::Data { key, payload }) = bus.next(Duration::from_millis(250)) {
            let what = match key.rsplit('/').next() {
                Some("info") => "info",
                Some("frame") => "frame",
                Some("event") => "event",
                Some("state") => "state",
                _ => continue,
            };
            if let Ok(v) = serde_json::from_slice::<Value>(&payload) {
                publish(&shared, what, v);
            }
        }
    }
}

fn publish(shared: &Shared, what: &'static str, v: Value) {
    let (m, cv) = &**shared;
    m.lock().unwrap_or_else(|p| p.into_inner()).update(what, v);
    cv.notify_all();
}

fn respond(s: &mut TcpStream, status: &str, ctype: &str, body: &[u8]) -> std::io::Result<()> {
    write!(
        s,
        "HTTP/1.1 {status}\r\nContent-Type: {ctype}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n\
         Content-Security-Policy: default-src 'none'; script-src 'self'; style-src 'self'; connect-src 'self'; img-src 'self'\r\n\
         X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    s.write_all(body)?;
    s.flush()
}

/// The page with the latest state embedded as JSON (numbers and strings
/// only; `<` escaped so nothing in it can close the element).
fn page(shared: &Shared) -> String {
    let snap = shared
        .0
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .snapshot();
    let data = serde_json::to_string(&snap)
        .unwrap_or_else(|_| "{}".into())
        .replace('<', "\\u003c");
    PAGE.replace("{{SNAPSHOT}}", &data)
}

fn connection(
    stream: TcpStream,
    shared: &Shared,
    commands: &Mutex<crate::net::Publisher>,
) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    // Skip the headers (no request here has a body we need).
    loop {
        let mut h = String::new();
        if reader.read_line(&mut h)? == 0 || h == "\r\n" || h == "\n" {
            break;
        }
    }
    let mut parts = line.split_whitespace();
    let (method, path) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    let mut s = stream;
    match (method, path) {
        ("GET", "/") | ("GET", "/index.html") => respond(
            &mut s,
            "200 OK",
            "text/html; charset=utf-8",
            page(shared).as_bytes(),
        ),
        ("GET", "/viewer.js") => respond(
            &mut s,
            "200 OK",
            "text/javascript; charset=utf-8",
            SCRIPT.as_bytes(),
        ),
        ("GET", "/viewer.css") => respond(
            &mut s,
            "200 OK",
            "text/css; charset=utf-8",
            STYLE.as_bytes(),
        ),
        ("GET", "/state") => {
            let snap = shared
                .0
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .snapshot();
            respond(
                &mut s,
                "200 OK",
                "application/json",
                serde_json::to_string(&snap).unwrap_or_default().as_bytes(),
            )
        }
        ("GET", "/events") => events(s, shared),
        ("POST", p) if p.starts_with("/control/") => {
            let cmd = match &p["/control/".len()..] {
                "start" => Some(Command::Start),
                "pause" => Some(Command::Pause),
                "resume" => Some(Command::Resume),
                "stop" => Some(Command::Stop),
                _ => None,
            };
            match cmd {
                Some(c) => {
                    let sent = commands
                        .lock()
                        .unwrap_or_else(|p| p.into_inner())
                        .put(serde_json::to_vec(&c).expect("json"));
                    match sent {
                        Ok(()) => respond(&mut s, "200 OK", "text/plain", b"sent"),
                        Err(e) => respond(
                            &mut s,
                            "502 Bad Gateway",
                            "text/plain",
                            e.to_string().as_bytes(),
                        ),
                    }
                }
                None => respond(&mut s, "404 Not Found", "text/plain", b"unknown command"),
            }
        }
        _ => respond(&mut s, "404 Not Found", "text/plain", b"not found"),
    }
}

/// The live stream: the snapshot first, then every change (frames at most
/// 25 a second: a frame waiting while a newer one arrives is dropped).
fn events(mut s: TcpStream, shared: &Shared) -> std::io::Result<()> {
    write!(
        s,
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nConnection: keep-alive\r\n\r\n"
    )?;
    let (m, cv) = &**shared;
    let (snap, mut seen) = {
        let g = m.lock().unwrap_or_else(|p| p.into_inner());
        (g.snapshot(), g.seq)
    };
    write!(s, "event: snapshot\ndata: {snap}\n\n")?;
    s.flush()?;
    loop {
        let batch: Vec<(&'static str, Value)> = {
            let mut g = m.lock().unwrap_or_else(|p| p.into_inner());
            if g.seq == seen {
                g = cv
                    .wait_timeout(g, Duration::from_secs(5))
                    .unwrap_or_else(|p| p.into_inner())
                    .0;
            }
            let new: Vec<_> = g
                .log
                .iter()
                .filter(|(q, _, _)| *q > seen)
                .map(|(_, w, v)| (*w, v.clone()))
                .collect();
            seen = g.seq;
            new
        };
        if batch.is_empty() {
            s.write_all(b": keep-alive\n\n")?;
        }
        let last_frame = batch.iter().rposition(|(w, _)| *w == "frame");
        for (i, (what, v)) in batch.iter().enumerate() {
            if *what == "frame" && Some(i) != last_frame {
                continue;
            }
            write!(s, "event: {what}\ndata: {v}\n\n")?;
        }
        s.flush()?;
        std::thread::sleep(Duration::from_millis(40));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_snapshot_cannot_close_its_script_element() {
        let shared: Shared = Arc::new((Mutex::new(Latest::default()), Condvar::new()));
        publish(
            &shared,
            "event",
            json!({"t": 1.0, "text": "</script><script>alert(1)</script>"}),
        );
        let html = page(&shared);
        assert!(!html.contains("</script><script>alert"), "{html}");
        assert!(html.contains("\\u003c/script>"));
    }

    #[test]
    fn late_viewers_get_the_last_events_only() {
        let mut l = Latest::default();
        for i in 0..(KEPT_EVENTS + 10) {
            l.update("event", json!({"t": i}));
        }
        assert_eq!(l.events.len(), KEPT_EVENTS);
        assert_eq!(l.events[0]["t"], json!(10));
        l.update("nonsense", json!(1));
        assert_eq!(l.seq, (KEPT_EVENTS + 10) as u64);
    }
}
