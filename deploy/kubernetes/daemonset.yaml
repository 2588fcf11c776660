# One legd per robot node (nodes labelled legd.io/robot=true), on the host
# network (the R2000 streams UDP to the host and lives on the robot's LAN).
# Non-root, read-only root file system, no capabilities, not privileged: the
# RoboClaw's serial port is handed in by a device plugin
# (smarter-device-manager, resource smarter-devices/ttyACM0), which puts the
# device node in the container and allows it in its cgroup; a hostPath
# device alone would be refused on open without privileged mode.
# No CPU limit: CFS throttling would stall the 100 Hz motion loop for the
# rest of a 100 ms quota period; the request and the priority class give it
# its share instead.
apiVersion: apps/v1
kind: DaemonSet
metadata:
  name: legd
  namespace: legd
  labels:
    app.kubernetes.io/name: legd
spec:
  selector:
    matchLabels:
      app.kubernetes.io/name: legd
  updateStrategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: legd
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
    spec:
      nodeSelector:
        legd.io/robot: "true"
      hostNetwork: true
      dnsPolicy: ClusterFirstWithHostNet
      terminationGracePeriodSeconds: 10
      priorityClassName: legd-robot-critical
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        supplementalGroups: [20]  # dialout: the serial port's group
        fsGroup: 10001            # the token secret is readable by legd's group
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: legd
          image: legd:0.1.0
          imagePullPolicy: IfNotPresent
          args:
            - --config=/etc/legd/legd.textproto
            - --auth_token_file=/var/run/legd/token
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
            - name: web
              containerPort: 8080
              protocol: TCP
            - name: foxglove
              containerPort: 8765
              protocol: TCP
          readinessProbe:
            exec:
              command: ["/usr/local/bin/legctl", "--address=127.0.0.1:50051", "--timeout_seconds=2", "health"]
            periodSeconds: 5
            timeoutSeconds: 3
          livenessProbe:
            exec:
              command: ["/usr/local/bin/legctl", "--address=127.0.0.1:50051", "--timeout_seconds=2", "health"]
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          resources:
            requests:
              cpu: 500m
              memory: 128Mi
              smarter-devices/ttyACM0: 1
            limits:
              memory: 512Mi
              smarter-devices/ttyACM0: 1
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/legd
              readOnly: true
            - name: token
              mountPath: /var/run/legd
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: legd-config
        - name: token
          secret:
            secretName: legd-token
            defaultMode: 0440  # legd refuses a token others can read
        - name: tmp
          emptyDir:
            medium: Memory
            sizeLimit: 16Mi
