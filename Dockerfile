# Bolyai in containers (docker-compose.yml runs three servers behind the proxy):
#   server  the binary, its shared libraries, scenes/ and the built client; runs as a non-root user
#   proxy   Debian's nginx with deploy/nginx.conf.template, routing each room to one server
# The builder runs the same `make build` as a bare Debian 12 machine.

FROM node:20-bookworm AS node

# Debian 12 with cargo from the Rust image and Node.js 20 from Node's: Debian's own are too old
# (cargo 0.66 cannot read Cargo.lock version 4, nodejs 18 is older than Vite needs).
# install-deps.sh, run by `make build`, finds both and adds every other package from Debian.
FROM rust:1.83-bookworm AS builder
COPY --from=node /usr/local/bin/node /usr/local/bin/node
COPY --from=node /usr/local/lib/node_modules /usr/local/lib/node_modules
RUN ln -s ../lib/node_modules/npm/bin/npm-cli.js /usr/local/bin/npm \
    && ln -s ../lib/node_modules/npm/bin/npx-cli.js /usr/local/bin/npx
WORKDIR /src
COPY . .
# Portable code rather than -march=native of whichever machine builds the image; no test binaries.
RUN make build JOBS="$(nproc)" CMAKE_FLAGS="-DBOLYAI_MARCH=x86-64-v2 -DBUILD_TESTING=OFF"

FROM debian:bookworm-slim AS server
RUN apt-get update \
    && apt-get install -y --no-install-recommends libembree3-3 libturbojpeg0 libtinyobjloader2rc10 libstb0 \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --home-dir /srv/bolyai --shell /usr/sbin/nologin bolyai
WORKDIR /srv/bolyai
COPY --from=builder /src/build/bolyai /usr/local/bin/bolyai
COPY --from=builder /src/scenes scenes
COPY --from=builder /src/web/dist web
# Inside a container the server must listen beyond loopback; publish the port with care.
ENV BOLYAI_HOST=0.0.0.0 \
    BOLYAI_PORT=8080 \
    BOLYAI_SCENES=/srv/bolyai/scenes \
    BOLYAI_WEB=/srv/bolyai/web
USER bolyai
EXPOSE 8080
# No curl in the image: bash's /dev/tcp speaks the one request.
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s --retries=3 \
    CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${BOLYAI_PORT} && printf 'GET /healthz HTTP/1.1\\r\\nHost: localhost\\r\\nConnection: close\\r\\n\\r\\n' >&3 && head -n 1 <&3 | grep -q ' 200 '"]
CMD ["bolyai", "serve"]

FROM debian:bookworm-slim AS proxy
RUN apt-get update \
    && apt-get install -y --no-install-recommends nginx \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --home-dir /var/lib/bolyai-proxy --shell /usr/sbin/nologin bolyai-proxy \
    && mkdir -p /var/lib/bolyai-proxy/temp \
    && chown -R bolyai-proxy /var/lib/bolyai-proxy
COPY deploy/nginx.conf.template deploy/render-nginx-conf.sh /etc/bolyai-proxy/
# The instances, HOST:PORT separated by spaces (docker-compose.yml sets them).
ENV BOLYAI_UPSTREAMS="bolyai-1:8080 bolyai-2:8080 bolyai-3:8080" \
    BOLYAI_PROXY_PORT=8080
USER bolyai-proxy
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
    CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${BOLYAI_PROXY_PORT} && printf 'GET /healthz HTTP/1.1\\r\\nHost: localhost\\r\\nConnection: close\\r\\n\\r\\n' >&3 && head -n 1 <&3 | grep -q ' 200 '"]
CMD ["bash", "-c", "/etc/bolyai-proxy/render-nginx-conf.sh \"$BOLYAI_PROXY_PORT\" $BOLYAI_UPSTREAMS > /var/lib/bolyai-proxy/nginx.conf && exec nginx -p /var/lib/bolyai-proxy/ -c /var/lib/bolyai-proxy/nginx.conf -e stderr"]
