# Ablation "No AS-ROI": the detector always sees the whole frame, downsampled to its input.
overlay: no_asroi
overrides:
  "*/roi.plugin": full_frame
