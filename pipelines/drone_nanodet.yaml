# One drone's pipeline on rendered pixels with a trained CNN: drone_hog.yaml with
# hog_people replaced by NanoDet-m (opencv_dnn, COCO, 416x416; fetched and converted at
# set-up by scripts/fetch_nanodet.sh into the model cache) on the active ROI.
#
#   camera (sim_camera) ──> detector (opencv_dnn: NanoDet) ──> b2w ──> tracker ──> roi ──(fb)──> detector
#
# Used by two_drones_moving_nanodet.yaml. Notes:
#   - the ROI is stretched to 416 x 416 (as NanoDet is evaluated), BGR normalised with
#     NanoDet's mean / std; person = COCO class 0; score >= 0.3 as the paper's SSD.
#   - service_time_ms 130: NanoDet's measured CPU cost per call here (one thread,
#     100-132 ms; docs/results-vision.md), fixed so deterministic runs are reproducible;
#     in realtime mode delete it to leave the node's real cost.
#   - box_to_world's edge noise is NanoDet's own, measured on rendered frames
#     (build/bin/mcdt_detector_noise --detector nanodet --frames 400, two-term fit:
#     person-relative, sd 1.3 / 1.2 % of the box height (top / bottom), 6 / 12 % of its
#     width (left / right); docs/results-vision.md).
#   - everything else is drone_hog.yaml (camera at 10 Hz, camera_out for b2w / roi).
pipeline: drone_nanodet
nodes:
  # Step 0: the rendered camera frame of this robot.
  - name: camera
    plugin: sim_camera
    params: {seed: 1, sprite: auto, max_rate_hz: 10}
    inputs:
      view: {from: world/sim.view, accept: own}
      camera: {from: world/sim.camera, accept: own}

  # Step 1: NanoDet looks at the ROI chosen last step.
  - name: detector
    plugin: opencv_dnn
    service_time_ms: 130
    params:
      model: cache:nanodet_416.onnx
      decoder: nanodet
      input_width: 416
      input_height: 416
      mean: [103.53, 116.28, 123.675]
      std: [57.375, 57.12, 58.395]
      person_class_ids: [0]
      score_threshold: 0.3
    inputs:
      image: camera.image
      roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}

  # Step 1b: boxes -> world measurements with covariance, self-pose bias removed.
  - name: b2w
    plugin: box_to_world
    # NanoDet's own edge noise: mcdt_detector_noise --detector nanodet --frames 400, two-term fit
    params: {edge_rel_var_top: 0.0, edge_rel_var_bottom: 0.0, edge_rel_var_left: 0.0, edge_rel_var_right: 0.00013,
             edge_box_rel_var_top: 0.00017, edge_box_rel_var_bottom: 0.00015,
             edge_box_rel_var_left: 0.00390, edge_box_rel_var_right: 0.01552}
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
