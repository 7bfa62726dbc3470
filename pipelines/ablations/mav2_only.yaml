# Ablation "MAV 2 only": as mav1_only, for MAV 2. Evaluate mav2.
overlay: mav2_only
overrides:
  "mav2/rx.loss": 1.0
