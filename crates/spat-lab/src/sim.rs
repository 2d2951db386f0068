//! Simulators for the thesis's experiments (§7.4): the robotic apartment and generated GPS
//! trajectories. Pure and deterministic for a seed.

use spat_core::rng::SplitMix64;
use spat_core::search::{Millis, Snapshot};

pub const MINUTE: Millis = 60_000;
pub const HOUR: Millis = 60 * MINUTE;
pub const DAY: Millis = 24 * HOUR;
/// Monday 2024-01-01 07:00 UTC: the household's first day starts here.
pub const APARTMENT_START: Millis = 1_704_092_400_000;
/// The household day the schedules run over (07:00–23:00); at night items stay put.
pub const HOUSEHOLD_DAY: Millis = 16 * HOUR;
/// The robot's operating hours per day (one window, placed at random within the
/// household day).
pub const OPERATING: Millis = 5 * HOUR;

pub const SURFACES: [&str; 7] = [
    "TV stand",
    "arm chair",
    "shelf",
    "couch",
    "coffee table",
    "kitchen counter",
    "kitchen table",
];

/// The six study conditions (§7.4.2), in Table 7.2's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    Ra1,
    Ra2,
    Ra3,
    Pc,
    S,
    R,
}

impl Condition {
    pub const ALL: [Condition; 6] = [
        Condition::Ra1,
        Condition::Ra2,
        Condition::Ra3,
        Condition::Pc,
        Condition::S,
        Condition::R,
    ];
    pub fn label(self) -> &'static str {
        ["RA1", "RA2", "RA3", "PC", "S", "R"][self as usize]
    }
    pub fn item(self) -> &'static str {
        ["plate", "fork", "candle", "book", "plant", "cup"][self as usize]
    }
}

const TV: usize = 0;
const SHELF: usize = 2;
const COFFEE: usize = 4;
const COUNTER: usize = 5;
const KTABLE: usize = 6;

/// Ground truth of one apartment run: the schedules, and the cup's random moves.
#[derive(Debug, Clone)]
pub struct Apartment {
    /// (time, surface) of every cup move, sorted; the cup starts at `cup_start`.
    cup_moves: Vec<(Millis, usize)>,
    cup_start: usize,
}

/// Day index since [`APARTMENT_START`] and the phase within the household day, clamped to
/// its last millisecond: at night items stay where the day left them, and each day's
/// schedule restarts at 07:00.
fn day_phase(t: Millis) -> (i64, Millis) {
    let d = (t - APARTMENT_START).div_euclid(DAY);
    let ph = (t - APARTMENT_START).rem_euclid(DAY);
    (d, ph.min(HOUSEHOLD_DAY - 1))
}

impl Apartment {
    /// Generates the cup's random schedule over `days` days.
    pub fn new(seed: u64, days: i64) -> Apartment {
        let mut rng = SplitMix64::derive(seed, b"apartment-cup");
        let cup_start = rng.below(7) as usize;
        let mut cup_moves = Vec::new();
        for d in 0..days {
            if d % 7 >= 6 {
                continue;
            }
            let start = APARTMENT_START + d * DAY;
            let mut t = start + uniform_minutes(&mut rng);
            while t < start + HOUSEHOLD_DAY {
                cup_moves.push((t, rng.below(7) as usize));
                t += uniform_minutes(&mut rng);
            }
        }
        Apartment {
            cup_moves,
            cup_start,
        }
    }

    /// Where an item really is at `t` (index into [`SURFACES`]).
    pub fn location(&self, c: Condition, t: Millis) -> usize {
        let (d, ph) = day_phase(t);
        let week = d.div_euclid(7);
        match c {
            // Counter for the first 3 h, kitchen table for 1 h, counter for the rest.
            Condition::Ra1 => {
                if (3 * HOUR..4 * HOUR).contains(&ph) {
                    KTABLE
                } else {
                    COUNTER
                }
            }
            // 2 h on the counter, 30 min on the coffee table, repeating.
            Condition::Ra2 => {
                if ph % (150 * MINUTE) < 2 * HOUR {
                    COUNTER
                } else {
                    COFFEE
                }
            }
            // 1 h coffee table, 1 h kitchen table, repeating.
            Condition::Ra3 => {
                if (ph / HOUR) % 2 == 0 {
                    COFFEE
                } else {
                    KTABLE
                }
            }
            // Odd weeks (1, 3): kitchen table for the first hour, then the shelf; even weeks
            // (2, 4): TV stand for the first 3 h, then the shelf.
            Condition::Pc => {
                if week % 2 == 0 {
                    if ph < HOUR { KTABLE } else { SHELF }
                } else if ph < 3 * HOUR {
                    TV
                } else {
                    SHELF
                }
            }
            Condition::S => SHELF,
            Condition::R => match self.cup_moves.partition_point(|&(m, _)| m <= t) {
                0 => self.cup_start,
                k => self.cup_moves[k - 1].1,
            },
        }
    }

