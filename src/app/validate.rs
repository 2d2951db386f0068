//! Input rules shared by the use cases: finite numbers, names, times, keys, pages, layouts.

use super::error::{AppError, AppResult};
use crate::store::Page;
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout};
use std::collections::HashSet;

/// Requires a finite number.
pub fn finite(field: &str, v: f64) -> AppResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(AppError::invalid(field, "must be a finite number"))
    }
}

/// Requires a finite pose.
pub fn finite_pose(field: &str, p: &Pose) -> AppResult<()> {
    finite(&format!("{field}.x"), p.x)?;
    finite(&format!("{field}.y"), p.y)?;
    finite(&format!("{field}.theta"), p.theta)?;
    Ok(())
}

/// Requires a non-empty name of at most 200 characters without control characters.
pub fn name(field: &str, v: &str) -> AppResult<()> {
    if v.trim().is_empty() {
        return Err(AppError::invalid(field, "must not be empty"));
    }
    if v.chars().count() > 200 {
        return Err(AppError::invalid(field, "must be at most 200 characters"));
    }
    if v.chars().any(|c| c.is_control()) {
        return Err(AppError::invalid(
            field,
            "must not contain control characters",
        ));
    }
    Ok(())
}

/// Requires a description of at most 10 000 bytes.
pub fn description(v: &str) -> AppResult<()> {
    if v.len() > 10_000 {
        return Err(AppError::invalid(
            "description",
            "must be at most 10 000 bytes",
        ));
    }
    Ok(())
}

/// Requires epoch milliseconds between 1970 and 2500 (anything else is a unit mistake:
/// seconds or microseconds).
pub fn check_time(field: &str, t: i64) -> AppResult<i64> {
    if !(0..=16_725_225_600_000).contains(&t) {
        return Err(AppError::invalid(
            field,
            "must be epoch milliseconds between 1970 and 2500",
        ));
    }
    Ok(t)
}

/// An idempotency key as received (raw bytes): 1 to 200 visible ASCII characters.
pub fn idempotency_key(raw: Option<&[u8]>) -> AppResult<Option<String>> {
    const FIELD: &str = "Idempotency-Key";
    let Some(raw) = raw else { return Ok(None) };
    if !raw
        .iter()
        .all(|&b| b == b'\t' || (b' '..=b'~').contains(&b))
    {
        return Err(AppError::invalid(FIELD, "must be visible ASCII"));
    }
    if raw.is_empty() || raw.len() > 200 {
        return Err(AppError::invalid(FIELD, "must be 1 to 200 characters"));
    }
    Ok(Some(String::from_utf8_lossy(raw).into_owned()))
}

/// A page of a list: `offset` ≥ 0 (default 0), `limit` 1–500 (default 50).
pub fn page(offset: Option<i64>, limit: Option<i64>) -> AppResult<Page> {
    let offset = offset.unwrap_or(0);
    let limit = limit.unwrap_or(50);
    if offset < 0 {
        return Err(AppError::invalid("offset", "must be 0 or more"));
    }
    if !(1..=500).contains(&limit) {
        return Err(AppError::invalid("limit", "must be between 1 and 500"));
    }
    Ok(Page { offset, limit })
}

/// Requires a footprint in (0, 1000] metres on both sides.
pub fn footprint(field: &str, f: &Footprint) -> AppResult<()> {
    for (k, v) in [("width", f.width), ("depth", f.depth)] {
        finite(&format!("{field}.{k}"), v)?;
        if v <= 0.0 || v > 1000.0 {
            return Err(AppError::invalid(
                format!("{field}.{k}"),
                "must be in (0, 1000] metres",
            ));
        }
    }
    Ok(())
}

