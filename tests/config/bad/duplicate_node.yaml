pipeline: dup
nodes:
  - name: source
    plugin: fake_source
  - name: source
    plugin: fake_source
