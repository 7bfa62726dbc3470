# Ablation "MAV 1 only": MAV 1 receives nothing from its teammate, so its track uses its
# own detections alone (AS-ROI still on). The world and MAV 2 are unchanged, so the run
# is paired with the others of the same seed. Evaluate mav1.
overlay: mav1_only
overrides:
  "mav1/rx.loss": 1.0
