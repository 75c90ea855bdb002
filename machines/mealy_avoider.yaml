# yaml-language-server: $schema=../schemas/machine.schema.json
#
# The spec's obstacle-avoider as a Mealy machine (the spec's footnote 2): the turn direction is
# an output of the transition that picks it, so one Turn state does the work of the spec's
# Turn_left and Turn_right; an output a transition does not set holds its value. `fsm-engine convert machines/mealy_avoider.yaml --to moore` splits
# Turn back into the spec's two turning states.
format: 1
name: mealy_avoider
kind: mealy
description: >-
  The obstacle-avoider with Mealy outputs: each transition sets the motors, so a single Turn
  state turns left or right as the transition into it chose.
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

initial_outputs: {Left_motor: Stop, Right_motor: Stop}
safe_outputs: {Left_motor: Stop, Right_motor: Stop}

states:
  Start:        {description: initial state (motors stopped)}
  Move_forward: {}
  Obstacle:     {description: robot has detected an obstacle}
  Move_back:    {}
  Turn:         {description: turning the way the transition into it chose}

transitions:
  - {from: Start,        to: Move_forward, guard: after 3s,
     outputs: {Left_motor: Forward, Right_motor: Forward}}
  - {from: Move_forward, to: Obstacle,     guard: Obstacle_detector,
     outputs: {Left_motor: Stop, Right_motor: Stop}}
  - {from: Obstacle,     to: Move_back,    guard: after 0.5s,
     outputs: {Left_motor: Reverse, Right_motor: Reverse}}
  # Both motors are in reverse here: a turn sets one of them forward, the other one holds.
  - {from: Move_back,    to: Turn,         guard: after 0.5s and Rnd_num_generator == 1,
     description: turn left, outputs: {Right_motor: Forward}}
  - {from: Move_back,    to: Turn,         guard: after 0.5s and Rnd_num_generator == 0,
     description: turn right, outputs: {Left_motor: Forward}}
  - {from: Turn,         to: Move_forward, guard: after 0.5s and not Obstacle_detector,
     outputs: {Left_motor: Forward, Right_motor: Forward}}
