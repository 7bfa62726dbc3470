pipeline: typo
nodes:
  - name: source
    plugin: fake_source
    prams: {rate: 5}
