fleet: missing
robots:
  - name: mav1
    id: 1
    pipeline: no_such_robot.yaml
