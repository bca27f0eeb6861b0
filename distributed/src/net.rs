//! The middleware: a Zenoh session with the options of the command line,
//! and the one inbox every process reads (samples, liveliness changes),
//! so that each process is a plain single-threaded loop over
//! [`Inbound`] messages.

use crate::keys::{Keys, Role};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;
use zenoh::Wait;
use zenoh::qos::CongestionControl;
use zenoh::sample::SampleKind;

/// How a process joins the Zenoh network.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NetOptions {
    /// Endpoints to listen on (`tcp/0.0.0.0:7447`); none: Zenoh's default
    /// (a random TCP port on every interface).
    pub listen: Vec<String>,
    /// Endpoints to connect to (`tcp/192.0.2.7:7447`, another unit or a
    /// `zenohd` router).
    pub connect: Vec<String>,
    /// Turn off multicast scouting (peers then meet only through `listen` /
    /// `connect`); the right choice on one machine and in CI.
    pub no_multicast: bool,
}

/// True for an endpoint on the loopback interface (`tcp/127.0.0.1:7447`,
/// `tcp/[::1]:7447`, `tcp/localhost:7447`).
pub fn is_loopback(endpoint: &str) -> bool {
    let addr = endpoint.split_once('/').map_or(endpoint, |(_, a)| a);
    let host = addr.rsplit_once(':').map_or(addr, |(h, _)| h);
    host == "localhost" || host == "[::1]" || host.starts_with("127.")
}

/// A network failure, with what was being done.
#[derive(Debug, thiserror::Error)]
#[error("{what}: {message}")]
pub struct NetError {
    /// What was being done.
    pub what: String,
    /// Zenoh's message.
    pub message: String,
}

fn net_err(what: impl Into<String>) -> impl FnOnce(zenoh::Error) -> NetError {
    let what = what.into();
    move |e| NetError {
        what,
        message: e.to_string(),
    }
}

/// Something that arrived.
#[derive(Clone, Debug)]
pub enum Inbound {
    /// A sample on a subscribed key.
    Data {
        /// Its key.
        key: String,
        /// Its payload.
        payload: Vec<u8>,
    },
    /// A liveliness token appeared (`alive`) or disappeared.
    Alive {
        /// The token's key.
        key: String,
        /// True when it appeared.
        alive: bool,
    },
}

/// A process's Zenoh session and inbox.
pub struct Bus {
    /// The session.
    pub session: zenoh::Session,
    /// The keys of the session.
    pub keys: Keys,
    tx: Sender<Inbound>,
    /// What arrived, in order.
    pub inbox: Receiver<Inbound>,
    subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    tokens: Vec<zenoh::liveliness::LivelinessToken>,
    queryables: Vec<zenoh::query::Queryable<()>>,
}

impl std::fmt::Debug for Bus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bus")
            .field("session", &self.keys.session())
            .field("zid", &self.zid())
            .finish_non_exhaustive()
    }
}

impl Bus {
    /// Opens a Zenoh session for session `keys`.
    pub fn open(keys: Keys, net: &NetOptions) -> Result<Self, NetError> {
        let mut config = zenoh::Config::default();
        let set = |c: &mut zenoh::Config, key: &str, value: String| {
            c.insert_json5(key, &value).map_err(|e| NetError {
                what: format!("Zenoh configuration {key} = {value}"),
                message: e.to_string(),
            })
        };
        let list = |v: &[String]| serde_json::to_string(v).expect("strings");
        if !net.listen.is_empty() {
            set(&mut config, "listen/endpoints", list(&net.listen))?;
        } else if !net.connect.is_empty() && net.connect.iter().all(|e| is_loopback(e)) {
            // Everything is on this machine: listen on the loopback
            // interface only, so the peers never learn (and connect to) an
            // address of another interface.
            set(
                &mut config,
                "listen/endpoints",
                list(&["tcp/127.0.0.1:0".to_string()]),
            )?;
        }
        if !net.connect.is_empty() {
            set(&mut config, "connect/endpoints", list(&net.connect))?;
        }
        if net.no_multicast {
            set(&mut config, "scouting/multicast/enabled", "false".into())?;
        }
        // Retry connecting at start-up for a while: units may be started in
        // any order, before or after the process they connect to.
        set(&mut config, "connect/timeout_ms", "-1".into())?;
        set(&mut config, "connect/exit_on_failure", "false".into())?;
        let session = zenoh::open(config)
            .wait()
            .map_err(net_err("opening the Zenoh session"))?;
        let (tx, inbox) = channel();
        Ok(Self {
            session,
            keys,
            tx,
            inbox,
            subscribers: vec![],
            tokens: vec![],
            queryables: vec![],
        })
    }

    /// This session's Zenoh id.
    pub fn zid(&self) -> String {
        self.session.zid().to_string()
    }

    /// Delivers the samples of `key` (a key expression) to the inbox.
    pub fn subscribe(&mut self, key: &str) -> Result<(), NetError> {
        let tx = self.tx.clone();
        let s = self
            .session
            .declare_subscriber(key)
            .callback(move |sample| {
                let _ = tx.send(Inbound::Data {
                    key: sample.key_expr().as_str().to_string(),
                    payload: sample.payload().to_bytes().into_owned(),
                });
            })
            .wait()
            .map_err(net_err(format!("subscribing to {key}")))?;
        self.subscribers.push(s);
        Ok(())
    }

