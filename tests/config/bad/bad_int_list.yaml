pipeline: int_list
nodes:
  - name: source
    plugin: fake_source
  - name: gain
    plugin: fake_gain
    params:
      ids: [1, 2.5]
    inputs: {in: source.out}
