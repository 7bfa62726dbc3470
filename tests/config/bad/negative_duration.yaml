pipeline: duration
duration_s: -1
nodes:
  - name: source
    plugin: fake_source
