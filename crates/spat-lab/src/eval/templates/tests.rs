//! Tests of the template experiments.

use super::*;

fn opts(seed: u64) -> EvalOptions {
    EvalOptions {
        seed,
        seeds: 1,
        json: false,
    }
}

#[test]
fn household_magazines_and_napkin_hypotheses_across_seeds() {
    for seed in 0..3 {
        let e = household(seed).unwrap();
        let mag = &e.parts[0];
        assert!(mag.expected_plan, "seed {seed}: magazines\n{}", mag.text);
        // Table setting: spoon and fork relative to the plate depends on K from Alg. 1,
        // which noise can hold at 1 (see `docs/thesis-map.md`, Alg. 1); it is printed, not asserted.
        let napkin = &e.parts[3].template;
        for (item, r) in [
            ("Plate", pref("Chair")),
            ("Napkin", iref("Plate")),
            ("Fork", iref("Napkin")),
            ("Spoon", iref("Napkin")),
            ("Cup", iref("Plate")),
        ] {
            assert!(
                napkin.model(item, &r).is_some_and(|m| m.valid),
                "seed {seed}: {item}|{r} not valid"
            );
        }
    }
}

/// The napkin plan of thesis §6.3.3 across generator seeds: plate|chair first, the napkin before
/// fork and spoon (the thesis's order or one of equal standing).
#[test]
fn household_napkin_plan_across_seeds() {
    let ok = (0..8)
        .filter(|&seed| {
            napkin_ok(
                household(seed).unwrap().parts[3]
                    .template
                    .plans
                    .optimal
                    .as_ref(),
            )
        })
        .count();
    assert!(ok >= 8, "napkin plan in {ok}/8 seeds");
}

#[test]
fn reports_print() {
    for name in ["tower", "pyramid"] {
        let s = run(name, &opts(1)).unwrap();
        assert!(s.contains("thesis") && s.contains("Optimal"), "{s}");
    }
    let j = run(
        "tower",
        &EvalOptions {
            seed: 0,
            seeds: 2,
            json: true,
        },
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&j).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
    assert!(run("nope", &opts(0)).is_err());
    let s = run(
        "tower",
        &EvalOptions {
            seed: 0,
            seeds: 3,
            json: false,
        },
    )
    .unwrap();
    assert!(s.contains("thesis finding reproduced in 3/3 seeds"), "{s}");
}

mod print {

    /// `cargo test --release --no-default-features --lib eval::templates::print -- --ignored --nocapture`
    /// prints every report without the CLI.
    #[test]
    #[ignore = "prints the reports"]
    fn print_reports() {
        let opts = super::super::EvalOptions {
            seed: 0,
            seeds: 1,
            json: false,
        };
        for name in ["tower", "pyramid", "household"] {
            println!("{}", super::super::run(name, &opts).unwrap());
        }
    }
}
