pipeline: name
nodes:
  - name: 1st-source
    plugin: fake_source
