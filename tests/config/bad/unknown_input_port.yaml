pipeline: port
nodes:
  - name: source
    plugin: fake_source
  - name: sink
    plugin: fake_sink
    inputs:
      inn: source.out
