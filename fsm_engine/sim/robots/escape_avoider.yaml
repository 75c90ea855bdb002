# yaml-language-server: $schema=../../../schemas/robot.schema.json
#
# The simulated robot for machines/escape_avoider.yaml: the obstacle-avoider's robot (a small
# two-wheeled robot with an IR obstacle module in front), so the two machines compare. `fsm-engine simulate` picks this file for a machine named
# escape_avoider; pass --robot FILE for another machine of the same shape.
format: 1
description: A 20 cm two-wheeled robot with an active-low IR obstacle detector.
body:
  radius: 0.1        # m: the robot is a disc 20 cm across
  wheel_base: 0.16   # m between the wheels
wheels:
  left:
    output: Left_motor
    speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0.0}   # m/s
  right:
    output: Right_motor
    speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0.0}
sensors:
  Obstacle_detector:
    type: obstacle_cone
    range: 0.25      # m beyond the robot's front edge
    cone: 50         # degrees, full width
    rays: 5
    obstacle: 0      # active low: raw 0 = obstacle detected
    clear: 1
