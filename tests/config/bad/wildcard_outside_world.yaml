pipeline: wildcard
nodes:
  - name: sink
    plugin: fake_sink
    inputs:
      in: "*/det.out"
