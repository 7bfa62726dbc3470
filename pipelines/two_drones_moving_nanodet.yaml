# two_drones_moving.yaml on rendered pixels with a trained CNN: each drone renders its
# camera (sim_camera) and runs NanoDet-m (drone_nanodet.yaml) instead of the simulated SSD.
# Needs the model (scripts/fetch_nanodet.sh, run by scripts/build.sh).
# 30 s (rendering costs ~1-2 s of wall time per simulated second on 2 cores).
#
#   build/bin/mcdt run pipelines/two_drones_moving_nanodet.yaml
#   build/bin/mcdt run pipelines/two_drones_moving_nanodet.yaml --overlay pipelines/ablations/no_asroi.yaml
fleet: two_drones_moving_nanodet
mode: deterministic
seed: 1
duration_s: 30
world:
  nodes:
    - name: sim
      plugin: sim_world
      tick_hz: 40
      params: {scenario: square, robot_ids: [1, 2]}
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
  - {name: mav1, id: 1, pipeline: drone_nanodet.yaml}
  - {name: mav2, id: 2, pipeline: drone_nanodet.yaml}
