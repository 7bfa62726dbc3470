pipeline: drone
mode: realtime      # ignored inside a fleet
seed: 99            # ignored inside a fleet
executors:
  - {name: gpu, threads: 1}
nodes:
  - name: camera
    plugin: fake_camera
    tick_hz: 30
  - name: det
    plugin: fake_gain
    executor: gpu
    inputs:
      in: camera.frame
  - name: fuse
    plugin: fake_fuse
    inputs:
      meas: {from: world/bus.out, accept: others}
      roi: {from: det.out}
