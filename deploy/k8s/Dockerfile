# An image with the cushion binary for the Jobs in deploy/k8s/ (shards.yaml,
# screen.yaml, sweeps.yaml, merge.yaml).
# Build from the repository root:
#   docker build -f deploy/k8s/Dockerfile -t cushion:latest .
# Untested here (no container daemon available): see docs/scale-out.md.
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin cushion

FROM debian:bookworm-slim
COPY --from=build /src/target/release/cushion /usr/local/bin/cushion
ENTRYPOINT []
CMD ["cushion", "--help"]
