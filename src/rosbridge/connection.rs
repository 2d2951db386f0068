//! One rosbridge connection: reads operations, answers them, runs its subscriptions.
//! Nothing a client sends closes the connection: an unknown op, a malformed frame, a
//! message over the size limit or over the rate limit each get a `status` error.

use super::protocol::{self, Compression, Frame};
use super::services::{self, Outcome};
use super::topics::{self, Delivery, Source, SuggestionFilter};
use super::{Bridge, status_error, status_of};
use axum::extract::ws::{Message, WebSocket};
use futures::{SinkExt, StreamExt};
use serde_json::{Value, json};
use std::collections::{HashMap, HashSet};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;
use tokio::task::JoinHandle;

struct Conn {
    b: Bridge,
    token: Option<String>,
    out: mpsc::Sender<Frame>,
    subs: HashMap<String, JoinHandle<()>>,
    advertised: HashSet<String>,
    filter: Option<SuggestionFilter>,
    /// Incoming fragments by message id: parts received, and their total size.
    partial: HashMap<String, (Vec<Option<String>>, usize)>,
    tokens: f64,
    refilled: Instant,
}

/// Serves one upgraded socket until the client leaves.
pub async fn run(b: Bridge, socket: WebSocket, token: Option<String>) {
    let (mut sink, mut stream) = socket.split();
    let (tx, mut rx) = mpsc::channel::<Frame>(256);
    let writer = tokio::spawn(async move {
        while let Some(f) = rx.recv().await {
            let m = match f {
                Frame::Text(t) => Message::Text(t.into()),
                Frame::Binary(b) => Message::Binary(b.into()),
            };
            if sink.send(m).await.is_err() {
                break;
            }
        }
        let _ = sink.close().await;
    });
    let burst = b.config.rate * 2.0;
    let mut c = Conn {
        b,
        token,
        out: tx,
        subs: HashMap::new(),
        advertised: HashSet::new(),
        filter: None,
        partial: HashMap::new(),
        tokens: burst,
        refilled: Instant::now(),
    };
    while let Some(m) = stream.next().await {
        match m {
            Ok(Message::Text(t)) => c.frame(t.as_bytes(), false).await,
            Ok(Message::Binary(b)) => c.frame(&b, true).await,
            Ok(Message::Close(_)) | Err(_) => break,
            Ok(_) => {}
        }
    }
    for (_, h) in c.subs.drain() {
        h.abort();
    }
    drop(c);
    let _ = writer.await;
}

fn str_field<'a>(v: &'a Value, k: &str) -> Option<&'a str> {
    v.get(k).and_then(Value::as_str)
}

impl Conn {
    async fn send(&self, v: Value) {
        let _ = self.out.send(Frame::Text(v.to_string())).await;
    }

    async fn error(&self, kind: &'static str, status: u16, id: Option<&str>, detail: &str) {
        self.send(status_error(kind, status, id, detail)).await;
    }

    fn take_token(&mut self) -> bool {
        let rate = self.b.config.rate;
        let now = Instant::now();
        let dt = now.duration_since(self.refilled).as_secs_f64();
        self.refilled = now;
        self.tokens = (self.tokens + dt * rate).min(rate * 2.0);
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }

    /// One incoming WebSocket message: JSON text, or CBOR in a binary frame.
    async fn frame(&mut self, bytes: &[u8], binary: bool) {
        if bytes.len() > self.b.config.max_message {
            let d = format!(
                "message of {} bytes exceeds the limit of {} bytes",
                bytes.len(),
                self.b.config.max_message
            );
            return self.error("body-too-large", 413, None, &d).await;
        }
        if !self.take_token() {
            let d = "too many messages on this connection; slow down";
            return self.error("rate-limited", 429, None, d).await;
        }
        let parsed: Result<Value, String> = if binary {
            ciborium::from_reader(bytes).map_err(|e| format!("not CBOR: {e}"))
        } else {
            serde_json::from_slice(bytes).map_err(|e| format!("not JSON: {e}"))
        };
        match parsed {
            Ok(v) if v.is_object() => Box::pin(self.op(v)).await,
            Ok(_) => {
                self.error("bad-request", 400, None, "a message must be a JSON object")
                    .await
            }
            Err(e) => self.error("bad-request", 400, None, &e).await,
        }
    }

