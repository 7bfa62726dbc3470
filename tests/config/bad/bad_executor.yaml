pipeline: exec
executors:
  - {name: gpu, threads: 1}
nodes:
  - name: source
    plugin: fake_source
    executor: gpus
