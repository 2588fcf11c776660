# kubectl apply -k deploy/kubernetes
#
# The bearer token for control RPCs comes from a file you make, never from
# the repository (it is git-ignored):
#   openssl rand -hex 32 > deploy/kubernetes/token && chmod 600 deploy/kubernetes/token
# Without it, kustomize stops with "token: no such file or directory".
# The secret's name gets a hash of its contents, so a new token rolls the
# pods.
#
# The RoboClaw's serial port reaches the pod through a device plugin
# (smarter-device-manager), not privileged mode: docs/operations.md,
# "Kubernetes".
#
# The fleet Prometheus also needs the shipped rules (outside this folder, so
# not generated here):
#   kubectl -n legd create configmap legd-prometheus-rules --from-file=deploy/prometheus/rules.yml
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: legd
resources:
  - namespace.yaml
  - priority-class.yaml
  - configmap.yaml
  - daemonset.yaml
  - service.yaml
  - prometheus-config.yaml
secretGenerator:
  - name: legd-token
    files:
      - token
    options:
      labels:
        app.kubernetes.io/name: legd
