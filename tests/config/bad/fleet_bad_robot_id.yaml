fleet: ids
world:
  nodes:
    - {name: bus, plugin: fake_gain, inputs: {in: "*/det.out"}}
robots:
  - {name: mav1, id: 0, pipeline: ../good/robot.yaml}
  - {name: mav2, id: two, pipeline: ../good/robot.yaml}
