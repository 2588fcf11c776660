# promtool test rules: the shipped alerts fire when they should and not
# otherwise (run by tests/deploy/deploy_test.py).
rule_files:
  - ../../deploy/prometheus/rules.yml

evaluation_interval: 5s

tests:
  - interval: 5s
    input_series:
      - series: 'legd_lidar_connected{instance="10.0.0.1:9464",robot="robot1"}'
        values: '1 1 0 0 0 0 0'
      - series: 'legd_lidar_connected{instance="10.0.0.2:9464",robot="robot2"}'
        values: '1 1 1 1 1 1 1'
      - series: 'legd_lock_state{instance="10.0.0.1:9464",robot="robot1",state="locked"}'
        values: '1 1 0 0 0 0 0'
      - series: 'legd_lock_state{instance="10.0.0.1:9464",robot="robot1",state="lost"}'
        values: '0 0 0 1 1 1 1'
      - series: 'legd_lock_state{instance="10.0.0.2:9464",robot="robot2",state="lost"}'
        values: '0 0 0 0 0 0 0'
      - series: 'legd_mot_ground_truth_total{instance="10.0.0.1:9464",robot="robot1"}'
        values: '0+100x6'
      - series: 'legd_mot_misses_total{instance="10.0.0.1:9464",robot="robot1"}'
        values: '0+10x6'
      - series: 'legd_mot_false_positives_total{instance="10.0.0.1:9464",robot="robot1"}'
        values: '0+5x6'
      - series: 'legd_mot_id_switches_total{instance="10.0.0.1:9464",robot="robot1"}'
        values: '0+1x6'
      # robot1's daemon stops answering after 10 s; robot2's keeps going.
      - series: 'up{job="legd",instance="10.0.0.1:9464",robot="robot1"}'
        values: '1 1 1 0 0 0 0 0 0 0 0 0 0 0'
      - series: 'up{job="legd",instance="10.0.0.2:9464",robot="robot2"}'
        values: '1 1 1 1 1 1 1 1 1 1 1 1 1 1'
      # robot2's motors fault from 15 s on.
      - series: 'legd_motor_fault{instance="10.0.0.2:9464",robot="robot2"}'
        values: '0 0 0 1 1 1 1'
      - series: 'legd_motor_fault{instance="10.0.0.1:9464",robot="robot1"}'
        values: '0 0 0 0 0 0 0'
      # robot2's recording component fails at 5 s; its source runs.
      - series: 'legd_component_state{instance="10.0.0.2:9464",robot="robot2",component="recording",state="failed"}'
        values: '0 1 1 1 1 1 1 1 1 1 1 1 1'
      - series: 'legd_component_state{instance="10.0.0.2:9464",robot="robot2",component="source",state="failed"}'
        values: '0 0 0 0 0 0 0 0 0 0 0 0 0'
    alert_rule_test:
      - eval_time: 30s
        alertname: LegdLidarDisconnected
        exp_alerts:
          - exp_labels:
              severity: critical
              instance: 10.0.0.1:9464
              robot: robot1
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
              instance: 10.0.0.1:9464
              robot: robot1
              state: lost
            exp_annotations:
              summary: "legd on robot1 lost its target"
              description: "The lock is LOST; the robot has stopped and waits for LockTarget."
      - eval_time: 35s
        alertname: LegdDown
        exp_alerts: []
      - eval_time: 45s
        alertname: LegdDown
        exp_alerts:
          - exp_labels:
              severity: critical
              job: legd
              instance: 10.0.0.1:9464
              robot: robot1
            exp_annotations:
              summary: "legd on robot1 (10.0.0.1:9464) is down"
              description: "Prometheus has not scraped legd for 30 s: the daemon is stopped, hung or unreachable."
      - eval_time: 15s
        alertname: LegdMotorFault
        exp_alerts: []
      - eval_time: 25s
        alertname: LegdMotorFault
        exp_alerts:
          - exp_labels:
              severity: critical
              instance: 10.0.0.2:9464
              robot: robot2
            exp_annotations:
              summary: "legd on robot2: motor fault"
              description: "Motor commands or reads fail; the wheels are held at zero until the motors answer again for 0.5 s."
      - eval_time: 30s
        alertname: LegdComponentFailed
        exp_alerts: []
      - eval_time: 40s
        alertname: LegdComponentFailed
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: 10.0.0.2:9464
              robot: robot2
              component: recording
              state: failed
            exp_annotations:
              summary: "legd on robot2: recording failed"
              description: "legctl status shows the reason (docs/troubleshooting.md)."
    promql_expr_test:
      - expr: legd:mota:since_start
        eval_time: 30s
        exp_samples:
          - labels: 'legd:mota:since_start{instance="10.0.0.1:9464",robot="robot1"}'
            value: 0.84

  - interval: 5s
    input_series:
      # Nothing named legd is scraped.
      - series: 'up{job="other",instance="x:1"}'
        values: '1x30'
    alert_rule_test:
      - eval_time: 30s
        alertname: LegdTargetsMissing
        exp_alerts: []
      - eval_time: 90s
        alertname: LegdTargetsMissing
        exp_alerts:
          - exp_labels:
              severity: critical
              job: legd
            exp_annotations:
              summary: "Prometheus scrapes no legd"
              description: "No up{job=\"legd\"} series for 1 minute: no legd pod exists or none is discovered."
      - eval_time: 90s
        alertname: LegdDown
        exp_alerts: []

  - interval: 1s
    input_series:
      # 20 scans per second, every scan 0.2 s end to end: above the 50 ms period.
      - series: 'legd_scans_total{instance="slow",robot="slow"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",robot="slow",le="0.1"}'
        values: '0x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",robot="slow",le="0.25"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="slow",robot="slow",le="+Inf"}'
        values: '0+20x400'
      # A fast one: 1 ms.
      - series: 'legd_scans_total{instance="fast",robot="fast"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="fast",robot="fast",le="0.001"}'
        values: '0+20x400'
      - series: 'legd_end_to_end_latency_seconds_bucket{instance="fast",robot="fast",le="+Inf"}'
        values: '0+20x400'
      - series: 'legd_stream_frames_dropped_total{instance="fast",robot="fast",rpc="StreamScans"}'
        values: '0+15x400'
    alert_rule_test:
      - eval_time: 6m
        alertname: LegdLatencyAboveScanPeriod
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: slow
              robot: slow
            exp_annotations:
              summary: "legd on slow: p99 latency above the scan period"
              description: "The p99 from scan completion to the frames handed to subscribers exceeds one scan period: scans queue up and setpoints go stale."
      - eval_time: 6m
        alertname: LegdStreamDrops
        exp_alerts:
          - exp_labels:
              severity: warning
              instance: fast
              robot: fast
              rpc: StreamScans
            exp_annotations:
              summary: "StreamScans subscribers of legd on fast drop frames"
              description: "More than one frame per second dropped for 5 minutes: a client reads slower than legd publishes; it should set max_rate_hz (docs/api.md)."
