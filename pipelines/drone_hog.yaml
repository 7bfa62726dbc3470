# One drone's pipeline on rendered pixels: drone.yaml with the simulated SSD replaced by
# a rendered camera (sim_camera: ground, sky, a vtest.avi pedestrian at the true person's
# place) and OpenCV's HOG people detector (hog_people) on the active ROI.
#
#   camera (sim_camera) ──> detector (hog_people) ──> b2w ──> tracker ──> roi ──(fb)──> detector
#
# Used by two_drones_moving_hog.yaml. Notes:
#   - input_height 640 (not hog_people's default 256): the track starts from whole-frame
#     searches, and with 256 px the whole 2040x1086 frame keeps only persons taller than
#     38 % of it (~410 px, nearer than ~6 m): the fleet never initialises (measured: NND
#     4-14 %, RMS 4-7 m). With 640 px persons from 15 % of the frame height (~163 px,
#     about 8 m with this camera) are found on the whole frame, and the active ROI keeps
#     the person at 32-42 % of its height = 205-270 px.
#   - service_time_ms 220: HOG's measured CPU cost per frame at input height 640 on the
#     active ROI (whole frame: ~300 ms; docs/results-vision.md), fixed so deterministic
#     runs are reproducible; in realtime mode (`--mode realtime`) delete it to leave the
#     node's real cost.
#   - the camera renders at 10 Hz per robot (max_rate_hz; a 2040x1086 frame costs
#     ~50-100 ms on 2 cores), the world still ticks at 40 Hz.
#   - box_to_world's edge noise is HOG's own, measured at input height 640 on rendered
#     frames (build/bin/mcdt_detector_noise --frames 1000 --input-height 640 --rel-min 0.2,
#     two-term fit): person-relative, sd 3.4 / 2.6 % of the box height (top / bottom) and
#     6 % of its width, not the paper's SSD300 ROI-relative Table I (docs/results-vision.md).
#   - the camera info b2w and roi use is the one the frames were rendered with
#     (camera.camera_out), so `scale` on the camera stays consistent.
#   - from b2w on this is drone.yaml (as of commit a67a5eb); keep the two in sync.
pipeline: drone_hog
nodes:
  # Step 0: the rendered camera frame of this robot.
  - name: camera
    plugin: sim_camera
    params: {seed: 1, sprite: auto, max_rate_hz: 10}
    inputs:
      view: {from: world/sim.view, accept: own}
      camera: {from: world/sim.camera, accept: own}

  # Step 1: HOG looks at the ROI chosen last step.
  - name: detector
    plugin: hog_people
    service_time_ms: 220
    params: {input_height: 640}
    inputs:
      image: camera.image
      roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}

  # Step 1b: boxes -> world measurements with covariance, self-pose bias removed.
  - name: b2w
    plugin: box_to_world
    params: {edge_rel_var_top: 0.00017, edge_rel_var_bottom: 0.0, edge_rel_var_left: 0.0, edge_rel_var_right: 0.00001,
             edge_box_rel_var_top: 0.00119, edge_box_rel_var_bottom: 0.00068,
             edge_box_rel_var_left: 0.00392, edge_box_rel_var_right: 0.00365}
    inputs:
      detections: detector.detections
      # every pose enters a short history: a frame is projected with the pose at its
      # capture time, 257 ms before its detections are published
      pose: {from: world/sim.pose, accept: own, policy: queue, size: 64}
      camera: camera.camera_out
      bias: {from: bias.bias, feedback: true}

  # Steps 2-3: the other robots' measurements, through this robot's own link.
  - name: rx
    plugin: measurement_link
    params: {latency_ms: 20, jitter_ms: 10, loss: 0.0}
    inputs:
      in: {from: world/bus.out, policy: queue, size: 64, accept: others}

  # Steps 4-7: EKF with the exponentially decelerating model, all measurements fused in
  # capture-time order (late ones re-filtered).
  - name: tracker
    plugin: ekf_decel
    # covariances evaluated at the predicted depth: no bias toward the cameras
    params: {depth_rescale: true}
    inputs:
      measurements: {from: [b2w.measurements, rx.out], policy: queue, size: 64}

  # Steps 8-9: the next ROI from the prediction.
  - name: roi
    plugin: active_roi
    # k = 3 (paper Eqs. 1-2), and no taller than 3.33 x the predicted person: below 30 %
    # of the ROI the detector's chance falls (paper Sec. III-D, "an upper boundary for
    # desired ROI size").
    params: {k_sigma: 3.0, max_height_factor: 3.33}
    inputs:
      track: tracker.track
      pose: {from: world/sim.pose, accept: own}
      camera: camera.camera_out
      # the track lives in the bias-corrected frame: project it with the corrected pose
      bias: {from: bias.bias, feedback: true}

  # Step 10: self-pose bias from own measurements against the fused estimate (the
  # paper's and the reference's choice). spbc can instead take a `reference` track built
  # from the other robots' measurements only (statistically cleaner), but under the
  # paper's detector noise that single-view reference is worse in the closed loop: over
  # 6 seeds the moving-person truth MSE was 4.9 m^2 with it and 2.5 m^2 without
  # (plugins/bias/spbc/README.md).
  - name: bias
    plugin: spbc
    inputs:
      measurements: b2w.measurements
      track: {from: tracker.track, feedback: true}

  # Formation: distance, altitude, heading; teammate avoidance.
  - name: controller
    plugin: formation
    params: {distance: 8.0, altitude: 8.0}
    inputs:
      track: tracker.track
      pose: {from: world/sim.pose, accept: own}
      teammates: {from: world/sim.pose, accept: others}
