# kubectl apply -k deploy/kubernetes
# The fleet Prometheus also needs the shipped rules (outside this folder, so
# not generated here):
#   kubectl -n legd create configmap legd-prometheus-rules --from-file=deploy/prometheus/rules.yml
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: legd
resources:
  - namespace.yaml
  - configmap.yaml
  - secret.yaml
  - daemonset.yaml
  - service.yaml
  - prometheus-config.yaml
