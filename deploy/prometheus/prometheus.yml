# Prometheus config for one robot (deploy/docker-compose.yml, host network):
# scrapes legd on the same host and loads the shipped rules.
global:
  scrape_interval: 5s
  evaluation_interval: 5s

rule_files:
  - rules.yml

scrape_configs:
  - job_name: legd
    static_configs:
      - targets: ["127.0.0.1:9464"]
        # The robot's name, as the fleet's pods get their node's (the
        # dashboard and alerts group by it): set it to this robot's.
        labels:
          robot: robot-1
