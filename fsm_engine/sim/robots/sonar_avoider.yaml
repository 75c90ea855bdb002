# yaml-language-server: $schema=../../../schemas/robot.schema.json
#
# The simulated robot for machines/sonar_avoider.yaml: the obstacle-avoider's 20 cm robot with an
# HC-SR04 ultrasonic sensor in front instead of the IR module, and a Slow speed. `fsm-engine
# simulate machines/sonar_avoider.yaml` picks this file for a machine named sonar_avoider.
format: 1
description: A 20 cm two-wheeled robot with an HC-SR04 ultrasonic distance sensor in front.
body:
  radius: 0.1        # m: the robot is a disc 20 cm across
  wheel_base: 0.16   # m between the wheels
wheels:
  left:
    output: Left_motor
    speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0.0}   # m/s
  right:
    output: Right_motor
    speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0.0}
sensors:
  Distance:
    type: range
    max: 4.0         # m beyond the front edge: 400 cm, the top of Distance's range
    cone: 30         # degrees, full width: the HC-SR04's measuring angle
    rays: 7
    near: 0.2        # the summary counts an obstacle seen under 20 cm (the machine's Obstacle)
