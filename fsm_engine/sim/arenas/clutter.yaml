# yaml-language-server: $schema=../../../schemas/arena.schema.json
# The default arena: a room with furniture, so the robot has to turn away every few metres.
format: 1
name: clutter
description: A 4 m x 3 m room with boxes and posts to avoid.
size: {width: 4.0, height: 3.0}
start: {x: 0.5, y: 0.5, heading: 20}
obstacles:
  - {box: {x: 1.4, y: 1.9, width: 0.6, height: 0.4}}
  - {box: {x: 2.9, y: 0.8, width: 0.4, height: 0.8}}
  - {box: {x: 3.4, y: 2.4, width: 0.5, height: 0.3}}
  - {box: {x: 0.25, y: 2.3, width: 0.5, height: 0.2}}
  - {circle: {x: 2.1, y: 1.2, radius: 0.15}}
  - {circle: {x: 2.4, y: 2.5, radius: 0.12}}
  - {circle: {x: 0.9, y: 1.0, radius: 0.1}}
