//! 2-D rigid transforms (thesis §4.2.2, Eq. 4.2 with the rotation block in its standard form).
//!
//! A [`Pose`] `(x, y, θ)` stands for the homogeneous matrix
//! `T = [[cos θ, −sin θ, x], [sin θ, cos θ, y], [0, 0, 1]]`. Angles are always wrapped to
//! (−π, π].

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use utoipa::ToSchema;

/// A planar pose: position in metres and heading in radians, relative to a parent frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema, Default)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let mut r = a % (2.0 * PI);
    if r <= -PI {
        r += 2.0 * PI;
    } else if r > PI {
        r -= 2.0 * PI;
    }
    r
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };

    pub fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose {
            x,
            y,
            theta: wrap_angle(theta),
        }
    }

    /// True when every component is a finite number.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// `self · other`: the pose `other`, given in the frame `self`, expressed in the parent
    /// frame of `self`.
    pub fn compose(&self, other: &Pose) -> Pose {
        let (s, c) = self.theta.sin_cos();
        Pose::new(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            self.theta + other.theta,
        )
    }

    /// `self⁻¹`.
    pub fn inverse(&self) -> Pose {
        let (s, c) = self.theta.sin_cos();
        Pose::new(
            -(c * self.x + s * self.y),
            s * self.x - c * self.y,
            -self.theta,
        )
    }

    /// The pose of `b` relative to `self`: `T_self⁻¹ · T_b` (both in the same parent frame).
    pub fn relative(&self, b: &Pose) -> Pose {
        self.inverse().compose(b)
    }

    /// Applies the transform to a point `(x, y)` given in this frame.
    pub fn transform_point(&self, x: f64, y: f64) -> (f64, f64) {
        let (s, c) = self.theta.sin_cos();
        (self.x + c * x - s * y, self.y + s * x + c * y)
    }

    /// Euclidean distance over (x, y, θ) with the wrapped angular difference (thesis Eq. 5.2).
    pub fn distance(&self, other: &Pose) -> f64 {
        let dx = self.x - other.x;
        let dy = self.y - other.y;
        let dt = wrap_angle(self.theta - other.theta);
        (dx * dx + dy * dy + dt * dt).sqrt()
    }

    /// Distance over (x, y) only.
    pub fn planar_distance(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: &Pose, b: &Pose) -> bool {
        (a.x - b.x).abs() < 1e-9
            && (a.y - b.y).abs() < 1e-9
            && wrap_angle(a.theta - b.theta).abs() < 1e-9
    }

    #[test]
    fn wrap_is_half_open() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn compose_matches_matrix_product() {
        let a = Pose::new(1.0, 2.0, PI / 2.0);
        let b = Pose::new(1.0, 0.0, 0.0);
        let c = a.compose(&b);
        assert!(close(&c, &Pose::new(1.0, 3.0, PI / 2.0)));
    }

    fn pose() -> impl Strategy<Value = Pose> {
        (-100.0f64..100.0, -100.0f64..100.0, -10.0f64..10.0)
            .prop_map(|(x, y, t)| Pose::new(x, y, t))
    }

    proptest! {
        #[test]
        fn inverse_round_trip(a in pose()) {
            prop_assert!(close(&a.compose(&a.inverse()), &Pose::IDENTITY));
            prop_assert!(close(&a.inverse().compose(&a), &Pose::IDENTITY));
        }

        #[test]
        fn relative_then_compose(a in pose(), b in pose()) {
            prop_assert!(close(&a.compose(&a.relative(&b)), &b));
        }

        #[test]
        fn compose_is_associative(a in pose(), b in pose(), c in pose()) {
            prop_assert!(close(&a.compose(&b).compose(&c), &a.compose(&b.compose(&c))));
        }

        #[test]
        fn wrap_range(t in -1e6f64..1e6) {
            let w = wrap_angle(t);
            prop_assert!(w > -PI && w <= PI);
            prop_assert!((w - t).rem_euclid(2.0 * PI).min(2.0 * PI - (w - t).rem_euclid(2.0 * PI)) < 1e-6);
        }

        #[test]
        fn distance_invariant_under_rigid_motion(m in pose(), a in pose(), b in pose()) {
            let d0 = a.distance(&b);
            let d1 = m.compose(&a).planar_distance(&m.compose(&b));
            prop_assert!((a.planar_distance(&b) - d1).abs() < 1e-6);
            prop_assert!(d0.is_finite());
        }
    }
}
