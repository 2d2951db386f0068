//! Tests of EM: monotone likelihood, recovery of a known mixture, circular θ, degenerate
//! inputs, determinism.

use super::*;
use rand::{RngExt, SeedableRng};

fn sample_mixture(comps: &[(f64, Point, [f64; 3])], n: usize, seed: u64) -> Vec<Point> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let total: f64 = comps.iter().map(|c| c.0).sum();
    (0..n)
        .map(|_| {
            let mut r = rng.random::<f64>() * total;
            let mut c = &comps[0];
            for cc in comps {
                r -= cc.0;
                if r < 0.0 {
                    c = cc;
                    break;
                }
            }
            [
                c.1[0] + c.2[0] * std_normal(&mut rng),
                c.1[1] + c.2[1] * std_normal(&mut rng),
                wrap_angle(c.1[2] + c.2[2] * std_normal(&mut rng)),
            ]
        })
        .collect()
}

#[test]
fn log_likelihood_never_decreases() {
    for seed in 0..5 {
        let pts = sample_mixture(
            &[
                (1.0, [0.0, 0.0, 0.0], [0.3, 0.2, 0.1]),
                (1.0, [2.0, 1.0, 1.0], [0.2, 0.4, 0.3]),
                (0.5, [-1.0, 2.0, -2.0], [0.1, 0.1, 0.2]),
            ],
            600,
            seed,
        );
        for k in 1..=5 {
            let f = fit(
                &pts,
                k,
                &EmSettings {
                    tol: 0.0,
                    max_iter: 60,
                    ..Default::default()
                },
                seed,
            )
            .unwrap();
            for w in f.report.history.windows(2) {
                assert!(
                    w[1] >= w[0] - 1e-9,
                    "k={k} seed={seed}: {} then {}",
                    w[0],
                    w[1]
                );
            }
        }
    }
}

#[test]
fn recovers_known_mixture() {
    let pts = sample_mixture(
        &[
            (2.0, [0.0, 0.0, 0.5], [0.1, 0.2, 0.05]),
            (1.0, [3.0, -2.0, -1.0], [0.3, 0.1, 0.1]),
        ],
        3000,
        7,
    );
    let f = fit(&pts, 2, &EmSettings::default(), 1).unwrap();
    let mut cs = f.gmm.components.clone();
    cs.sort_by(|a, b| a.mean[0].total_cmp(&b.mean[0]));
    let a = &cs[0];
    let b = &cs[1];
    assert!((a.weight - 2.0 / 3.0).abs() < 0.03, "{a:?}");
    assert!(a.mean[0].abs() < 0.02 && a.mean[1].abs() < 0.03 && (a.mean[2] - 0.5).abs() < 0.01);
    assert!(
        (b.mean[0] - 3.0).abs() < 0.05
            && (b.mean[1] + 2.0).abs() < 0.02
            && (b.mean[2] + 1.0).abs() < 0.02
    );
    assert!((a.covariance[0][0] - 0.01).abs() < 0.002 && (a.covariance[1][1] - 0.04).abs() < 0.006);
    assert!((a.covariance[2][2] - 0.0025).abs() < 0.0005 && a.covariance[0][1].abs() < 0.003);
    assert!((b.covariance[0][0] - 0.09).abs() < 0.015 && (b.covariance[2][2] - 0.01).abs() < 0.002);
}

#[test]
fn cluster_straddling_pi_is_one_cluster() {
    // θ around π: half the points are near +π, half near −π.
    let pts = sample_mixture(&[(1.0, [1.0, 1.0, PI], [0.05, 0.05, 0.1])], 400, 3);
    assert!(pts.iter().any(|p| p[2] < 0.0) && pts.iter().any(|p| p[2] > 0.0));
    let f = fit(&pts, 1, &EmSettings::default(), 0).unwrap();
    let c = &f.gmm.components[0];
    assert!(
        wrap_angle(c.mean[2] - PI).abs() < 0.02,
        "mean θ {}",
        c.mean[2]
    );
    assert!(
        (c.covariance[2][2] - 0.01).abs() < 0.003,
        "var θ {}",
        c.covariance[2][2]
    );
    // With K selection the straddling cluster is not split in two.
    let sel =
        crate::learn::kfold::select_k(&pts, &crate::learn::LearnParams::default(), 5).unwrap();
    assert_eq!(sel.k, 1, "{sel:?}");
}

#[test]
fn degenerate_inputs() {
    let s = EmSettings::default();
    assert_eq!(fit(&[], 1, &s, 0).unwrap_err(), GmmError::Empty);
    assert_eq!(
        fit(&[[0.0, 0.0, 0.0]], 2, &s, 0).unwrap_err(),
        GmmError::TooFewPoints { n: 1, k: 2 }
    );
    assert_eq!(
        fit(&[[0.0, f64::NAN, 0.0]], 1, &s, 0).unwrap_err(),
        GmmError::NonFinite { index: 0 }
    );
    assert_eq!(
        fit(&[[0.0; 3]], 0, &s, 0).unwrap_err(),
        GmmError::ZeroComponents
    );
    // One point, two points, all equal, collinear: results, all finite.
    let one = fit(&[[1.0, 2.0, 3.0]], 1, &s, 0).unwrap();
    let two = fit(&[[1.0, 2.0, 3.0], [2.0, 2.0, 3.0]], 2, &s, 0).unwrap();
    let same = fit(&vec![[0.5, 0.5, 0.5]; 20], 3, &s, 0).unwrap();
    let line: Vec<Point> = (0..30)
        .map(|i| [i as f64 * 0.1, i as f64 * 0.2, 0.0])
        .collect();
    let col = fit(&line, 2, &s, 0).unwrap();
    for f in [&one, &two, &same, &col] {
        assert!(f.report.log_likelihood.is_finite());
        for c in &f.gmm.components {
            assert!(c.weight.is_finite() && c.mean.iter().all(|v| v.is_finite()));
            assert!(c.covariance.iter().flatten().all(|v| v.is_finite()));
        }
    }
    // Without a ridge, identical points have a singular covariance: a typed error.
    let no_ridge = EmSettings {
        reg_covar: 0.0,
        ..s
    };
    assert!(matches!(
        fit(&[[0.5, 0.5, 0.5]; 5], 1, &no_ridge, 0),
        Err(GmmError::SingularCovariance { .. })
    ));
}

#[test]
fn deterministic_for_seed() {
    let pts = sample_mixture(&[(1.0, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0])], 200, 1);
    let a = fit(&pts, 3, &EmSettings::default(), 9).unwrap();
    let b = fit(&pts, 3, &EmSettings::default(), 9).unwrap();
    assert_eq!(a.gmm.components, b.gmm.components);
}
