pipeline: rate
nodes:
  - name: source
    plugin: fake_source
    tick_hz: -5
