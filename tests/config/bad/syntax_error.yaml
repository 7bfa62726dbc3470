pipeline: broken
nodes:
  - name: source
    plugin: fake_source
    params: {rate: 5
  - name: sink
