# yaml-language-server: $schema=../schemas/machine.schema.json
#
# The obstacle-avoiding robot of TeamUR, from robot-fsm-spec.txt.
#
# How the spec's slips are resolved here:
# - The output table lists Move_back twice with the same row (Reverse, Reverse); it appears once.
# - "Froward" in the Turn_left and Turn_right rows is the output value Forward.
# - The transition table's "Turn_Left" is the state Turn_left of the state list.
# - Every "Timer=Xs elapsed" is time in the current state (the timer restarts on entering a
#   state), written `after Xs`; Timer_100ms is the tick period.
# - Obstacle_detector=True/False in the rules is the logical value; the sensor is active low
#   (raw 0 = obstacle detected, raw 1 = no obstacle), declared in `encoding`.
# - Rnd_num_generator = 1 turns left and = 0 turns right; with the RNG disabled it reads 0.
format: 1
name: obstacle_avoider
description: >-
  Drives forward, and when the obstacle detector fires it stops, backs off, and turns a
  random way until the path is clear.
tick: 100ms
initial: Start

inputs:
  Obstacle_detector:
    type: bool
    description: IR obstacle module in front of the robot (active low).
    encoding:
      - {raw: 0, value: true}   # obstacle_detected=0
      - {raw: 1, value: false}  # no_obstacle_detected=1
    default: 1

random:
  Rnd_num_generator:
    description: Picks the turn direction.
    values: [0, 1]
    disabled: 0

outputs:
  Left_motor:
    values: [Stop, Forward, Reverse]
  Right_motor:
    values: [Stop, Forward, Reverse]

safe_outputs: {Left_motor: Stop, Right_motor: Stop}

# Outputs depend on state (Moore): the spec's first table.
states:
  Start:        {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: initial state}
  Move_forward: {outputs: {Left_motor: Forward, Right_motor: Forward}}
  Move_back:    {outputs: {Left_motor: Reverse, Right_motor: Reverse}}
  Obstacle:     {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: robot has detected an obstacle}
  Turn_left:    {outputs: {Left_motor: Reverse, Right_motor: Forward}}
  Turn_right:   {outputs: {Left_motor: Forward, Right_motor: Reverse}}

# The spec's second table; a state's transitions are tried in this order.
transitions:
  - {from: Start,        to: Move_forward, guard: after 3s}
  - {from: Move_forward, to: Obstacle,     guard: Obstacle_detector}
  - {from: Obstacle,     to: Move_back,    guard: after 0.5s}
  - {from: Move_back,    to: Turn_left,    guard: after 0.5s and Rnd_num_generator == 1}
  - {from: Move_back,    to: Turn_right,   guard: after 0.5s and Rnd_num_generator == 0}
  - {from: Turn_left,    to: Move_forward, guard: after 0.5s and not Obstacle_detector}
  - {from: Turn_right,   to: Move_forward, guard: after 0.5s and not Obstacle_detector}
