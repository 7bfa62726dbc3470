# The paper's experiment matrix (Price et al. 2018, Sec. IV), in simulation.
#   build/bin/mcdt eval pipelines/eval/paper.yaml --out eval-out
evaluation: paper
duration_s: 120
seeds: 10
first_seed: 1
scenarios:
  - {name: stationary, fleet: ../two_drones_stationary.yaml, reference: mean_point}
  - {name: moving, fleet: ../two_drones_moving.yaml, reference: square, square_side: 3.0}
datasets:
  - {name: Online, evaluate: [mav1, mav2]}
  # Offline datasets, as in the paper: the estimation re-runs with one part disabled on
  # the data of the online flight (same seed: same person, biases, noise; same flight).
  - {name: No SPBC, overlay: ../ablations/no_spbc.yaml, evaluate: [mav1, mav2], replay_online_flight: true}
  - {name: No AS-ROI, overlay: ../ablations/no_asroi.yaml, evaluate: [mav1, mav2], replay_online_flight: true}
  - {name: MAV 1 only, overlay: ../ablations/mav1_only.yaml, evaluate: [mav1], replay_online_flight: true}
  - {name: MAV 2 only, overlay: ../ablations/mav2_only.yaml, evaluate: [mav2], replay_online_flight: true}
# The paper's figures (real flights), for the side-by-side table.
paper:
  stationary:
    Online: {mse_2d: 0.024, mse_3d: 0.067}
    No SPBC: {mse_2d: 0.026, mse_3d: 0.071}
    No AS-ROI: {mse_2d: 0.036, mse_3d: 0.077}
    MAV 1 only: {mse_2d: 0.061, mse_3d: 0.140}
    MAV 2 only: {mse_2d: 0.079, mse_3d: 0.116}
  moving:
    Online: {mse_2d: 0.030, mse_3d: 0.100, nnd: [91.0, 97.5]}
    No SPBC: {mse_2d: 0.081, mse_3d: 0.132, nnd: [91.0, 92.8]}
    No AS-ROI: {mse_2d: 0.058, mse_3d: 0.147, nnd: [70.4, 63.9]}
    MAV 1 only: {mse_2d: 0.138, mse_3d: 0.218, nnd: [89.5, "-"]}
    MAV 2 only: {mse_2d: 0.245, mse_3d: 0.365, nnd: ["-", 97.7]}
