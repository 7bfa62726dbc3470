pipeline: choice
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params: {mode: cubic}
    inputs: {in: source.out}
