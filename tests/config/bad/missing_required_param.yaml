pipeline: required
nodes:
  - name: source
    plugin: fake_source
  - name: thresh
    plugin: fake_required
    inputs: {in: source.out}
