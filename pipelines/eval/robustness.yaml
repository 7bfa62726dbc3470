# Robustness (issue 12): find the person, never lock onto a ghost, lose and re-acquire.
# Closed loop, the shipped drone.yaml with fleet changes only, 50 seeds x 120 s each.
#   build/bin/mcdt eval pipelines/eval/robustness.yaml --out robustness-out
# Targets: no lost robot-run (NND < 20 %, RMS 3D > 5 m, or never confirmed); median
# time to the first confirmed track <= 3 s at 14 m / 12 m; re-acquired within 2 s after
# the occlusion; no confirmed false track in the nominal scenario.
evaluation: robustness
duration_s: 120
seeds: 50
first_seed: 1
scenarios:
  - {name: nominal, fleet: ../two_drones_moving.yaml, reference: square, square_side: 3.0}
  - {name: start at 14 m / 12 m, fleet: ../robustness/far_start.yaml, reference: square, square_side: 3.0}
  - {name: one drone live, fleet: ../robustness/one_drone.yaml, reference: square, square_side: 3.0, evaluate: [mav1]}
  - {name: false positives x5, fleet: ../robustness/false_positives_x5.yaml, reference: square, square_side: 3.0}
  - {name: occluded 40-45 s, fleet: ../robustness/occluded.yaml, reference: square, square_side: 3.0, reacquire_after_s: 45.0}
datasets:
  - {name: Online, evaluate: [mav1, mav2]}
  # the same, the search starting at the nearest ground instead of the image centre
  - {name: search from nearest, overlay: ../robustness/search_from_nearest.yaml, evaluate: [mav1, mav2]}
