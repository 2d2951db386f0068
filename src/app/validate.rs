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
