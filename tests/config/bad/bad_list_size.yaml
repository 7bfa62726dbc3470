pipeline: list
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params:
      weights: [1, 2]
    inputs: {in: source.out}
