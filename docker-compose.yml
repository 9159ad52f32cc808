# Three Bolyai instances behind nginx, which sends each room to one of them by consistent hash of
# the room name (deploy/nginx.conf.template): `docker compose up --build`, then open
# http://localhost:8080/?room=NAME. Everything is configured by BOLYAI_* variables (README,
# "Running at scale"). The same topology without Docker is tests/integration/scale_out_test.cpp.
x-instance: &instance
  build:
    context: .
    target: server
  image: bolyai-server
  restart: unless-stopped
  networks: [bolyai]

x-instance-environment: &instance-environment
  # The proxy's fixed address below: only its X-Real-IP names the client.
  BOLYAI_TRUSTED_PROXIES: 172.28.0.2
  # Pages from the address viewers type are allowed without this (same host as the request);
  # list other origins here, e.g. https://bolyai.example.org.
  # BOLYAI_ALLOWED_ORIGINS: https://bolyai.example.org
  # Requests are served for localhost and IP addresses; the name viewers type, if another, goes here.
  # BOLYAI_ALLOWED_HOSTS: bolyai.example.org
  BOLYAI_MAX_CONNECTIONS_PER_ADDRESS: "8"
  BOLYAI_JPEG_QUALITY: "80"

services:
  bolyai-1:
    <<: *instance
    environment:
      <<: *instance-environment
      BOLYAI_INSTANCE_ID: bolyai-1
  bolyai-2:
    <<: *instance
    environment:
      <<: *instance-environment
      BOLYAI_INSTANCE_ID: bolyai-2
  bolyai-3:
    <<: *instance
    environment:
      <<: *instance-environment
      BOLYAI_INSTANCE_ID: bolyai-3

  proxy:
    build:
      context: .
      target: proxy
    image: bolyai-proxy
    restart: unless-stopped
    environment:
      BOLYAI_UPSTREAMS: "bolyai-1:8080 bolyai-2:8080 bolyai-3:8080"
      BOLYAI_PROXY_PORT: "8080"
    # Loopback of the host, as the server itself defaults to; "8080:8080" to let others in.
    ports: ["127.0.0.1:8080:8080"]
    depends_on:
      bolyai-1: {condition: service_healthy}
      bolyai-2: {condition: service_healthy}
      bolyai-3: {condition: service_healthy}
    networks:
      bolyai:
        ipv4_address: 172.28.0.2

networks:
  bolyai:
    ipam:
      config:
        - subnet: 172.28.0.0/24
