pipeline: queue
nodes:
  - name: source
    plugin: fake_source
  - name: sink
    plugin: fake_sink
    inputs:
      in: {from: source.out, policy: queue, size: 0}
