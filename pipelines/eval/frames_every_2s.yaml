# For hog_frames.yaml: the video node writes one frame per robot every 2 s (20 frames at
# the cameras' 10 Hz), enough for the report's drill-down and small on disk.
overlay: frames_every_2s
overrides:
  "world/video.every_n": 20
