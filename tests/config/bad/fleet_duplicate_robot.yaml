fleet: dup
robots:
  - {name: mav1, id: 1, pipeline: ../good/robot.yaml}
  - {name: mav1, id: 2, pipeline: ../good/robot.yaml}
  - {name: mav3, id: 1, pipeline: ../good/robot.yaml}
world:
  nodes:
    - {name: bus, plugin: fake_gain, inputs: {in: "*/det.out"}}
