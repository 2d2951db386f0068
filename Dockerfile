# Reference image: multi-stage build, small runtime, non-root user.
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock build.rs ./
COPY crates crates
COPY src src
COPY migrations migrations
COPY static static
COPY openapi openapi
RUN cargo build --release --locked --bin spat && strip target/release/spat

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --home /var/lib/spat --create-home spat
COPY --from=build /src/target/release/spat /usr/local/bin/spat
USER spat
WORKDIR /var/lib/spat
# The SQLite database (the default backend) lives here; mount a volume to keep it.
VOLUME ["/var/lib/spat"]
EXPOSE 8080
ENV SPAT_BIND=0.0.0.0:8080 DATABASE_URL=sqlite:///var/lib/spat/spat.db
# `spat` handles SIGTERM itself (drains requests, releases job leases, exits 0), so it can
# run as PID 1; `docker stop` sends SIGTERM and waits for the drain.
STOPSIGNAL SIGTERM
# `spat healthcheck` asks this container's own /readyz (port from SPAT_BIND) with a short
# timeout: healthy means the database is reachable and writable.
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 CMD ["spat", "healthcheck"]
ENTRYPOINT ["spat"]
CMD ["serve"]
