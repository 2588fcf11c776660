# promtool test rules: the shipped alerts fire when they should and not
# otherwise (run by tests/deploy/deploy_test.py).
rule_files:
  - ../../deploy/prometheus/rules.yml

evaluation_interval: 5s

tests:
  - interval: 5s
    input_series:
      - series: 'legd_lidar_connected{instance="robot1"}'
        values: '1 1 0 0 0 0 0'
      - series: 'legd_lidar_connected{instance="robot2"}'
        values: '1 1 1 1 1 1 1'
      - series: 'legd_lock_state{instance="robot1"}'
        values: '1 1 2 3 3 3 3'
      - series: 'legd_mot_ground_truth_total{instance="robot1"}'
        values: '0+100x6'
      - series: 'legd_mot_misses_total{instance="robot1"}'
        values: '0+10x6'
      - series: 'legd_mot_false_positives_total{instance="robot1"}'
        values: '0+5x6'
      - series: 'legd_mot_id_switches_total{instance="robot1"}'
        values: '0+1x6'
    alert_rule_test:
      - eval_time: 30s
        alertname: LegdLidarDisconnected
        exp_alerts:
          - exp_labels:
              severity: critical
              instance: robot1
            exp_annotations:
              summary: "legd on robot1 gets no scans from its LiDAR"
              description: "legd_lidar_connected has been 0 for 10 s: cable, power or network. The wheels are stopped (stale scans)."
      - eval_time: 10s
        alertname: LegdLidarDisconnected
        exp_alerts: []
      - eval_time: 30s
        alertname: LegdTargetLost
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: robot1
            exp_annotations:
              summary: "legd on robot1 lost its target"
              description: "The lock is LOST; the robot has stopped and waits for LockTarget."
    promql_expr_test:
      - expr: legd:mota:since_start
        eval_time: 30s
        exp_samples:
          - labels: 'legd:mota:since_start{instance="robot1"}'
            value: 0.84

  - interval: 1s
    input_series:
      # 20 scans per second, every scan 0.2 s end to end: above the 50 ms period.
      - series: 'legd_scans_total{instance="slow"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",le="0.1"}'
        values: '0x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",le="0.25"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",le="+Inf"}'
        values: '0+20x400'
      # A fast one: 1 ms.
      - series: 'legd_scans_total{instance="fast"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="fast",le="0.001"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="fast",le="+Inf"}'
        values: '0+20x400'
      - series: 'legd_stream_frames_dropped_total{instance="fast",rpc="StreamScans"}'
        values: '0+15x400'
    alert_rule_test:
      - eval_time: 6m
        alertname: LegdLatencyAboveScanPeriod
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: slow
            exp_annotations:
              summary: "legd on slow: p99 latency above the scan period"
              description: "The p99 from scan completion to the frames handed to subscribers exceeds one scan period: scans queue up and setpoints go stale."
      - eval_time: 6m
        alertname: LegdStreamDrops
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: fast
              rpc: StreamScans
            exp_annotations:
              summary: "StreamScans subscribers of fast drop frames"
              description: "More than one frame per second dropped for 5 minutes: a client reads slower than legd publishes; it should set max_rate_hz (docs/api.md)."
