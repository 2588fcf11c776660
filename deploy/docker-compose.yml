# legd and a Prometheus that scrapes it.
#   docker compose -f deploy/docker-compose.yml up --build
services:
  legd:
    build:
      context: ..
      dockerfile: Dockerfile
    image: legd:latest
    restart: unless-stopped
    ports:
      - "50051:50051"
      - "9464:9464"
      - "8080:8080"
    volumes:
      - ./legd.textproto:/etc/legd/legd.textproto:ro
    stop_grace_period: 5s

  prometheus:
    image: prom/prometheus:v2.42.0
    restart: unless-stopped
    depends_on:
      - legd
    ports:
      - "9090:9090"
    volumes:
      - ./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro
