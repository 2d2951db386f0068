//! `spat`: the service, the demo loader, the thesis experiments and the benchmarks.

use clap::{Parser, Subcommand};
use spat::api::{self, ApiConfig, AppState};
use spat::app::App;
use spat::app::auth::{hash_token, new_token};
use spat_lab::eval::EvalOptions;
use std::net::SocketAddr;

#[derive(Parser)]
#[command(
    name = "spat",
    version,
    about = "Spatial and temporal pick-and-place templates for robots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone)]
struct DbArgs {
    /// Database: a SQLite file path or `sqlite://…`, or `postgres://…`.
    #[arg(long, env = "DATABASE_URL", default_value = "sqlite://spat.db")]
    database_url: String,
}

#[derive(clap::Args, Clone)]
struct WorkerArgs {
    /// Background retrain workers in this process (0: an API-only node).
    #[arg(long, env = "SPAT_WORKERS", default_value_t = 1)]
    workers: usize,
    /// Milliseconds from the first new placement of a task to its retrain.
    #[arg(long, env = "SPAT_DEBOUNCE_MS", default_value_t = 3000)]
    debounce_ms: u64,
    /// Milliseconds a worker's claim on a job lasts without renewal.
    #[arg(long, env = "SPAT_LEASE_MS", default_value_t = 30000)]
    lease_ms: u64,
}

