# two_drones_moving_hog.yaml with annotated video: each drone's rendered frames with the
# ROI the detector looked at, HOG's boxes and scores, the fused track's 3-sigma ellipse
# and a status line, written by video_writer to video/robot1.avi and video/robot2.avi
# (MJPG, half size). 10 s; the same fleet otherwise (keep the two in sync).
#
#   build/bin/mcdt run pipelines/two_drones_moving_hog_video.yaml
fleet: two_drones_moving_hog_video
mode: deterministic
seed: 1
duration_s: 10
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
    # Every input a queue: each frame, detection, track and pose is taken once.
    - name: video
      plugin: video_writer
      params: {path: video, format: avi, fps: 10, scale: 0.5}
      inputs:
        image: {from: "*/camera.image", policy: queue, size: 64}
        detections: {from: "*/detector.detections", policy: queue, size: 64}
        track: {from: "*/tracker.track", policy: queue, size: 256}
        pose: {from: sim.pose, policy: queue, size: 256}
        camera: {from: "*/camera.camera_out", policy: queue, size: 8}
        bias: {from: "*/bias.bias", policy: queue, size: 64}
robots:
  - {name: mav1, id: 1, pipeline: drone_hog.yaml}
  - {name: mav2, id: 2, pipeline: drone_hog.yaml}
