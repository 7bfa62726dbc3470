pipeline: range
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params:
      gain: 30
    inputs: {in: source.out}
