//! `/spat/suggestions` over simulated hours of robot activity: the bridge's own
//! subscription loop (`rosbridge::topics::run_with_clock`) on a simulated clock
//! (`rosbridge::clock::SimClock`), so every re-evaluation tick the real subscription makes
//! in an hour is made, against the demo apartment (thesis §7.4.2: spat-lab's apartment
//! and robot schedule, seed 7 as `spat serve --demo`), with its snapshots ingested at their
//! simulated times through the same `App` call as `POST …/snapshots`.
//!
//! - `suggestions_follow_the_last_sent_message_and_the_throttle` (a test): a delta
//!   subscription republishes exactly when the suggestion moved beyond the delta from the
//!   last message it *sent*, a throttled one honours `throttle_rate`.
//! - `the_simulated_clock_wakes_sleepers_in_order_and_waits_for_them`: the clock itself.
//! - `bench_rosbridge_hour` (ignored; prints the figures of bench/RESULTS-transport.md):
//!   `cargo test --release --test rosbridge_hour -- --ignored --nocapture`.

mod common;

use common::ADMIN;
use serde_json::Value;
use spat::app::App;
use spat::app::environments::SnapshotInput;
use spat::app::events::ChangeFeed;
use spat::rosbridge::BridgeConfig;
use spat::rosbridge::clock::SimClock;
use spat::rosbridge::protocol::{self, Compression, Frame};
use spat::rosbridge::topics::{Delivery, Source, SuggestionFilter, changed, run_with_clock};
use spat_core::search::Suggestion;
use spat_lab::sim::{Apartment, HOUR, MINUTE, robot_schedule};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The demo's seed (`spat serve --demo` loads the apartment with it).
const SEED: u64 = 7;
/// The operating day simulated: the demo holds days 0 and 1.
const DAY: usize = 2;

/// One subscription to follow.
#[derive(Clone, Copy)]
struct Spec {
    delta: f64,
    throttle_ms: u64,
    queue_length: usize,
}

/// What one subscription sent.
#[derive(Default)]
struct Sent {
    frames: usize,
    /// Bytes as sent (`compression: none`), and the same messages as `png` and `cbor`.
    none: usize,
    png: usize,
    cbor: usize,
    /// The messages themselves, when kept.
    messages: Vec<Suggestion>,
}

struct World {
    _t: common::TestApp,
    app: App,
    env: i64,
    robot: String,
    items: Vec<String>,
    apartment: Apartment,
    /// Start of the simulated day's operating window, and the robot's visits that day.
    start: i64,
    visits: Vec<(i64, usize)>,
}

async fn demo_apartment() -> World {
    let t = common::sqlite().await;
    let app = App::new(t.store.clone(), spat::api::support::hash_token(ADMIN));
    let d = spat::demo_load::load_environment(t.store.as_ref(), SEED)
        .await
        .unwrap();
    let env = app.get_environment(d.environment_id).await.unwrap();
    // The demo's two days, continued: the same draws give the same first days.
    let (visits, windows) = robot_schedule(SEED, b"demo-robot", 0, DAY as i64 + 1);
    let start = windows[DAY].0;
    let visits = visits
        .into_iter()
        .filter(|v| v.0 >= start && v.0 < windows[DAY].1)
        .collect();
    World {
        app,
        env: d.environment_id,
        robot: d.robot_token.unwrap(),
        items: env.environment.items.clone(),
        apartment: Apartment::new(SEED, DAY as i64 + 1),
        start,
        visits,
        _t: t,
    }
}