/// Checks a layout (thesis §4.2.2): finite poses, positive footprints, names unique across
/// the configuration's surfaces and POIs, at least one room and one surface.
pub fn layout(field: &str, layout: &Layout) -> AppResult<()> {
    let mut names = HashSet::new();
    let mut surfaces = 0;
    if layout.rooms.is_empty() {
        return Err(AppError::invalid(
            format!("{field}.rooms"),
            "a configuration needs at least one room",
        ));
    }
    for (ri, room) in layout.rooms.iter().enumerate() {
        let rf = format!("{field}.rooms[{ri}]");
        name(&format!("{rf}.name"), &room.name)?;
        finite_pose(&format!("{rf}.position"), &room.position)?;
        if let Some(f) = &room.footprint {
            footprint(&format!("{rf}.footprint"), f)?;
        }
        for (si, s) in room.surface.iter().enumerate() {
            let sf = format!("{rf}.surface[{si}]");
            name(&format!("{sf}.name"), &s.name)?;
            finite_pose(&format!("{sf}.position"), &s.position)?;
            footprint(&format!("{sf}.footprint"), &s.footprint)?;
            if !names.insert(s.name.clone()) {
                return Err(AppError::invalid(
                    format!("{sf}.name"),
                    format!("{:?} is used twice", s.name),
                ));
            }
            surfaces += 1;
            for (pi, p) in s.poi.iter().enumerate() {
                let pf = format!("{sf}.poi[{pi}]");
                name(&format!("{pf}.name"), &p.name)?;
                name(&format!("{pf}.type"), &p.poi_type)?;
                finite_pose(&format!("{pf}.position"), &p.position)?;
                footprint(&format!("{pf}.footprint"), &p.footprint)?;
                if !names.insert(p.name.clone()) {
                    return Err(AppError::invalid(
                        format!("{pf}.name"),
                        format!("{:?} is used twice", p.name),
                    ));
                }
            }
        }
    }
    if surfaces == 0 {
        return Err(AppError::invalid(
            format!("{field}.rooms"),
            "a configuration needs at least one surface",
        ));
    }
    Ok(())
}

/// Requires 1 to 1000 distinct names.
pub fn names(field: &str, v: &[String]) -> AppResult<()> {
    if v.is_empty() || v.len() > 1000 {
        return Err(AppError::invalid(field, "must list 1 to 1000 names"));
    }
    let mut seen = HashSet::new();
    for (i, n) in v.iter().enumerate() {
        name(&format!("{field}[{i}]"), n)?;
        if !seen.insert(n) {
            return Err(AppError::invalid(
                format!("{field}[{i}]"),
                format!("{n:?} is listed twice"),
            ));
        }
    }
    Ok(())
}

/// A client time as sent in a body: epoch milliseconds (a JSON integer; an integral
/// number such as `1.7e12` is the same integer) or an RFC 3339 date-time string
/// (`2026-12-16T09:30:00Z`, `…+01:00`, at most millisecond precision). [`time`] turns it
/// into epoch milliseconds or a 422 naming the field.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum TimeInput {
    Millis(i64),
    Number(f64),
    Text(String),
}

impl utoipa::PartialSchema for TimeInput {
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        serde_json::from_value(serde_json::json!({
            "description": "Epoch milliseconds (an integer, 1970–2500) or an RFC 3339 date-time string with at most millisecond precision.",
            "oneOf": [
                {"type": "integer", "format": "int64", "minimum": 0, "maximum": MAX_TIME_MS},
                {"type": "string", "format": "date-time"}
            ],
            "example": 1_797_400_000_000i64
        }))
        .expect("a schema")
    }
}

impl utoipa::ToSchema for TimeInput {}

const MAX_TIME_MS: i64 = 16_725_225_600_000;
const TIME_RULE: &str =
    "must be epoch milliseconds (an integer) or an RFC 3339 date-time, between 1970 and 2500";

/// Epoch milliseconds of a body time (see [`TimeInput`]).
pub fn time(field: &str, v: &TimeInput) -> AppResult<i64> {
    let t = match v {
        TimeInput::Millis(t) => *t,
        TimeInput::Number(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e15 => *x as i64,
        TimeInput::Number(x) if x.is_finite() && x.fract() != 0.0 => {
            return Err(AppError::invalid(
                field,
                format!("{x} has a fraction of a millisecond; {TIME_RULE}"),
            ));
        }
        TimeInput::Number(_) => return Err(AppError::invalid(field, TIME_RULE)),
        TimeInput::Text(s) => return time_text(field, s),
    };
    check_time(field, t).map_err(|_| AppError::invalid(field, TIME_RULE))
}

/// Epoch milliseconds of a query-string time: digits (epoch ms) or RFC 3339.
pub fn time_text(field: &str, s: &str) -> AppResult<i64> {
    let s = s.trim();
    let t = if !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) {
        s.parse::<i64>().ok()
    } else {
        rfc3339_ms(s)
    };
    match t {
        Some(t) if (0..=MAX_TIME_MS).contains(&t) => Ok(t),
        _ => Err(AppError::invalid(field, TIME_RULE)),
    }
}

