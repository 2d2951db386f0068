// Rebuild when a migration is added: `sqlx::migrate!` embeds the migration files.
fn main() {
    println!("cargo:rerun-if-changed=migrations");
}
