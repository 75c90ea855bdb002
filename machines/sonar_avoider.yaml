# yaml-language-server: $schema=../schemas/machine.schema.json
#
# The obstacle-avoider of robot-fsm-spec.txt with an ultrasonic (HC-SR04) distance sensor
# instead of the IR obstacle detector: it slows down under 40 cm and stops, backs off and turns
# under 20 cm, then turns until the way ahead is clear again.
format: 1
name: sonar_avoider
description: >-
  Drives forward, slows down when something is nearer than 40 cm, and under 20 cm stops,
  backs off and turns a random way until the path ahead is clear.
tick: 100ms
initial: Start

inputs:
  Distance:
    type: number
    unit: cm
    range: [0, 400]
    default: 400
    description: HC-SR04 ultrasonic sensor at the front; 400 cm is its far end.

random:
  Rnd_num_generator:
    description: Picks the turn direction.
    values: [0, 1]
    disabled: 0

outputs:
  Left_motor:
    values: [Stop, Slow, Forward, Reverse]
  Right_motor:
    values: [Stop, Slow, Forward, Reverse]

safe_outputs: {Left_motor: Stop, Right_motor: Stop}

states:
  Start:        {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: initial state}
  Move_forward: {outputs: {Left_motor: Forward, Right_motor: Forward}}
  Slow_down:    {outputs: {Left_motor: Slow,    Right_motor: Slow},    description: something within 40 cm}
  Obstacle:     {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: something within 20 cm}
  Move_back:    {outputs: {Left_motor: Reverse, Right_motor: Reverse}}
  Turn_left:    {outputs: {Left_motor: Reverse, Right_motor: Forward}}
  Turn_right:   {outputs: {Left_motor: Forward, Right_motor: Reverse}}

# Guards of one state never hold together: the order is not needed to decide.
transitions:
  - {from: Start,        to: Move_forward, guard: after 3s}
  - {from: Move_forward, to: Obstacle,     guard: Distance < 20}
  - {from: Move_forward, to: Slow_down,    guard: Distance >= 20 and Distance < 40}
  - {from: Slow_down,    to: Obstacle,     guard: Distance < 20}
  - {from: Slow_down,    to: Move_forward, guard: Distance >= 40}
  - {from: Obstacle,     to: Move_back,    guard: after 0.5s}
  - {from: Move_back,    to: Turn_left,    guard: after 0.5s and Rnd_num_generator == 1}
  - {from: Move_back,    to: Turn_right,   guard: after 0.5s and Rnd_num_generator == 0}
  - {from: Turn_left,    to: Move_forward, guard: after 0.5s and Distance >= 40}
  - {from: Turn_left,    to: Slow_down,    guard: after 0.5s and Distance >= 20 and Distance < 40}
  - {from: Turn_right,   to: Move_forward, guard: after 0.5s and Distance >= 40}
  - {from: Turn_right,   to: Slow_down,    guard: after 0.5s and Distance >= 20 and Distance < 40}
