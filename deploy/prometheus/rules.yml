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
        expr: histogram_quantile(0.5, sum by (instance, stage, le) (rate(legd_stage_latency_seconds_bucket[1m])))
      - record: legd:stage_latency_seconds:p99
        expr: histogram_quantile(0.99, sum by (instance, stage, le) (rate(legd_stage_latency_seconds_bucket[1m])))
      - record: legd:end_to_end_latency_seconds:p99
        expr: histogram_quantile(0.99, sum by (instance, le) (rate(legd_end_to_end_latency_seconds_bucket[1m])))
      - record: legd:stream_frames_dropped:rate1m
        expr: sum by (instance, rpc) (rate(legd_stream_frames_dropped_total[1m]))

  - name: legd-alerts
    rules:
      - alert: LegdLidarDisconnected
        # The live R2000 (or the simulation's emulated one) is not streaming.
        expr: legd_lidar_connected == 0
        for: 10s
        labels:
          severity: critical
        annotations:
          summary: "legd on {{ $labels.instance }} gets no scans from its LiDAR"
          description: "legd_lidar_connected has been 0 for 10 s: cable, power or network. The wheels are stopped (stale scans)."
      - alert: LegdStreamDrops
        # A subscriber cannot keep up (it misses frames; the others do not).
        expr: sum by (instance, rpc) (rate(legd_stream_frames_dropped_total[5m])) > 1
        for: 5m
        labels:
          severity: warning
        annotations:
          summary: "{{ $labels.rpc }} subscribers of {{ $labels.instance }} drop frames"
          description: "More than one frame per second dropped for 5 minutes: a client reads slower than legd publishes; it should set max_rate_hz (docs/api.md)."
      - alert: LegdLatencyAboveScanPeriod
        # Processing a scan takes longer than the time between scans.
        expr: >
          histogram_quantile(0.99, sum by (instance, le) (rate(legd_end_to_end_latency_seconds_bucket[5m])))
          > on (instance) (1 / rate(legd_scans_total[5m]))
        for: 2m
        labels:
          severity: warning
        annotations:
          summary: "legd on {{ $labels.instance }}: p99 latency above the scan period"
          description: "The p99 from scan completion to the frames handed to subscribers exceeds one scan period: scans queue up and setpoints go stale."
      - alert: LegdTargetLost
        # The followed person was occluded longer than the timeout.
        expr: legd_lock_state == 3
        for: 5s
        labels:
          severity: warning
        annotations:
          summary: "legd on {{ $labels.instance }} lost its target"
          description: "The lock is LOST; the robot has stopped and waits for LockTarget."
