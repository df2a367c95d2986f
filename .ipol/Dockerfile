# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
# The image IPOL's Docker demo runner builds from this repository
# (ipol_description.json: build.dockerfile).  Debian 12, the packages of
# scripts/install_deps.sh, the executables built by make; run_demo.py and the
# executables on the PATH, so that the DDL's run line is the same here and on
# a classic demo runner (where IPOL puts the moved files on the PATH).
FROM debian:12-slim
COPY . /app
WORKDIR /app
RUN sh scripts/install_deps.sh \
    && make clean && make -j2 \
    && chmod a+rx demo/run_demo.py \
    && rm -rf /var/lib/apt/lists/*
ENV PATH=/app/bin:/app/demo:$PATH
WORKDIR /workdir
