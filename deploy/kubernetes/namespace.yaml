apiVersion: v1
kind: Namespace
metadata:
  name: legd
  labels:
    app.kubernetes.io/part-of: legd
