//! The time a subscription runs on: real time in production; a simulated clock when a
//! benchmark or test drives hours of robot activity through the very loop the bridge
//! runs ([`super::topics::run_with_clock`]), with every re-evaluation tick it would make.
//!
//! A subscription reads the clock for three things: "now" for its searches (the P of
//! thesis Eq. 7.3 decays with time alone), the spacing of its re-evaluations (the bridge's
//! `poll`) and of its messages (`throttle_rate`), and its sleeps between them. With a
//! [`SimClock`] a sleep ends only when the driver advances the clock past its deadline
//! ([`SimClock::advance_to`]) or announces a stored change ([`SimClock::announce_change`],
//! what PostgreSQL's `NOTIFY` does in production); the driver's calls return once every
//! participant has finished its work and sleeps again, so a simulated hour is exact and
//! does not depend on the machine's speed.

use crate::app::events::{Change, Waiter};
use std::collections::HashMap;
use std::sync::{Arc, LazyLock, Mutex, MutexGuard};
use std::time::{Duration, Instant};
use tokio::sync::{Notify, oneshot};

/// What a subscription reads for "now" and sleeps on.
pub enum Clock {
    /// The machine's clock; searches are evaluated at the server's now.
    Real,
    /// One participant of a [`SimClock`].
    Simulated(Participant),
}

static ORIGIN: LazyLock<Instant> = LazyLock::new(Instant::now);

impl Clock {
    /// Monotonic time, for re-evaluation and throttling.
    pub fn now(&self) -> Duration {
        match self {
            Clock::Real => ORIGIN.elapsed(),
            Clock::Simulated(p) => Duration::from_millis(p.clock.now_ms().max(0) as u64),
        }
    }

    /// The time searches are evaluated at (epoch ms); `None`: the server's now.
    pub fn at(&self) -> Option<i64> {
        match self {
            Clock::Real => None,
            Clock::Simulated(p) => Some(p.clock.now_ms()),
        }
    }

    /// Sleeps at most `limit`; true when woken by a change `wanted` accepts (real time:
    /// the store's change feed; simulated: [`SimClock::announce_change`]).
    pub async fn wait(
        &self,
        waiter: &mut Waiter,
        limit: Duration,
        wanted: impl Fn(Change) -> bool,
    ) -> bool {
        match self {
            Clock::Real => waiter.changed_within(limit, wanted).await,
            Clock::Simulated(p) => p.sleep(limit).await,
        }
    }
}

/// A simulated clock in epoch milliseconds, shared by the participants it drives.
pub struct SimClock {
    state: Mutex<State>,
    /// Signalled when a participant goes to sleep or leaves.
    settled: Notify,
}

#[derive(Default)]
struct State {
    now: i64,
    next_id: u64,
    /// Every live participant: `None` while it works, `Some((deadline, wake))` asleep.
    parts: HashMap<u64, Option<(i64, oneshot::Sender<bool>)>>,
}

impl SimClock {
    pub fn new(start_ms: i64) -> Arc<SimClock> {
        Arc::new(SimClock {
            state: Mutex::new(State {
                now: start_ms,
                ..State::default()
            }),
            settled: Notify::new(),
        })
    }

    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub fn now_ms(&self) -> i64 {
        self.lock().now
    }

    /// A new participant, counted as working until its first sleep: create it before the
    /// task that uses it is spawned, so the driver waits for that task.
    pub fn participant(self: &Arc<Self>) -> Clock {
        let mut s = self.lock();
        let id = s.next_id;
        s.next_id += 1;
        s.parts.insert(id, None);
        Clock::Simulated(Participant {
            clock: self.clone(),
            id,
        })
    }

    /// Waits until every participant sleeps (or has left).
    async fn settle(&self) {
        loop {
            if self.lock().parts.values().all(Option::is_some) {
                return;
            }
            // notify_one keeps a permit, so a sleep between the check and here is not lost.
            self.settled.notified().await;
        }
    }

    /// Moves the clock to `t`, waking each sleeper at its deadline in order and letting it
    /// work before time moves on; returns with every participant asleep past `t`.
    pub async fn advance_to(&self, t: i64) {
        loop {
            self.settle().await;
            let mut s = self.lock();
            let next = s
                .parts
                .values()
                .filter_map(|p| p.as_ref().map(|(d, _)| *d))
                .min();
            match next {
                Some(d) if d <= t => {
                    s.now = s.now.max(d);
                    let now = s.now;
                    wake(&mut s, |deadline| deadline <= now, false);
                }
                _ => {
                    s.now = s.now.max(t);
                    return;
                }
            }
        }
    }

    /// Wakes every sleeper as a stored change would, and waits until they sleep again.
    pub async fn announce_change(&self) {
        self.settle().await;
        wake(&mut self.lock(), |_| true, true);
        self.settle().await;
    }
}

fn wake(s: &mut State, due: impl Fn(i64) -> bool, changed: bool) {
    for p in s.parts.values_mut() {
        if p.as_ref().is_some_and(|(d, _)| due(*d))
            && let Some((_, tx)) = p.take()
        {
            // A participant whose task was aborted while asleep is removed by its Drop.
            let _ = tx.send(changed);
        }
    }
}

/// One task's handle on a [`SimClock`]; leaving (drop) releases the driver.
pub struct Participant {
    clock: Arc<SimClock>,
    id: u64,
}

impl Participant {
    async fn sleep(&self, limit: Duration) -> bool {
        let ms = limit.as_millis().min(i64::MAX as u128) as i64;
        if ms == 0 {
            return false;
        }
        let rx = {
            let mut s = self.clock.lock();
            let deadline = s.now.saturating_add(ms);
            let (tx, rx) = oneshot::channel();
            s.parts.insert(self.id, Some((deadline, tx)));
            rx
        };
        self.clock.settled.notify_one();
        rx.await.unwrap_or(false)
    }
}

impl Drop for Participant {
    fn drop(&mut self) {
        self.clock.lock().parts.remove(&self.id);
        self.clock.settled.notify_one();
    }
}