    async fn op(&mut self, v: Value) {
        let id = str_field(&v, "id").map(str::to_string);
        let id = id.as_deref();
        let Some(op) = str_field(&v, "op") else {
            return self
                .error("bad-request", 400, id, "the message has no op")
                .await;
        };
        match op {
            "auth" => match str_field(&v, "mac") {
                Some(mac) if !mac.is_empty() => self.token = Some(mac.to_string()),
                _ => {
                    let d = "auth carries the token in mac";
                    self.error("bad-request", 400, id, d).await
                }
            },
            "call_service" => self.call_service(&v, id).await,
            "advertise" => match str_field(&v, "topic") {
                Some(topics::SNAPSHOTS) => {
                    self.advertised.insert(topics::SNAPSHOTS.into());
                }
                Some(t) => {
                    let d = format!(
                        "{t:?} cannot be published to; publish on {}",
                        topics::SNAPSHOTS
                    );
                    self.error("not-found", 404, id, &d).await
                }
                None => {
                    self.error("bad-request", 400, id, "advertise needs a topic")
                        .await
                }
            },
            "unadvertise" => {
                if let Some(t) = str_field(&v, "topic") {
                    self.advertised.remove(t);
                }
            }
            "publish" => self.publish(&v, id).await,
            "subscribe" => self.subscribe(&v, id).await,
            "unsubscribe" => {
                let key = id
                    .or(str_field(&v, "topic"))
                    .unwrap_or_default()
                    .to_string();
                if let Some(h) = self.subs.remove(&key) {
                    h.abort();
                } else if let Some(t) = str_field(&v, "topic") {
                    // roslibpy unsubscribes by its subscribe id, others by topic only.
                    let keys: Vec<String> = self
                        .subs
                        .keys()
                        .filter(|k| k.starts_with(&format!("{t}#")))
                        .cloned()
                        .collect();
                    for k in keys {
                        if let Some(h) = self.subs.remove(&k) {
                            h.abort();
                        }
                    }
                }
            }
            "fragment" => self.fragment(&v, id).await,
            "png" => match str_field(&v, "data").map(protocol::png_unpack) {
                Some(Ok(text)) => Box::pin(self.frame(text.trim_end().as_bytes(), false)).await,
                _ => {
                    self.error("bad-request", 400, id, "png data is not a base64 PNG")
                        .await
                }
            },
            "set_level" | "status" => {}
            other => {
                let d = format!("op {other:?} is not supported");
                self.error("bad-request", 400, id, &d).await
            }
        }
    }

    async fn call_service(&mut self, v: &Value, id: Option<&str>) {
        let Some(service) = str_field(v, "service") else {
            return self
                .error("bad-request", 400, id, "call_service needs a service")
                .await;
        };
        let compression = match Compression::parse(v.get("compression")) {
            Ok(c) => c,
            Err(e) => return self.error("bad-request", 400, id, &e).await,
        };
        let fragment_size = v
            .get("fragment_size")
            .and_then(Value::as_u64)
            .map(|n| n as usize);
        let outcome = services::call(
            &self.b.app,
            self.token.as_deref(),
            service,
            v.get("args").cloned(),
        )
        .await;
        let mut res = json!({"op": "service_response", "service": service});
        if let Some(id) = id {
            res["id"] = json!(id);
        }
        match outcome {
            Ok(Outcome::Values(values)) => {
                res["values"] = values;
                res["result"] = json!(true);
            }
            Ok(Outcome::Filter(f, echo)) => {
                self.filter = Some(f);
                res["values"] = echo;
                res["result"] = json!(true);
            }
            Err(e) => {
                let st = status_of(&e, id);
                res["values"] = st["problem"].clone();
                res["result"] = json!(false);
                self.send(st).await;
            }
        }
        for f in protocol::encode(&res, compression, fragment_size) {
            let _ = self.out.send(f).await;
        }
    }

    async fn publish(&mut self, v: &Value, id: Option<&str>) {
        match str_field(v, "topic") {
            Some(topics::SNAPSHOTS) => {}
            Some(t) => {
                let d = format!(
                    "{t:?} cannot be published to; publish on {}",
                    topics::SNAPSHOTS
                );
                return self.error("not-found", 404, id, &d).await;
            }
            None => {
                return self
                    .error("bad-request", 400, id, "publish needs a topic")
                    .await;
            }
        }
        let Some(msg) = v.get("msg").cloned() else {
            return self
                .error("bad-request", 400, id, "publish needs a msg")
                .await;
        };
        if let Err(e) = topics::ingest(&self.b.app, self.token.as_deref(), msg).await {
            self.send(status_of(&e, id)).await;
        }
    }

