# Robustness: the moving-person run with the person hidden from both drones for 5 s from
# t = 40 s (loss, then re-acquisition). Shipped drone.yaml.
#   build/bin/mcdt run pipelines/robustness/occluded.yaml
fleet: occluded
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1, 2], occlusions: [40.0, 45.0, 0]}
      inputs:
        commands: {from: "*/controller.command", policy: queue, size: 64, feedback: true}
    - name: bus
      plugin: measurement_link
      inputs:
        in: {from: "*/b2w.measurements", policy: queue, size: 64}
    - name: score
      plugin: track_score
      params: {reacquire_after_s: 45.0}
      inputs:
        tracks: {from: "*/tracker.track", policy: queue, size: 256}
        detections: {from: "*/detector.detections", policy: queue, size: 256}
        truth: sim.truth
robots:
  - {name: mav1, id: 1, pipeline: ../drone.yaml}
  - {name: mav2, id: 2, pipeline: ../drone.yaml}
