# yaml-language-server: $schema=../../../schemas/arena.schema.json
# A line-follower track: a loop of black tape, 2 cm wide, round the middle of an empty room.
format: 1
name: track
description: An empty 4 m x 3 m room with a closed loop of tape (2.8 m x 1.8 m, rounded corners).
size: {width: 4.0, height: 3.0}
start: {x: 2.0, y: 0.6, heading: 0}
lines:
  - width: 0.02
    closed: true
    points: [
      [2.9, 0.6], [3.029, 0.617], [3.15, 0.667], [3.254, 0.746], [3.333, 0.85], [3.383, 0.971],
      [3.4, 1.1], [3.4, 1.9], [3.383, 2.029], [3.333, 2.15], [3.254, 2.254], [3.15, 2.333],
      [3.029, 2.383], [2.9, 2.4], [1.1, 2.4], [0.971, 2.383], [0.85, 2.333], [0.746, 2.254],
      [0.667, 2.15], [0.617, 2.029], [0.6, 1.9], [0.6, 1.1], [0.617, 0.971], [0.667, 0.85],
      [0.746, 0.746], [0.85, 0.667], [0.971, 0.617], [1.1, 0.6]]
