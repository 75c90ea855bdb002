# yaml-language-server: $schema=../../../schemas/arena.schema.json
# A long narrow corridor with two posts and a half wall: turning room is short.
format: 1
name: corridor
description: A 6 m x 1.2 m corridor with two posts and a half wall.
size: {width: 6.0, height: 1.2}
start: {x: 0.4, y: 0.6, heading: 0}
obstacles:
  - {circle: {x: 1.8, y: 0.45, radius: 0.12}}
  - {box: {x: 3.2, y: 0.95, width: 0.15, height: 0.5}}
  - {circle: {x: 4.6, y: 0.7, radius: 0.12}}
