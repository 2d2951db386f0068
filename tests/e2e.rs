//! Runs the browser end-to-end tests in `tests/e2e/` (Node + playwright-core + headless
//! Chromium) against the `spat` binary cargo just built.
//!
//! Needs `node`, Chromium (`/usr/bin/chromium`, or `CHROMIUM`) and `npm ci --prefix
//! tests/e2e`. When any of them is missing the test is skipped with a loud message, except
//! when the `CI` environment variable is set: then it fails, so CI never passes silently
//! without the browser tests. Screenshots go to `<target dir>/e2e-screenshots` (or
//! `SPAT_E2E_SCREENSHOTS`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn missing_prerequisites(root: &Path, chromium: &Path) -> Vec<String> {
    let mut missing = Vec::new();
    match Command::new("node").arg("--version").output() {
        Ok(o) if o.status.success() => {}
        _ => missing.push("node (apt-get install -y nodejs)".to_string()),
    }
    if !chromium.exists() {
        missing.push(format!(
            "chromium at {} (apt-get install -y chromium, or set CHROMIUM)",
            chromium.display()
        ));
    }
    for module in ["playwright-core", "axe-core"] {
        if !root.join("tests/e2e/node_modules").join(module).exists() {
            missing.push(format!(
                "tests/e2e/node_modules/{module} (npm ci --prefix tests/e2e)"
            ));
        }
    }
    missing
}

#[test]
fn browser_end_to_end() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_spat"));
    let chromium = PathBuf::from(
        std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".to_string()),
    );
    let missing = missing_prerequisites(&root, &chromium);
    if !missing.is_empty() {
        let msg = format!(
            "browser end-to-end tests cannot run; missing:\n  - {}",
            missing.join("\n  - ")
        );
        if std::env::var_os("CI").is_some() {
            panic!("{msg}\n(CI is set, so this is a failure)");
        }
        // Straight to the process's stderr: libtest captures eprintln! of passing tests,
        // and a skip must be seen.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "\n==================== SKIPPED ====================\n{msg}\n=================================================\n"
        );
        return;
    }
    let shots = std::env::var_os("SPAT_E2E_SCREENSHOTS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            bin.parent()
                .and_then(Path::parent)
                .map(|t| t.join("e2e-screenshots"))
                .unwrap_or_else(|| root.join("target/e2e-screenshots"))
        });
    let status = Command::new("node")
        .arg(root.join("tests/e2e/run.mjs"))
        .current_dir(&root)
        .env("SPAT_BIN", &bin)
        .env("CHROMIUM", &chromium)
        .env("SPAT_E2E_SCREENSHOTS", &shots)
        .status()
        .expect("run node tests/e2e/run.mjs");
    assert!(
        status.success(),
        "browser end-to-end tests failed ({status}); screenshots in {}",
        shots.display()
    );
}
