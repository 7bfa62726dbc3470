pipeline: type
nodes:
  - name: source
    plugin: fake_source
    params:
      count: 2.5
      rate: fast