    /// The snapshot of surface `s` at `t`.
    pub fn observe(&self, s: usize, t: Millis) -> Snapshot {
        let items = Condition::ALL
            .iter()
            .filter(|c| self.location(**c, t) == s)
            .map(|c| c.item().to_string())
            .collect();
        Snapshot {
            surface: SURFACES[s].to_string(),
            time: t,
            items,
        }
    }
}

fn uniform_minutes(rng: &mut SplitMix64) -> Millis {
    (rng.range_f64(1.0, 20.0) * MINUTE as f64).round() as Millis
}

/// The robot's visits (§7.4.2): pick a surface uniformly, observe it, wait U[1, 20] min,
/// during one 5-hour operating window per day, 6 days a week, for days
/// `[from_day, to_day)`. The window starts at a uniform time between 07:00 and 18:00.
/// Returns (time, surface).
pub fn robot_visits(seed: u64, tag: &[u8], from_day: i64, to_day: i64) -> Vec<(Millis, usize)> {
    robot_schedule(seed, tag, from_day, to_day).0
}

/// A robot visit: (time, surface index).
pub type Visit = (Millis, usize);
/// An operating window `[start, end)`.
pub type Window = (Millis, Millis);

/// [`robot_visits`] and the operating windows `[start, end)` they fall in (one per
/// operating day), from the same draws.
pub fn robot_schedule(
    seed: u64,
    tag: &[u8],
    from_day: i64,
    to_day: i64,
) -> (Vec<Visit>, Vec<Window>) {
    let mut rng = SplitMix64::derive(seed, tag);
    let mut out = Vec::new();
    let mut windows = Vec::new();
    for d in from_day..to_day {
        if d % 7 >= 6 {
            continue;
        }
        let offset = rng.below((HOUSEHOLD_DAY - OPERATING) as u64 / MINUTE as u64 + 1) as i64;
        let start = APARTMENT_START + d * DAY + offset * MINUTE;
        windows.push((start, start + OPERATING));
        let mut t = start;
        while t < start + OPERATING {
            out.push((t, rng.below(7) as usize));
            t += uniform_minutes(&mut rng);
        }
    }
    (out, windows)
}

// ---------------------------------------------------------------------------------------
// Mobility (§7.4.1 without GeoLife)

/// A generated person: routine parameters.
#[derive(Debug, Clone)]
pub struct Person {
    pub name: String,
    /// Weeks of logging.
    pub weeks: i64,
    /// Probability of going to work on a weekday.
    pub p_work: f64,
    /// Mean errands per day (Poisson-like).
    pub errands_per_day: f64,
    /// Standard deviation of departure times (h).
    pub jitter_h: f64,
    /// Mean errand length (h).
    pub errand_h: f64,
    /// Number of errand places.
    pub places: usize,
    /// Logging interval (ms).
    pub every: Millis,
}

/// Ten generated users spanning sedentary to restless (users 1, 3 and 5 sedentary, as in
/// the thesis's reading of its GeoLife users).
pub fn mobility_users() -> Vec<Person> {
    let p = |name: &str, weeks, p_work, errands, jitter, errand_h, places, every_s: i64| Person {
        name: name.to_string(),
        weeks,
        p_work,
        errands_per_day: errands,
        jitter_h: jitter,
        errand_h,
        places,
        every: every_s * 1000,
    };
    vec![
        p("user 1", 4, 0.1, 0.2, 0.5, 1.0, 2, 120),
        p("user 2", 6, 0.9, 1.0, 0.5, 1.0, 4, 120),
        p("user 3", 8, 0.0, 0.3, 1.0, 2.0, 2, 180),
        p("user 4", 3, 0.8, 2.0, 1.0, 0.7, 6, 120),
        p("user 5", 2, 0.2, 0.1, 0.5, 1.0, 1, 240),
        p("user 6", 4, 0.95, 0.5, 0.3, 1.5, 3, 120),
        p("user 7", 6, 0.7, 1.5, 1.5, 1.0, 5, 120),
        p("user 8", 2, 0.6, 3.0, 1.5, 0.5, 8, 180),
        p("user 9", 1, 0.5, 4.0, 2.0, 0.5, 10, 300),
        p("user 10", 3, 0.9, 0.8, 0.4, 1.0, 3, 240),
    ]
}

