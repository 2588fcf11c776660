# legd with Prometheus and Grafana on one robot.
#   docker compose -f deploy/docker-compose.yml up --build
# Grafana: http://localhost:3000 (dashboard "legd"); Prometheus :9090;
# legd gRPC :50051, metrics :9464.
#
# Host networking: the R2000 sends UDP scan data to the host's address and
# is reached on the robot's own LAN, which a bridge network would hide; it
# also keeps the scan path free of NAT. On a robot set, e.g.:
#   LEGD_MOTOR_DEVICE=/dev/serial/by-id/usb-03eb_USB_Roboclaw_2x30A-if00 docker compose -f deploy/docker-compose.yml up
# and in legd.textproto: lidar_uri "r2000://10.0.10.9?..." and
# motors { uri: "roboclaw:///dev/roboclaw?baud=115200&address=128" }.
services:
  legd:
    build:
      context: ..
      dockerfile: Dockerfile
    image: legd:0.1.0
    restart: unless-stopped
    network_mode: host
    volumes:
      - ./legd.textproto:/etc/legd/legd.textproto:ro
    # The RoboClaw's serial port (by default /dev/null, so the simulated
    # robot runs on a machine without one); group_add gives the image's user
    # the dialout group that owns serial ports.
    devices:
      - "${LEGD_MOTOR_DEVICE:-/dev/null}:/dev/roboclaw"
    group_add:
      - dialout
    read_only: true
    tmpfs:
      - /tmp
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    stop_grace_period: 5s

  prometheus:
    image: prom/prometheus:v2.42.0
    restart: unless-stopped
    network_mode: host
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
      - --storage.tsdb.retention.time=15d
      - --web.listen-address=127.0.0.1:9090
    volumes:
      - ./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro
      - ./prometheus/rules.yml:/etc/prometheus/rules.yml:ro
      - prometheus-data:/prometheus
    depends_on:
      - legd

  grafana:
    image: grafana/grafana:9.5.2
    restart: unless-stopped
    network_mode: host
    environment:
      GF_SERVER_HTTP_ADDR: 127.0.0.1
      GF_SERVER_HTTP_PORT: "3000"
      GF_AUTH_ANONYMOUS_ENABLED: "true"
      GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer
      GF_ANALYTICS_REPORTING_ENABLED: "false"
      GF_ANALYTICS_CHECK_FOR_UPDATES: "false"
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
      - grafana-data:/var/lib/grafana
    depends_on:
      - prometheus

volumes:
  prometheus-data:
  grafana-data:
