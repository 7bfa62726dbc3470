# Ablation "No SPBC": the self-pose bias is not corrected (the bias node publishes zero).
#   build/bin/mcdt run pipelines/two_drones_moving.yaml --overlay pipelines/ablations/no_spbc.yaml
overlay: no_spbc
overrides:
  "*/bias.plugin": no_bias
