pipeline: inf
nodes:
  - name: source
    plugin: fake_source
    service_time_ms: .inf
