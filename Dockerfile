# Reference image: multi-stage build, small runtime, non-root user.
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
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
EXPOSE 8080
ENV SPAT_BIND=0.0.0.0:8080 DATABASE_URL=sqlite:///var/lib/spat/spat.db
HEALTHCHECK --interval=10s --timeout=3s CMD ["/bin/sh", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080"]
ENTRYPOINT ["spat"]
CMD ["serve"]