/// Parses `YYYY-MM-DDTHH:MM:SS[.fff]` followed by `Z` or `±HH:MM` (RFC 3339 §5.6) into
/// epoch milliseconds; None when malformed or finer than a millisecond.
fn rfc3339_ms(s: &str) -> Option<i64> {
    let b = s.as_bytes();
    if b.len() < 20 || b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b't' | b' ') {
        return None;
    }
    if b[13] != b':' || b[16] != b':' {
        return None;
    }
    let num = |r: std::ops::Range<usize>| -> Option<i64> {
        let part = s.get(r)?;
        part.bytes()
            .all(|c| c.is_ascii_digit())
            .then(|| part.parse().ok())?
    };
    let (y, mo, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (h, mi, sec) = (num(11..13)?, num(14..16)?, num(17..19)?);
    let mut i = 19;
    let mut ms = 0;
    if b.get(i) == Some(&b'.') {
        let start = i + 1;
        let mut end = start;
        while end < b.len() && b[end].is_ascii_digit() {
            end += 1;
        }
        let frac = &s[start..end];
        if frac.is_empty() || frac.bytes().skip(3).any(|c| c != b'0') {
            return None;
        }
        let digits: String = frac.chars().chain("000".chars()).take(3).collect();
        ms = digits.parse::<i64>().ok()?;
        i = end;
    }
    let offset_min = match b.get(i)? {
        b'Z' | b'z' if i + 1 == b.len() => 0,
        sign @ (b'+' | b'-') if i + 6 == b.len() && b[i + 3] == b':' => {
            let v = num(i + 1..i + 3)? * 60 + num(i + 4..i + 6)?;
            if *sign == b'-' { -v } else { v }
        }
        _ => return None,
    };
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days_in = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !(1..=12).contains(&mo) || d < 1 || d > days_in[(mo - 1) as usize] {
        return None;
    }
    if h > 23 || mi > 59 || sec > 60 {
        return None;
    }
    // Days from the civil date (proleptic Gregorian), 1970-01-01 = 0.
    let (yy, mm) = if mo <= 2 {
        (y - 1, mo + 9)
    } else {
        (y, mo - 3)
    };
    let era = yy.div_euclid(400);
    let yoe = yy - era * 400;
    let doy = (153 * mm + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    let secs = days * 86_400 + h * 3600 + mi * 60 + sec.min(59) - offset_min * 60;
    Some(secs * 1000 + ms)
}

/// The token of an `Authorization: Bearer <token>` credential (scheme case-insensitive),
/// as every transport receives it; None for another scheme or a malformed value.
pub fn bearer_credential(authorization: &str) -> Option<&str> {
    let (scheme, token) = authorization.split_once(' ')?;
    scheme.eq_ignore_ascii_case("bearer").then(|| token.trim())
}

#[cfg(test)]
mod time_tests {
    use super::*;

    #[test]
    fn accepts_millis_and_rfc3339() {
        assert_eq!(rfc3339_ms("1970-01-01T00:00:00Z"), Some(0));
        assert_eq!(
            rfc3339_ms("2026-12-16T09:30:00.250Z"),
            Some(1_797_413_400_250)
        );
        assert_eq!(
            rfc3339_ms("2026-12-16T10:30:00.250+01:00"),
            Some(1_797_413_400_250)
        );
        assert_eq!(
            time("at", &TimeInput::Number(1.5e12)).unwrap(),
            1_500_000_000_000
        );
        assert_eq!(time("at", &TimeInput::Millis(5)).unwrap(), 5);
        assert_eq!(time_text("at", "1797413400250").unwrap(), 1_797_413_400_250);
    }

    #[test]
    fn rejects_the_rest_naming_the_field() {
        for bad in [
            TimeInput::Number(1.5),
            TimeInput::Millis(-1),
            TimeInput::Text("yesterday".into()),
            TimeInput::Text("2026-02-30T00:00:00Z".into()),
            TimeInput::Text("2026-12-16T09:30:00.0001Z".into()),
            TimeInput::Text("2026-12-16T09:30:00".into()),
        ] {
            match time("observed_at", &bad) {
                Err(AppError::Invalid { field, .. }) => assert_eq!(field, "observed_at"),
                other => panic!("{bad:?}: {other:?}"),
            }
        }
    }
}
