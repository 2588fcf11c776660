# legd's config for every robot node (the same as deploy/legd.textproto,
# with the robot's LiDAR and motors). Per-robot differences go in a node
# label-selected copy or a kustomize overlay.
apiVersion: v1
kind: ConfigMap
metadata:
  name: legd-config
  namespace: legd
  labels:
    app.kubernetes.io/name: legd
data:
  legd.textproto: |
    server {
      grpc_address: "0.0.0.0:50051"
      metrics_address: "0.0.0.0:9464"
      web_address: "0.0.0.0:8080"
      foxglove_address: "0.0.0.0:8765"
    }
    heartbeat { period_s: 10 }
    source { lidar_uri: "r2000://10.0.10.9?transport=tcp&scan_frequency_hz=20&samples_per_scan=3600" }
    # The device plugin's node (smarter-devices/ttyACM0, the kernel's name:
    # udev's /dev/serial/by-id links are not in the container).
    motors { uri: "roboclaw:///dev/ttyACM0?baud=115200&address=128" }