    /// Delivers the appearance and disappearance of the liveliness tokens
    /// under `key` to the inbox (tokens already there arrive first).
    pub fn watch_alive(&mut self, key: &str) -> Result<(), NetError> {
        let tx = self.tx.clone();
        let s = self
            .session
            .liveliness()
            .declare_subscriber(key)
            .history(true)
            .callback(move |sample| {
                let _ = tx.send(Inbound::Alive {
                    key: sample.key_expr().as_str().to_string(),
                    alive: sample.kind() == SampleKind::Put,
                });
            })
            .wait()
            .map_err(net_err(format!("watching the liveliness of {key}")))?;
        self.subscribers.push(s);
        Ok(())
    }

    /// The liveliness tokens under `key` now (waits at most `timeout`).
    pub fn alive_now(&self, key: &str, timeout: Duration) -> Result<Vec<String>, NetError> {
        let replies = self
            .session
            .liveliness()
            .get(key)
            .timeout(timeout)
            .wait()
            .map_err(net_err(format!("querying the liveliness of {key}")))?;
        let mut out = vec![];
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                out.push(sample.key_expr().as_str().to_string());
            }
        }
        out.sort();
        out.dedup();
        Ok(out)
    }

    /// Declares a liveliness token (kept while this bus lives).
    pub fn declare_alive(&mut self, key: &str) -> Result<(), NetError> {
        let t = self
            .session
            .liveliness()
            .declare_token(key)
            .wait()
            .map_err(net_err(format!("declaring the liveliness token {key}")))?;
        self.tokens.push(t);
        Ok(())
    }

    /// Answers queries on `key` with `payload` (a unit's description).
    pub fn answer(&mut self, key: &str, payload: Vec<u8>) -> Result<(), NetError> {
        let k = key.to_string();
        let q = self
            .session
            .declare_queryable(key)
            .callback(move |query| {
                let _ = query.reply(k.as_str(), payload.clone()).wait();
            })
            .wait()
            .map_err(net_err(format!("declaring the queryable {key}")))?;
        self.queryables.push(q);
        Ok(())
    }

    /// The answers to a query on `key` (waits at most `timeout`).
    pub fn query(&self, key: &str, timeout: Duration) -> Result<Vec<(String, Vec<u8>)>, NetError> {
        let replies = self
            .session
            .get(key)
            .timeout(timeout)
            .wait()
            .map_err(net_err(format!("querying {key}")))?;
        let mut out = vec![];
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                out.push((
                    sample.key_expr().as_str().to_string(),
                    sample.payload().to_bytes().into_owned(),
                ));
            }
        }
        Ok(out)
    }

    /// A publisher of `key`: reliable, blocking when queues are full (never
    /// dropping a sample) and express (sent at once, not batched: the
    /// lockstep waits on every message).
    pub fn publisher(&self, key: &str) -> Result<Publisher, NetError> {
        let p = self
            .session
            .declare_publisher(key.to_string())
            .congestion_control(CongestionControl::Block)
            .express(true)
            .wait()
            .map_err(net_err(format!("declaring the publisher {key}")))?;
        Ok(Publisher {
            key: key.to_string(),
            inner: p,
        })
    }

    /// Publishes once on `key` (JSON announcements and status).
    pub fn put(&self, key: &str, payload: Vec<u8>) -> Result<(), NetError> {
        self.session
            .put(key, payload)
            .congestion_control(CongestionControl::Block)
            .wait()
            .map_err(net_err(format!("publishing on {key}")))
    }

    /// Waits for the next inbound message, at most `timeout`.
    pub fn next(&self, timeout: Duration) -> Option<Inbound> {
        self.inbox.recv_timeout(timeout).ok()
    }

    /// Closes the session (tokens disappear at once for the others).
    pub fn close(self) {
        let _ = self.session.close().wait();
    }
}

/// A declared publisher.
pub struct Publisher {
    key: String,
    inner: zenoh::pubsub::Publisher<'static>,
}

impl Publisher {
    /// Publishes `payload`.
    pub fn put(&self, payload: Vec<u8>) -> Result<(), NetError> {
        self.inner
            .put(payload)
            .wait()
            .map_err(net_err(format!("publishing on {}", self.key)))
    }
}

/// The role of a liveliness key under `keys`, if any.
pub fn alive_role(keys: &Keys, key: &str) -> Option<(Role, String)> {
    keys.parse_alive(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_endpoints_are_recognised() {
        for e in [
            "tcp/127.0.0.1:7447",
            "tcp/127.1.2.3:1",
            "tcp/[::1]:7447",
            "tcp/localhost:80",
        ] {
            assert!(is_loopback(e), "{e}");
        }
        for e in [
            "tcp/192.0.2.7:7447",
            "tcp/0.0.0.0:7447",
            "tcp/[::]:7447",
            "tcp/host:1",
        ] {
            assert!(!is_loopback(e), "{e}");
        }
    }
}
