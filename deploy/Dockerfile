# The headless tiedarch for clusters: the numerical core and the command line, built
# --no-default-features (no eframe, wgpu or egui in the image). From the repository root:
#   docker build -f deploy/Dockerfile -t tiedarch .
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --no-default-features \
    && install -m 755 target/release/tiedarch /usr/local/bin/tiedarch

FROM debian:bookworm-slim
COPY --from=build /usr/local/bin/tiedarch /usr/local/bin/tiedarch
WORKDIR /work
ENTRYPOINT ["tiedarch"]
CMD ["--help"]
