# Prometheus scrape config for legd (used by deploy/docker-compose.yml).
global:
  scrape_interval: 5s
  evaluation_interval: 5s

rule_files:
  - rules.yml

scrape_configs:
  - job_name: legd
    static_configs:
      - targets: ["legd:9464"]