/// Runs `specs` as subscriptions from `w.start` for `minutes` of simulated time, one
/// re-evaluation every `poll` as the bridge does, ingesting the robot's snapshots at their
/// times. `announce`: wake the subscriptions after each snapshot as PostgreSQL's `NOTIFY`
/// does (otherwise the next tick reads it, as on SQLite). `probe` is called at every
/// multiple of `poll` after the subscriptions' ticks and before that moment's snapshot.
async fn simulate<F, Fut>(
    w: &World,
    minutes: i64,
    poll: Duration,
    specs: &[Spec],
    announce: bool,
    keep: bool,
    mut probe: F,
) -> Vec<Sent>
where
    F: FnMut(i64) -> Fut,
    Fut: std::future::Future<Output = ()>,
{
    let end = w.start + minutes * MINUTE;
    let clock = SimClock::new(w.start);
    let mut running = Vec::new();
    for s in specs {
        let (tx, mut rx) = tokio::sync::mpsc::channel::<Frame>(4096);
        let filter = SuggestionFilter {
            environment_id: w.env,
            items: w.items.clone(),
            delta: s.delta,
            strategy: None,
        };
        let d = Delivery {
            id: None,
            topic: "/spat/suggestions".into(),
            compression: Compression::None,
            fragment_size: None,
            throttle: Duration::from_millis(s.throttle_ms),
            queue_length: s.queue_length,
        };
        let task = tokio::spawn(run_with_clock(
            w.app.clone(),
            Source::Suggestions {
                filter,
                last: Default::default(),
            },
            d,
            poll,
            clock.participant(),
            tx,
        ));
        let counter = tokio::spawn(async move {
            let mut sent = Sent::default();
            while let Some(f) = rx.recv().await {
                let Frame::Text(text) = f else {
                    panic!("compression none sends text frames")
                };
                let v: Value = serde_json::from_str(&text).unwrap();
                assert_eq!(v["op"], "publish", "{text}");
                sent.frames += 1;
                sent.none += text.len();
                for (c, n) in [
                    (Compression::Png, &mut sent.png),
                    (Compression::Cbor, &mut sent.cbor),
                ] {
                    *n += protocol::encode(&v, c, None)
                        .iter()
                        .map(|f| match f {
                            Frame::Text(s) => s.len(),
                            Frame::Binary(b) => b.len(),
                        })
                        .sum::<usize>();
                }
                if keep {
                    sent.messages
                        .push(serde_json::from_value(v["msg"].clone()).unwrap());
                }
            }
            sent
        });
        running.push((task, counter));
    }
    let step = poll.as_millis() as i64;
    let mut visits = w.visits.iter().filter(|v| v.0 < end).peekable();
    let mut tick = w.start;
    while tick <= end {
        clock.advance_to(tick).await;
        probe(tick).await;
        while let Some(&&(at, s)) = visits.peek() {
            if at >= tick + step {
                break;
            }
            visits.next();
            clock.advance_to(at).await;
            let obs = w.apartment.observe(s, at);
            w.app
                .ingest_snapshot(
                    Some(&w.robot),
                    w.env,
                    None,
                    SnapshotInput {
                        surface: obs.surface,
                        observed_at: Some(spat::app::validate::TimeInput::Millis(at)),
                        items: obs.items,
                        learn: None,
                    },
                )
                .await
                .unwrap();
            if announce {
                clock.announce_change().await;
            }
        }
        tick += step;
    }
    let mut out = Vec::new();
    for (task, counter) in running {
        task.abort();
        let _ = task.await;
        out.push(counter.await.unwrap());
    }
    out
}

/// The simulated clock wakes sleepers in deadline order, waits for each to work and sleep
/// again before time moves on, wakes everyone on a change, and lets aborted tasks go.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_simulated_clock_wakes_sleepers_in_order_and_waits_for_them() {
    let t = common::sqlite().await;
    let clock = SimClock::new(1_000);
    let log = Arc::new(Mutex::new(Vec::new()));
    let mut tasks = Vec::new();
    for period in [300u64, 500] {
        let p = clock.participant();
        let mut waiter = ChangeFeed::of(&t.store).subscribe(Duration::from_millis(period));
        let (log, c) = (log.clone(), clock.clone());
        tasks.push(tokio::spawn(async move {
            loop {
                // Work that takes real time finishes before the clock moves on.
                tokio::time::sleep(Duration::from_millis(2)).await;
                log.lock().unwrap().push((period, c.now_ms()));
                if p.wait(&mut waiter, Duration::from_millis(period), |_| true)
                    .await
                {
                    log.lock().unwrap().push((period, -c.now_ms()));
                }
            }
        }));
    }
    clock.advance_to(2_000).await;
    assert_eq!(clock.now_ms(), 2_000);
    let mut seen = log.lock().unwrap().clone();
    seen.sort_by_key(|&(p, t)| (t, p));
    assert_eq!(
        seen,
        [
            (300, 1_000),
            (500, 1_000),
            (300, 1_300),
            (500, 1_500),
            (300, 1_600),
            (300, 1_900),
            (500, 2_000)
        ]
    );
    log.lock().unwrap().clear();
    clock.announce_change().await;
    let mut seen = log.lock().unwrap().clone();
    seen.sort();
    assert_eq!(
        seen,
        [(300, -2_000), (300, 2_000), (500, -2_000), (500, 2_000)]
    );
    for task in tasks {
        task.abort();
        let _ = task.await;
    }
    // The aborted participants left: time moves on without them.
    clock.advance_to(10_000).await;
    assert_eq!(clock.now_ms(), 10_000);
}

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// A delta subscription sends exactly when the suggestion moved beyond the delta from the
/// last message it sent (slow drift included), and sends what the search answers at that
/// tick; a throttled subscription sends at most one message per `throttle_rate` and never
/// an item's older state after a newer one.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn suggestions_follow_the_last_sent_message_and_the_throttle() {
    let w = demo_apartment().await;
    let poll = Duration::from_secs(20);
    let minutes = 60;
    let delta = 0.02;
    let throttle = 3 * poll.as_millis() as u64;
    let specs = [
        Spec {
            delta,
            throttle_ms: 0,
            queue_length: 100,
        },
        Spec {
            delta: 0.0,
            throttle_ms: throttle,
            queue_length: 100,
        },
    ];
    let truth = Mutex::new(Vec::<(i64, Suggestion)>::new());
    let sent = simulate(&w, minutes, poll, &specs, false, true, |at| {
        let (w, truth) = (&w, &truth);
        async move {
            for item in &w.items {
                let f = SuggestionFilter {
                    environment_id: w.env,
                    items: w.items.clone(),
                    delta,
                    strategy: None,
                };
                let s = f.query(&w.app, item, Some(at)).await.unwrap();
                truth.lock().unwrap().push((at, s));
            }
        }
    })
    .await;
    let truth = truth.into_inner().unwrap();
    let ticks = (minutes * MINUTE) / poll.as_millis() as i64 + 1;
    assert_eq!(truth.len() as i64, ticks * w.items.len() as i64);

    // Delta: at every tick the item's last sent message is either this tick's answer, or
    // within delta of it; and no two consecutive messages of an item are within delta.
    let msgs = &sent[0].messages;
    let mut drift_sends = 0;
    for item in &w.items {
        let mine: Vec<&Suggestion> = msgs.iter().filter(|m| &m.item == item).collect();
        assert!(!mine.is_empty(), "{item}: a first message");
        for pair in mine.windows(2) {
            assert!(
                changed(pair[0], pair[1], delta),
                "{item}: a message at {} within delta of the one at {}",
                pair[1].at,
                pair[0].at
            );
        }
        for (at, answer) in truth.iter().filter(|(_, s)| &s.item == item) {
            let last = mine
                .iter()
                .rev()
                .find(|m| m.at <= *at)
                .unwrap_or_else(|| panic!("{item}: nothing sent by {at}"));
            if last.at == *at {
                // The same ranking and P (to the last bits the JSON text keeps).
                assert!(
                    !changed(last, answer, 1e-9),
                    "{item}: the message sent at {at} is the answer"
                );
            } else {
                assert!(
                    !changed(last, answer, delta),
                    "{item}: at {at} the answer moved beyond {delta} from the last sent ({}) and nothing was sent",
                    last.at
                );
            }
        }
        // Sends between visits (no snapshot at or just before) come from drift alone.
        drift_sends += mine
            .iter()
            .skip(1)
            .filter(|m| {
                // A snapshot stored at v is first read at the tick after v.
                !w.visits
                    .iter()
                    .any(|v| v.0 < m.at && m.at - v.0 <= poll.as_millis() as i64)
            })
            .count();
    }
    assert!(
        drift_sends > 0,
        "the hour has sends caused by P's decay between visits (Eq. 7.3)"
    );

    // Throttle: at most one message per throttle_rate, each item's states in order.
    let thr = &sent[1].messages;
    let bound = (minutes * MINUTE) as u64 / throttle + 1;
    assert!(
        thr.len() as u64 <= bound && !thr.is_empty(),
        "{} messages with throttle_rate {throttle} ms over {minutes} min (at most {bound})",
        thr.len()
    );
    for item in &w.items {
        let ats: Vec<i64> = thr
            .iter()
            .filter(|m| &m.item == item)
            .map(|m| m.at)
            .collect();
        assert!(
            ats.windows(2).all(|p| p[0] < p[1]),
            "{item}: {ats:?} in order"
        );
    }
}

