fleet: two_drones
mode: deterministic
seed: 7
duration_s: 120
world:
  nodes:
    - name: bus
      plugin: fake_gain
      inputs:
        in: {from: "*/det.out"}
    - name: recorder
      plugin: fake_sink
      inputs:
        in: "*/fuse.out"
transport: {plugin: fake_sink, inputs: {in: world/bus.out}}
robots:
  - name: mav1
    id: 1
    pipeline: robot.yaml
    overrides:
      camera.fx: 1482.0
      det.gain: 3
  - name: mav2
    id: 2
    pipeline: robot.yaml
