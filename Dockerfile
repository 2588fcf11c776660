# legd container: the build stage runs the same install and build as CI; the
# runtime stage carries only runtime libraries and runs as a fixed non-root UID.
#   docker build --build-arg GIT_COMMIT=$(git rev-parse --short=12 HEAD) -t legd:0.1.0 .
#   docker run --rm -p 50051:50051 -p 9464:9464 legd:0.1.0

# Both stages on one base, pinned by digest so a rebuild gets the same OS:
# debian:bookworm-slim as published in August 2026. To move it on, take the
# digest `docker buildx imagetools inspect debian:bookworm-slim` prints.
ARG DEBIAN_BASE=debian:bookworm-slim@sha256:abd67ffcfa541b485a3dff59865ab629aa048a6c613e639d36e7456b0b229241

FROM ${DEBIAN_BASE} AS build
# The source comes without .git (.dockerignore): the commit legd reports.
ARG GIT_COMMIT=unknown
WORKDIR /src
COPY scripts/ scripts/
RUN scripts/install-deps
COPY . .
RUN LEGD_BUILD_DIR=build scripts/build -DLEGD_BUILD_TESTS=OFF -DLEGD_GIT_COMMIT_OVERRIDE=${GIT_COMMIT}

FROM ${DEBIAN_BASE} AS runtime
# (An ARG before the first FROM is seen inside a stage only when declared there.)
ARG DEBIAN_BASE
ARG GIT_COMMIT=unknown
LABEL org.opencontainers.image.title="legd" \
      org.opencontainers.image.description="LiDAR leg detection, people tracking and person following daemon" \
      org.opencontainers.image.version="0.1.0" \
      org.opencontainers.image.revision="${GIT_COMMIT}" \
      org.opencontainers.image.licenses="Apache-2.0" \
      org.opencontainers.image.documentation="docs/operations.md" \
      org.opencontainers.image.base.name="${DEBIAN_BASE}"
COPY deploy/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && grep -v '^#' /tmp/runtime-packages.txt | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && groupadd --gid 10001 legd \
 && useradd --uid 10001 --gid 10001 --no-create-home --shell /usr/sbin/nologin legd
COPY --from=build /src/build/bin/legd /src/build/bin/legctl /usr/local/bin/
COPY deploy/legd.textproto /etc/legd/legd.textproto
USER 10001:10001
# gRPC, Prometheus metrics, live view, Foxglove WebSocket.
EXPOSE 50051 9464 8080 8765
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/usr/local/bin/legctl", "--address=127.0.0.1:50051", "--timeout_seconds=2", "health"]
# tini reaps children and forwards SIGTERM, which legd turns into a clean stop.
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/legd"]
CMD ["--config=/etc/legd/legd.textproto"]
