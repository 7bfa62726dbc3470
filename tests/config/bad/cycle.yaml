pipeline: cycle
nodes:
  - name: source
    plugin: fake_source
  - name: fuse
    plugin: fake_fuse
    inputs:
      meas: source.out
      roi: policy.out
  - name: policy
    plugin: fake_gain
    inputs:
      in: fuse.out
