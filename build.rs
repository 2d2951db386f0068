// Rebuild when a migration is added: `sqlx::migrate!` embeds the migration files.
// `SPAT_GIT_HASH` (the commit being built, when built from a git checkout) goes into every
// template version's code version, so a stored template says which code trained it.
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=migrations");
    println!("cargo:rerun-if-env-changed=SPAT_GIT_HASH");
    if std::env::var_os("SPAT_GIT_HASH").is_some() {
        return;
    }
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(hash) = git(&["rev-parse", "--short=12", "HEAD"]) else {
        return;
    };
    // Rerun when HEAD moves: the files git changes on a commit or checkout (only those
    // that exist; a missing one would rerun this script on every build).
    let mut watch = vec![git(&["rev-parse", "--git-path", "HEAD"])];
    if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch.push(git(&["rev-parse", "--git-path", &r]));
    }
    for path in watch.into_iter().flatten() {
        if std::path::Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    println!("cargo:rustc-env=SPAT_GIT_HASH={hash}");
}
