overlay: typo
overrides:
  "doubler.gian": 3
