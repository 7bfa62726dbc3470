pipeline: unconnected
nodes:
  - name: source
    plugin: fake_source
  - name: sink
    plugin: fake_sink
