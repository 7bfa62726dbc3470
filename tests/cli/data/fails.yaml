pipeline: cli_fails
mode: deterministic
duration_s: 1
on_error: stop
nodes:
  - name: ticker
    plugin: test_source
    tick_hz: 10
  - name: thrower
    plugin: test_thrower
    inputs:
      in: ticker.out
