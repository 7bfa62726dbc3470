pipeline: from
nodes:
  - name: source
    plugin: fake_source
  - name: sink
    plugin: fake_sink
    inputs:
      in: source.ot
