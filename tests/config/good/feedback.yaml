pipeline: loop
nodes:
  - name: source
    plugin: fake_source
    tick_hz: 10
  - name: fuse
    plugin: fake_fuse
    inputs:
      meas: source.out
      roi: {from: policy.out, feedback: true, max_staleness_ms: 500}
  - name: policy
    plugin: fake_gain
    inputs:
      in: fuse.out
