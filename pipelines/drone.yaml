# One drone's pipeline: Algorithm 1 of the paper (Price et al. 2018), in simulation.
#
#   view ──> detector ──> b2w ──> tracker ──> roi ──(feedback)──> detector
#                          ^  \        ^   \
#               bias ──(fb)┘   └─> bus  rx  └──> controller ──> world
#
# It is instantiated once per robot by a fleet file (two_drones_*.yaml); `world/...`
# names the fleet's shared nodes, and `accept: own | others` picks packets by robot id.
pipeline: drone
nodes:
  # Step 1: the detector looks at the ROI chosen last step; busy 257 ms (3.89 Hz), so
  # frames arriving meanwhile are skipped and counted.
  - name: detector
    plugin: sim_ssd
    service_time_ms: 257
    inputs:
      view: {from: world/sim.view, accept: own}
      roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}

  # Step 1b: boxes -> world measurements with covariance, self-pose bias removed.
  - name: b2w
    plugin: box_to_world
    inputs:
      detections: detector.detections
      # every pose enters a short history: a frame is projected with the pose at its
      # capture time, 257 ms before its detections are published
      pose: {from: world/sim.pose, accept: own, policy: queue, size: 64}
      camera: {from: world/sim.camera, accept: own}
      bias: {from: bias.bias, feedback: true}

  # Steps 2-3: the other robots' measurements, through this robot's own link.
  - name: rx
    plugin: measurement_link
    params: {latency_ms: 20, jitter_ms: 10, loss: 0.0}
    inputs:
      in: {from: world/bus.out, policy: queue, size: 64, accept: others}

  # Steps 4-7: EKF with the exponentially decelerating model, all measurements fused in
  # capture-time order (late ones re-filtered). A new track is tentative (it steers the
  # ROI, nothing else) until 3 of its first 5 frames hit with its feet on the ground; a
  # confirmed track without an update for 2 s is lost (plugins/tracker/ekf_decel/README.md).
  - name: tracker
    plugin: ekf_decel
    # covariances evaluated at the predicted depth: no bias toward the cameras
    params: {depth_rescale: true}
    inputs:
      measurements: {from: [b2w.measurements, rx.out], policy: queue, size: 64}

  # Steps 8-9: the next ROI from the prediction (a tentative or confirmed track). With no
  # track: one window of the camera's ground footprint per detector run, sized so a
  # person of the prior height fills 37.5 % of it, from the image centre outward (where
  # the formation points the camera; 50 seeds at 14 m / 12 m: median 1.3 s to the first
  # confirmed track, 8.2 s nearest-ground-first, docs/results.md) or, after a loss, from
  # the last estimate outward. A teammate's detections start a tentative track here too,
  # so this drone looks where its teammate sees the person.
  - name: roi
    plugin: active_roi
    # k = 3 (paper Eqs. 1-2), and no taller than 3.33 x the predicted person: below 30 %
    # of the ROI the detector's chance falls (paper Sec. III-D, "an upper boundary for
    # desired ROI size").
    params: {k_sigma: 3.0, max_height_factor: 3.33, search: footprint, search_start: image_centre}
    inputs:
      track: tracker.track
      # the search moves to its next window once the detector has looked at this one
      detections: detector.detections
      pose: {from: world/sim.pose, accept: own}
      camera: {from: world/sim.camera, accept: own}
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
