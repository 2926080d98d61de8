# rotamag on Debian 12, built the way a lab machine is set up (docs/deploy.md): the image runs deploy/setup.sh,
# so the package list lives in one place and the two cannot drift; then the same CMake build as deploy/bench.sh
# (without the tests). From the source tree:
#   docker build -f deploy/Dockerfile -t rotamag-bench .
#   ROTAMAG_OUT=/tmp/bench-out docker compose -f deploy/bench.compose.yaml up --exit-code-from scenario
# The compose files' container defaults name the paths below (/opt/rotamag, /opt/rotamag/build/bin).
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/rotamag

# setup.sh alone first: this layer is rebuilt only when the package list changes, not on every source edit.
COPY deploy/setup.sh deploy/setup.sh
RUN bash deploy/setup.sh --no-test-tools && rm -rf /var/lib/apt/lists/*

COPY . .
# A build folder copied from the host (when deploy/Dockerfile.dockerignore is not honoured: the legacy builder)
# belongs to another source path: start clean.
ARG JOBS=2
RUN rm -rf build \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DROTAMAG_BUILD_TESTS=OFF -DROTAMAG_BUILD_BENCHMARKS=OFF \
 && cmake --build build -j"${JOBS}"

ENV PATH=/opt/rotamag/build/bin:${PATH}
# Each compose service gives its own command; alone, the image shows the operator CLI.
CMD ["rotamag", "--help"]
