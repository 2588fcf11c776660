# Recording and alerting rules for legd (docs/operations.md, Metrics).
# Checked by `promtool check rules` and unit-tested by
# tests/deploy/prometheus_rules_test.yml (`promtool test rules`).
groups:
  - name: legd-recording
    rules:
      # CLEAR MOT since the daemon started (equal to legd-eval on the same
      # frames) and over the last minute, when the source has ground truth.
      - record: legd:mota:since_start
        expr: >
          1 - (legd_mot_misses_total + legd_mot_false_positives_total + legd_mot_id_switches_total)
          / legd_mot_ground_truth_total
      - record: legd:motp_meters:since_start
        expr: legd_mot_match_distance_meters_total / legd_mot_matches_total
      - record: legd:mota:rate1m
        expr: >
          1 - (rate(legd_mot_misses_total[1m]) + rate(legd_mot_false_positives_total[1m])
               + rate(legd_mot_id_switches_total[1m]))
          / rate(legd_mot_ground_truth_total[1m])
      - record: legd:motp_meters:rate1m
        expr: rate(legd_mot_match_distance_meters_total[1m]) / rate(legd_mot_matches_total[1m])
      - record: legd:scan_rate_hertz:rate1m
        expr: rate(legd_scans_total[1m])
      - record: legd:stage_latency_seconds:p50
        expr: histogram_quantile(0.5, sum by (instance, robot, stage, le) (rate(legd_stage_latency_seconds_bucket[1m])))
      - record: legd:stage_latency_seconds:p99
        expr: histogram_quantile(0.99, sum by (instance, robot, stage, le) (rate(legd_stage_latency_seconds_bucket[1m])))
      - record: legd:end_to_end_latency_seconds:p99
        expr: histogram_quantile(0.99, sum by (instance, robot, le) (rate(legd_end_to_end_latency_seconds_bucket[1m])))
      - record: legd:stream_frames_dropped:rate1m
        expr: sum by (instance, robot, rpc) (rate(legd_stream_frames_dropped_total[1m]))

  - name: legd-alerts
    rules:
      - alert: LegdDown
        # Prometheus cannot scrape legd: the daemon is not running, hung or
        # unreachable. Its motor controller stops the wheels on its own
        # serial timeout (docs/robot-setup.md).
        expr: up{job="legd"} == 0
        for: 30s
        labels:
          severity: critical
        annotations:
          summary: "legd on {{ $labels.robot }} ({{ $labels.instance }}) is down"
          description: "Prometheus has not scraped legd for 30 s: the daemon is stopped, hung or unreachable."
      - alert: LegdTargetsMissing
        # No legd is scraped at all: every pod gone (Kubernetes discovery then
        # drops the `up` series LegdDown watches) or the scrape config broken.
        expr: absent(up{job="legd"})
        for: 1m
        labels:
          severity: critical
        annotations:
          summary: "Prometheus scrapes no legd"
          description: "No up{job=\"legd\"} series for 1 minute: no legd pod exists or none is discovered."
      - alert: LegdMotorFault
        # Motor commands or reads fail: the wheels are held at zero.
        expr: legd_motor_fault == 1
        for: 5s
        labels:
          severity: critical
        annotations:
          summary: "legd on {{ $labels.robot }}: motor fault"
          description: "Motor commands or reads fail; the wheels are held at zero until the motors answer again for 0.5 s."
      - alert: LegdComponentFailed
        # A part of the daemon has failed (a port it could not bind, a
        # source it cannot open).
        expr: legd_component_state{state="failed"} == 1
        for: 30s
        labels:
          severity: warning
        annotations:
          summary: "legd on {{ $labels.robot }}: {{ $labels.component }} failed"
          description: "legctl status shows the reason (docs/troubleshooting.md)."
      - alert: LegdLidarDisconnected
        # The live R2000 (or the simulation's emulated one) is not streaming.
        expr: legd_lidar_connected == 0
        for: 10s
        labels:
          severity: critical
        annotations:
          summary: "legd on {{ $labels.robot }} gets no scans from its LiDAR"
          description: "legd_lidar_connected has been 0 for 10 s: cable, power or network. The wheels are stopped (stale scans)."
      - alert: LegdStreamDrops
        # A subscriber cannot keep up (it misses frames; the others do not).
        expr: sum by (instance, robot, rpc) (rate(legd_stream_frames_dropped_total[5m])) > 1
        for: 5m
        labels:
          severity: warning
        annotations:
          summary: "{{ $labels.rpc }} subscribers of legd on {{ $labels.robot }} drop frames"
          description: "More than one frame per second dropped for 5 minutes: a client reads slower than legd publishes; it should set max_rate_hz (docs/api.md)."
      - alert: LegdLatencyAboveScanPeriod
        # Processing a scan takes longer than the time between scans.
        expr: >
          histogram_quantile(0.99, sum by (instance, robot, le) (rate(legd_end_to_end_latency_seconds_bucket[5m])))
          > on (instance, robot) (1 / rate(legd_scans_total[5m]))
        for: 2m
        labels:
          severity: warning
        annotations:
          summary: "legd on {{ $labels.robot }}: p99 latency above the scan period"
          description: "The p99 from scan completion to the frames handed to subscribers exceeds one scan period: scans queue up and setpoints go stale."
      - alert: LegdTargetLost
        # The followed person was occluded longer than the timeout.
        expr: legd_lock_state{state="lost"} == 1
        for: 5s
        labels:
          severity: warning
        annotations:
          summary: "legd on {{ $labels.robot }} lost its target"
          description: "The lock is LOST; the robot has stopped and waits for LockTarget."
