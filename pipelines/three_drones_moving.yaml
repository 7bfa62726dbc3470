# The moving-person experiment with three drones (120 deg apart), D_per = 8 m,
# H_mav = 8 m, a person walking the outline of a north-aligned 3 m square, 120 s.
#
#   build/bin/mcdt run pipelines/three_drones_moving.yaml
fleet: three_drones_moving
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1, 2, 3], start_spacing_deg: 120}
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
  - {name: mav3, id: 3, pipeline: drone.yaml}
