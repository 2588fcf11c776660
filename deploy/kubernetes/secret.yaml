# The bearer token for control RPCs (replace before applying:
#   kubectl -n legd create secret generic legd-token --from-file=token=./token).
# Mounted read-only with mode 0440 and legd's group (fsGroup).
apiVersion: v1
kind: Secret
metadata:
  name: legd-token
  namespace: legd
  labels:
    app.kubernetes.io/name: legd
type: Opaque
stringData:
  token: "REPLACE-WITH-openssl-rand-hex-32"
