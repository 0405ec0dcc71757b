# quadswarm container image: one image, any of the three programs.
#
#   docker build -t quadswarm -f deploy/container/Dockerfile .
#   docker run --rm quadswarm sim_world paper_delta.yaml --transport lan
#   docker run --rm quadswarm agent paper_delta.yaml --ids 2
#   docker run --rm quadswarm ground_station record paper_delta.yaml --run-dir /runs/x
#   docker run --rm quadswarm discovery-server -i 0 -l 0.0.0.0 -p 11811
#
# Build arguments:
#   BASE      Debian 12 base image (default debian:bookworm-slim; without a
#             registry: deploy/container/make_base.sh builds one from Debian's archive)
#   BINARIES  builder (default): compile Release in the build stage;
#             prebuilt: take executables from deploy/container/prebuilt/ in the
#             build context (deploy/container/build_image.sh --prebuilt BUILD_DIR
#             stages them)
# Needs BuildKit (default since Docker 23; DOCKER_BUILDKIT=1 with Debian 12's
# docker.io 20.10, as build_image.sh does): it builds only the stages used.
ARG BASE=debian:bookworm-slim
ARG BINARIES=builder

# --- builder: the -dev packages, a Release build of the three programs ---
FROM ${BASE} AS builder
# fastddsgen (Java) pulls a JRE whose postinst needs /usr/share/man/man1, which
# -slim images (and make_base.sh's) do not have.
RUN mkdir -p /usr/share/man/man1 \
 && apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake g++ make pkg-config libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools \
      libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libcpp-httplib-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCH=OFF > /dev/null \
 && cmake --build /build -j"$(nproc)" --target sim_world agent ground_station \
 && mkdir -p /out/bin \
 && cp /build/sim_world/sim_world /build/agents/agent /build/ground_station/ground_station \
       /usr/bin/fast-discovery-server /out/bin/ \
 && strip --strip-unneeded /out/bin/*

# --- prebuilt: executables built outside (CI reuses its build) ---
FROM ${BASE} AS prebuilt
COPY deploy/container/prebuilt/ /out/bin/

FROM ${BINARIES} AS binaries

# --- runtime: only the runtime libraries, a non-root user ---
FROM ${BASE} AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 libyaml-cpp0.7 libcpp-httplib0.11 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log \
 && useradd --uid 10001 --user-group --create-home --shell /usr/sbin/nologin swarm \
 && mkdir -p /runs && chown swarm:swarm /runs
COPY --from=binaries /out/bin/ /opt/quadswarm/bin/
COPY deploy/scenarios/ /opt/quadswarm/scenarios/
COPY deploy/container/entrypoint.sh /opt/quadswarm/entrypoint.sh
ENV PATH=/opt/quadswarm/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    SWARM_TRANSPORT=lan
USER swarm
WORKDIR /runs
ENTRYPOINT ["/opt/quadswarm/entrypoint.sh"]
CMD ["--help"]
