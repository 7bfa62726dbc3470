# Robustness: the moving-person run with the formation at 14 m distance and 12 m altitude
# from the start (the person 10 % of the frame height: the whole frame finds it ~1.5 % of
# the time). Shipped drone.yaml; the controllers hold 14 m / 12 m.
#   build/bin/mcdt run pipelines/robustness/far_start.yaml
fleet: far_start
mode: deterministic
seed: 1
duration_s: 120
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1, 2], formation_distance: 14.0, formation_altitude: 12.0}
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
  - {name: mav1, id: 1, pipeline: ../drone.yaml, overrides: {controller.distance: 14.0, controller.altitude: 12.0}}
  - {name: mav2, id: 2, pipeline: ../drone.yaml, overrides: {controller.distance: 14.0, controller.altitude: 12.0}}