#[derive(Subcommand)]
enum Command {
    /// Run the HTTP service.
    Serve {
        #[command(flatten)]
        db: DbArgs,
        /// Address to listen on.
        #[arg(long, env = "SPAT_BIND", default_value = "127.0.0.1:8080")]
        bind: SocketAddr,
        /// Load the demo world, tasks and crowd data first (skipped when present).
        #[arg(long)]
        demo: bool,
        /// Largest request body in bytes.
        #[arg(long, env = "SPAT_BODY_LIMIT", default_value_t = 1 << 20)]
        body_limit: usize,
        /// Placements per second allowed per crowd session and per client address.
        #[arg(long, env = "SPAT_PLACEMENT_RATE", default_value_t = 20.0)]
        placement_rate: f64,
        /// Behind a reverse proxy: rate-limit by the last X-Forwarded-For entry.
        #[arg(long, env = "SPAT_TRUST_FORWARDED_FOR")]
        trust_forwarded_for: bool,
        /// transport: also serve rosbridge v2 (WebSocket, root path) on this address.
        #[arg(long, env = "SPAT_ROSBRIDGE")]
        rosbridge: Option<SocketAddr>,
        #[command(flatten)]
        workers: WorkerArgs,
    },
    /// Load the demo world, tasks and crowd data into the database.
    Demo {
        #[command(flatten)]
        db: DbArgs,
        /// Seed of the generated crowd.
        #[arg(long, default_value_t = 7)]
        seed: u64,
    },
    /// Re-run a thesis experiment: tower, pyramid, household, apartment, mobility.
    Eval {
        experiment: String,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Number of seeds for mean ± std.
        #[arg(long, default_value_t = 5)]
        seeds: usize,
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// In-process benchmarks that print medians: learn, search.
    Bench {
        which: String,
        /// Smaller sizes, for a quick look.
        #[arg(long)]
        quick: bool,
    },
    /// Print the OpenAPI document.
    Openapi,
}

fn init_tracing() {
    use tracing_subscriber::EnvFilter;
    let _ = tracing_subscriber::fmt()
        .with_env_filter(
            EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")),
        )
        .try_init();
}

/// The admin token's hash: from `SPAT_ADMIN_TOKEN`, else generated at first start, stored
/// as a hash only, and printed once.
async fn admin_token_hash(store: &spat::store::Store) -> anyhow::Result<String> {
    if let Ok(t) = std::env::var("SPAT_ADMIN_TOKEN") {
        if t.len() < 16 {
            anyhow::bail!("SPAT_ADMIN_TOKEN must be at least 16 characters");
        }
        return Ok(hash_token(&t));
    }
    let token = new_token();
    let hash = hash_token(&token);
    let stored = store.init_setting("admin_token_sha256", &hash).await?;
    if stored == hash {
        eprintln!("Generated the admin token (printed once; only its hash is stored):\n  {token}");
    }
    Ok(stored)
}

async fn serve(
    db: DbArgs,
    bind: SocketAddr,
    demo: bool,
    config: ApiConfig,
    workers: WorkerArgs,
    rosbridge: Option<SocketAddr>, // transport
) -> anyhow::Result<()> {
    let store = spat::store::connect(&db.database_url).await?;
    tracing::info!(backend = store.backend(), "database ready");
    if demo {
        let s = spat::demo_load::load(store.as_ref(), 7).await?;
        tracing::info!(
            created = s.created,
            placements = s.placements,
            "demo loaded"
        );
    }
    let hash = admin_token_hash(store.as_ref()).await?;
    let wcfg = spat::jobs::WorkerConfig {
        debounce: std::time::Duration::from_millis(workers.debounce_ms),
        lease: std::time::Duration::from_millis(workers.lease_ms),
        ..Default::default()
    };
    let app = App::new(store.clone(), hash)
        .with_notifier(spat::jobs::retrain_notifier(store.clone(), wcfg.clone()));
    let retrain_workers = spat::jobs::spawn_workers(store.clone(), &wcfg, workers.workers);
    if demo {
        // Train the demo tasks right away so the dashboards have templates.
        let (tasks, _) = store
            .list_tasks(spat::store::Page {
                offset: 0,
                limit: 500,
            })
            .await?;
        for t in tasks {
            if store.template_head(t.id).await?.is_none() {
                store
                    .enqueue_job(
                        spat::app::templates::RETRAIN,
                        t.id,
                        spat::store::now_ms(),
                        5,
                        true,
                        0,
                    )
                    .await?;
            }
        }
    }
    tracing::info!(workers = workers.workers, "retrain workers started");
    if let Some(addr) = rosbridge {
        // transport: rosbridge v2 at the root path of its own listener
        let l = tokio::net::TcpListener::bind(addr).await?;
        tracing::info!("rosbridge on ws://{}", l.local_addr()?);
        let r: axum::Router = spat::rosbridge::routes(app.clone(), Default::default(), "/");
        tokio::spawn(async move { axum::serve(l, r).await });
    }
    let router = api::app(AppState::for_app(app, config));
    let listener = tokio::net::TcpListener::bind(bind).await?;
    tracing::info!("listening on http://{}", listener.local_addr()?);
    // Without TCP_NODELAY, Nagle's algorithm and the client's delayed ACK hold about one
    // response in a hundred for 40 ms.
    use axum::serve::ListenerExt;
    let listener = listener.tap_io(|tcp| {
        if let Err(e) = tcp.set_nodelay(true) {
            tracing::debug!(error = %e, "could not set TCP_NODELAY");
        }
    });
    axum::serve(
        listener,
        router.into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(async {
        let _ = tokio::signal::ctrl_c().await;
    })
    .await?;
    // Let a retrain in progress finish and record its outcome before the process exits.
    retrain_workers.stop().await;
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Serve {
            db,
            bind,
            demo,
            body_limit,
            placement_rate,
            trust_forwarded_for,
            workers,
            rosbridge,
        } => {
            init_tracing();
            let config = ApiConfig {
                body_limit,
                placement_rate,
                trust_forwarded_for,
                ..ApiConfig::default()
            };
            tokio::runtime::Runtime::new()?
                .block_on(serve(db, bind, demo, config, workers, rosbridge))
        }
        Command::Demo { db, seed } => {
            init_tracing();
            tokio::runtime::Runtime::new()?.block_on(async {
                let store = spat::store::connect(&db.database_url).await?;
                let s = spat::demo_load::load(store.as_ref(), seed).await?;
                println!("{}", serde_json::to_string_pretty(&s)?);
                Ok(())
            })
        }
        Command::Eval {
            experiment,
            seed,
            seeds,
            json,
        } => {
            let opts = EvalOptions { seed, seeds, json };
            let report = match experiment.as_str() {
                "tower" | "pyramid" | "household" => {
                    spat_lab::eval::templates::run(&experiment, &opts)?
                }
                "apartment" | "mobility" => spat_lab::eval::search_eval::run(&experiment, &opts)?,
                other => anyhow::bail!(
                    "unknown experiment {other:?}: choose tower, pyramid, household, apartment or mobility"
                ),
            };
            println!("{report}");
            Ok(())
        }
        Command::Bench { which, quick } => {
            let report = match which.as_str() {
                "learn" => spat_lab::bench::learn::run(quick)?,
                "search" => spat_lab::bench::search::run(quick)?,
                other => anyhow::bail!("unknown benchmark {other:?}: choose learn or search"),
            };
            println!("{report}");
            Ok(())
        }
        Command::Openapi => {
            println!("{}", api::openapi().to_pretty_json()?);
            Ok(())
        }
    }
}
