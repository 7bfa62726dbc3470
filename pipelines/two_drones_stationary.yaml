# The paper's stationary-person experiment in simulation: two drones, D_per = 8 m,
# H_mav = 8 m, a person standing still, 120 s.
#
#   build/bin/mcdt run pipelines/two_drones_stationary.yaml
fleet: two_drones_stationary
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: stationary, robot_ids: [1, 2]}
      inputs:
        commands: {from: "*/controller.command", policy: queue, size: 64, feedback: true}
    # Every robot's measurements meet here; each robot's `rx` link takes the others'.
    - name: bus
      plugin: measurement_link
      inputs:
        in: {from: "*/b2w.measurements", policy: queue, size: 64}
    # Says how well each robot tracked, at the end of the run.
    - name: score
      plugin: track_score
      inputs:
        tracks: {from: "*/tracker.track", policy: queue, size: 256}
        detections: {from: "*/detector.detections", policy: queue, size: 256}
        truth: sim.truth
robots:
  - {name: mav1, id: 1, pipeline: drone.yaml}
  - {name: mav2, id: 2, pipeline: drone.yaml}
