# legd drives the wheels at 100 Hz: on a busy node it is the last pod to be
# preempted or evicted, ahead of ordinary workloads but not of the node's
# own system pods (system-node-critical is 2000001000).
apiVersion: scheduling.k8s.io/v1
kind: PriorityClass
metadata:
  name: legd-robot-critical
  labels:
    app.kubernetes.io/name: legd
value: 1000000
globalDefault: false
preemptionPolicy: PreemptLowerPriority
description: "legd, the robot's perception and motion daemon"
