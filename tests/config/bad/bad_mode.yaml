pipeline: mode
mode: fast
nodes:
  - name: source
    plugin: fake_source
