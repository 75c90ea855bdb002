# yaml-language-server: $schema=../schemas/machine.schema.json
#
# The obstacle-avoider of robot-fsm-spec.txt with one counter added: it escapes the pattern that
# keeps the spec's machine stuck. Near a wall met at a shallow angle, the spec's fixed 0.5 s turn
# (about 72 degrees) drives the robot back at the same wall, again and again. This machine counts
# the obstacles it meets without a clear run in between; at the third, it turns for longer (1.4 s,
# about 200 degrees) and starts counting again. A clear run of 5 s forgets the count.
#
# Everything else is the spec's machine (machines/obstacle_avoider.yaml): the same sensor, motors,
# states, timings and random turn direction.
format: 1
name: escape_avoider
description: >-
  The spec's obstacle-avoider with a counter: after the third obstacle without a 5 s clear run
  in between, it turns for longer to escape the wall it keeps meeting.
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

variables:
  obstacles:
    description: Obstacles met since the last clear run of 5 s (or the last long turn).
    range: [0, 3]
    initial: 0

outputs:
  Left_motor:
    values: [Stop, Forward, Reverse]
  Right_motor:
    values: [Stop, Forward, Reverse]

safe_outputs: {Left_motor: Stop, Right_motor: Stop}

states:
  Start:        {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: initial state}
  Move_forward: {outputs: {Left_motor: Forward, Right_motor: Forward}}
  Move_back:    {outputs: {Left_motor: Reverse, Right_motor: Reverse}}
  Obstacle:     {outputs: {Left_motor: Stop,    Right_motor: Stop},    description: robot has detected an obstacle}
  Turn_left:    {outputs: {Left_motor: Reverse, Right_motor: Forward}}
  Turn_right:   {outputs: {Left_motor: Forward, Right_motor: Reverse}}

transitions:
  - {from: Start,        to: Move_forward, guard: after 3s}
  # Counting needs no guard of its own: check proves the count never passes 3 here.
  - {from: Move_forward, to: Obstacle,     guard: Obstacle_detector, actions: obstacles = obstacles + 1}
  - {from: Move_forward, to: Move_forward, guard: after 5s and obstacles > 0 and not Obstacle_detector,
     actions: obstacles = 0,
     description: a clear run forgets the count}
  - {from: Obstacle,     to: Move_back,    guard: after 0.5s}
  - {from: Move_back,    to: Turn_left,    guard: after 0.5s and Rnd_num_generator == 1}
  - {from: Move_back,    to: Turn_right,   guard: after 0.5s and Rnd_num_generator == 0}
  # The spec's 0.5 s turn, until the third obstacle; then a long turn, and the count starts again.
  - {from: Turn_left,    to: Move_forward, guard: after 0.5s and obstacles < 3 and not Obstacle_detector}
  - {from: Turn_left,    to: Move_forward, guard: after 1.4s and obstacles == 3 and not Obstacle_detector,
     actions: obstacles = 0}
  - {from: Turn_right,   to: Move_forward, guard: after 0.5s and obstacles < 3 and not Obstacle_detector}
  - {from: Turn_right,   to: Move_forward, guard: after 1.4s and obstacles == 3 and not Obstacle_detector,
     actions: obstacles = 0}
