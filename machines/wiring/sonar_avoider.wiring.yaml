# yaml-language-server: $schema=../../schemas/wiring.schema.json
#
# The sonar avoider on a Raspberry Pi: an HC-SR04 ultrasonic sensor (its 5 V echo line through a
# voltage divider to GPIO24, trigger on GPIO23) and an L298N-style dual H-bridge driving the two
# motors with PWM, so Slow can be half speed. Pin numbers are BCM (GPIO) numbers.
format: 1
machine: sonar_avoider

inputs:
  Distance:
    distance: {echo: 24, trigger: 23}   # metres -> cm; capped at 4 m, the top of the range

outputs:
  Left_motor:
    motor: {forward: 5, backward: 6}
    speeds: {Slow: 0.5}                 # Forward and Reverse: full speed
    actions: {Forward: forward, Slow: forward, Reverse: backward, Stop: stop}
  Right_motor:
    motor: {forward: 13, backward: 19}
    speeds: {Slow: 0.5}
    actions: {Forward: forward, Slow: forward, Reverse: backward, Stop: stop}