/// Bytes a `/spat/suggestions` subscriber receives over one simulated hour of the demo
/// apartment (the first hour of a robot operating window), unfiltered (delta 0) and with a
/// delta; printed for bench/RESULTS-transport.md. `SPAT_BENCH_MINUTES` shortens the hour.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "benchmark: prints the rosbridge suggestions bandwidth over a simulated hour"]
async fn bench_rosbridge_hour() {
    let minutes: i64 = std::env::var("SPAT_BENCH_MINUTES")
        .ok()
        .and_then(|m| m.parse().ok())
        .unwrap_or(HOUR / MINUTE);
    let load_before = loadavg();
    let w = demo_apartment().await;
    let poll = BridgeConfig::default().poll;
    let spec = |delta, throttle_ms| Spec {
        delta,
        throttle_ms,
        queue_length: 100,
    };
    let specs = [
        spec(0.0, 0),
        spec(0.0, 1000),
        spec(0.01, 0),
        spec(0.05, 0),
        spec(0.1, 0),
    ];
    let wall = Instant::now();
    let sent = simulate(&w, minutes, poll, &specs, true, false, |_| async {}).await;
    let wall = wall.elapsed().as_secs_f64();
    let end = w.start + minutes * MINUTE;
    let visits = w.visits.iter().filter(|v| v.0 < end).count();
    let ticks = minutes * MINUTE / poll.as_millis() as i64;
    let base = sent[0].none as f64;
    println!("\n### rosbridge /spat/suggestions over a simulated hour\n");
    println!(
        "demo apartment (seed {SEED}), operating day {DAY}, {minutes} min from {}: {visits} robot visits; \
         {} items followed; one re-evaluation every {} ms ({ticks} ticks per subscription, plus one per visit).\n",
        w.start,
        w.items.len(),
        poll.as_millis()
    );
    println!(
        "| subscription | messages | none KB | png KB | cbor KB | saving vs delta 0 (none) |\n|---|---:|---:|---:|---:|---:|"
    );
    for (s, r) in specs.iter().zip(&sent) {
        let label = if s.throttle_ms > 0 {
            format!("delta {}, throttle_rate {} ms", s.delta, s.throttle_ms)
        } else {
            format!("delta {}", s.delta)
        };
        println!(
            "| {label} | {} | {:.1} | {:.1} | {:.1} | {:.2} % |",
            r.frames,
            r.none as f64 / 1024.0,
            r.png as f64 / 1024.0,
            r.cbor as f64 / 1024.0,
            100.0 * (1.0 - r.none as f64 / base.max(1.0))
        );
    }
    println!();
    for (s, r) in specs.iter().zip(&sent).skip(2) {
        println!(
            "delta {}: delta-0 bytes {}, delta bytes {}, saving {:.2} %",
            s.delta,
            sent[0].none,
            r.none,
            100.0 * (1.0 - r.none as f64 / base.max(1.0))
        );
    }
    println!(
        "\nwall {wall:.1} s; load average (1, 5, 15 min) before {load_before}, after {}",
        loadavg()
    );
}
