# The paper's MPC formation controller (plugins/controller/formation_mpc) in place of the
# proportional `formation`, same ports and wiring:
#   build/bin/mcdt run pipelines/two_drones_moving.yaml --overlay pipelines/controllers/formation_mpc.yaml
#   build/bin/mcdt eval pipelines/eval/paper.yaml --overlay pipelines/controllers/formation_mpc.yaml --out DIR
# drone.yaml's `teammates` port is `latest`: with two robots that is the one teammate;
# with more, bind it with `policy: queue` (plugins/controller/formation_mpc/README.md).
overlay: formation_mpc
overrides:
  "*/controller.plugin": formation_mpc
