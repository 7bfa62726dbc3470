fleet: overrides
world:
  nodes:
    - {name: bus, plugin: fake_gain, inputs: {in: "*/det.out"}}
robots:
  - name: mav1
    id: 1
    pipeline: ../good/robot.yaml
    overrides:
      camera.fxx: 1482.0
      cmera.fx: 1.0
      camera.fy: -3
