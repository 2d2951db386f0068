//! Ties between ranking values (π, Φ, plan costs): values equal up to a relative
//! [`REL_TIE`] are the same value, and the documented tie order decides (reference kind
//! surface < POI < item, then reference name, then item name; `docs/thesis-map.md`).
//! Equivalent datasets (the same points in frames that differ by a rigid transform) give
//! values that differ only by rounding, and must rank the same way on every machine.

/// Relative tolerance under which two ranking values tie.
pub const REL_TIE: f64 = 1e-9;

/// True when `a` and `b` are equal up to a relative [`REL_TIE`].
#[inline]
pub fn ties(a: f64, b: f64) -> bool {
    a == b || (a.is_finite() && b.is_finite() && (a - b).abs() <= REL_TIE * a.abs().max(b.abs()))
}

/// `a` is smaller than `b` by more than a tie.
#[inline]
pub fn less(a: f64, b: f64) -> bool {
    a < b && !ties(a, b)
}

/// Tie classes of `values`: element i gets the index of its class, classes numbered in
/// increasing value. Values are sorted, and a class is a run of sorted values each within
/// a tie of the run's first value (so classes never chain across more than one tie).
pub fn tie_classes(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    let mut class = vec![0; values.len()];
    let mut current = 0;
    let mut first: Option<f64> = None;
    for &i in &order {
        let v = values[i];
        match first {
            Some(f) if ties(f, v) => {}
            Some(_) => {
                current += 1;
                first = Some(v);
            }
            None => first = Some(v),
        }
        class[i] = current;
    }
    class
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_group_near_equal_values() {
        let v = [
            2.0,
            1.0,
            1.0 + 1e-12,
            3.0,
            2.0 * (1.0 + 5e-10),
            f64::INFINITY,
        ];
        assert_eq!(tie_classes(&v), vec![1, 0, 0, 2, 1, 3]);
        assert!(ties(0.0, 0.0) && !ties(0.0, 1e-300) && ties(1.0, 1.0 + 1e-10));
        assert!(less(1.0, 1.1) && !less(1.0, 1.0 + 1e-12));
    }
}
