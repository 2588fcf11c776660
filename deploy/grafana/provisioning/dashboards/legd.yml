# Grafana dashboard provisioning: everything in /var/lib/grafana/dashboards
# (deploy/grafana/dashboards mounted there by deploy/docker-compose.yml).
apiVersion: 1
providers:
  - name: legd
    folder: legd
    type: file
    disableDeletion: true
    allowUiUpdates: false
    options:
      path: /var/lib/grafana/dashboards
