# Robustness: the moving-person run with five times the detector's false positives
# (0.1 instead of 0.02 false boxes per frame). Shipped drone.yaml.
#   build/bin/mcdt run pipelines/robustness/false_positives_x5.yaml
fleet: false_positives_x5
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1, 2]}
      inputs:
        commands: {from: "*/controller.command", policy: queue, size: 64, feedback: true}
    - name: bus
      plugin: measurement_link
      inputs:
        in: {from: "*/b2w.measurements", policy: queue, size: 64}
    - name: score
      plugin: track_score
      inputs:
        tracks: {from: "*/tracker.track", policy: queue, size: 256}
        detections: {from: "*/detector.detections", policy: queue, size: 256}
        truth: sim.truth
robots:
  - {name: mav1, id: 1, pipeline: ../drone.yaml, overrides: {detector.false_positive_rate: 0.1}}
  - {name: mav2, id: 2, pipeline: ../drone.yaml, overrides: {detector.false_positive_rate: 0.1}}
