//! Template learning (thesis Ch. 5–6, SPEC §2–5).
