//! `spat`: the service, the demo loader, the thesis experiments and the benchmarks.

use clap::{Parser, Subcommand};
use spat::api::{self, ApiConfig, AppState};
use spat::app::App;
use spat::app::auth::{hash_token, new_token};
use spat_lab::eval::EvalOptions;
use std::net::SocketAddr;
use std::time::Duration;

// Most of a request's allocations are small and short-lived; with glibc's malloc they
// took about a seventh of a sweep's server CPU (docs/design.md, "A snapshot").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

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
    /// Longest wait for a database connection before a request answers 503.
    #[arg(long, env = "SPAT_DB_ACQUIRE_TIMEOUT_MS", default_value_t = 1500)]
    db_acquire_timeout_ms: u64,
    /// Longest a statement may run (PostgreSQL) or wait for the write lock (SQLite).
    #[arg(long, env = "SPAT_DB_STATEMENT_TIMEOUT_MS", default_value_t = 5000)]
    db_statement_timeout_ms: u64,
    /// Pool size (default: 8 for a SQLite file, 16 for PostgreSQL).
    #[arg(long, env = "SPAT_DB_MAX_CONNECTIONS")]
    db_max_connections: Option<u32>,
    /// SQLite: `full` waits for the disk at every commit (survives a power loss);
    /// `normal` only at checkpoints (survives the process being killed, not a power loss).
    #[arg(long, env = "SPAT_SQLITE_SYNCHRONOUS", value_enum, default_value_t = spat::store::SqliteSync::Full)]
    sqlite_synchronous: spat::store::SqliteSync,
}

impl DbArgs {
    fn store_config(&self) -> spat::store::StoreConfig {
        spat::store::StoreConfig {
            acquire_timeout: Duration::from_millis(self.db_acquire_timeout_ms),
            statement_timeout: Duration::from_millis(self.db_statement_timeout_ms),
            max_connections: self.db_max_connections.filter(|&n| n > 0),
            sqlite_synchronous: self.sqlite_synchronous,
        }
    }

    async fn connect(&self) -> anyhow::Result<std::sync::Arc<spat::store::Store>> {
        Ok(std::sync::Arc::new(
            spat::store::Store::connect(&self.database_url, self.store_config()).await?,
        ))
    }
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
        /// Served behind TLS: send `Strict-Transport-Security`.
        #[arg(long, env = "SPAT_HSTS")]
        hsts: bool,
        /// Crowd sessions started per second per client address (burst 10×).
        #[arg(long, env = "SPAT_SESSION_RATE", default_value_t = 2.0)]
        session_rate: f64,
        /// Requests per second per bearer token (burst 5×).
        #[arg(long, env = "SPAT_TOKEN_RATE", default_value_t = 100.0)]
        token_rate: f64,
        /// On SIGTERM/SIGINT: how long in-flight requests and a running training may take
        /// to finish before the process exits anyway.
        #[arg(long, env = "SPAT_SHUTDOWN_GRACE_MS", default_value_t = 20000)]
        shutdown_grace_ms: u64,
        /// transport: also serve rosbridge v2 (WebSocket, root path) on this address.
        #[arg(long, env = "SPAT_ROSBRIDGE")]
        rosbridge: Option<SocketAddr>,
        #[command(flatten)]
        workers: WorkerArgs,
    },
    /// Exit 0 when the local server answers `/readyz` with 200 in time, else 1.
    Healthcheck {
        #[arg(long, env = "SPAT_BIND", default_value = "127.0.0.1:8080")]
        bind: SocketAddr,
        #[arg(long, default_value_t = 2000)]
        timeout_ms: u64,
    },
    /// Load the demo world, tasks and crowd data into the database.
    Demo {
        #[command(flatten)]
        db: DbArgs,
        /// Seed of the generated crowd.
        #[arg(long, default_value_t = 7)]
        seed: u64,
    },
    /// Re-run a thesis experiment: tower, pyramid, household, apartment, mobility, or the
    /// K-selection grid: kselect (kselect-small, kselect-full).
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

