# Reference deployment: PostgreSQL, two SPAT replicas sharing it (both run retrain
# workers; claims use FOR UPDATE SKIP LOCKED), and nginx balancing between them.
# tests/processes.rs runs the same topology without Docker: two `spat serve` processes
# on different ports against one PostgreSQL.
services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: spat
      POSTGRES_PASSWORD: spat
      POSTGRES_DB: spat
    volumes: [pgdata:/var/lib/postgresql/data]
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U spat"]
      interval: 2s
      retries: 30

  spat-a: &spat
    build: .
    environment:
      DATABASE_URL: postgres://spat:spat@db:5432/spat
      SPAT_BIND: 0.0.0.0:8080
      SPAT_ADMIN_TOKEN: ${SPAT_ADMIN_TOKEN:?set SPAT_ADMIN_TOKEN (16+ characters)}
      SPAT_WORKERS: "1"
      # Rate limits per crowd client, not per proxy: nginx appends the client address.
      SPAT_TRUST_FORWARDED_FOR: "true"
    depends_on:
      db: { condition: service_healthy }
    healthcheck:
      test: ["CMD", "spat", "healthcheck"]
      interval: 5s
      timeout: 3s
      start_period: 10s
      retries: 5
    # Time to drain in-flight requests and release job leases after SIGTERM.
    stop_grace_period: 30s
    restart: unless-stopped

  spat-b: *spat

  proxy:
    image: nginx:1.27-alpine
    volumes: ["./deploy/nginx.conf:/etc/nginx/nginx.conf:ro"]
    ports: ["8080:8080"]
    depends_on:
      spat-a: { condition: service_healthy }
      spat-b: { condition: service_healthy }

volumes:
  pgdata:
