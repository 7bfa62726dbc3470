# Annotated frames in the evaluation report: the moving-person fleet on rendered pixels
# with HOG (two_drones_moving_hog_video.yaml). `mcdt eval` points its video_writer node
# at <out>/frames/<scenario>_<dataset>_seed<N>/ (PNGs) and index.html shows a few per
# robot beside the run's map. ~1-2 s of wall time per simulated second on 2 cores.
#
#   build/bin/mcdt eval pipelines/eval/hog_frames.yaml --out eval-hog
evaluation: hog_frames
duration_s: 20
seeds: 1
scenarios:
  - {name: moving_hog, fleet: ../two_drones_moving_hog_video.yaml, reference: square, square_side: 3.0}
datasets:
  - {name: Online, overlay: frames_every_2s.yaml, evaluate: [mav1, mav2]}
