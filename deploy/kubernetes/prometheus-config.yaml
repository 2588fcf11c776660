# Scrape config for the fleet's Prometheus: every legd pod through the
# Kubernetes API, labelled with its node (the robot), plus the shipped rules.
apiVersion: v1
kind: ConfigMap
metadata:
  name: legd-prometheus
  namespace: legd
  labels:
    app.kubernetes.io/name: legd
data:
  prometheus.yml: |
    global:
      scrape_interval: 5s
      evaluation_interval: 5s
    rule_files:
      - /etc/prometheus/rules/rules.yml
    scrape_configs:
      - job_name: legd
        kubernetes_sd_configs:
          - role: pod
            namespaces:
              names: [legd]
        relabel_configs:
          - source_labels: [__meta_kubernetes_pod_label_app_kubernetes_io_name]
            regex: legd
            action: keep
          - source_labels: [__meta_kubernetes_pod_container_port_name]
            regex: metrics
            action: keep
          - source_labels: [__meta_kubernetes_pod_node_name]
            target_label: robot
          - source_labels: [__meta_kubernetes_pod_name]
            target_label: pod