/// A generated GPS trajectory: (time, x, y) in metres, sorted by time.
pub fn trajectory(person: &Person, seed: u64) -> Vec<(Millis, f64, f64)> {
    let mut rng = SplitMix64::derive(seed, person.name.as_bytes());
    let mut place = || (rng.range_f64(0.0, 20_000.0), rng.range_f64(0.0, 20_000.0));
    let home = place();
    let work = place();
    let errands: Vec<(f64, f64)> = (0..person.places).map(|_| place()).collect();
    let mut rng = SplitMix64::derive(seed, &[person.name.as_bytes(), b"-days"].concat());
    // Stays: (arrive, depart, position); trips interpolate between consecutive stays.
    let mut stays: Vec<(Millis, Millis, (f64, f64))> = Vec::new();
    let t0 = APARTMENT_START - 9 * HOUR; // midnight
    let end = t0 + person.weeks * 7 * DAY;
    let speed = 8.0; // m/s, door to door
    let hour = |h: f64| (h * HOUR as f64) as Millis;
    let mut cur = home;
    let mut arrived = t0;
    for day in 0..person.weeks * 7 {
        let midnight = t0 + day * DAY;
        let weekday = day % 7 < 5;
        let mut plan: Vec<((f64, f64), Millis)> = Vec::new(); // (destination, leave at)
        let jitter = |rng: &mut SplitMix64| hour(rng.normal() * person.jitter_h);
        let works = weekday && rng.uniform() < person.p_work;
        if works {
            plan.push((work, midnight + hour(8.0) + jitter(&mut rng)));
            plan.push((home, midnight + hour(17.0) + jitter(&mut rng)));
        }
        // Errands: a Poisson number (by inversion), evening on work days, else from late
        // morning.
        let n_err = {
            let l = (-person.errands_per_day).exp();
            let (mut k, mut p) = (0usize, rng.uniform());
            while p > l {
                p *= rng.uniform();
                k += 1;
            }
            k
        };
        let mut at = if works {
            midnight + hour(18.0 + rng.uniform() * 2.0)
        } else {
            midnight + hour(10.0 + rng.uniform() * 3.0)
        } + jitter(&mut rng);
        for _ in 0..n_err.min(4) {
            if errands.is_empty() {
                break;
            }
            let e = errands[rng.below(errands.len() as u64) as usize];
            plan.push((e, at));
            at += hour(person.errand_h * (0.3 + 1.4 * rng.uniform()));
            plan.push((home, at));
            at += hour(0.5 + rng.uniform());
        }
        plan.sort_by_key(|p| p.1);
        for (to, leave) in plan {
            if to == cur {
                continue;
            }
            let leave = leave.max(arrived + 10 * MINUTE);
            if leave >= end {
                break;
            }
            stays.push((arrived, leave, cur));
            let d = (to.0 - cur.0).hypot(to.1 - cur.1);
            arrived = leave + (d / speed * 1000.0) as Millis;
            cur = to;
        }
    }
    stays.push((arrived, end.max(arrived), cur));
    // Sample every `every` ms with 15 m GPS noise.
    let mut out = Vec::new();
    let mut k = 0;
    let mut s = t0;
    while s < end {
        while k + 1 < stays.len() && stays[k + 1].0 <= s {
            k += 1;
        }
        let (_, depart, p) = stays[k];
        let pos = if s < depart || k + 1 == stays.len() {
            p
        } else {
            let (next_arrive, _, np) = stays[k + 1];
            let f = ((s - depart) as f64 / (next_arrive - depart).max(1) as f64).clamp(0.0, 1.0);
            (p.0 + f * (np.0 - p.0), p.1 + f * (np.1 - p.1))
        };
        out.push((s, pos.0 + 15.0 * rng.normal(), pos.1 + 15.0 * rng.normal()));
        s += person.every;
    }
    out
}

/// Discretises a trajectory on a `n × n` grid over its bounding box: (time, cell index).
pub fn discretise(traj: &[(Millis, f64, f64)], n: usize) -> Vec<(Millis, usize)> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(_, x, y) in traj {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let cell = |v: f64, lo: f64, hi: f64| {
        (((v - lo) / (hi - lo).max(1e-9)) * n as f64)
            .floor()
            .clamp(0.0, n as f64 - 1.0) as usize
    };
    traj.iter()
        .map(|&(t, x, y)| (t, cell(y, y0, y1) * n + cell(x, x0, x1)))
        .collect()
}
