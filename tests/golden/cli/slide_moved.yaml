# a grasp reached after the slide and, on the first move's hardware_failure, without it: where
# the tile is at the grasp is ambiguous (MPC509); the approach, after the slide only, is planned
# at the slide's target
statemachine:
  name: slide_moved
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: tile, shape: box, size: [0.05, 0.05, 0.03], mass: 0.1, position: [0.1, 0.6, 0.015], approach: [0, 0, -1]}
  states:
    - {name: above, type: move, movement: free, hand_shape: closed, object: tile, distance: 0.08}
    - {name: slide_it, type: slide, object: tile, hand_shape: closed, path: [{position: [0.25, 0.6, 0.015]}], force_range: [3, 10]}
    - {name: approach, type: move, movement: free, hand_shape: open, object: tile, distance: 0.1}
    - {name: grasp, type: grasp, object: tile}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: above, destination: slide_it, events: [success]}
    - {origin: above, destination: grasp, events: [hardware_failure]}
    - {origin: above, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: slide_it, destination: approach, events: [success]}
    - {origin: slide_it, destination: fail_end, events: [failure]}
    - {origin: slide_it, destination: fail_end, events: [{timeout: {duration: 30}}]}
    - {origin: approach, destination: grasp, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: grasp, destination: success_end, events: [success]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 25}}]}
