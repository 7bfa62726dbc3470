# Robustness: one drone flown live (not a replay of a two-drone flight), moving person.
# Shipped drone.yaml; nothing arrives on its link.
#   build/bin/mcdt run pipelines/robustness/one_drone.yaml
fleet: one_drone
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1]}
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
  - {name: mav1, id: 1, pipeline: ../drone.yaml}
