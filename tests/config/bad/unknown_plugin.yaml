pipeline: unknown
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gian
    inputs: {in: source.out}
