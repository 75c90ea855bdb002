# yaml-language-server: $schema=../../schemas/wiring.schema.json
#
# The escape-avoider (machines/escape_avoider.yaml) on the same Raspberry Pi as the
# obstacle-avoider: an FC-51 IR module on GPIO17 (it pulls the line low
# when it sees something, which the machine's encoding reads as Obstacle_detector = true) and
# an L298N-style dual H-bridge driving the two motors. Pin numbers are BCM (GPIO) numbers.
format: 1
machine: escape_avoider

inputs:
  Obstacle_detector: {pin: 17, pull_up: true}   # the FC-51 output is open collector

outputs:
  Left_motor:
    motor: {forward: 5, backward: 6}
    pwm: false                                   # on/off drive; set true (and speed) to slow down
    actions: {Forward: forward, Reverse: backward, Stop: stop}
  Right_motor:
    motor: {forward: 13, backward: 19}
    pwm: false
    actions: {Forward: forward, Reverse: backward, Stop: stop}
