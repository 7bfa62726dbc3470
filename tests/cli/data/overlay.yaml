overlay: triple
overrides:
  "doubler.gain": 3
