pipeline: nan
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params:
      gain: .nan
    inputs: {in: source.out}