    async fn subscribe(&mut self, v: &Value, id: Option<&str>) {
        let Some(topic) = str_field(v, "topic") else {
            return self
                .error("bad-request", 400, id, "subscribe needs a topic")
                .await;
        };
        let compression = match Compression::parse(v.get("compression")) {
            Ok(c) => c,
            Err(e) => return self.error("bad-request", 400, id, &e).await,
        };
        let source = match topic {
            topics::TEMPLATE_UPDATES => match self.b.app.store.template_versions_cursor().await {
                Ok(after_id) => Source::Templates {
                    after_id,
                    token: self.token.clone(),
                },
                Err(e) => return self.send(status_of(&e.into(), id)).await,
            },
            topics::SUGGESTIONS => match &self.filter {
                Some(f) => Source::Suggestions {
                    filter: f.clone(),
                    last: Default::default(),
                },
                None => {
                    let d = "call /spat/suggestion_filter first to say which environment and items to follow";
                    return self.error("conflict", 409, id, d).await;
                }
            },
            other => {
                let d = format!(
                    "topic {other:?} does not exist; subscribe to {} or {}",
                    topics::TEMPLATE_UPDATES,
                    topics::SUGGESTIONS
                );
                return self.error("not-found", 404, id, &d).await;
            }
        };
        let key = match id {
            Some(id) => id.to_string(),
            None => format!("{topic}#"),
        };
        if !self.subs.contains_key(&key) && self.subs.len() >= self.b.config.max_subscriptions {
            let d = "too many subscriptions on this connection";
            return self.error("rate-limited", 429, id, d).await;
        }
        let d = Delivery {
            id: id.map(str::to_string),
            topic: topic.to_string(),
            compression,
            fragment_size: v
                .get("fragment_size")
                .and_then(Value::as_u64)
                .map(|n| n as usize),
            throttle: Duration::from_millis(
                v.get("throttle_rate").and_then(Value::as_u64).unwrap_or(0),
            ),
            queue_length: v
                .get("queue_length")
                .and_then(Value::as_u64)
                .unwrap_or(100)
                .clamp(1, 1000) as usize,
        };
        let h = tokio::spawn(topics::run(
            self.b.app.clone(),
            source,
            d,
            self.b.config.poll,
            self.out.clone(),
        ));
        if let Some(old) = self.subs.insert(key, h) {
            old.abort();
        }
    }

    /// A client's fragmented message: kept until every part arrived, then handled whole.
    async fn fragment(&mut self, v: &Value, id: Option<&str>) {
        let (Some(mid), Some(data), Some(num), Some(total)) = (
            id,
            str_field(v, "data"),
            v.get("num").and_then(Value::as_u64),
            v.get("total").and_then(Value::as_u64),
        ) else {
            return self
                .error(
                    "bad-request",
                    400,
                    id,
                    "a fragment needs id, data, num and total",
                )
                .await;
        };
        let (num, total) = (num as usize, total as usize);
        let max = self.b.config.max_message;
        if total == 0 || num >= total || total > max || self.partial.len() > 16 {
            return self
                .error("bad-request", 400, id, "fragment num/total out of range")
                .await;
        }
        let entry = self
            .partial
            .entry(mid.to_string())
            .or_insert_with(|| (vec![None; total], 0));
        if entry.0.len() != total {
            self.partial.remove(mid);
            return self
                .error("bad-request", 400, id, "fragments disagree on total")
                .await;
        }
        entry.1 += data.len();
        if entry.1 > max {
            self.partial.remove(mid);
            let d = "the reassembled message exceeds the size limit";
            return self.error("body-too-large", 413, id, d).await;
        }
        entry.0[num] = Some(data.to_string());
        if entry.0.iter().all(Option::is_some) {
            let (parts, _) = self.partial.remove(mid).unwrap_or_default();
            let text: String = parts.into_iter().flatten().collect();
            Box::pin(self.frame(text.as_bytes(), false)).await;
        }
    }
}
