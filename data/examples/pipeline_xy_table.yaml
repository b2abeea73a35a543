# The whole commissioning loop on the actual XY-table (5.1), with no external data:
#   simulate  a PD run of the "true" table (P1..P4 = 46.5 kg, 4.3 kg, 50 N, 15 N) with encoder
#             quantisation and noise at 1 kHz -> log.csv (identify_xy_table_sim.yaml)
#   identify  IDIM of P1..P4 from that log -> fitted.yaml (identify_xy_table_idim.yaml), checked
#             against the truth (pipeline_xy_table_expected.yaml)
#   design    PD gains on the fitted model (design_pipeline_xy_table.yaml) -> controller.yaml
#   emit      ros2_control parameters, a C header and a YAML summary of the designed gains
#   poles     frozen-time closed-loop poles of the designed loop
#   adaptune pipeline data/examples/pipeline_xy_table.yaml -d xy_table_out
description: "XY-table: synthesised PD log -> IDIM fit -> PD design on the fit -> emit, poles"
simulate:
  config: identify_xy_table_sim.yaml
identify:
  spec: identify_xy_table_idim.yaml
  log_field: runs.0.file                # the spec field that receives log.csv
  expect: pipeline_xy_table_expected.yaml
design:
  problem: design_pipeline_xy_table.yaml
  fitted_parameters: [controller, plant]   # P1..P4 -> controller.model_parameters; P1, P2 -> plant.parameters
  expect_objective_max: 3.0             # mean |e| x + y over the third cycle [mm], worst scenario
emit:
  formats: [yaml, ros2_control, header]
  name: xy_table_pd
poles:
  at_s: [0.01, 1.0]                      # start of the motion, and mid-cycle
  mode: pd