/// Logs: JSON lines when stdout is not a terminal (files, containers, journald) or when
/// `SPAT_LOG_FORMAT=json`; coloured text on a terminal (`SPAT_LOG_FORMAT=text` forces it).
fn init_tracing() {
    use std::io::IsTerminal;
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let json = match std::env::var("SPAT_LOG_FORMAT").as_deref() {
        Ok("json") => true,
        Ok("text") => false,
        _ => !std::io::stdout().is_terminal(),
    };
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stdout);
    let _ = if json {
        builder.json().flatten_event(true).try_init()
    } else {
        builder.with_ansi(true).try_init()
    };
}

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
    grace: Duration,
    rosbridge: Option<SocketAddr>,
) -> anyhow::Result<()> {
    let store = db.connect().await?;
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
    let (stop_tx, mut stop_rx) = tokio::sync::watch::channel(false);
    let signal = tokio::spawn(async move {
        let name = shutdown_signal().await;
        tracing::info!(
            signal = name,
            "shutting down: draining requests, stopping workers"
        );
        let _ = stop_tx.send(true);
        // Open SSE streams end now, so they do not hold the drain open.
        spat::app::events::close_streams();
    });
    let mut drain_rx = stop_rx.clone();
    let mut deadline_rx = stop_rx.clone();
    let server = axum::serve(
        listener,
        router.into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(async move {
        let _ = drain_rx.wait_for(|s| *s).await;
    });
    // Requests drain while the workers stop claiming and finish the job in hand; both
    // bounded by the grace period once the signal came.
    let workers_done = async move {
        let _ = stop_rx.wait_for(|s| *s).await;
        retrain_workers.stop().await;
    };
    let bounded = async {
        let _ = deadline_rx.wait_for(|s| *s).await;
        tokio::time::sleep(grace).await;
    };
    tokio::select! {
        (served, ()) = async { tokio::join!(server, workers_done) } => served?,
        () = bounded => tracing::warn!(
            grace_ms = grace.as_millis() as u64,
            "shutdown grace period over; exiting with work still in flight"
        ),
    }
    signal.abort();
    tracing::info!("stopped");
    Ok(())
}

/// Waits for SIGTERM or SIGINT (Ctrl-C); returns which.
async fn shutdown_signal() -> &'static str {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{SignalKind, signal};
        match signal(SignalKind::terminate()) {
            Ok(mut term) => tokio::select! {
                _ = term.recv() => "SIGTERM",
                _ = tokio::signal::ctrl_c() => "SIGINT",
            },
            Err(_) => {
                let _ = tokio::signal::ctrl_c().await;
                "SIGINT"
            }
        }
    }
    #[cfg(not(unix))]
    {
        let _ = tokio::signal::ctrl_c().await;
        "SIGINT"
    }
}

/// `spat healthcheck`: GET /readyz on the local port of `bind` within `timeout`.
async fn healthcheck(bind: SocketAddr, timeout: Duration) -> bool {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let host = if bind.ip().is_unspecified() {
        match bind {
            SocketAddr::V4(_) => std::net::IpAddr::from([127, 0, 0, 1]),
            SocketAddr::V6(_) => std::net::IpAddr::from(std::net::Ipv6Addr::LOCALHOST),
        }
    } else {
        bind.ip()
    };
    let addr = SocketAddr::new(host, bind.port());
    let probe = async {
        let mut s = tokio::net::TcpStream::connect(addr).await?;
        s.write_all(b"GET /readyz HTTP/1.0\r\nHost: localhost\r\nConnection: close\r\n\r\n")
            .await?;
        let mut buf = Vec::new();
        s.read_to_end(&mut buf).await?;
        let head = String::from_utf8_lossy(&buf);
        Ok::<bool, std::io::Error>(head.split_whitespace().nth(1) == Some("200"))
    };
    match tokio::time::timeout(timeout, probe).await {
        Ok(Ok(ok)) => ok,
        _ => false,
    }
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
            hsts,
            session_rate,
            token_rate,
            shutdown_grace_ms,
            workers,
            rosbridge,
        } => {
            init_tracing();
            let config = ApiConfig {
                body_limit,
                placement_rate,
                trust_forwarded_for,
                hsts,
                session_rate,
                token_rate,
                ..ApiConfig::default()
            };
            let grace = Duration::from_millis(shutdown_grace_ms);
            tokio::runtime::Runtime::new()?
                .block_on(serve(db, bind, demo, config, workers, grace, rosbridge))
        }
        Command::Healthcheck { bind, timeout_ms } => {
            let ok = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()?
                .block_on(healthcheck(bind, Duration::from_millis(timeout_ms)));
            std::process::exit(if ok { 0 } else { 1 })
        }
        Command::Demo { db, seed } => {
            init_tracing();
            tokio::runtime::Runtime::new()?.block_on(async {
                let store = db.connect().await?;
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
            let report = spat_lab::eval::run(&experiment, &opts)?;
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
