pipeline: good
mode: deterministic
seed: 42
duration_s: 2.5
on_error: continue
executors:
  - {name: gpu, threads: 2}
nodes:
  - name: source
    plugin: fake_source
    tick_hz: 20
    tick_offset_ms: 5
    params: {rate: 5, count: 3}
  - name: gain
    plugin: fake_gain
    executor: gpu
    service_time_ms: 257
    on_error: stop
    params:
      gain: 2          # an int for a double: widened
      mode: square
      weights: [0.5, 1, 2]
      enabled: false
      tags: [a, b]
      ids: [3, 40]       # an integer list
    inputs:
      in: source.out
      bias: {from: source.out, policy: latest}
  - name: queued
    plugin: fake_sink
    inputs:
      in: {from: gain.out, policy: queue, size: 4, overflow: block}
  - name: fanin
    plugin: fake_sink
    inputs:
      in: [source.out, gain.out]
  - name: synced
    plugin: fake_sink
    inputs:
      in: {from: gain.out, policy: sync, tolerance_ms: 5}
  - name: pushed
    plugin: fake_sink
    inputs:
      in: {external: true}
