pipeline: param
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params:
      gian: 2
    inputs: {in: source.out}
